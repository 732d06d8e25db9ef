//! `relief view`: the interactive window.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::ValueEnum;
use relief_render::Backend;
use relief_viewer::{ViewerEvent, ViewerOptions, ViewerReport, WipePreset};

use super::{SceneArgs, Size};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum WipeArg {
    /// Phong left, Blinn-Phong right.
    Lighting,
    /// Normal maps off left, on right.
    NormalMap,
}

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Window size in pixels (the 3D view is what the panel leaves).
    #[arg(long, default_value = "1280x800")]
    pub size: Size,
    /// Draw this many frames without input (vsync off), then close.
    #[arg(long)]
    pub frames: Option<u32>,
    /// Print min/median/max frame times when the window closes.
    #[arg(long)]
    pub report: bool,
    /// Where the screenshot key (P, F12) writes; with --frames, one is also taken at the end.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Hide the spheres drawn at point and spot lights.
    #[arg(long)]
    pub no_light_markers: bool,
    /// Start with the settings panel hidden (H shows it).
    #[arg(long)]
    pub no_panel: bool,
    /// Start in wipe-compare mode.
    #[arg(long, value_enum)]
    pub wipe: Option<WipeArg>,
    /// With --frames: orbit the camera this many degrees every frame (as a steady drag), then
    /// stop and wait for the full-quality frame; --report says how long that took.
    #[arg(
        long,
        value_name = "DEG_PER_FRAME",
        requires = "frames",
        allow_negative_numbers = true
    )]
    pub script_orbit: Option<f32>,
    /// Draw at full resolution and quality while the camera or a light moves, too.
    #[arg(long)]
    pub no_dynamic_resolution: bool,
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    if args.frames == Some(0) {
        bail!("--frames must be at least 1");
    }
    if let Some(d) = args.script_orbit
        && !(d.is_finite() && d.abs() <= 360.0)
    {
        bail!("--script-orbit must be a number of degrees between -360 and 360, not {d}");
    }
    let scene = args.scene.scene()?;
    let options = ViewerOptions {
        backend,
        title: format!("relief: {}", args.scene.name()),
        window_size: (args.size.width, args.size.height),
        frames: args.frames,
        screenshot: args.screenshot.clone(),
        light_markers: !args.no_light_markers,
        panel: !args.no_panel,
        wipe: args.wipe.map(|w| match w {
            WipeArg::Lighting => WipePreset::Lighting,
            WipeArg::NormalMap => WipePreset::NormalMapping,
        }),
        on_event: Some(Box::new(announce)),
        script_orbit: args.script_orbit,
        dynamic_resolution: !args.no_dynamic_resolution,
    };
    let report = relief_viewer::run(scene, options)?;
    if args.report {
        print_report(&args, &report);
    }
    Ok(())
}

/// One line per event on stdout, so scripts and tests can follow the window.
fn announce(event: &ViewerEvent) {
    match event {
        ViewerEvent::Ready {
            adapter,
            window_id,
            view,
        } => {
            let id = window_id.map_or_else(|| "-".to_owned(), |id| id.to_string());
            crate::output::out!(
                "ready: window {id}, view at {},{} size {}x{}, {adapter}",
                view[0],
                view[1],
                view[2],
                view[3]
            );
        }
        ViewerEvent::Screenshot { path, size } => {
            crate::output::out!("screenshot: {} {}x{}", path.display(), size.0, size.1);
        }
    }
}

fn print_report(args: &Args, report: &ViewerReport) {
    let (w, h) = report.view_size;
    crate::output::out!(
        "view {} window {} (3D view {w}x{h}) on {}, {}",
        args.scene.name(),
        args.size,
        report.adapter,
        report.present_mode
    );
    match &report.frame_ms {
        Some(s) => crate::output::out!("frame (wall): {s}"),
        None => crate::output::out!("frame (wall): no frames measured"),
    }
    match &report.gpu_ms {
        Some(s) => crate::output::out!("3D pass (GPU timestamps): {s}"),
        None => crate::output::out!("3D pass (GPU timestamps): not available on this adapter"),
    }
    if let Some(s) = report.mean_scale {
        crate::output::out!("3D view drawn at {:.0}% of its size on average", 100.0 * s);
    }
    if let Some(d) = args.script_orbit {
        match report.refined_ms {
            Some(ms) => {
                crate::output::out!("orbit {d}°/frame: full quality {ms:.0} ms after the last step")
            }
            None => crate::output::out!("orbit {d}°/frame: full quality not reached"),
        }
    }
}
