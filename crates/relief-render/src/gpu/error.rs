//! Everything that can go wrong between relief and the GPU.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter found for {backends}: install Mesa's drivers \
         (Debian/Ubuntu: apt-get install mesa-vulkan-drivers libegl-mesa0 libgl1-mesa-dri)"
    )]
    NoAdapter { backends: String },
    #[error("cannot open the graphics device")]
    Device(#[from] wgpu::RequestDeviceError),
    #[error("invalid scene")]
    Scene(#[from] relief_core::SceneError),
    #[error("render target {width}×{height} exceeds the device limit of {limit} pixels per side")]
    TargetTooLarge { width: u32, height: u32, limit: u32 },
    #[error("render target format {0:?} is not supported (use an RGBA8 or BGRA8 format)")]
    TargetFormat(wgpu::TextureFormat),
    #[error("GPU readback failed: {0}")]
    Readback(String),
    #[error("GPU error: {0}")]
    Gpu(String),
    #[error("GPU out of memory: {0}")]
    OutOfMemory(String),
    #[error("the graphics device was lost: {0}")]
    DeviceLost(String),
}
