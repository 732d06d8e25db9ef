//! `relief procedural`: a seamless material (albedo, height, normal PNGs) from a seed.

use std::path::PathBuf;

use anyhow::Context;
use relief_core::procedural::{ProceduralKind, write_pngs};

use super::choice::choice;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which material.
    #[arg(value_parser = choice::<ProceduralKind>())]
    pub kind: ProceduralKind,
    /// Width and height in texels.
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub size: u32,
    /// Same seed, same textures.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Folder to write KIND_albedo.png, KIND_height.png and KIND_normal.png into (created if missing).
    #[arg(short, long, default_value = ".")]
    pub output: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    // Refused before the folder is made: a run over its budget leaves nothing behind.
    drop(
        relief_core::procedural::reserve(args.kind, args.size)
            .with_context(|| format!("relief procedural {}", args.kind))?,
    );
    if args.output.exists() && !args.output.is_dir() {
        anyhow::bail!(
            "cannot write into {}: it is not a directory",
            args.output.display()
        );
    }
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("cannot create {}", args.output.display()))?;
    // Band by band into the files: no map is held whole, whatever the size.
    let (paths, strength) = write_pngs(
        args.kind,
        args.size,
        args.seed,
        &args.output,
        args.kind.name(),
    )
    .with_context(|| format!("relief procedural {}", args.kind))?;
    for p in paths {
        crate::output::status!("wrote {}", p.display());
    }
    crate::output::status!("normals baked at strength {strength:.2} (OpenGL convention)");
    Ok(())
}
