//! Everything that can go wrong between relief and the GPU.

use thiserror::Error;

/// Why a frame, a context or a readback failed; every GPU fault ends here instead of in a
/// panic (see [`crate::DeviceHealth`]).
#[derive(Debug, Error)]
pub enum RenderError {
    /// No adapter for the backends asked for: usually missing drivers.
    #[error(
        "no graphics adapter found for {backends}: install Mesa's drivers \
         (Debian/Ubuntu: apt-get install mesa-vulkan-drivers libegl-mesa0 libgl1-mesa-dri)"
    )]
    NoAdapter {
        /// The backends that were tried, as wgpu names them.
        backends: String,
    },
    /// The adapter passes fewer values between shader stages than relief's surface shader
    /// hands on.
    #[error(
        "the graphics adapter passes {has} values between shader stages; relief's surface \
         shader needs {needs}"
    )]
    TooFewInterstageVariables {
        /// The adapter's `max_inter_stage_shader_variables`.
        has: u32,
        /// What the surface shader hands on at most.
        needs: u32,
    },
    /// The adapter refused a device with the features and limits relief needs.
    #[error("cannot open the graphics device")]
    Device(#[from] wgpu::RequestDeviceError),
    /// The scene failed [`relief_core::Scene::validate`]; nothing was drawn.
    #[error("invalid scene")]
    Scene(#[from] relief_core::SceneError),
    /// A headless target larger than the device's largest texture, or empty.
    #[error("render target {width}×{height} exceeds the device limit of {limit} pixels per side")]
    TargetTooLarge {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// The device's `max_texture_dimension_2d`.
        limit: u32,
    },
    /// A target view whose format the pipelines are not built for.
    #[error("render target format {0:?} is not supported (use an RGBA8 or BGRA8 format)")]
    TargetFormat(wgpu::TextureFormat),
    /// Mapping a readback buffer failed.
    #[error("GPU readback failed: {0}")]
    Readback(String),
    /// A validation or internal error wgpu reported for a frame.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// The device ran out of memory for a frame's buffers or textures.
    #[error("GPU out of memory: {0}")]
    OutOfMemory(String),
    /// The device is gone (driver reset, GPU removed): this frame and every later one fail.
    #[error("the graphics device was lost: {0}")]
    DeviceLost(String),
    /// Preparing the scene's GPU data would take the run over its memory budget.
    #[error(transparent)]
    Budget(#[from] relief_core::budget::BudgetError),
}
