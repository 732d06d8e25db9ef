//! Bind group layouts and the render pipelines built from them, one per target configuration
//! and [`ShaderKey`].

use std::collections::HashMap;
use std::num::NonZeroU64;

use relief_core::MapSlot;

use crate::RenderError;
use crate::codes::{DRAW_BINDING, SAMPLER_BINDING};
use crate::keys::{FrameKey, MaterialKey, ShaderKey};
use crate::resources::{Vertex, color_layout, curvature_layout};
use crate::uniforms::{DrawUniform, FrameUniform};

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// What a pipeline depends on: the target and the shader's key. Culling and the fragment entry
/// point follow from the material's key (double-sidedness, depth offset), stored there only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    pub format: wgpu::TextureFormat,
    pub samples: u32,
    pub shader: ShaderKey,
}

impl PipelineKey {
    /// The key of `object`'s draw in `scene` into a target of `format`.
    pub(crate) fn for_object(
        format: wgpu::TextureFormat,
        scene: &relief_core::Scene,
        frame: FrameKey,
        object: &relief_core::Object,
    ) -> Self {
        let m = &object.material;
        Self {
            format,
            samples: scene.settings.msaa,
            shader: ShaderKey {
                frame,
                material: MaterialKey::new(m, scene.lighting_for(m))
                    .with_vertex_colors(object.mesh.colors.is_some()),
            },
        }
    }
}

#[derive(Debug)]
pub struct Pipelines {
    pub frame_layout: wgpu::BindGroupLayout,
    pub draw_layout: wgpu::BindGroupLayout,
    pub shadow_layout: wgpu::BindGroupLayout,
    pub shadow_pass_layout: wgpu::BindGroupLayout,
    /// Depth only, the mesh shader's vertex stage: draws one shadow-map layer.
    pub shadow_pass: wgpu::RenderPipeline,
    layout: wgpu::PipelineLayout,
    shader: wgpu::ShaderModule,
    cache: HashMap<PipelineKey, wgpu::RenderPipeline>,
    /// Shadow passes of depth-offset materials, specialised like their main pipelines.
    shadow_cache: HashMap<ShaderKey, wgpu::RenderPipeline>,
}

fn uniform_entry(binding: u32, dynamic: bool, size: usize) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: NonZeroU64::new(size as u64),
        },
        count: None,
    }
}

fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// The per-draw group: the draw uniform, the sampler, one texture per [`MapSlot`] and the
/// height map's bounds.
fn draw_entries() -> Vec<wgpu::BindGroupLayoutEntry> {
    let mut entries = vec![
        uniform_entry(DRAW_BINDING, true, size_of::<DrawUniform>()),
        wgpu::BindGroupLayoutEntry {
            binding: SAMPLER_BINDING,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        },
    ];
    entries.extend(MapSlot::ALL.map(|slot| texture_entry(slot.binding())));
    entries.push(texture_entry(crate::codes::BOUNDS_BINDING));
    entries
}

