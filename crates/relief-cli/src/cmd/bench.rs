//! `relief bench`: offscreen frame times of a preset, or of every preset on every backend.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Result, bail};
use relief_core::Scene;
use relief_render::{Backend, GpuContext, HeadlessTarget, Renderer};
use serde::Serialize;

use super::{SceneArgs, Size, check_size, open_renderer};
use crate::output::write_atomically;

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[arg(long, default_value = "800x600")]
    pub size: Size,
    /// Frames measured, after the warm-up.
    #[arg(long, default_value_t = 200)]
    pub frames: usize,
    /// Frames rendered first and not measured (pipeline creation, uploads, caches).
    #[arg(long, default_value_t = 10)]
    pub warmup: usize,
    /// Every preset at 800x600 and 1920x1080 on Vulkan and GL: one table and a JSON file.
    #[arg(long)]
    pub suite: bool,
    /// Where `--suite` writes its figures.
    #[arg(long, default_value = "bench.json")]
    pub json: PathBuf,
}

/// One measured configuration.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub preset: String,
    pub backend: String,
    pub adapter: String,
    pub width: u32,
    pub height: u32,
    pub frames: usize,
    pub min_ms: f64,
    pub median_ms: f64,
    pub max_ms: f64,
    pub ms_per_megapixel: f64,
    /// "gpu-timestamps" or "wall-clock".
    pub timing: String,
}

/// min, median and max of `samples`.
pub fn summarize(samples: &mut [f64]) -> (f64, f64, f64) {
    samples.sort_by(f64::total_cmp);
    let n = samples.len();
    let median = if n % 2 == 1 {
        samples[n / 2]
    } else {
        (samples[n / 2 - 1] + samples[n / 2]) / 2.0
    };
    (samples[0], median, samples[n - 1])
}

/// Renders `warmup + frames` frames of `scene`, each waited for, and times the last `frames`.
pub fn measure(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    name: &str,
    scene: &Scene,
    size: Size,
    frames: usize,
    warmup: usize,
) -> Result<Row> {
    let gpu_timing = renderer.enable_timing();
    let target = HeadlessTarget::new(&ctx.device, size.width, size.height, scene.settings.output)?;
    let mut samples = Vec::with_capacity(frames);
    for i in 0..warmup + frames {
        let start = Instant::now();
        renderer.render(scene, &target.view)?;
        // Waiting for the timestamps (or for an idle queue) makes each sample one whole frame.
        let ms = match renderer.last_gpu_ms() {
            Some(gpu) => gpu?,
            None => {
                wait_idle(&ctx.device)?;
                start.elapsed().as_secs_f64() * 1e3
            }
        };
        if i >= warmup {
            samples.push(ms);
        }
    }
    let (min_ms, median_ms, max_ms) = summarize(&mut samples);
    let mpx = size.width as f64 * size.height as f64 / 1e6;
    Ok(Row {
        preset: name.to_owned(),
        backend: format!("{:?}", ctx.backend()),
        adapter: ctx.adapter.get_info().name,
        width: size.width,
        height: size.height,
        frames,
        min_ms,
        median_ms,
        max_ms,
        ms_per_megapixel: median_ms / mpx,
        timing: if gpu_timing {
            "gpu-timestamps"
        } else {
            "wall-clock"
        }
        .to_owned(),
    })
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    if args.frames == 0 {
        bail!("--frames must be at least 1");
    }
    if args.suite {
        return suite(&args, backend);
    }
    let scene = args.scene.scene()?;
    let (ctx, mut renderer) = open_renderer(backend)?;
    check_size(&ctx, args.size)?;
    let r = measure(
        &ctx,
        &mut renderer,
        &args.scene.name(),
        &scene,
        args.size,
        args.frames,
        args.warmup,
    )?;
    println!(
        "{} {} on {}: min {:.2} / median {:.2} / max {:.2} ms per frame, {:.2} ms/Mpx ({} frames, {})",
        r.preset,
        args.size,
        ctx.describe(),
        r.min_ms,
        r.median_ms,
        r.max_ms,
        r.ms_per_megapixel,
        r.frames,
        r.timing,
    );
    Ok(())
}

fn suite(args: &Args, backend: Option<Backend>) -> Result<()> {
    let backends = match backend {
        Some(b) => vec![b],
        None => vec![Backend::Vulkan, Backend::Gl],
    };
    let sizes = [
        Size {
            width: 800,
            height: 600,
        },
        Size {
            width: 1920,
            height: 1080,
        },
    ];
    let mut rows = Vec::new();
    println!("| preset | backend | size | min ms | median ms | max ms | ms/Mpx | timing |");
    println!("|---|---|---|---|---|---|---|---|");
    for b in backends {
        let (ctx, mut renderer) = match open_renderer(Some(b)) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("skipping {b:?}: {e:#}");
                continue;
            }
        };
        for name in relief_core::presets::NAMES {
            let mut scene = super::preset(name)?;
            args.scene.apply(&mut scene);
            for size in sizes {
                let r = measure(
                    &ctx,
                    &mut renderer,
                    name,
                    &scene,
                    size,
                    args.frames,
                    args.warmup,
                )?;
                println!(
                    "| {} | {} | {size} | {:.2} | {:.2} | {:.2} | {:.2} | {} |",
                    r.preset,
                    r.backend,
                    r.min_ms,
                    r.median_ms,
                    r.max_ms,
                    r.ms_per_megapixel,
                    r.timing
                );
                rows.push(r);
            }
        }
    }
    write_atomically(&args.json, serde_json::to_string_pretty(&rows)?.as_bytes())?;
    println!("wrote {}", args.json.display());
    Ok(())
}

fn wait_idle(device: &relief_render::wgpu::Device) -> Result<()> {
    loop {
        match device.poll(relief_render::wgpu::PollType::wait_indefinitely()) {
            Ok(_) => return Ok(()),
            Err(relief_render::wgpu::PollError::Timeout) => continue,
            Err(e) => bail!("GPU wait failed: {e}"),
        }
    }
}
