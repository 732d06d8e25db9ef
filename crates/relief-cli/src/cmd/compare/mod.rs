//! `relief compare`: figures that put techniques side by side in one labelled PNG.
//!
//! Figures are deterministic by default: the same command gives the same PNG. Frame times
//! change from run to run, so they go into the labels only with `--timings`.

pub mod layout;
pub mod shadow_filters;
mod silhouette;
pub mod specular_aa;
mod teaching;

use std::path::PathBuf;

use anyhow::{Result, bail};
use relief_core::material::ParallaxMethod;
use relief_core::orbit::fill_view;
use relief_core::presets::{self, WallView};
use relief_core::{LightingModel, Scene};
use relief_render::{Backend, GpuContext, Renderer, render_to_image};

use super::measure::{Clock, measure};
use super::views::ViewArgs;
use super::{Size, check_size, open_renderer};
use crate::output::write_png;
use layout::{Panel, compose};

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Phong | Blinn-Phong on a floor lit at a grazing angle, where Phong's cut-off shows.
    #[arg(long, group = "figure")]
    pub lighting: bool,
    /// The course's figure: diffuse only | + normal map | + normal map and displacement.
    #[arg(long, group = "figure")]
    pub parallax: bool,
    /// Every parallax method on a wall seen at a grazing angle.
    #[arg(long, group = "figure")]
    pub parallax_all: bool,
    /// The two TBN strategies on a low-poly sphere: world | tangent | their difference, amplified.
    #[arg(long, group = "figure")]
    pub tbn: bool,
    /// A normal map read right | read with the green channel flipped (the wrong convention).
    #[arg(long, group = "figure")]
    pub convention: bool,
    /// Every --debug view of the default scene, with a legend where colours count something.
    #[arg(long, group = "figure")]
    pub debug_views: bool,
    /// The default scene without shadows | with shadow maps | the `shadow-map` debug view,
    /// each labelled with its frame time.
    #[arg(long, group = "figure")]
    pub shadows: bool,
    /// One contact shadow under every --shadow-filter (hard | pcf3 | pcf5 | poisson | pcss).
    #[arg(long, group = "figure")]
    pub shadow_filters: bool,
    /// A shiny normal-mapped floor to the horizon: specular AA off | toksvig | a 16×
    /// supersampled reference, each labelled with its mean FLIP against the reference and its
    /// frame-to-frame FLIP over a short orbit (flicker).
    #[arg(long, group = "figure")]
    pub specular_aa: bool,
    /// A parallax-occlusion sphere with the mesh's flat silhouette | the curved one clipped to
    /// the relief, labelled with the mean FLIP between them.
    #[arg(long, group = "figure")]
    pub silhouette: bool,
    /// Size of each panel.
    #[arg(long, default_value = "480x360")]
    pub size: Size,
    /// Add each panel's median GPU frame time to its label (then the figure is no longer the
    /// same from run to run).
    #[arg(long)]
    pub timings: bool,
    /// Frames timed per panel with --timings.
    #[arg(long, default_value_t = 30)]
    pub frames: usize,
    #[command(flatten)]
    pub views: ViewArgs,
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

/// Turns and zooms `scene`'s camera so its objects cover the panel (same eye point).
pub fn frame_to_fill(scene: &mut Scene, size: Size) {
    if let Some((lo, hi)) = scene.bounds() {
        let corners: Vec<glam::Vec3> = (0..8)
            .map(|i| {
                let pick = |bit, a: f32, b: f32| if i & bit == 0 { a } else { b };
                glam::Vec3::new(
                    pick(1, lo.x, hi.x),
                    pick(2, lo.y, hi.y),
                    pick(4, lo.z, hi.z),
                )
            })
            .collect();
        let aspect = size.width as f32 / size.height as f32;
        scene.camera = fill_view(&scene.camera, &corners, aspect);
    }
}

/// The `--shadows` figure's panels: the default scene as it is, without its shadows, and
/// what its shadow maps let through.
pub fn shadow_panels() -> Vec<(String, Scene)> {
    let on = presets::default_scene();
    let mut off = on.clone();
    for l in &mut off.lights {
        l.shadow.enabled = false;
    }
    let mut debug = on.clone();
    debug.settings.debug = relief_core::DebugView::ShadowMap;
    vec![
        ("shadows off".into(), off),
        ("shadow maps".into(), on),
        ("debug shadow-map".into(), debug),
    ]
}

