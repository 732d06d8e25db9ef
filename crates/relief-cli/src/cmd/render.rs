//! `relief render`: one scene to one PNG.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Result, bail};
use relief_render::{Backend, GpuContext, HeadlessTarget, Renderer};

use super::{SceneArgs, Size, check_size};
use crate::output::{check_not_input, encode_png, out, status, write_atomically};

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Image size; defaults to the scene's own (1024x768 for the default scene).
    #[arg(long)]
    pub size: Option<Size>,
    /// Where to write the PNG; `-` for standard output (status then goes to stderr).
    #[arg(short, long, default_value = "relief.png")]
    pub output: PathBuf,
    /// Print how long each phase took, from process start to the PNG on disk.
    #[arg(long)]
    pub timings: bool,
    /// Print what was written as JSON on standard output (path, size, bytes, adapter, phase
    /// timings) instead of the status line.
    #[arg(long)]
    pub json: bool,
}

impl Default for Args {
    fn default() -> Self {
        Self {
            scene: SceneArgs {
                preset: "default".into(),
                ..SceneArgs::default()
            },
            size: None,
            output: PathBuf::from("relief.png"),
            timings: false,
            json: false,
        }
    }
}

fn elapsed_ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// Milliseconds of each phase, in order.
#[derive(Debug, Default)]
struct Phases(Vec<(&'static str, f64)>);

impl Phases {
    fn mark(&mut self, name: &'static str, since: &mut Instant) {
        self.0.push((name, elapsed_ms(*since)));
        *since = Instant::now();
    }
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    let started = Instant::now();
    let mut phases = Phases::default();
    if args.json && relief_core::files::is_stdout(&args.output) {
        bail!(
            "-o {}: --json already goes to standard output",
            args.output.display()
        );
    }
    relief_core::files::claim_stdout(&args.output);
    // The device and the renderer's shader modules do not depend on the scene: they are made
    // while the scene's textures are generated, which a cold start otherwise waits for.
    let (scene, gpu) = std::thread::scope(|s| {
        let scene = s.spawn(|| {
            let t = Instant::now();
            args.scene.scene().map(|scene| (scene, elapsed_ms(t)))
        });
        let t = Instant::now();
        let gpu = GpuContext::headless(backend).map(|ctx| {
            let renderer = Renderer::for_context(&ctx);
            (ctx, renderer, elapsed_ms(t))
        });
        let scene = scene
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (scene, gpu)
    });
    let (scene, scene_ms) = scene?;
    check_not_input(&args.output)?;
    let (ctx, mut renderer, device_ms) = gpu?;
    let size = args.size.unwrap_or(Size {
        width: scene.settings.size.x,
        height: scene.settings.size.y,
    });
    check_size(&ctx, size)?;
    phases.0.push(("scene and textures", scene_ms));
    phases.0.push(("device (beside the scene)", device_ms));
    let mut t = Instant::now();
    let target = HeadlessTarget::new(&ctx.device, size.width, size.height, scene.settings.output)?;
    renderer.prepare(&scene, target.texture.format())?;
    phases.mark("shaders and pipelines", &mut t);
    renderer.upload(&scene)?;
    phases.mark("uploads", &mut t);
    renderer.render(&scene, &target.view)?;
    let image = target.read(&ctx.device, &ctx.queue)?;
    phases.mark("draw and readback", &mut t);
    let png = encode_png(&image)?;
    phases.mark("encode", &mut t);
    write_atomically(&args.output, &png)?;
    phases.mark("write", &mut t);
    if args.json {
        let phases_ms: serde_json::Map<String, serde_json::Value> = phases
            .0
            .iter()
            .map(|(name, ms)| ((*name).to_owned(), serde_json::json!(ms)))
            .collect();
        let report = serde_json::json!({
            "output": args.output.display().to_string(),
            "scene": args.scene.name(),
            "width": size.width,
            "height": size.height,
            "bytes": png.len(),
            "adapter": ctx.describe(),
            "total_ms": started.elapsed().as_secs_f64() * 1e3,
            "phases_ms": phases_ms,
        });
        out!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    status!(
        "wrote {} ({size}, {}, {:.0} ms)",
        args.output.display(),
        ctx.describe(),
        started.elapsed().as_secs_f64() * 1e3
    );
    if args.timings {
        for (name, ms) in &phases.0 {
            status!("  {name:>22}: {ms:8.1} ms");
        }
    }
    Ok(())
}

/// Renders `scene` at `size`: what `relief preview` does with its scene, for commands that
/// make their own.
pub fn render_image(
    scene: &relief_core::Scene,
    size: Size,
    backend: Option<Backend>,
) -> Result<image::RgbaImage> {
    let ctx = GpuContext::headless(backend)?;
    check_size(&ctx, size)?;
    let mut renderer = Renderer::for_context(&ctx);
    let target = HeadlessTarget::new(&ctx.device, size.width, size.height, scene.settings.output)?;
    renderer.prepare(scene, target.texture.format())?;
    renderer.upload(scene)?;
    renderer.render(scene, &target.view)?;
    Ok(target.read(&ctx.device, &ctx.queue)?)
}
