//! `relief bake`: height map to tangent-space normal map, or back with `--to-height`, or to
//! the cone map of `--parallax cone` with `--cone`, for one file or a batch.

use std::path::{Path, PathBuf};
use std::time::Duration;

use super::choice::choice;
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use relief_core::bake::io::{BakeFileOptions, BakeStage};
use relief_core::bake::{BakeOptions, BitDepth, Kernel, Wrap, bake_to};
use relief_core::doctor::{Finding, Looks};
use relief_core::material::NormalConvention;

/// Images at least this large (in texels) get a progress bar of their own.
const PROGRESS_TEXELS: u64 = 2048 * 2048;

/// The default relief depth: a full-range height map rising by 2% of the texture's width
/// gives the tilt of a typical shipped map (about 10° on average; see the README).
pub const DEFAULT_DEPTH: f32 = 0.02;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Height maps to read (white = high), or normal maps with --to-height; folders stand for
    /// the images in them.
    #[arg(required = true, num_args = 1..)]
    pub inputs: Vec<PathBuf>,
    /// Output: a file (its extension picks PNG, TGA or EXR), `-` for standard output, a folder,
    /// or a pattern with {stem} (e.g. out/{stem}_normal.png); several inputs need a folder or
    /// a pattern. Never an input.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Relief depth as a fraction of the texture's width: how far the full height range rises
    /// (0.02: by 2% of the width). The unit of `relief procedural` and of a scene's parallax
    /// height scale, so the same number gives the same look at any resolution.
    #[arg(long, value_parser = parse_depth, conflicts_with = "strength")]
    pub depth: Option<f32>,
    /// Slope scale in height units per texel instead of --depth:
    /// n = normalize(−s·∂h/∂x, −s·∂h/∂y, 1). Depends on the resolution.
    #[arg(long, value_parser = parse_strength)]
    pub strength: Option<f32>,
    /// Derivative estimate.
    #[arg(long, default_value = "central", value_parser = choice::<Kernel>())]
    pub kernel: Kernel,
    /// What lies beyond the edges: repeat for tiling maps, mirror for maps sampled mirrored,
    /// clamp otherwise.
    #[arg(long, default_value = "repeat", value_parser = choice::<Wrap>())]
    pub wrap: Wrap,
    /// Green channel convention: opengl (green up) or directx (green down). Written maps
    /// default to opengl; with --to-height the doctor detects it unless given.
    #[arg(long, value_parser = choice::<NormalConvention>())]
    pub convention: Option<NormalConvention>,
    /// Bits per channel of the written image (EXR is always 32-bit float).
    #[arg(long, default_value = "8", value_parser = super::choice::bits())]
    pub bits: BitDepth,
    /// The input is a depth map (white = deep); with --to-height, write depth.
    #[arg(long)]
    pub invert: bool,
    /// Integrate a normal map into a height map (Frankot–Chellappa) instead.
    #[arg(long)]
    pub to_height: bool,
    /// Bake the cone map `--parallax cone` marches instead (a PNG: R the height as read, G the
    /// cone of empty space above each texel, B the local slope bound, each stored as the
    /// square root of UV per unit of depth; level 0 of what the renderer builds at upload).
    /// With --invert the input is read as depth.
    #[arg(long, conflicts_with_all = ["to_height", "depth", "strength", "convention"])]
    pub cone: bool,
}

/// A finite number: `nan` and `inf` parse as `f32` but would bake nothing meaningful.
fn finite(what: &str, s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("invalid {what} '{s}': expected a finite number")),
    }
}

fn parse_strength(s: &str) -> Result<f32, String> {
    finite("strength", s)
}

fn parse_depth(s: &str) -> Result<f32, String> {
    finite("depth", s)
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let (inputs, batch) = super::batch::expand(&args.inputs)?;
    let default = if args.to_height {
        "{stem}_height.png"
    } else if args.cone {
        "{stem}_cone.png"
    } else {
        "{stem}_normal.png"
    };
    let jobs = super::batch::plan(&inputs, &args.output, batch, default)?;
    if !batch {
        relief_core::files::claim_stdout(&jobs[0].1);
    }
    let verb = if args.to_height {
        "integrated"
    } else {
        "baked"
    };
    let bake = |input: &Path, output: &Path| match args.cone {
        true => bake_cone(args.invert, input, output),
        false => bake_one(&args, input, output, !batch),
    };
    super::batch::run(
        &jobs,
        |(i, _)| i.display().to_string(),
        verb,
        batch,
        |(input, output)| {
            bake(input, output).with_context(|| format!("relief bake {}", input.display()))
        },
    )
}

