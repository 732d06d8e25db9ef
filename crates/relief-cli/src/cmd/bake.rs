//! `relief bake`: height map to tangent-space normal map, or back with `--to-height`.

use std::path::PathBuf;
use std::time::Duration;

use super::choice::choice;
use anyhow::Context;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use indicatif::{ProgressBar, ProgressStyle};
use relief_core::bake::io::{BakeFileOptions, BakeStage, bake_file};
use relief_core::bake::{BakeOptions, BitDepth, Kernel, Wrap};
use relief_core::material::NormalConvention;

/// Images at least this large (in texels) get a progress bar.
const PROGRESS_TEXELS: u64 = 2048 * 2048;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Height map to read (white = high), or a normal map with --to-height.
    pub input: PathBuf,
    /// Where to write the result (PNG), `-` for standard output; never the input itself.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Slope scale: n = normalize(−s·∂h/∂x, −s·∂h/∂y, 1), derivatives in height units per texel.
    #[arg(long, default_value_t = 1.0, value_parser = parse_strength)]
    pub strength: f32,
    /// Derivative estimate.
    #[arg(long, default_value = "central", value_parser = choice::<Kernel>())]
    pub kernel: Kernel,
    /// What lies beyond the edges: repeat for tiling maps, clamp otherwise.
    #[arg(long, default_value = "repeat", value_parser = choice::<Wrap>())]
    pub wrap: Wrap,
    /// Green channel convention of the normal map: opengl (green up) or directx (green down).
    #[arg(long, default_value = "opengl", value_parser = choice::<NormalConvention>())]
    pub convention: NormalConvention,
    /// Bits per channel of the written PNG.
    #[arg(long, default_value = "8",
        value_parser = PossibleValuesParser::new(["8", "16"])
            .map(|s| if s == "16" { BitDepth::Sixteen } else { BitDepth::Eight }))]
    pub bits: BitDepth,
    /// The input is a depth map (white = deep); with --to-height, write depth.
    #[arg(long)]
    pub invert: bool,
    /// Integrate a normal map into a height map (Frankot–Chellappa) instead.
    #[arg(long)]
    pub to_height: bool,
}

/// A finite number: `nan` and `inf` parse as `f32` but would bake nothing meaningful.
fn parse_strength(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("invalid strength '{s}': expected a finite number")),
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    relief_core::files::claim_stdout(&args.output);
    let opts = BakeFileOptions {
        bake: BakeOptions {
            strength: args.strength,
            kernel: args.kernel,
            wrap: args.wrap,
            convention: args.convention,
            invert: args.invert,
        },
        bits: args.bits,
        to_height: args.to_height,
    };
    // The header alone says whether a progress bar is worth drawing; a bad file is reported by
    // the bake itself.
    let big = relief_core::texture::dimensions(&args.input)
        .map(|(w, h)| w as u64 * h as u64 >= PROGRESS_TEXELS)
        .unwrap_or(false);
    let bar = if big && !crate::output::quiet() {
        ProgressBar::new(BakeStage::ALL.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{bar:20}] {msg} ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.enable_steady_tick(Duration::from_millis(100));
    let mut first = true;
    let report = bake_file(&args.input, &args.output, &opts, |stage| {
        if !first {
            bar.inc(1);
        }
        first = false;
        bar.set_message(stage.name());
    });
    bar.finish_and_clear();
    let report = report.with_context(|| format!("relief bake {}", args.input.display()))?;
    let bits = match args.bits {
        BitDepth::Eight => 8,
        BitDepth::Sixteen => 16,
    };
    match report.strength {
        Some(s) => crate::output::status!(
            "wrote {} ({}×{}, {bits}-bit height); bake it back with --strength {s:.3}",
            args.output.display(),
            report.width,
            report.height
        ),
        None => crate::output::status!(
            "wrote {} ({}×{}, {} kernel, strength {}, {}, {bits}-bit)",
            args.output.display(),
            report.width,
            report.height,
            args.kernel,
            args.strength,
            match args.convention {
                NormalConvention::OpenGl => "OpenGL",
                NormalConvention::DirectX => "DirectX",
            }
        ),
    }
    Ok(())
}
