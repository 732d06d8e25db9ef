//! `relief bench`: offscreen frame times of a preset, or of every preset on every backend.

use std::path::PathBuf;

use anyhow::{Result, bail};
use relief_core::{Scene, ShadowFilter};
use relief_render::{Backend, Renderer, render_to_image};

use super::measure::{Clock, Row, measure};
use super::{SceneArgs, Size, check_size, open_renderer};
use crate::output::write_atomically;

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Image size; defaults to the scene's own (`--suite`: 800x600 and 1920x1080).
    #[arg(long)]
    pub size: Option<Size>,
    /// Frames measured, after the warm-up.
    #[arg(long, default_value_t = 200)]
    pub frames: usize,
    /// Frames rendered first and not measured (pipeline creation, uploads, caches).
    #[arg(long, default_value_t = 10)]
    pub warmup: usize,
    /// Every preset at 800x600 and 1920x1080 on Vulkan and GL: one table and a JSON file.
    #[arg(long)]
    pub suite: bool,
    /// With --suite: only the rows whose name contains this (and the rows without shadows
    /// they are compared with), e.g. `--rows shadow`.
    #[arg(long, value_name = "TEXT", requires = "suite")]
    pub rows: Option<String>,
    /// Where `--suite` writes its figures as JSON; `-` for standard output.
    #[arg(short, long, value_name = "FILE", default_value = "bench.json")]
    pub output: PathBuf,
    /// Print the result as JSON on standard output (one row; with `--suite`, every row, in
    /// place of the file).
    #[arg(long)]
    pub json: bool,
    /// Which time the min/median/max are of: `wall` (submit to finished, what a caller waits
    /// for, and how LearnOpenGL's demos are timed with glFinish) or `gpu` (the pass's
    /// timestamp queries, where the adapter has them).
    #[arg(long, value_enum, default_value_t = Clock::Wall)]
    pub clock: Clock,
    /// Also read the pass's GPU timestamps (where the adapter has them) for the GPU-timestamp
    /// column: one more map and wait per frame, so off by default. `--clock gpu` implies it.
    #[arg(long)]
    pub timestamps: bool,
    /// Also measure image quality: mean FLIP of each frame against a 256-layer relief-mapped
    /// render of the same view (scenes with parallax materials only).
    #[arg(long)]
    pub quality: bool,
}

/// The view of `scene` with every parallax material relief-mapped through 256 layers and 8
/// binary-search steps: the converged image the cheaper methods approximate. `None` when no
/// material displaces anything.
pub fn relief_reference(scene: &Scene) -> Option<Scene> {
    use relief_core::material::ParallaxMethod;
    let mut reference = scene.clone();
    let mut any = false;
    for o in &mut reference.objects {
        let m = &mut o.material;
        if m.effective_parallax().method != ParallaxMethod::None {
            m.parallax.method = ParallaxMethod::Relief;
            m.parallax.min_layers = 256.0;
            m.parallax.max_layers = 256.0;
            m.parallax.refine_steps = 8;
            any = true;
        }
    }
    any.then_some(reference)
}

/// The accelerated marches the suite times beside every layered preset: empty-space skipping
/// over a maximum mipmap, and cone step mapping.
pub const ACCELERATED: [relief_core::material::ParallaxMethod; 2] = [
    relief_core::material::ParallaxMethod::MaxMip,
    relief_core::material::ParallaxMethod::Cone,
];

/// `scene` with every occlusion-mapped or steep material marched with `method` instead, for
/// the suite's accelerated rows; `None` when there is none.
pub fn accelerated(scene: &Scene, method: relief_core::material::ParallaxMethod) -> Option<Scene> {
    use relief_core::material::ParallaxMethod;
    let mut fast = scene.clone();
    let mut any = false;
    for o in &mut fast.objects {
        let m = &mut o.material;
        let was = m.effective_parallax().method;
        if matches!(was, ParallaxMethod::Occlusion | ParallaxMethod::Steep) {
            m.parallax.method = method;
            any = true;
        }
    }
    any.then_some(fast)
}

/// Mean FLIP of `scene` against [`relief_reference`], both rendered at `size`.
pub fn quality(renderer: &mut Renderer, scene: &Scene, size: Size) -> Result<Option<f32>> {
    let Some(reference) = relief_reference(scene) else {
        return Ok(None);
    };
    let test = render_to_image(renderer, scene, size.width, size.height)?;
    let reference = render_to_image(renderer, &reference, size.width, size.height)?;
    Ok(Some(relief_core::image_diff::mean_flip(&reference, &test)))
}

fn gpu_column(r: &Row) -> String {
    r.gpu_median_ms
        .map_or_else(|| "-".to_owned(), |ms| format!("{ms:.2}"))
}

