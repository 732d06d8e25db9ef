//! The window's GPU side: surface, the scene renderer, the offscreen 3D views and egui.

use std::sync::Arc;

use relief_core::Scene;
use relief_render::{Backend, GpuContext, RenderError, Renderer, gpu, render_to_image, wgpu};
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use crate::ViewerError;
use crate::paint::{Painter, Screen};

/// An offscreen 3D view and the copy of it that egui shows.
///
/// The scene renders into the format `relief render` uses for its output encoding (sRGB for
/// gamma-correct output, so MSAA resolves in linear light), then the stored bytes are copied
/// into a plain UNORM texture: egui treats texture values as already encoded, and a copy that
/// only drops the sRGB tag moves bytes unchanged on every backend, where a reinterpreting view
/// would not exist on GL.
struct ViewTarget {
    render: wgpu::Texture,
    render_view: wgpu::TextureView,
    shown: wgpu::Texture,
    id: egui::TextureId,
}

/// What became of a frame at the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Presented {
    Yes,
    /// The surface had no image to give (timeout, occluded, outdated, lost): try next frame.
    Skipped,
}

pub struct WindowGpu {
    pub ctx: GpuContext,
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// Draws both wipe sides, so they share one cache of meshes, textures and pipelines.
    pub renderer: Renderer,
    pub egui: Painter,
    targets: [ViewTarget; 2],
    /// GPU timestamps are available for the 3D passes.
    pub timing: bool,
    /// The last image was suboptimal: reconfigure once it has been presented.
    stale: bool,
}

