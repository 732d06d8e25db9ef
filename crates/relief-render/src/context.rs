//! The wgpu instance, adapter, device and queue, headless or for a window.

use std::sync::Arc;

use crate::gpu::{Backend, RenderError, backend_names, instance_backends};
use crate::health::DeviceHealth;

/// Everything needed to talk to one GPU.
#[derive(Debug)]
pub struct GpuContext {
    /// The instance the adapter came from; a window's surface must be made from it.
    pub instance: wgpu::Instance,
    /// The chosen adapter, for its name, backend and limits.
    pub adapter: wgpu::Adapter,
    /// The device every renderer, target and upload on this context uses.
    pub device: wgpu::Device,
    /// The device's queue.
    pub queue: wgpu::Queue,
    /// Errors raised outside any error scope, and device loss: recorded, never a panic.
    pub health: Arc<DeviceHealth>,
}

impl GpuContext {
    /// A context with no window. `backend` overrides `WGPU_BACKEND`; with neither, wgpu picks
    /// (Vulkan first when its driver is present).
    pub fn headless(backend: Option<Backend>) -> Result<Self, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = instance_backends(backend, desc.backends);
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
        let has = adapter.limits().max_inter_stage_shader_variables;
        let needs = crate::shaders::INTERSTAGE_VARIABLES;
        if has < needs {
            return Err(RenderError::TooFewInterstageVariables { has, needs });
        }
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

    /// The backend the adapter runs on (Vulkan, GL, ...), for reports and backend-specific
    /// tolerances.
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
