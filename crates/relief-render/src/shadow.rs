//! Shadow maps on the GPU: one `Depth32Float` array texture per frame configuration, one layer
//! per view of [`ShadowPlan`] (six for a point light), drawn by a depth-only pass of the mesh
//! shader's vertex stage before the main pass, and read by `shaders/shadow.wgsl` through a
//! comparison sampler. [`ShadowUniform`] is the GPU twin of the plan.

use bytemuck::{Pod, Zeroable};
use relief_core::MAX_LIGHTS;
use relief_core::shading::shadow::{MAX_SHADOW_VIEWS, ShadowPlan};

use std::sync::Arc;

use crate::codes::{SHADOW_MAP_BINDING, SHADOW_SAMPLER_BINDING, SHADOW_UNIFORM_BINDING};
use crate::resources::GpuMesh;
use crate::uniforms::{FrameUniform, LightUniform};
use relief_core::Light;

/// The shadow maps' texel format: the depth pass writes it, the receivers compare against it.
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct ShadowLight {
    /// Constant bias, slope bias, normal offset (texels), world size of a texel.
    pub offsets: [f32; 4],
    pub first_layer: u32,
    /// The light's size for `pcss` (world units).
    pub size: f32,
    pub _pad1: u32,
    pub _pad2: u32,
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct ShadowUniform {
    pub views: [[[f32; 4]; 4]; MAX_SHADOW_VIEWS],
    pub lights: [ShadowLight; MAX_LIGHTS],
    pub map_size: f32,
    pub _pad0: f32,
    pub _pad1: f32,
    pub _pad2: f32,
}

impl ShadowUniform {
    pub fn new(plan: &ShadowPlan) -> Self {
        let mut u = Self::zeroed();
        u.map_size = plan.size as f32;
        for (slot, light) in u.lights.iter_mut().zip(&plan.lights) {
            let Some(l) = light else { continue };
            let s = l.settings;
            slot.offsets = [s.bias, s.slope_bias, s.normal_offset, l.texel];
            slot.first_layer = l.first_layer;
            slot.size = s.size;
            for (k, v) in l.views.iter().enumerate() {
                u.views[l.first_layer as usize + k] = v.to_cols_array_2d();
            }
        }
        u
    }
}

/// The group-2 layout of the main pipelines: uniform, map array, comparison sampler.
pub fn group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("shadow"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: SHADOW_UNIFORM_BINDING,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<ShadowUniform>() as u64),
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: SHADOW_MAP_BINDING,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Depth,
                    view_dimension: wgpu::TextureViewDimension::D2Array,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: SHADOW_SAMPLER_BINDING,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                count: None,
            },
        ],
    })
}

/// The depth pass's group 0: a frame uniform per view, picked by dynamic offset.
pub fn pass_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("shadow pass"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: true,
                min_binding_size: wgpu::BufferSize::new(size_of::<FrameUniform>() as u64),
            },
            count: None,
        }],
    })
}

/// wgpu's GL backend picks a texture's target from its shape: one layer makes a plain 2D
/// texture and a multiple of six square layers a cube map, neither of which can be viewed as
/// a 2D array (one point light's six layers read back as nothing there). One spare layer
/// avoids both.
fn gl_safe_layers(layers: u32) -> u32 {
    if layers < 2 || layers.is_multiple_of(6) {
        layers + 1
    } else {
        layers
    }
}

struct Maps {
    key: (u32, u32),
    layers: Vec<wgpu::TextureView>,
    group: wgpu::BindGroup,
}

/// The frame's shadow maps and what draws and reads them; kept between frames while the size
/// and layer count stay the same.
#[derive(Debug)]
pub struct ShadowMaps {
    uniform: wgpu::Buffer,
    sampler: wgpu::Sampler,
    pass_buffer: wgpu::Buffer,
    pass_group: wgpu::BindGroup,
    pass_stride: u64,
    maps: Option<Maps>,
    /// The layers' views written by the last `prepare`.
    views: Vec<u8>,
    /// What the maps hold now, if they were drawn and nothing has changed them since.
    drawn: Option<Drawn>,
}