impl WindowGpu {
    pub fn new(
        event_loop: &ActiveEventLoop,
        window: Arc<Window>,
        backend: Option<Backend>,
        vsync: bool,
        timestamps: bool,
    ) -> Result<Self, ViewerError> {
        // Without the display handle, GL through EGL cannot find an adapter for the window.
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            event_loop.owned_display_handle(),
        ));
        desc.backends = gpu::instance_backends(backend, desc.backends);
        let chosen = desc.backends;
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| ViewerError::Surface(e.to_string()))?;
        let ctx = pollster::block_on(GpuContext::for_surface(instance, chosen, Some(&surface)))?;
        let size = window.inner_size();
        let mut config = surface
            .get_default_config(&ctx.adapter, size.width.max(1), size.height.max(1))
            .ok_or_else(|| ViewerError::Surface("the adapter cannot present to it".into()))?;
        let caps = surface.get_capabilities(&ctx.adapter);
        config.format = gpu::surface_format(&caps.formats, config.format);
        config.present_mode = pick_present_mode(&caps.present_modes, vsync);
        config.alpha_mode = caps
            .alpha_modes
            .first()
            .copied()
            .unwrap_or(wgpu::CompositeAlphaMode::Auto);
        surface.configure(&ctx.device, &config);

        let mut renderer = Renderer::for_context(&ctx);
        // Reading timestamps back waits for the GPU after every frame; only measured runs
        // (`--frames`) pay for that.
        let timing = timestamps && renderer.enable_timing();
        let mut egui = Painter::new(&ctx.device, config.format);
        let targets = [0, 1].map(|_| {
            let format = wgpu::TextureFormat::Rgba8Unorm;
            let (render, render_view) = texture(&ctx.device, (1, 1), format, false);
            let (shown, shown_view) = texture(&ctx.device, (1, 1), format, true);
            let id = egui.register_native(&ctx.device, &shown_view, wgpu::FilterMode::Nearest);
            ViewTarget {
                render,
                render_view,
                shown,
                id,
            }
        });
        Ok(Self {
            ctx,
            window,
            surface,
            config,
            renderer,
            egui,
            targets,
            timing,
            stale: false,
        })
    }

    pub fn present_mode(&self) -> wgpu::PresentMode {
        self.config.present_mode
    }

    pub fn texture_id(&self, side: usize) -> egui::TextureId {
        self.targets[side].id
    }

    pub fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 {
            return;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&self.ctx.device, &self.config);
    }

    /// Draws `scene` into side `side`'s offscreen view at `size` and returns the GPU time of
    /// the pass where timestamps exist. `stretched`: the image is smaller than the view it is
    /// shown in (dynamic resolution) and is filtered linearly on the way up.
    pub fn render_view(
        &mut self,
        side: usize,
        scene: &Scene,
        size: (u32, u32),
        stretched: bool,
    ) -> Result<Option<f64>, RenderError> {
        let limit = self.ctx.device.limits().max_texture_dimension_2d;
        let size = (size.0.clamp(1, limit), size.1.clamp(1, limit));
        let format = gpu::target_format(scene.settings.output);
        let device = &self.ctx.device;
        let t = &mut self.targets[side];
        if (t.render.width(), t.render.height()) != size || t.render.format() != format {
            (t.render, t.render_view) = texture(device, size, format, false);
        }
        if (t.shown.width(), t.shown.height()) != size {
            let (shown, view) = texture(device, size, wgpu::TextureFormat::Rgba8Unorm, true);
            // Full-size images map pixel to pixel, so the screen shows exactly what was drawn.
            let filter = if stretched {
                wgpu::FilterMode::Linear
            } else {
                wgpu::FilterMode::Nearest
            };
            self.egui.replace_native(device, &view, filter, t.id);
            t.shown = shown;
        }
        let renderer = &mut self.renderer;
        renderer.render(scene, &t.render_view)?;
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_texture(
            t.render.as_image_copy(),
            t.shown.as_image_copy(),
            t.render.size(),
        );
        self.ctx.queue.submit([encoder.finish()]);
        renderer.last_gpu_ms().transpose()
    }

    /// The view as `relief render` would write it: the same renderer at the same size, into a
    /// headless target of the scene's own output format.
    pub fn screenshot(
        &mut self,
        scene: &Scene,
        size: (u32, u32),
    ) -> Result<image::RgbaImage, RenderError> {
        render_to_image(&mut self.renderer, scene, size.0, size.1)
    }

    /// Uploads egui's texture changes, draws its shapes over a cleared surface image and
    /// presents it. Texture frees are applied even when the surface gives no image.
    pub fn paint(
        &mut self,
        mut textures: egui::TexturesDelta,
        jobs: &[egui::ClippedPrimitive],
        pixels_per_point: f32,
        clear: [f64; 3],
    ) -> Result<Presented, ViewerError> {
        self.egui
            .set_textures(&self.ctx.device, &self.ctx.queue, &mut textures);
        let result = self.draw(jobs, pixels_per_point, clear);
        self.egui.free_textures(&mut textures);
        result
    }

    fn draw(
        &mut self,
        jobs: &[egui::ClippedPrimitive],
        pixels_per_point: f32,
        clear: [f64; 3],
    ) -> Result<Presented, ViewerError> {
        use wgpu::CurrentSurfaceTexture as Current;
        let frame = match self.surface.get_current_texture() {
            Current::Success(f) => f,
            Current::Suboptimal(f) => {
                // Use this image; the surface cannot be reconfigured while it is held.
                self.stale = true;
                f
            }
            Current::Timeout | Current::Occluded => return Ok(Presented::Skipped),
            Current::Outdated => {
                let size = self.window.inner_size();
                self.resize(size.width, size.height);
                return Ok(Presented::Skipped);
            }
            Current::Lost => {
                self.surface = self
                    .ctx
                    .instance
                    .create_surface(self.window.clone())
                    .map_err(|e| ViewerError::Surface(e.to_string()))?;
                self.surface.configure(&self.ctx.device, &self.config);
                return Ok(Presented::Skipped);
            }
            Current::Validation => {
                return Err(ViewerError::Surface(
                    "the surface reported a validation error".into(),
                ));
            }
        };
        let target = frame.texture.create_view(&Default::default());
        let screen = Screen {
            size: [self.config.width, self.config.height],
            pixels_per_point,
        };
        self.egui
            .prepare(&self.ctx.device, &self.ctx.queue, jobs, screen);
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target,
                    resolve_target: None,
                    depth_slice: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: clear[0],
                            g: clear[1],
                            b: clear[2],
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.egui.render(&mut pass);
        }
        self.ctx.queue.submit([encoder.finish()]);
        self.window.pre_present_notify();
        self.ctx.queue.present(frame);
        if std::mem::take(&mut self.stale) {
            self.surface.configure(&self.ctx.device, &self.config);
        }
        Ok(Presented::Yes)
    }
}

/// A 2D texture the renderer draws into (`shown` false) or egui samples (`shown` true).
fn texture(
    device: &wgpu::Device,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    shown: bool,
) -> (wgpu::Texture, wgpu::TextureView) {
    let usage = if shown {
        wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST
    } else {
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(if shown { "3D view (shown)" } else { "3D view" }),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    (texture, view)
}

/// Vsync: FIFO, which every surface has. Without: the first of Immediate and Mailbox the
/// surface offers, else FIFO after all.
fn pick_present_mode(available: &[wgpu::PresentMode], vsync: bool) -> wgpu::PresentMode {
    use wgpu::PresentMode as P;
    let wanted: &[P] = if vsync {
        &[P::Fifo]
    } else {
        &[P::Immediate, P::Mailbox, P::Fifo]
    };
    wanted
        .iter()
        .copied()
        .find(|m| available.contains(m))
        .or_else(|| available.first().copied())
        .unwrap_or(P::Fifo)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::PresentMode as P;

    #[test]
    fn present_mode_falls_back_to_fifo() {
        assert_eq!(
            pick_present_mode(&[P::Fifo, P::Immediate], false),
            P::Immediate
        );
        assert_eq!(pick_present_mode(&[P::Fifo, P::Mailbox], false), P::Mailbox);
        assert_eq!(pick_present_mode(&[P::Fifo], false), P::Fifo);
        assert_eq!(pick_present_mode(&[P::Immediate, P::Fifo], true), P::Fifo);
    }
}