fn render_panels(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    panels: Vec<(String, Scene)>,
    size: Size,
    timed: Option<usize>,
) -> Result<Vec<Panel>> {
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
                format!("{label} {:.1} ms", row.median_ms)
            }
            None => label,
        };
        let image = render_to_image(renderer, &scene, size.width, size.height)?;
        out.push(Panel::new(label, image));
    }
    Ok(out)
}

/// The figure flags, from the `figure` group clap already knows, so the message cannot fall
/// behind the options: `--lighting, --parallax, … or --silhouette`.
fn figure_flags() -> String {
    let mut cmd = <Args as clap::Args>::augment_args(clap::Command::new("compare"));
    // Groups named on their arguments are gathered when the command is built.
    cmd.build();
    let members: Vec<&clap::Id> = cmd
        .get_groups()
        .filter(|g| g.get_id() == "figure")
        .flat_map(|g| g.get_args())
        .collect();
    let flags: Vec<String> = cmd
        .get_arguments()
        .filter(|a| members.contains(&a.get_id()))
        .filter_map(|a| a.get_long().map(|l| format!("--{l}")))
        .collect();
    match flags.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => flags.concat(),
    }
}

/// Writes one row of panels as the figure.
fn write_row(panels: &[Panel], output: &std::path::Path) -> Result<()> {
    let (figure, _) = compose(panels, panels.len());
    write_png(&figure, output)
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    relief_core::files::claim_stdout(&args.output);
    if args.specular_aa {
        let (ctx, mut renderer) = open_renderer(backend)?;
        check_size(&ctx, args.size)?;
        let (panels, m) = specular_aa::panels(&mut renderer, args.size, &args.views)?;
        write_row(&panels, &args.output)?;
        crate::output::status!(
            "mean FLIP vs reference: off {:.4}, toksvig {:.4}; frame to frame: off {:.4}, \
             toksvig {:.4}, reference {:.4}",
            m.flip[0],
            m.flip[1],
            m.flicker[0],
            m.flicker[1],
            m.flicker[2]
        );
        crate::output::status!("wrote {}", args.output.display());
        return Ok(());
    }
    if args.silhouette {
        let (ctx, mut renderer) = open_renderer(backend)?;
        check_size(&ctx, args.size)?;
        let (panels, flip) = silhouette::panels(&mut renderer, args.size, &args.views)?;
        write_row(&panels, &args.output)?;
        crate::output::status!("mean FLIP between flat and curved silhouettes: {flip:.4}");
        crate::output::status!("wrote {}", args.output.display());
        return Ok(());
    }
    let walls = args.parallax || args.parallax_all;
    let mut scenes: Vec<(String, Scene)> = if args.lighting {
        LightingModel::ALL
            .into_iter()
            .map(|m| (m.label().to_owned(), presets::phong_cutoff(m)))
            .collect()
    } else if args.parallax {
        course_figure()
    } else if args.parallax_all {
        parallax_all_panels()
    } else if args.tbn {
        teaching::tbn_scenes()
    } else if args.convention {
        teaching::convention_scenes()
    } else if args.debug_views {
        teaching::debug_scenes()
    } else if args.shadows {
        shadow_panels()
    } else if args.shadow_filters {
        shadow_filters::panels()
    } else {
        bail!("choose a comparison: {}", figure_flags());
    };
    for (_, scene) in &mut scenes {
        args.views.apply(&mut scene.camera);
        if walls {
            frame_to_fill(scene, args.size);
        }
    }
    let (ctx, mut renderer) = open_renderer(backend)?;
    check_size(&ctx, args.size)?;
    let timed = args.timings.then_some(args.frames.max(1));
    let mut panels = render_panels(&ctx, &mut renderer, scenes, args.size, timed)?;
    let columns = if args.tbn {
        teaching::with_difference(&mut panels);
        panels.len()
    } else if args.debug_views {
        teaching::add_legends(&mut panels);
        4
    } else {
        panels.len()
    };
    let (figure, _) = compose(&panels, columns);
    write_png(&figure, &args.output)?;
    crate::output::status!("wrote {}", args.output.display());
    Ok(())
}
