//! `relief compare`: figures that put techniques side by side in one labelled PNG.

use std::path::PathBuf;

use anyhow::{Result, bail};
use relief_core::material::ParallaxMethod;
use relief_core::presets::{self, WallView};
use relief_core::{LightingModel, Scene};
use relief_render::{Backend, GpuContext, Renderer, render_to_image};

use super::measure::{Clock, measure};
use super::{Size, check_size, open_renderer};
use crate::output::{labelled_row, write_png};

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Phong | Blinn-Phong on a floor lit at a grazing angle, where Phong's cut-off shows.
    #[arg(long, group = "figure")]
    pub lighting: bool,
    /// The course's figure: diffuse only | + normal map | + normal map and displacement.
    #[arg(long, group = "figure")]
    pub parallax: bool,
    /// Every parallax method on a wall seen at a grazing angle, each labelled with its frame time.
    #[arg(long, group = "figure")]
    pub parallax_all: bool,
    /// Size of each panel.
    #[arg(long, default_value = "480x360")]
    pub size: Size,
    /// Frames timed per panel for --parallax-all's labels.
    #[arg(long, default_value_t = 30)]
    pub frames: usize,
    /// Where to write the PNG; `-` for standard output (status then goes to stderr).
    #[arg(short, long, default_value = "compare.png")]
    pub output: PathBuf,
}

/// A `--parallax-all` panel's label: the method's name, except that no method is just the
/// normal map.
fn method_label(m: ParallaxMethod) -> &'static str {
    match m {
        ParallaxMethod::None => "normal map",
        m => m.name(),
    }
}

/// The methods `--parallax-all` shows, one panel each, in order.
pub fn parallax_all_methods() -> impl Iterator<Item = ParallaxMethod> {
    ParallaxMethod::ALL.into_iter()
}

/// The panels of the `--parallax-all` figure.
pub fn parallax_all_panels() -> Vec<(String, Scene)> {
    parallax_all_methods()
        .map(|m| {
            (
                method_label(m).to_owned(),
                presets::parallax_wall(m, WallView::Grazing),
            )
        })
        .collect()
}

/// The three panels of the course's displacement-mapping figure, same camera and light.
fn course_figure() -> Vec<(String, Scene)> {
    let full = presets::parallax_wall(ParallaxMethod::Occlusion, WallView::Oblique);
    let mut normal_only = full.clone();
    normal_only.objects[0].material.height_map = None;
    let mut diffuse_only = normal_only.clone();
    diffuse_only.objects[0].material.normal_map = None;
    vec![
        ("diffuse only".into(), diffuse_only),
        ("+ normal map".into(), normal_only),
        ("+ displacement".into(), full),
    ]
}

fn render_panels(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    panels: Vec<(String, Scene)>,
    size: Size,
    timed: Option<usize>,
) -> Result<Vec<(String, image::RgbaImage)>> {
    let mut out = Vec::new();
    for (label, scene) in panels {
        let label = match timed {
            Some(frames) => {
                let row = measure(
                    ctx,
                    renderer,
                    &label,
                    &scene,
                    size,
                    frames,
                    3,
                    Clock::Wall,
                    false,
                )?;
                format!("{label} {:.1}ms", row.median_ms)
            }
            None => label,
        };
        out.push((
            label,
            render_to_image(renderer, &scene, size.width, size.height)?,
        ));
    }
    Ok(out)
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    relief_core::files::claim_stdout(&args.output);
    let panels: Vec<(String, Scene)> = if args.lighting {
        LightingModel::ALL
            .into_iter()
            .map(|m| (m.label().to_owned(), presets::phong_cutoff(m)))
            .collect()
    } else if args.parallax {
        course_figure()
    } else if args.parallax_all {
        parallax_all_panels()
    } else {
        bail!("choose a comparison: --lighting, --parallax or --parallax-all");
    };
    let (ctx, mut renderer) = open_renderer(backend)?;
    check_size(&ctx, args.size)?;
    let timed = args.parallax_all.then_some(args.frames.max(1));
    let images = render_panels(&ctx, &mut renderer, panels, args.size, timed)?;
    write_png(&labelled_row(&images), &args.output)?;
    crate::output::status!("wrote {}", args.output.display());
    Ok(())
}
