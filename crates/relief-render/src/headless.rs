//! Rendering without a window: an offscreen target and readback into an `image::RgbaImage`.

use image::RgbaImage;
use relief_core::{OutputEncoding, Scene};

use crate::gpu::{RenderError, map_and_read, target_format};
use crate::health::scoped;
use crate::renderer::Renderer;

/// An offscreen colour texture that can be rendered into and read back.
#[derive(Debug)]
pub struct HeadlessTarget {
    /// The colour texture; its format follows the scene's output encoding.
    pub texture: wgpu::Texture,
    /// The view [`Renderer::render`] draws into.
    pub view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
}

impl HeadlessTarget {
    /// sRGB output renders into an sRGB texture (the hardware encodes); linear output into a
    /// plain UNORM one, so no shader-side transfer is needed on this path.
    pub fn new(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        output: OutputEncoding,
    ) -> Result<Self, RenderError> {
        let limit = device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > limit || height > limit {
            return Err(RenderError::TargetTooLarge {
                width,
                height,
                limit,
            });
        }
        let format = target_format(output);
        scoped(device, None, || Self::create(device, width, height, format))
    }

    fn create(device: &wgpu::Device, width: u32, height: u32, format: wgpu::TextureFormat) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("headless target"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * height as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let view = texture.create_view(&Default::default());
        Self {
            texture,
            view,
            readback,
            padded_row,
        }
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.texture.width(), self.texture.height())
    }

    /// Copies the target to the CPU, removing the 256-byte row padding wgpu requires.
    pub fn read(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RgbaImage, RenderError> {
        let (width, height) = self.size();
        scoped(device, None, || self.copy_to_readback(device, queue))?;
        let padded = map_and_read(device, &self.readback)?;
        let row = width as usize * 4;
        let mut pixels = Vec::with_capacity(row * height as usize);
        for r in padded.chunks_exact(self.padded_row as usize) {
            pixels.extend_from_slice(&r[..row]);
        }
        RgbaImage::from_raw(width, height, pixels)
            .ok_or_else(|| RenderError::Readback("pixel buffer has the wrong size".into()))
    }

    fn copy_to_readback(&self, device: &wgpu::Device, queue: &wgpu::Queue) {
        let height = self.size().1;
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(height),
                },
            },
            self.texture.size(),
        );
        queue.submit([encoder.finish()]);
    }
}

/// Renders `scene` at `width × height` offscreen and returns the image: the shortest way
/// from a [`Scene`] to pixels.
///
/// ```
/// use relief_core::glam::Vec4;
/// use relief_core::{LightingModel, presets};
/// use relief_render::{GpuContext, Renderer, render_to_image};
///
/// let ctx = GpuContext::headless(None)?;
/// let mut renderer = Renderer::for_context(&ctx);
/// let mut scene = presets::phong_cutoff(LightingModel::Phong);
/// scene.settings.clear_color = Vec4::new(1.0, 0.0, 0.0, 1.0);
/// scene.objects.clear();
/// let image = render_to_image(&mut renderer, &scene, 32, 16)?;
/// let red = image.get_pixel(5, 5);
/// assert!(red[0] == 255 && red[1] == 0, "{red:?}");
/// # Ok::<(), relief_render::RenderError>(())
/// ```
pub fn render_to_image(
    renderer: &mut Renderer,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<RgbaImage, RenderError> {
    let target = HeadlessTarget::new(renderer.device(), width, height, scene.settings.output)?;
    renderer.render(scene, &target.view)?;
    target.read(renderer.device(), renderer.queue())
}

/// `scene` rendered at `factor` times `width` and `height` and box-filtered back down in linear
/// light ([`relief_core::image_diff::downsample`]): `factor²` shading samples per pixel, the
/// reference that anti-aliasing of shading (not only of edges, which MSAA covers) is judged by.
pub fn render_supersampled(
    renderer: &mut Renderer,
    scene: &Scene,
    width: u32,
    height: u32,
    factor: u32,
) -> Result<RgbaImage, RenderError> {
    let f = factor.max(1);
    let big = render_to_image(renderer, scene, width * f, height * f)?;
    let srgb = scene.settings.output == relief_core::OutputEncoding::Srgb;
    Ok(relief_core::image_diff::downsample(&big, f, srgb))
}