/// Everything a shadow map's texels depend on: the layers' views, every caster's draw
/// uniforms (its model matrix among them) and its mesh. Holding the meshes keeps their
/// addresses from being reused by others while compared.
struct Drawn {
    views: Vec<u8>,
    draws: Vec<u8>,
    meshes: Vec<*const GpuMesh>,
    _held: Vec<Arc<GpuMesh>>,
}

impl std::fmt::Debug for Drawn {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Drawn")
            .field("casters", &self.meshes.len())
            .finish()
    }
}

impl PartialEq for Drawn {
    fn eq(&self, other: &Self) -> bool {
        self.views == other.views && self.draws == other.draws && self.meshes == other.meshes
    }
}

/// The scene's draws as the shadow passes see them.
pub struct Casters<'a> {
    /// Every draw's uniforms, as uploaded for this frame.
    pub draws: &'a [u8],
    /// Every draw's mesh, in draw order.
    pub meshes: Vec<Arc<GpuMesh>>,
}

impl std::fmt::Debug for Maps {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Maps").field("key", &self.key).finish()
    }
}

impl ShadowMaps {
    pub fn new(device: &wgpu::Device, pass_layout: &wgpu::BindGroupLayout) -> Self {
        let align = device.limits().min_uniform_buffer_offset_alignment as u64;
        let pass_stride = (size_of::<FrameUniform>() as u64).div_ceil(align) * align;
        let pass_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow pass frames"),
            size: pass_stride * MAX_SHADOW_VIEWS as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let pass_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow pass"),
            layout: pass_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &pass_buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(size_of::<FrameUniform>() as u64),
                }),
            }],
        });
        Self {
            uniform: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("shadow uniform"),
                size: size_of::<ShadowUniform>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            sampler: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("shadow"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                compare: Some(wgpu::CompareFunction::LessEqual),
                ..Default::default()
            }),
            pass_buffer,
            pass_group,
            pass_stride,
            maps: None,
            views: Vec::new(),
            drawn: None,
        }
    }

    /// Writes the plan's uniforms and makes sure its layers exist. A plan without casters
    /// still gets a (tiny) map: the main pipelines always bind group 2.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        plan: &ShadowPlan,
        lights: &[Light],
    ) {
        queue.write_buffer(
            &self.uniform,
            0,
            bytemuck::bytes_of(&ShadowUniform::new(plan)),
        );
        let mut frames = vec![0u8; (self.pass_stride * plan.layers as u64) as usize];
        for (slot, l) in plan.lights.iter().enumerate() {
            let Some(l) = l else { continue };
            for (k, v) in l.views.iter().enumerate() {
                // The layer's light in slot 0: a depth-offset caster marches along its rays.
                let mut frame = FrameUniform {
                    view_proj: v.to_cols_array_2d(),
                    ..FrameUniform::zeroed()
                };
                if let Some(light) = lights.get(slot) {
                    frame.lights[0] = LightUniform::from(light);
                }
                let at = (l.first_layer as usize + k) * self.pass_stride as usize;
                frames[at..at + size_of::<FrameUniform>()]
                    .copy_from_slice(bytemuck::bytes_of(&frame));
            }
        }
        if !frames.is_empty() {
            queue.write_buffer(&self.pass_buffer, 0, &frames);
        }
        self.views = frames;
        let key = if plan.layers == 0 {
            (1, 2)
        } else {
            (plan.size, gl_safe_layers(plan.layers))
        };
        if self.maps.as_ref().is_some_and(|m| m.key == key) {
            return;
        }
        self.drawn = None;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow maps"),
            size: wgpu::Extent3d {
                width: key.0,
                height: key.0,
                depth_or_array_layers: key.1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let array = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let layers = (0..key.1)
            .map(|i| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: i,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow"),
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: SHADOW_UNIFORM_BINDING,
                    resource: self.uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: SHADOW_MAP_BINDING,
                    resource: wgpu::BindingResource::TextureView(&array),
                },
                wgpu::BindGroupEntry {
                    binding: SHADOW_SAMPLER_BINDING,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        self.maps = Some(Maps { key, layers, group });
    }

    /// The group the main pass binds at [`crate::codes::SHADOW_GROUP`].
    pub fn group(&self) -> &wgpu::BindGroup {
        &self.maps.as_ref().expect("prepared before use").group
    }

    /// Draws every layer of `plan`: `draw` sets each draw's shadow pipeline and issues the
    /// scene's draws into a pass whose group 0 is already the layer's view. Maps that already hold these casters seen from these views
    /// are kept as they are: a camera that moves (the viewer's orbit, a benchmark's frames)
    /// changes nothing a shadow map holds, and on a software rasteriser the passes cost more
    /// than the scene itself (six layers a point light).
    pub fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        plan: &ShadowPlan,
        casters: Casters<'_>,
        mut draw: impl FnMut(&mut wgpu::RenderPass<'_>),
    ) {
        let Some(maps) = &self.maps else { return };
        let now = Drawn {
            views: self.views.clone(),
            draws: casters.draws.to_vec(),
            meshes: casters.meshes.iter().map(Arc::as_ptr).collect(),
            _held: casters.meshes,
        };
        if self.drawn.as_ref() == Some(&now) {
            return;
        }
        for layer in 0..plan.layers {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow map"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &maps.layers[layer as usize],
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let offset = (layer as u64 * self.pass_stride) as u32;
            pass.set_bind_group(0, &self.pass_group, &[offset]);
            draw(&mut pass);
        }
        self.drawn = Some(now);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::offset_of;

    fn wgsl_layout(name: &str) -> (Vec<(String, u32)>, u32) {
        let module = naga::front::wgsl::parse_str(&crate::shaders::mesh_source())
            .expect("mesh shader parses");
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("struct {name} not in the shader"));
        match &ty.inner {
            naga::TypeInner::Struct { members, span } => (
                members
                    .iter()
                    .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                    .collect(),
                *span,
            ),
            other => panic!("{name} is not a struct: {other:?}"),
        }
    }

    #[test]
    fn no_layer_count_reads_as_a_plain_or_cube_texture_on_gl() {
        for n in 1..=48 {
            let k = gl_safe_layers(n);
            assert!(k >= n && k >= 2 && !k.is_multiple_of(6), "{n} -> {k}");
        }
    }

    #[test]
    fn shadow_layouts_match_the_shader() {
        let (members, span) = wgsl_layout("ShadowLight");
        let rust = vec![
            (
                "offsets".to_owned(),
                offset_of!(ShadowLight, offsets) as u32,
            ),
            (
                "first_layer".into(),
                offset_of!(ShadowLight, first_layer) as u32,
            ),
            ("size".into(), offset_of!(ShadowLight, size) as u32),
            ("_pad1".into(), offset_of!(ShadowLight, _pad1) as u32),
            ("_pad2".into(), offset_of!(ShadowLight, _pad2) as u32),
        ];
        assert_eq!(members, rust);
        assert_eq!(span as usize, size_of::<ShadowLight>());
        let (members, span) = wgsl_layout("ShadowUniform");
        let rust = vec![
            ("views".to_owned(), offset_of!(ShadowUniform, views) as u32),
            ("lights".into(), offset_of!(ShadowUniform, lights) as u32),
            (
                "map_size".into(),
                offset_of!(ShadowUniform, map_size) as u32,
            ),
            ("_pad0".into(), offset_of!(ShadowUniform, _pad0) as u32),
            ("_pad1".into(), offset_of!(ShadowUniform, _pad1) as u32),
            ("_pad2".into(), offset_of!(ShadowUniform, _pad2) as u32),
        ];
        assert_eq!(members, rust);
        assert_eq!(span as usize, size_of::<ShadowUniform>());
    }

    /// Group 2 of the layout binds exactly what the shader declares there.
    #[test]
    fn the_shadow_group_is_the_shaders() {
        let module = naga::front::wgsl::parse_str(&crate::shaders::mesh_source()).unwrap();
        let mut shader: Vec<u32> = module
            .global_variables
            .iter()
            .filter_map(|(_, g)| g.binding.as_ref())
            .filter(|b| b.group == crate::codes::SHADOW_GROUP)
            .map(|b| b.binding)
            .collect();
        shader.sort();
        assert_eq!(
            shader,
            [
                SHADOW_UNIFORM_BINDING,
                SHADOW_MAP_BINDING,
                SHADOW_SAMPLER_BINDING
            ]
        );
    }
}