/// Bakes one file; returns its status line. Warnings about what the input looks like go to
/// the log before the bake.
fn bake_one(args: &Args, input: &Path, output: &Path, show_bar: bool) -> anyhow::Result<String> {
    let (w, h) = relief_core::texture::dimensions(input).unwrap_or((0, 0));
    let convention = match (args.convention, args.to_height) {
        (Some(c), _) => c,
        (None, false) => NormalConvention::OpenGl,
        (None, true) => detected_convention(input),
    };
    if !args.to_height {
        warn_unless_height(input);
    }
    let strength = match (args.strength, args.depth) {
        (Some(s), _) => s,
        (None, d) => d.unwrap_or(DEFAULT_DEPTH) * w as f32,
    };
    let opts = BakeFileOptions {
        bake: BakeOptions {
            strength,
            kernel: args.kernel,
            wrap: args.wrap,
            convention,
            invert: args.invert,
        },
        bits: args.bits,
        to_height: args.to_height,
    };
    let big = w as u64 * h as u64 >= PROGRESS_TEXELS;
    let bar = if big && show_bar && !crate::output::quiet() {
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
    let report = bake_to(input, output, &opts, |stage| {
        if !first {
            bar.inc(1);
        }
        first = false;
        bar.set_message(stage.name());
    });
    bar.finish_and_clear();
    let report = report?;
    let bits = if output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"))
    {
        "32-bit float"
    } else if args.bits == BitDepth::Sixteen {
        "16-bit"
    } else {
        "8-bit"
    };
    let name = match convention {
        NormalConvention::OpenGl => "OpenGL",
        NormalConvention::DirectX => "DirectX",
    };
    Ok(match report.strength {
        Some(s) => format!(
            "wrote {} ({}×{}, {bits} height, read as {name}); bake it back with --depth {:.4} (--strength {s:.3})",
            output.display(),
            report.width,
            report.height,
            s / report.width.max(1) as f32,
        ),
        None => {
            let depth = match (args.strength, args.depth) {
                (Some(s), _) => format!("strength {s}"),
                (None, d) => format!("depth {}", d.unwrap_or(DEFAULT_DEPTH)),
            };
            let tilt = report.tilt.map(|t| format!(", {t}")).unwrap_or_default();
            format!(
                "wrote {} ({}×{}, {} kernel, {depth}, {name}, {bits}){tilt}",
                output.display(),
                report.width,
                report.height,
                args.kernel,
            )
        }
    })
}

/// Bakes the cone map of one height (or, `invert`, depth) map into a PNG.
fn bake_cone(invert: bool, input: &Path, output: &Path) -> anyhow::Result<String> {
    use relief_core::texture::cone::ConeMap;
    use relief_core::texture::{PngLayout, Texture, TextureRole};
    relief_core::bake::io::check_output(input, output)?;
    let is_png = output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    anyhow::ensure!(
        is_png || relief_core::files::is_stdout(output),
        "a cone map is written as PNG: {} does not end in .png",
        output.display()
    );
    warn_unless_height(input);
    let tex = Texture::load_for(input, TextureRole::Height)?;
    let _working = relief_core::budget::run()
        .reserve(ConeMap::working_bytes(tex.width, tex.height), || {
            format!("the cone map of {}", input.display())
        })?;
    let started = std::time::Instant::now();
    let map = ConeMap::build(&tex, 0, invert);
    let took = started.elapsed();
    map.texture(0, &output.display().to_string(), &tex)
        .save_png(output, PngLayout::Rgb)?;
    Ok(format!(
        "wrote {} ({}×{} cone map, {}-bit: R height, G cone, B local bound; built in {:.0?})",
        output.display(),
        tex.width,
        tex.height,
        if map.eight_bit { 8 } else { 16 },
        took,
    ))
}

/// The convention the doctor reads in a normal map, OpenGL when it cannot tell; said in the
/// log either way. An unreadable file is left for the bake to report.
fn detected_convention(input: &Path) -> NormalConvention {
    use relief_core::texture::{Texture, TextureRole};
    let Ok(t) = Texture::load_for(input, TextureRole::Normal) else {
        return NormalConvention::OpenGl;
    };
    match relief_core::doctor::classify(&t) {
        Looks::NormalMap => {}
        other => log::warn!(
            "{} looks like {}, not a normal map: integrating it anyway",
            input.display(),
            other.describe()
        ),
    }
    match relief_core::doctor::detect_convention(&t) {
        Finding::Convention {
            convention,
            confidence,
            ..
        } => {
            log::info!(
                "{}: the doctor reads {convention} (confidence {:.0}%)",
                input.display(),
                confidence * 100.0
            );
            convention
        }
        _ => {
            log::warn!(
                "{}: the doctor cannot tell OpenGL from DirectX; integrating as OpenGL (give --convention to choose)",
                input.display()
            );
            NormalConvention::OpenGl
        }
    }
}

/// Warns when a bake's input does not look like a height map.
fn warn_unless_height(input: &Path) {
    use relief_core::texture::{Texture, TextureRole};
    let Ok(t) = Texture::load_for(input, TextureRole::Height) else {
        return;
    };
    match relief_core::doctor::classify(&t) {
        Looks::HeightMap => {}
        Looks::NormalMap => log::warn!(
            "{} looks like a normal map, not heights: did you mean --to-height?",
            input.display()
        ),
        Looks::ColourPhoto => log::warn!(
            "{} looks like a colour photo: baking its red channel as heights",
            input.display()
        ),
    }
}
