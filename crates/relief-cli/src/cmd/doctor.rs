//! `relief doctor`: what a normal or height map is, and what is wrong with it, one line each.

use std::path::PathBuf;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use relief_core::doctor::{MapKind, diagnose_file};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map to examine.
    pub map: PathBuf,
    /// Examine it as a normal or a height map (default: height if grey, normal otherwise).
    #[arg(long,
        value_parser = PossibleValuesParser::new(["normal", "height"])
            .map(|s| if s == "height" { MapKind::Height } else { MapKind::Normal }))]
    pub role: Option<MapKind>,
}

/// Prints one line per finding and succeeds whatever they say: only an unreadable file fails.
pub fn run(args: Args) -> anyhow::Result<()> {
    // The error's message already names its cause: rebuilt from the message, so that a
    // `{:#}` chain does not print the cause twice.
    let (kind, findings) = diagnose_file(&args.map, args.role)
        .map_err(|e| anyhow::anyhow!("relief doctor {}: {e}", args.map.display()))?;
    let kind = match kind {
        MapKind::Normal => "normal map",
        MapKind::Height => "height map",
    };
    println!("{} (as a {kind}):", args.map.display());
    for finding in findings {
        println!("  {finding}");
    }
    Ok(())
}