/// The mesh shaders' module, compiled without wgpu's bounds checks and loop bounding. Both
/// are for code wgpu cannot trust; on Vulkan they wrap every dynamic array index in a clamp
/// and every loop in a second counter, which lavapipe runs at every step of every march (3%
/// of the fragment code's instructions with POM and self-shadows, 1% on the default scene).
/// What they guard is held by the shaders themselves: every loop ends on a counted step
/// limit (`tests/shader_loops.rs`), and every array index is a loop counter under the
/// array's length (a `codes` constant) or a shadow layer that the Rust side writes into the
/// same array first (`shadow.rs`). GL is compiled without them anyway (wgpu adds neither).
fn mesh_shader(device: &wgpu::Device) -> wgpu::ShaderModule {
    let desc = wgpu::ShaderModuleDescriptor {
        label: Some("mesh.wgsl"),
        source: wgpu::ShaderSource::Wgsl(crate::shaders::mesh_source().into()),
    };
    let checks = wgpu::ShaderRuntimeChecks {
        bounds_checks: false,
        force_loop_bounding: false,
        ..wgpu::ShaderRuntimeChecks::checked()
    };
    // SAFETY: the WGSL is the crate's own, with the invariants above; a module that broke
    // them could read outside a binding or hang the device, which wgpu's checks exist to stop.
    #[allow(unsafe_code)]
    unsafe {
        device.create_shader_module_trusted(desc, checks)
    }
}

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[uniform_entry(0, false, size_of::<FrameUniform>())],
        });
        let draw_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("draw"),
            entries: &draw_entries(),
        });
        let shadow_layout = crate::shadow::group_layout(device);
        let shadow_pass_layout = crate::shadow::pass_layout(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mesh"),
            bind_group_layouts: &[
                Some(&frame_layout),
                Some(&draw_layout),
                Some(&shadow_layout),
            ],
            immediate_size: 0,
        });
        let shader = mesh_shader(device);
        let shadow_pass =
            shadow_pass_pipeline(device, &shadow_pass_layout, &draw_layout, &shader, None);
        Self {
            frame_layout,
            draw_layout,
            shadow_layout,
            shadow_pass_layout,
            shadow_pass,
            layout,
            shader,
            cache: HashMap::new(),
            shadow_cache: HashMap::new(),
        }
    }

    /// Makes sure the shadow pass of a draw with `key` exists ([`Self::shadow_pipeline`]).
    pub fn prepare_shadow(&mut self, device: &wgpu::Device, key: ShaderKey) {
        if !casts_its_own_shadow(key) {
            return;
        }
        let (pass, draw, shader) = (&self.shadow_pass_layout, &self.draw_layout, &self.shader);
        self.shadow_cache
            .entry(key)
            .or_insert_with(|| shadow_pass_pipeline(device, pass, draw, shader, Some(key)));
    }

    /// The shadow pass of a draw with `key`: the vertex stage alone, or for a depth-offset
    /// material the relief's own depth and for a cut-out its holes ([`Self::prepare_shadow`]
    /// first).
    pub fn shadow_pipeline(&self, key: ShaderKey) -> &wgpu::RenderPipeline {
        match self.shadow_cache.get(&key) {
            Some(p) if casts_its_own_shadow(key) => p,
            _ => &self.shadow_pass,
        }
    }

    /// Pipelines built so far.
    pub fn len(&self) -> usize {
        self.cache.len()
    }

    pub fn get(&mut self, device: &wgpu::Device, key: PipelineKey) -> &wgpu::RenderPipeline {
        let (layout, shader) = (&self.layout, &self.shader);
        self.cache
            .entry(key)
            .or_insert_with(|| mesh_pipeline(device, layout, shader, key))
    }

    /// Builds every pipeline of `keys` not built yet, spread over the cores: a backend that
    /// compiles at pipeline creation (lavapipe translates and optimises each specialisation
    /// there) then uses every core for a scene's several materials. Each thread checks its
    /// own pipelines' errors: error scopes belong to the thread that pushed them.
    pub fn build_all(
        &mut self,
        device: &wgpu::Device,
        keys: impl IntoIterator<Item = PipelineKey>,
    ) -> Result<(), RenderError> {
        let mut missing: Vec<PipelineKey> = Vec::new();
        for key in keys {
            if !self.cache.contains_key(&key) && !missing.contains(&key) {
                missing.push(key);
            }
        }
        let (layout, shader) = (&self.layout, &self.shader);
        // As many threads as cores, not one a material: each compile holds its own working
        // memory, and a scene may have dozens of materials.
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let workers = missing.len().min(cores).max(1);
        let built: Vec<(PipelineKey, Result<wgpu::RenderPipeline, RenderError>)> =
            std::thread::scope(|s| {
                let threads: Vec<_> = (0..workers)
                    .map(|w| {
                        let missing = &missing;
                        s.spawn(move || {
                            (missing.iter().skip(w).step_by(workers))
                                .map(|&key| {
                                    let made = crate::health::scoped(device, None, || {
                                        mesh_pipeline(device, layout, shader, key)
                                    });
                                    (key, made)
                                })
                                .collect::<Vec<_>>()
                        })
                    })
                    .collect();
                threads
                    .into_iter()
                    .flat_map(|t| {
                        t.join()
                            .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
                    })
                    .collect()
            });
        for (key, pipeline) in built {
            self.cache.insert(key, pipeline?);
        }
        Ok(())
    }
}

