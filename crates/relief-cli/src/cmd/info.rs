//! `relief info`: which adapter relief would render with, and what it supports.

use anyhow::Result;
use relief_render::{Backend, GpuContext};

pub fn run(backend: Option<Backend>) -> Result<()> {
    let ctx = GpuContext::headless(backend)?;
    let limits = ctx.device.limits();
    let features = ctx.device.features();
    crate::output::out!("adapter: {}", ctx.describe());
    crate::output::out!("max texture size: {}", limits.max_texture_dimension_2d);
    crate::output::out!(
        "GPU timestamps: {}",
        if features.contains(wgpu_feature_timestamp()) {
            "yes"
        } else {
            "no (bench uses wall time)"
        }
    );
    Ok(())
}

fn wgpu_feature_timestamp() -> relief_render::wgpu::Features {
    relief_render::wgpu::Features::TIMESTAMP_QUERY
}
