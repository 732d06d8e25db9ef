//! A golden-image check: render a preset and compare it with a stored reference by FLIP,
//! failing (exit status 1) over a limit, the way a project's CI test would.
//!
//! `cargo run -p relief-render --example golden_image -- golden.png` compares with
//! `golden.png`, writing it first if it does not exist yet (look at it before trusting it).

use std::path::Path;
use std::process::ExitCode;

use relief_core::image_diff::diff;
use relief_render::{GpuContext, Renderer, render_to_image};

/// Renders on different GPUs and drivers differ in their last bits; a visible change (a
/// highlight moved, a map read with the wrong convention) is well above this mean FLIP.
const MAX_MEAN_FLIP: f32 = 0.02;

fn main() -> Result<ExitCode, Box<dyn std::error::Error>> {
    let golden = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "golden.png".into());
    let scene = relief_core::presets::by_name("phong-cutoff")?;
    let ctx = GpuContext::headless(None)?;
    let image = render_to_image(&mut Renderer::for_context(&ctx), &scene, 320, 240)?;
    if !Path::new(&golden).exists() {
        image.save(&golden)?;
        println!("wrote the reference {golden}; look at it, then run again to compare");
        return Ok(ExitCode::SUCCESS);
    }
    let reference = relief_core::image::open(&golden)?.into_rgba8();
    let d = diff(&reference, &image)?;
    println!(
        "mean FLIP {:.4} (limit {MAX_MEAN_FLIP}), max channel difference {}/255 on {}",
        d.mean_flip,
        d.max_channel,
        ctx.describe()
    );
    if d.mean_flip > MAX_MEAN_FLIP {
        d.heat_map().save("golden-diff.png")?;
        eprintln!("over the limit; the FLIP heat map is in golden-diff.png");
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}
