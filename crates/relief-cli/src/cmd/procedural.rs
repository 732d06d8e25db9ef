//! `relief procedural`: a seamless material (albedo, height, normal PNGs) from a seed.

use std::path::PathBuf;

use anyhow::Context;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use relief_core::procedural::{ProceduralKind, generate};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which material.
    #[arg(value_parser = PossibleValuesParser::new(ProceduralKind::ALL.map(|k| k.name()))
        .map(|s| s.parse::<ProceduralKind>().expect("listed values parse")))]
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
    if args.output.exists() && !args.output.is_dir() {
        anyhow::bail!(
            "cannot write into {}: it is not a directory",
            args.output.display()
        );
    }
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("cannot create {}", args.output.display()))?;
    let material = generate(args.kind, args.size, args.seed);
    let paths = material
        .save(&args.output, args.kind.name())
        .with_context(|| format!("relief procedural {}", args.kind))?;
    for p in paths {
        crate::output::status!("wrote {}", p.display());
    }
    crate::output::status!(
        "normals baked at strength {:.2} (OpenGL convention)",
        material.strength
    );
    Ok(())
}
