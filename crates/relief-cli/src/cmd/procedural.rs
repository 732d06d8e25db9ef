//! `relief procedural`: seamless materials (albedo, height, normal PNGs) from a seed.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use relief_core::bake::BitDepth;
use relief_core::material::NormalConvention;
use relief_core::procedural::{PatternParams, ProceduralKind, Recipe, write_recipe};

use super::choice::choice;

/// `N` (square) or `WIDTHxHEIGHT`, each side 1 to 16384.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TextureSize {
    pub width: u32,
    pub height: u32,
}

fn parse_size(s: &str) -> Result<TextureSize, String> {
    let side = |v: &str| -> Result<u32, String> {
        let v = v.trim();
        match v.parse::<u32>() {
            Ok(n) if (1..=16384).contains(&n) => Ok(n),
            Ok(n) => Err(format!("{n} is not in 1..=16384")),
            Err(_) => Err(format!(
                "expected N or WIDTHxHEIGHT (e.g. 512 or 300x200), each side 1 to 16384, not '{s}'"
            )),
        }
    };
    match s.split_once(['x', 'X', '×']) {
        Some((w, h)) => Ok(TextureSize {
            width: side(w)?,
            height: side(h)?,
        }),
        None => {
            let n = side(s)?;
            Ok(TextureSize {
                width: n,
                height: n,
            })
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which materials (several make a batch).
    #[arg(value_parser = choice::<ProceduralKind>(), required = true, num_args = 1..)]
    pub kinds: Vec<ProceduralKind>,
    /// Size in texels: N for N×N, or WIDTHxHEIGHT (e.g. 300x200). The pattern spans the
    /// texture once, so any shape tiles; on a non-square texture its elements stretch along
    /// the longer side (give more of them with --count/--per-row to compensate).
    #[arg(long, default_value = "1024", value_parser = parse_size)]
    pub size: TextureSize,
    /// Same seed, same textures.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Green channel of the normal map: opengl (green up) or directx (green down).
    #[arg(long, default_value = "opengl", value_parser = choice::<NormalConvention>())]
    pub convention: NormalConvention,
    /// Bits per channel of the normal map (the height map is always 16-bit).
    #[arg(long, default_value = "8", value_parser = super::choice::bits())]
    pub bits: BitDepth,
    /// How many elements across the texture: bricks' courses top to bottom (default 10),
    /// tiles per side (4), cobblestones per side (7), rivet panels per side (2).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub count: Option<u32>,
    /// Bricks only: bricks per course (default 4). With --count it sets the brick's
    /// proportions: 10 courses of 4 give bricks 2.5 times as long as high on a square.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub per_row: Option<u32>,
    /// Width of the joints as a fraction of the texture's side: bricks' mortar (default
    /// 0.0055), tiles' grout (0.004), the gaps between cobblestones (0.006), rivet panels'
    /// seams (0.005). Wider joints show more of the recessed mortar colour.
    #[arg(long)]
    pub joint: Option<f32>,
    /// Bricks and tiles: width of the rounded edge from joint to top, as a fraction of the
    /// side (bricks 0.010, tiles 0.008); 0 gives sharp steps, larger values pillowy tops.
    #[arg(long)]
    pub bevel: Option<f32>,
    /// Multiplies the surface noise (grain, wobbly edges, mottling; default 1): 0 gives smooth
    /// tops and straight edges, 2 twice the bumps.
    #[arg(long)]
    pub roughness: Option<f32>,
    /// Rivets only: rivets along each side of a panel (default 8), which sets their spacing.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub rivets: Option<u32>,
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

/// The recipe of `kind` from the arguments; a parameter `kind` has no use for is an error.
fn recipe(args: &Args, kind: ProceduralKind) -> anyhow::Result<Recipe> {
    let mut params = PatternParams::defaults(kind);
    let given: [(&str, bool); 6] = [
        ("count", args.count.is_some()),
        ("per-row", args.per_row.is_some()),
        ("joint", args.joint.is_some()),
        ("bevel", args.bevel.is_some()),
        ("roughness", args.roughness.is_some()),
        ("rivets", args.rivets.is_some()),
    ];
    let known = PatternParams::names(kind);
    if let Some((name, _)) = given.iter().find(|(n, g)| *g && !known.contains(n)) {
        bail!(
            "--{name} does not apply to {kind}, whose parameters are {}",
            known
                .iter()
                .map(|n| format!("--{n}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    params.count = args.count.unwrap_or(params.count);
    params.per_row = args.per_row.unwrap_or(params.per_row);
    params.joint = args.joint.unwrap_or(params.joint);
    params.bevel = args.bevel.unwrap_or(params.bevel);
    params.roughness = args.roughness.unwrap_or(params.roughness);
    params.rivets = args.rivets.unwrap_or(params.rivets);
    params.check()?;
    Ok(Recipe {
        params,
        convention: args.convention,
        bits: args.bits,
        ..Recipe::new(kind, 1, args.seed).sized(args.size.width, args.size.height)
    })
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let plans: Vec<(Recipe, [PathBuf; 3])> = args
        .kinds
        .iter()
        .map(|&k| Ok((recipe(&args, k)?, paths(&args.output, k)?)))
        .collect::<anyhow::Result<_>>()?;
    // Refused before any folder is made: a run over its budget leaves nothing behind.
    for (r, _) in &plans {
        drop(
            relief_core::procedural::reserve(r.kind, r.width.max(r.height))
                .with_context(|| format!("relief procedural {}", r.kind))?,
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
        |(r, _)| r.kind.to_string(),
        "generated",
        batch,
        |(recipe, paths)| {
            let kind = recipe.kind;
            // Band by band into the files: no map is held whole, whatever the size.
            let strength =
                write_recipe(recipe, paths).with_context(|| format!("relief procedural {kind}"))?;
            let mut s = String::new();
            for p in paths {
                s.push_str(&format!("wrote {}\n", p.display()));
            }
            s.push_str(&format!(
                "normals baked at depth {} (strength {strength:.2} per texel, {} convention, {})",
                kind.depth(),
                match recipe.convention {
                    NormalConvention::OpenGl => "OpenGL",
                    NormalConvention::DirectX => "DirectX",
                },
                match recipe.bits {
                    BitDepth::Eight => "8-bit",
                    BitDepth::Sixteen => "16-bit",
                }
            ));
            Ok(s)
        },
    )
}