/// The main pass's pipeline for `key`.
fn mesh_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    key: PipelineKey,
) -> wgpu::RenderPipeline {
    let constants = key.shader.constants();
    let material = &key.shader.material;
    let curved = material.silhouette == relief_core::Silhouette::Curved;
    // The vertex stage, and the second vertex buffer it reads, if any.
    let (entry, second) = if curved {
        ("vs_curved", Some(curvature_layout()))
    } else if material.vertex_colors {
        ("vs_colored", Some(color_layout()))
    } else {
        ("vs_main", None)
    };
    let buffers = [Some(Vertex::layout()), second];
    let options = wgpu::PipelineCompilationOptions {
        constants: &constants,
        ..Default::default()
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("mesh"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(entry),
            compilation_options: options.clone(),
            buffers: &buffers[..if buffers[1].is_some() { 2 } else { 1 }],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: if material.double_sided {
                None
            } else {
                Some(wgpu::Face::Back)
            },
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            // A see-through surface hides nothing drawn after it: those behind it are
            // farther, drawn first ([`relief_core::scene::draw_order`]).
            depth_write_enabled: Some(!material.alpha_blend),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: key.samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some(if curved {
                "fs_curved"
            } else if material.depth_offset {
                "fs_depth_offset"
            } else {
                "fs_main"
            }),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format: key.format,
                blend: material
                    .alpha_blend
                    .then_some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Whether a material's shadow pass needs a fragment stage of its own.
pub(crate) fn casts_its_own_shadow(key: ShaderKey) -> bool {
    key.material.depth_offset || key.material.alpha_mask || key.material.alpha_blend
}

/// Every face is drawn (no culling): a single-sided caster seen from behind by the light
/// still blocks it, and acne is the receiver's biases' business. A depth-offset material
/// (`depth_offset`, specialised by its key) also gets a fragment stage that writes the depth
/// of its relief as the light sees it (`fs_shadow_depth_offset`), and a cut-out one that
/// discards its holes (`fs_shadow_mask`, or the former).
fn shadow_pass_pipeline(
    device: &wgpu::Device,
    pass_layout: &wgpu::BindGroupLayout,
    draw_layout: &wgpu::BindGroupLayout,
    shader: &wgpu::ShaderModule,
    relief: Option<ShaderKey>,
) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("shadow pass"),
        bind_group_layouts: &[Some(pass_layout), Some(draw_layout)],
        immediate_size: 0,
    });
    let constants = relief.map(|k| k.constants()).unwrap_or_default();
    let options = wgpu::PipelineCompilationOptions {
        constants: &constants,
        ..Default::default()
    };
    // A cut-out's vertex colours take part in its coverage, in its shadow too.
    let colored = relief.is_some_and(|k| k.material.vertex_colors);
    let buffers = [Some(Vertex::layout()), colored.then(color_layout)];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadow pass"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(if colored { "vs_colored" } else { "vs_main" }),
            compilation_options: options.clone(),
            buffers: &buffers[..if colored { 2 } else { 1 }],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: crate::shadow::SHADOW_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: relief.map(|k| wgpu::FragmentState {
            module: shader,
            entry_point: Some(if k.material.depth_offset {
                "fs_shadow_depth_offset"
            } else {
                "fs_shadow_mask"
            }),
            compilation_options: options,
            targets: &[],
        }),
        multiview_mask: None,
        cache: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(location, components)` of every vertex input of `entry`: what its buffers must feed.
    fn vertex_inputs(module: &naga::Module, entry: &str) -> Vec<(u32, u32)> {
        let ep = module
            .entry_points
            .iter()
            .find(|e| e.name == entry)
            .unwrap_or_else(|| panic!("no entry point {entry}"));
        let width = |ty: naga::Handle<naga::Type>| match module.types[ty].inner {
            naga::TypeInner::Vector { size, .. } => size as u32,
            naga::TypeInner::Scalar(_) => 1,
            ref other => panic!("vertex input of type {other:?}"),
        };
        let mut out = Vec::new();
        for arg in &ep.function.arguments {
            match (&arg.binding, &module.types[arg.ty].inner) {
                (Some(naga::Binding::Location { location, .. }), _) => {
                    out.push((*location, width(arg.ty)))
                }
                (None, naga::TypeInner::Struct { members, .. }) => {
                    for m in members {
                        if let Some(naga::Binding::Location { location, .. }) = m.binding {
                            out.push((location, width(m.ty)));
                        }
                    }
                }
                _ => {}
            }
        }
        out.sort();
        out
    }

    fn buffer_inputs(layouts: &[wgpu::VertexBufferLayout]) -> Vec<(u32, u32)> {
        let mut out: Vec<(u32, u32)> = layouts
            .iter()
            .flat_map(|l| l.attributes.iter())
            .map(|a| (a.shader_location, (a.format.size() / 4) as u32))
            .collect();
        out.sort();
        out
    }

    /// The vertex buffers each pipeline binds feed exactly its entry point's inputs: the
    /// mesh's for `vs_main`, and the curvature or the colour buffer as well for `vs_curved` and
    /// `vs_colored`.
    #[test]
    fn vertex_buffers_are_the_entry_points_inputs() {
        let module = naga::front::wgsl::parse_str(&crate::shaders::mesh_source())
            .expect("mesh shader parses");
        assert_eq!(
            vertex_inputs(&module, "vs_main"),
            buffer_inputs(&[Vertex::layout()])
        );
        assert_eq!(
            vertex_inputs(&module, "vs_curved"),
            buffer_inputs(&[Vertex::layout(), curvature_layout()])
        );
        assert_eq!(
            vertex_inputs(&module, "vs_colored"),
            buffer_inputs(&[Vertex::layout(), color_layout()])
        );
    }

    /// The per-draw layout binds exactly what the shader declares in group 1.
    #[test]
    fn the_draw_group_layout_is_the_shaders() {
        let module = naga::front::wgsl::parse_str(&crate::shaders::mesh_source())
            .expect("mesh shader parses");
        let mut shader: Vec<u32> = module
            .global_variables
            .iter()
            .filter_map(|(_, g)| g.binding.as_ref().filter(|b| b.group == 1))
            .map(|b| b.binding)
            .collect();
        let mut ours: Vec<u32> = draw_entries().iter().map(|e| e.binding).collect();
        shader.sort();
        ours.sort();
        assert_eq!(ours, shader);
        assert_eq!(ours.len(), 3 + MapSlot::COUNT);
    }
}
