//! `relief doctor`: what a map is (colour photo, height map or normal map), and what is wrong
//! with it, one line each; for one file or a batch.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Context;
use relief_core::doctor::{Examination, MapKind, examine_file};

use super::choice::choice;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The maps to examine; folders stand for the images in them.
    #[arg(required = true, num_args = 1..)]
    pub maps: Vec<PathBuf>,
    /// Examine them as normal or height maps (default: what each looks like).
    #[arg(long, value_parser = choice::<MapKind>())]
    pub role: Option<MapKind>,
    /// Exit with status 1 when any finding is a warning (for pipelines that must not pass a
    /// bad map on).
    #[arg(long)]
    pub strict: bool,
    /// Print the verdicts as JSON (one array of objects) instead of lines.
    #[arg(long)]
    pub json: bool,
}

/// Prints the findings of every map; fails on an unreadable file, and with --strict on any
/// warning.
pub fn run(args: Args) -> anyhow::Result<()> {
    let (maps, batch) = super::batch::expand(&args.maps)?;
    let warned = AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    let examined = super::batch::run(
        &maps,
        |p| p.display().to_string(),
        "examined",
        batch && !args.json,
        |map| {
            let e = examine_file(map, args.role)
                .with_context(|| format!("relief doctor {}", map.display()))?;
            if e.warnings() > 0 {
                warned.fetch_add(1, Ordering::Relaxed);
            }
            if args.json {
                results.lock().expect("not poisoned").push((map.clone(), e));
                Ok(String::new())
            } else {
                Ok(lines(map, &e))
            }
        },
    );
    if args.json {
        let mut all = results.into_inner().expect("not poisoned");
        all.sort_by(|a, b| a.0.cmp(&b.0));
        let doc: Vec<_> = all.iter().map(|(p, e)| json(p, e)).collect();
        crate::output::out!("{}", serde_json::to_string_pretty(&doc)?);
    }
    examined?;
    let warned = warned.into_inner();
    if args.strict && warned > 0 {
        anyhow::bail!("--strict: {warned} of {} maps have warnings", maps.len());
    }
    Ok(())
}

fn lines(map: &std::path::Path, e: &Examination) -> String {
    let kind = match e.kind {
        Some(MapKind::Normal) => "as a normal map",
        Some(MapKind::Height) => "as a height map",
        None => "as neither a normal nor a height map",
    };
    let mut s = format!(
        "{} ({kind}):\n  looks like {}",
        map.display(),
        e.looks.describe()
    );
    for f in &e.findings {
        s.push_str(&format!("\n  {f}"));
    }
    s
}

fn json(map: &std::path::Path, e: &Examination) -> serde_json::Value {
    let findings: Vec<_> = e
        .findings
        .iter()
        .map(|f| {
            let text = f.to_string();
            let text = text
                .strip_prefix("warning: ")
                .or_else(|| text.strip_prefix("ok: "))
                .unwrap_or(&text)
                .to_owned();
            serde_json::json!({ "warning": f.is_problem(), "text": text })
        })
        .collect();
    serde_json::json!({
        "file": map.display().to_string(),
        "looks": e.looks.name(),
        "examined_as": e.kind.map(|k| k.to_string()),
        "warnings": e.warnings(),
        "findings": findings,
    })
}
