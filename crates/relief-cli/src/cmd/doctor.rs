//! `relief doctor`: what a normal or height map is, and what is wrong with it, one line each.

use std::path::PathBuf;

use anyhow::Context;
use relief_core::doctor::{MapKind, diagnose_file};

use super::choice::choice;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map to examine.
    pub map: PathBuf,
    /// Examine it as a normal or a height map (default: height if grey, normal otherwise).
    #[arg(long, value_parser = choice::<MapKind>())]
    pub role: Option<MapKind>,
    /// Print the findings as JSON on standard output.
    #[arg(long)]
    pub json: bool,
}

/// Prints one line per finding and succeeds whatever they say: only an unreadable file fails.
pub fn run(args: Args) -> anyhow::Result<()> {
    let (kind, findings) = diagnose_file(&args.map, args.role)
        .with_context(|| format!("relief doctor {}", args.map.display()))?;
    let kind = match kind {
        MapKind::Normal => "normal map",
        MapKind::Height => "height map",
    };
    if args.json {
        let report = serde_json::json!({
            "map": args.map.display().to_string(),
            "kind": kind,
            "findings": findings.iter().map(ToString::to_string).collect::<Vec<_>>(),
        });
        crate::output::out!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    crate::output::out!("{} (as a {kind}):", args.map.display());
    for finding in findings {
        crate::output::out!("  {finding}");
    }
    Ok(())
}
