//! egui's textures on the GPU: the font atlas and images egui manages, and the viewer's own
//! render targets registered as native textures.

use std::collections::HashMap;

use egui::epaint::{ImageData, ImageDelta, TextureId};
use egui::{TextureFilter, TextureOptions, TextureWrapMode};
use relief_render::wgpu;

/// One texture egui can draw with.
#[derive(Debug)]
struct Entry {
    /// Present for textures egui manages (it may update them in place); native ones belong to
    /// their owner.
    texture: Option<wgpu::Texture>,
    options: Option<TextureOptions>,
    group: wgpu::BindGroup,
}

/// Every texture egui's shapes refer to, by id, with one bind group each.
#[derive(Debug)]
pub struct Textures {
    layout: wgpu::BindGroupLayout,
    entries: HashMap<TextureId, Entry>,
    samplers: HashMap<TextureOptions, wgpu::Sampler>,
    native_samplers: HashMap<wgpu::FilterMode, wgpu::Sampler>,
    next_native: u64,
}

impl Textures {
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("egui texture"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        multisampled: false,
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        Self {
            layout,
            entries: HashMap::new(),
            samplers: HashMap::new(),
            native_samplers: HashMap::new(),
            next_native: 0,
        }
    }

    pub fn layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    pub fn group(&self, id: TextureId) -> Option<&wgpu::BindGroup> {
        self.entries.get(&id).map(|e| &e.group)
    }

    /// Creates, replaces or patches a texture egui manages. A delta with a position patches
    /// that rectangle of an existing texture; one without replaces the whole texture.
    pub fn set(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        id: TextureId,
        delta: &ImageDelta,
    ) {
        let ImageData::Color(image) = &delta.image;
        let [width, height] = image.size.map(|s| s as u32);
        if width == 0 || height == 0 {
            return;
        }
        let patched = delta
            .pos
            .and_then(|pos| Some((pos, self.entries.get(&id)?.texture.clone()?)));
        if delta.pos.is_some() && patched.is_none() {
            log::warn!("egui patched texture {id:?}, which it never created");
            return;
        }
        let (texture, origin) = match patched {
            Some((pos, texture)) => (texture, [pos[0] as u32, pos[1] as u32]),
            None => (create_texture(device, width, height), [0, 0]),
        };
        write(queue, &texture, origin, image);
        let keep = patched_options(&self.entries, id, delta);
        if keep {
            return;
        }
        let sampler = self
            .samplers
            .entry(delta.options)
            .or_insert_with(|| sampler(device, delta.options))
            .clone();
        let group = self.bind(device, &texture.create_view(&Default::default()), &sampler);
        self.entries.insert(
            id,
            Entry {
                texture: Some(texture),
                options: Some(delta.options),
                group,
            },
        );
    }

    pub fn free(&mut self, id: TextureId) {
        if let Some(texture) = self.entries.remove(&id).and_then(|e| e.texture) {
            texture.destroy();
        }
    }

    /// A texture the caller owns (an RGBA8 UNORM view holding encoded colours), for
    /// `egui::Image`; `filter` applies both ways.
    pub fn register_native(
        &mut self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        filter: wgpu::FilterMode,
    ) -> TextureId {
        let id = TextureId::User(self.next_native);
        self.next_native += 1;
        self.replace_native(device, view, filter, id);
        id
    }

    /// Points a native texture id at another view (the render target was resized).
    pub fn replace_native(
        &mut self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        filter: wgpu::FilterMode,
        id: TextureId,
    ) {
        let sampler = self
            .native_samplers
            .entry(filter)
            .or_insert_with(|| {
                device.create_sampler(&wgpu::SamplerDescriptor {
                    label: Some("egui native texture"),
                    mag_filter: filter,
                    min_filter: filter,
                    ..Default::default()
                })
            })
            .clone();
        let group = self.bind(device, view, &sampler);
        self.entries.insert(
            id,
            Entry {
                texture: None,
                options: None,
                group,
            },
        );
    }

    fn bind(
        &self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("egui texture"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
            ],
        })
    }
}

/// A patch with unchanged options keeps the texture's bind group.
fn patched_options(entries: &HashMap<TextureId, Entry>, id: TextureId, delta: &ImageDelta) -> bool {
    delta.pos.is_some()
        && entries
            .get(&id)
            .is_some_and(|e| e.options == Some(delta.options))
}

fn write(queue: &wgpu::Queue, texture: &wgpu::Texture, origin: [u32; 2], image: &egui::ColorImage) {
    let [width, height] = image.size.map(|s| s as u32);
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: origin[0],
                y: origin[1],
                z: 0,
            },
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(&image.pixels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4 * width),
            rows_per_image: Some(height),
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
}

fn create_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("egui"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        // egui's colours are sRGB-encoded and blended as stored; a plain UNORM texture hands
        // them to the shader unchanged.
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

fn filter(f: TextureFilter) -> wgpu::FilterMode {
    match f {
        TextureFilter::Nearest => wgpu::FilterMode::Nearest,
        TextureFilter::Linear => wgpu::FilterMode::Linear,
    }
}

fn sampler(device: &wgpu::Device, options: TextureOptions) -> wgpu::Sampler {
    let address = match options.wrap_mode {
        TextureWrapMode::ClampToEdge => wgpu::AddressMode::ClampToEdge,
        TextureWrapMode::Repeat => wgpu::AddressMode::Repeat,
        TextureWrapMode::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
    };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("egui"),
        mag_filter: filter(options.magnification),
        min_filter: filter(options.minification),
        address_mode_u: address,
        address_mode_v: address,
        ..Default::default()
    })
}
