//! Timing frames: what `relief bench` reports and `relief compare --parallax-all` labels its
//! panels with. Every sample is one whole frame, submitted, executed and waited for.

use std::time::Instant;

use anyhow::{Result, bail};
use relief_core::Scene;
use relief_render::{GpuContext, HeadlessTarget, Renderer};
use serde::Serialize;

use super::Size;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Clock {
    Wall,
    Gpu,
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
    /// What min/median/max measure: "wall-clock" or "gpu-timestamps".
    pub timing: String,
    /// Median of the pass's GPU timestamps, where the adapter has them. A software rasteriser
    /// may do work outside the timed span: llvmpipe GL with MSAA reads several times lower
    /// than the wall clock.
    pub gpu_median_ms: Option<f64>,
    /// Mean FLIP against the 256-layer relief reference (`--quality`).
    pub flip_vs_relief256: Option<f32>,
    /// The suite's cost of a feature: this row's median frame time over that of each named
    /// row (the same scene with shadow maps off, or without specular anti-aliasing), measured
    /// on the same backend at the same size.
    pub vs: std::collections::BTreeMap<String, f64>,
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
/// With `timestamps` (implied by [`Clock::Gpu`]) each frame also carries GPU timestamp
/// queries, read back after it: one more map and wait per frame, so they are off unless asked
/// for.
#[allow(clippy::too_many_arguments)]
pub fn measure(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    name: &str,
    scene: &Scene,
    size: Size,
    frames: usize,
    warmup: usize,
    clock: Clock,
    timestamps: bool,
) -> Result<Row> {
    let gpu_timing = if timestamps || clock == Clock::Gpu {
        renderer.enable_timing()
    } else {
        renderer.disable_timing();
        false
    };
    if clock == Clock::Gpu && !gpu_timing {
        bail!(
            "--clock gpu: {} has no timestamp queries; use --clock wall",
            ctx.describe()
        );
    }
    let target = HeadlessTarget::new(&ctx.device, size.width, size.height, scene.settings.output)?;
    let mut wall = Vec::with_capacity(frames);
    let mut gpu = Vec::with_capacity(frames);
    for i in 0..warmup + frames {
        let start = Instant::now();
        renderer.render(scene, &target.view)?;
        // Each sample is one whole frame: submitted, executed and waited for.
        relief_render::gpu::wait(&ctx.device)?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        let gpu_ms = renderer.last_gpu_ms().transpose()?;
        if i >= warmup {
            wall.push(wall_ms);
            gpu.extend(gpu_ms);
        }
    }
    let gpu_median_ms = (!gpu.is_empty()).then(|| summarize(&mut gpu).1);
    let samples = match clock {
        Clock::Wall => &mut wall,
        Clock::Gpu => &mut gpu,
    };
    let (min_ms, median_ms, max_ms) = summarize(samples);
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
        timing: match clock {
            Clock::Wall => "wall-clock",
            Clock::Gpu => "gpu-timestamps",
        }
        .to_owned(),
        gpu_median_ms,
        flip_vs_relief256: None,
        vs: Default::default(),
    })
}
