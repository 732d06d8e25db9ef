//! `relief bench`: offscreen frame times of a preset.

use std::time::Instant;

use anyhow::{Result, bail};
use relief_render::{Backend, HeadlessTarget};

use super::{SceneArgs, Size, check_size, open_renderer};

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
}

/// min, median and max of `samples`, in the order given back.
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

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    if args.frames == 0 {
        bail!("--frames must be at least 1");
    }
    let scene = args.scene.scene()?;
    let (ctx, mut renderer) = open_renderer(backend)?;
    check_size(&ctx, args.size)?;
    let gpu_timing = renderer.enable_timing();
    let target = HeadlessTarget::new(
        &ctx.device,
        args.size.width,
        args.size.height,
        scene.settings.output,
    )?;
    let mut samples = Vec::with_capacity(args.frames);
    for i in 0..args.warmup + args.frames {
        let start = Instant::now();
        renderer.render(&scene, &target.view)?;
        // Waiting for the timestamps (or for an idle queue) makes each sample one whole frame.
        let ms = match renderer.last_gpu_ms() {
            Some(gpu) => gpu?,
            None => {
                wait_idle(&ctx.device)?;
                start.elapsed().as_secs_f64() * 1e3
            }
        };
        if i >= args.warmup {
            samples.push(ms);
        }
    }
    let (min, median, max) = summarize(&mut samples);
    let mpx = args.size.width as f64 * args.size.height as f64 / 1e6;
    println!(
        "{} {} on {}: min {min:.2} / median {median:.2} / max {max:.2} ms per frame, {:.2} ms/Mpx ({} frames, {})",
        args.scene.preset,
        args.size,
        ctx.describe(),
        median / mpx,
        args.frames,
        if gpu_timing {
            "GPU timestamps"
        } else {
            "wall time to completion"
        },
    );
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
