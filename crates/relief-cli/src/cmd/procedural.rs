//! `relief procedural`: seamless materials (albedo, height, normal PNGs) from a seed.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use relief_core::procedural::{ProceduralKind, write_pngs_to};

use super::choice::choice;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which materials (several make a batch).
    #[arg(value_parser = choice::<ProceduralKind>(), required = true, num_args = 1..)]
    pub kinds: Vec<ProceduralKind>,
    /// Width and height in texels.
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub size: u32,
    /// Same seed, same textures.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A folder to write KIND_albedo.png, KIND_height.png and KIND_normal.png into (created if
    /// missing), or a pattern naming each file with {kind} and {map} (e.g. out/{kind}-{map}.png).
    #[arg(short, long, default_value = ".")]
    pub output: PathBuf,
}

const MAPS: [&str; 3] = ["albedo", "height", "normal"];

/// The three outputs of `kind`: from the pattern, or in the folder.
fn paths(output: &Path, kind: ProceduralKind) -> anyhow::Result<[PathBuf; 3]> {
    let text = output.to_string_lossy();
    if text.contains("{map}") {
        if !text.to_ascii_lowercase().ends_with(".png") {
            bail!("relief procedural writes PNG: the pattern {text} must end in .png");
        }
        return Ok(
            MAPS.map(|m| PathBuf::from(text.replace("{kind}", kind.name()).replace("{map}", m)))
        );
    }
    if text.contains("{kind}") {
        bail!("the pattern {text} needs {{map}} too: the three maps would overwrite each other");
    }
    let looks_like_file = output.extension().is_some_and(|e| {
        relief_core::texture::OutputFormat::from_path(Path::new(&format!(
            "x.{}",
            e.to_string_lossy()
        )))
        .is_ok()
    });
    if looks_like_file && !output.is_dir() {
        bail!(
            "-o {} looks like a file name, but relief procedural writes three maps: give a folder (e.g. out/) or a pattern with {{map}} (e.g. out/{{kind}}_{{map}}.png)",
            output.display()
        );
    }
    if output.exists() && !output.is_dir() {
        bail!(
            "cannot write into {}: it is not a directory",
            output.display()
        );
    }
    Ok(MAPS.map(|m| output.join(format!("{}_{m}.png", kind.name()))))
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let plans: Vec<(ProceduralKind, [PathBuf; 3])> = args
        .kinds
        .iter()
        .map(|&k| Ok((k, paths(&args.output, k)?)))
        .collect::<anyhow::Result<_>>()?;
    // Refused before any folder is made: a run over its budget leaves nothing behind.
    for (kind, _) in &plans {
        drop(
            relief_core::procedural::reserve(*kind, args.size)
                .with_context(|| format!("relief procedural {kind}"))?,
        );
    }
    for (_, p) in &plans {
        for dir in p
            .iter()
            .filter_map(|p| p.parent())
            .filter(|d| !d.as_os_str().is_empty())
        {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
    }
    let batch = plans.len() > 1;
    super::batch::run(
        &plans,
        |(k, _)| k.to_string(),
        "generated",
        batch,
        |(kind, paths)| {
            // Band by band into the files: no map is held whole, whatever the size.
            let strength = write_pngs_to(*kind, args.size, args.seed, paths)
                .with_context(|| format!("relief procedural {kind}"))?;
            let mut s = String::new();
            for p in paths {
                s.push_str(&format!("wrote {}\n", p.display()));
            }
            s.push_str(&format!(
                "normals baked at depth {} (strength {strength:.2} per texel, OpenGL convention)",
                kind.depth()
            ));
            Ok(s)
        },
    )
}
