//! The wgpu instance, adapter, device and queue, headless or for a window.

use std::sync::Arc;

use thiserror::Error;

use crate::health::DeviceHealth;

/// Graphics backends relief is tested on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    Vulkan,
    Gl,
}

impl Backend {
    fn backends(self) -> wgpu::Backends {
        match self {
            Self::Vulkan => wgpu::Backends::VULKAN,
            Self::Gl => wgpu::Backends::GL,
        }
    }
}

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

/// Everything needed to talk to one GPU.
#[derive(Debug)]
pub struct GpuContext {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// Errors raised outside any error scope, and device loss: recorded, never a panic.
    pub health: Arc<DeviceHealth>,
}

impl GpuContext {
    /// A context with no window. `backend` overrides `WGPU_BACKEND`; with neither, wgpu picks
    /// (Vulkan first when its driver is present).
    pub fn headless(backend: Option<Backend>) -> Result<Self, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if let Some(b) = backend {
            desc.backends = b.backends();
        }
        let backends = desc.backends;
        let instance = wgpu::Instance::new(desc);
        pollster::block_on(Self::for_surface(instance, backends, None))
    }

    /// A context able to present to `surface` (created from `instance`, which was made for
    /// `backends`).
    pub async fn for_surface(
        instance: wgpu::Instance,
        backends: wgpu::Backends,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, RenderError> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                compatible_surface: surface,
                ..Default::default()
            })
            .await
            .map_err(|_| RenderError::NoAdapter {
                backends: backend_names(backends),
            })?;
        let wanted = wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TEXTURE_FORMAT_16BIT_NORM;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("relief"),
                required_features: adapter.features() & wanted,
                required_limits: adapter.limits(),
                ..Default::default()
            })
            .await?;
        log::info!("adapter: {}", describe(&adapter.get_info()));
        let health = DeviceHealth::watch(&device);
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
            health,
        })
    }

    /// One line: name, backend, device type, driver.
    pub fn describe(&self) -> String {
        describe(&self.adapter.get_info())
    }

    pub fn backend(&self) -> wgpu::Backend {
        self.adapter.get_info().backend
    }
}

fn describe(info: &wgpu::AdapterInfo) -> String {
    format!(
        "{} ({:?}, {:?}, driver {} {})",
        info.name, info.backend, info.device_type, info.driver, info.driver_info
    )
}

fn backend_names(b: wgpu::Backends) -> String {
    let mut names = Vec::new();
    if b.contains(wgpu::Backends::VULKAN) {
        names.push("Vulkan");
    }
    if b.contains(wgpu::Backends::GL) {
        names.push("GL");
    }
    if names.is_empty() {
        "the requested backends".to_owned()
    } else {
        names.join(" and ")
    }
}