fn flip_column(r: &Row) -> String {
    r.flip_vs_relief256
        .map_or_else(|| "-".to_owned(), |f| format!("{f:.4}"))
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    if args.frames == 0 {
        bail!("--frames must be at least 1");
    }
    if args.suite {
        return suite(&args, backend);
    }
    let scene = args.scene.scene()?;
    let size = args.size.unwrap_or(Size {
        width: scene.settings.size.x,
        height: scene.settings.size.y,
    });
    let (ctx, mut renderer) = open_renderer(backend)?;
    check_size(&ctx, size)?;
    let mut r = measure(
        &ctx,
        &mut renderer,
        &args.scene.name(),
        &scene,
        size,
        args.frames,
        args.warmup,
        args.clock,
        args.timestamps,
    )?;
    if args.quality {
        r.flip_vs_relief256 = quality(&mut renderer, &scene, size)?;
    }
    if args.json {
        crate::output::out!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    crate::output::status!(
        "{} {} on {}: min {:.2} / median {:.2} / max {:.2} ms per frame, {:.2} ms/Mpx ({} frames, {}; GPU timestamps median {} ms{})",
        r.preset,
        size,
        ctx.describe(),
        r.min_ms,
        r.median_ms,
        r.max_ms,
        r.ms_per_megapixel,
        r.frames,
        r.timing,
        gpu_column(&r),
        if args.quality {
            format!("; FLIP vs 256-layer relief {}", flip_column(&r))
        } else {
            String::new()
        },
    );
    Ok(())
}

/// `scene` with specular anti-aliasing off wherever it is in effect; `None` where no material
/// uses it.
pub fn without_specular_aa(scene: &Scene) -> Option<Scene> {
    use relief_core::SpecularAa;
    let mut off = scene.clone();
    let mut any = false;
    for o in &mut off.objects {
        if o.material.effective_specular_aa() != SpecularAa::Off {
            o.material.specular_aa = SpecularAa::Off;
            any = true;
        }
    }
    any.then_some(off)
}

/// A suite row: its name, its scene, and for a row that casts shadows the name of the row
/// with every shadow map off, which comes before it.
/// A suite row: its name, its scene and the rows it reports its cost over.
type SuiteRow = (String, Scene, Vec<String>);

/// Every preset; before each one whose lights cast shadows the same preset without them, and
/// after it the preset under every other shadow filter, each with its cost over the row
/// without; before each one with specular anti-aliasing the same preset without it, which the
/// preset reports its cost over too. So the suite gives the cost of shadow mapping, of each
/// filter and of specular anti-aliasing.
fn suite_scenes(args: &Args) -> Result<Vec<SuiteRow>> {
    let mut out = Vec::new();
    for name in relief_core::presets::NAMES {
        let mut scene = super::preset(name)?;
        args.scene.apply(&mut scene);
        let mut over = Vec::new();
        let shadowed = scene.lights.iter().any(|l| l.shadow.enabled);
        let off_name = format!("{name} --shadows off");
        if shadowed {
            let mut off = scene.clone();
            for l in &mut off.lights {
                l.shadow.enabled = false;
            }
            out.push((off_name.clone(), off, Vec::new()));
            over.push(off_name.clone());
        }
        if let Some(no_aa) = without_specular_aa(&scene) {
            let row = format!("{name} --specular-aa off");
            out.push((row.clone(), no_aa, Vec::new()));
            over.push(row);
        }
        out.push((name.to_string(), scene.clone(), over));
        if shadowed {
            let own = scene.settings.shadow_filter;
            for f in ShadowFilter::ALL.iter().copied().filter(|f| *f != own) {
                let mut s = scene.clone();
                s.settings.shadow_filter = f;
                let row = format!("{name} --shadow-filter {}", f.name());
                out.push((row, s, vec![off_name.clone()]));
            }
        }
    }
    Ok(out)
}

/// The rows whose name contains `filter` (all without one), and those they compare with.
fn selected(all: Vec<SuiteRow>, filter: Option<&str>) -> Vec<SuiteRow> {
    let Some(filter) = filter else { return all };
    let wanted: Vec<&SuiteRow> = all.iter().filter(|r| r.0.contains(filter)).collect();
    let needed = |r: &SuiteRow| wanted.iter().any(|w| w.0 == r.0 || w.2.contains(&r.0));
    all.iter().filter(|r| needed(r)).cloned().collect()
}

/// `r`'s median over that of the row named `other` measured on the same backend at its size.
fn cost_over(rows: &[Row], r: &Row, other: &str) -> Option<f64> {
    rows.iter()
        .find(|o| {
            o.preset == other
                && o.backend == r.backend
                && (o.width, o.height) == (r.width, r.height)
        })
        .map(|o| r.median_ms / o.median_ms)
}

/// The cost column: `×1.68 vs shadows off; ×1.02 vs specular-aa off`.
fn cost_column(r: &Row) -> String {
    if r.vs.is_empty() {
        return "–".to_owned();
    }
    r.vs.iter()
        .map(|(other, x)| {
            let what = other.split_once(" --").map_or(other.as_str(), |(_, w)| w);
            format!("×{x:.2} vs {what}")
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn suite(args: &Args, backend: Option<Backend>) -> Result<()> {
    // With the JSON on standard output, the table is status and goes to stderr.
    let stdout = PathBuf::from("-");
    let json = if args.json { &stdout } else { &args.output };
    relief_core::files::claim_stdout(json);
    let backends = match backend {
        Some(b) => vec![b],
        None => vec![Backend::Vulkan, Backend::Gl],
    };
    let sizes = match args.size {
        Some(size) => vec![size],
        None => vec![
            Size {
                width: 800,
                height: 600,
            },
            Size {
                width: 1920,
                height: 1080,
            },
        ],
    };
    let mut rows = Vec::new();
    crate::output::status!(
        "| preset | backend | size | min ms | median ms | max ms | ms/Mpx | timing | GPU-timestamp median ms | FLIP vs 256-layer relief | cost over the row it is compared with |"
    );
    crate::output::status!("|---|---|---|---|---|---|---|---|---|---|---|");
    for b in backends {
        let (ctx, mut renderer) = match open_renderer(Some(b)) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("skipping {b:?}: {e:#}");
                continue;
            }
        };
        for (name, scene, over) in selected(suite_scenes(args)?, args.rows.as_deref()) {
            // An accelerated row is costed against the march it replaces; the preset's own
            // rows against the rows they are compared with.
            let mut variants = vec![(name.clone(), scene.clone(), over.clone())];
            // The accelerated marches beside each layered preset as it is (not its variants).
            if !name.contains(" --") {
                variants.extend(ACCELERATED.iter().filter_map(|&m| {
                    let row = format!("{name} --parallax {}", m.name());
                    accelerated(&scene, m).map(|s| (row, s, vec![name.clone()]))
                }));
            }
            for ((name, scene, against), size) in variants
                .iter()
                .flat_map(|v| sizes.iter().map(move |s| (v, *s)))
            {
                let mut r = measure(
                    &ctx,
                    &mut renderer,
                    name,
                    scene,
                    size,
                    args.frames,
                    args.warmup,
                    args.clock,
                    args.timestamps,
                )?;
                if args.quality {
                    r.flip_vs_relief256 = quality(&mut renderer, scene, size)?;
                }
                for other in against {
                    if let Some(x) = cost_over(&rows, &r, other) {
                        r.vs.insert(other.clone(), x);
                    }
                }
                crate::output::status!(
                    "| {} | {} | {size} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} | {} | {} |",
                    r.preset,
                    r.backend,
                    r.min_ms,
                    r.median_ms,
                    r.max_ms,
                    r.ms_per_megapixel,
                    r.timing,
                    gpu_column(&r),
                    flip_column(&r),
                    cost_column(&r),
                );
                rows.push(r);
            }
        }
    }
    write_atomically(json, serde_json::to_string_pretty(&rows)?.as_bytes())?;
    if !relief_core::files::is_stdout(json) {
        crate::output::status!("wrote {}", json.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<SuiteRow> {
        let scene = super::super::preset("default").unwrap();
        let row = |name: &str, over: &[&str]| {
            let over = over.iter().map(|s| s.to_string()).collect();
            (name.to_owned(), scene.clone(), over)
        };
        vec![
            row("default --shadows off", &[]),
            row("default --specular-aa off", &[]),
            row(
                "default",
                &["default --shadows off", "default --specular-aa off"],
            ),
            row("default --shadow-filter hard", &["default --shadows off"]),
            row("teaching", &[]),
        ]
    }

    fn names(rows: &[SuiteRow]) -> Vec<&str> {
        rows.iter().map(|r| r.0.as_str()).collect()
    }

    #[test]
    fn a_selected_row_brings_the_rows_it_is_compared_with() {
        let all = rows();
        assert_eq!(names(&selected(all.clone(), None)).len(), 5);
        assert_eq!(
            names(&selected(all.clone(), Some("hard"))),
            ["default --shadows off", "default --shadow-filter hard"]
        );
        assert_eq!(
            names(&selected(all.clone(), Some("default"))),
            names(&all[..4])
        );
        assert!(selected(all, Some("nothing")).is_empty());
    }

    #[test]
    fn the_cost_column_names_each_feature() {
        let mut r = Row {
            preset: "default".into(),
            backend: "Gl".into(),
            adapter: String::new(),
            width: 8,
            height: 8,
            frames: 1,
            min_ms: 1.0,
            median_ms: 2.0,
            max_ms: 3.0,
            ms_per_megapixel: 0.0,
            timing: "wall-clock".into(),
            gpu_median_ms: None,
            flip_vs_relief256: None,
            vs: Default::default(),
        };
        assert_eq!(cost_column(&r), "–");
        let off = Row {
            preset: "default --shadows off".into(),
            median_ms: 1.25,
            ..r.clone()
        };
        let x = cost_over(&[off], &r, "default --shadows off").unwrap();
        assert!((x - 1.6).abs() < 1e-12);
        r.vs.insert("default --shadows off".into(), x);
        r.vs.insert("default --specular-aa off".into(), 1.02);
        assert_eq!(
            cost_column(&r),
            "×1.60 vs shadows off; ×1.02 vs specular-aa off"
        );
    }
}
