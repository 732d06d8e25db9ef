//! Bind group layouts and the render pipelines built from them, one per target configuration.

use std::collections::HashMap;
use std::num::NonZeroU64;

use crate::resources::Vertex;
use crate::uniforms::{
    DrawUniform, FrameUniform, MAT_HEIGHT_MAP, MAT_NORMAL_MAP, MAT_PARALLAX_SHADOWS,
};

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// What a pipeline depends on besides the shader.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    pub format: wgpu::TextureFormat,
    pub samples: u32,
    /// Back faces are culled for single-sided materials and drawn for double-sided ones.
    pub double_sided: bool,
    /// Writes the parallax hit's depth (`fs_depth_offset`) instead of the polygon's.
    pub depth_offset: bool,
    pub spec: ShaderSpec,
}

/// Values of the shader's `override SPEC_*` constants: the code paths a pipeline keeps.
///
/// Mesa's software rasterisers run both sides of a branch on a uniform value, masked, so every
/// per-frame or per-material choice the shader would branch on is baked in here instead. The
/// values are taken from the frame's and draw's uniforms ([`ShaderSpec::new`]), so the two
/// cannot disagree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShaderSpec {
    pub parallax: u32,
    pub normal_map: bool,
    pub shadows: bool,
    pub debug: u32,
    pub tbn: u32,
    pub lights: u32,
    /// `OutputTransfer` code.
    pub transfer: u32,
    /// `FRAME_*` bits.
    pub frame_flags: u32,
    /// `MAT_*` bits.
    pub material_flags: u32,
    pub lighting_model: u32,
    /// Two bits per light slot: its `LIGHT_*` kind.
    pub light_kinds: u32,
    /// The material sampler filters anisotropically.
    pub anisotropic: bool,
}

impl ShaderSpec {
    pub fn new(frame: &FrameUniform, draw: &DrawUniform, anisotropy: u16) -> Self {
        let has = |flag: u32| draw.material_flags & flag != 0;
        let lights = frame.light_count.min(relief_core::MAX_LIGHTS as u32);
        let parallax = if has(MAT_HEIGHT_MAP) {
            draw.parallax_method
        } else {
            0
        };
        Self {
            parallax,
            normal_map: has(MAT_NORMAL_MAP),
            shadows: has(MAT_PARALLAX_SHADOWS) && parallax != 0,
            debug: frame.debug_view,
            tbn: frame.tbn_mode,
            lights,
            transfer: frame.output_transfer,
            frame_flags: frame.frame_flags,
            material_flags: draw.material_flags,
            lighting_model: draw.lighting_model,
            light_kinds: frame.lights[..lights as usize]
                .iter()
                .enumerate()
                .fold(0, |bits, (i, l)| bits | (l.kind << (2 * i))),
            anisotropic: anisotropy > 1,
        }
    }

    fn constants(&self) -> [(&'static str, f64); 12] {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        [
            ("SPEC_PARALLAX", self.parallax as f64),
            ("SPEC_NORMAL_MAP", flag(self.normal_map)),
            ("SPEC_SHADOWS", flag(self.shadows)),
            ("SPEC_DEBUG", self.debug as f64),
            ("SPEC_TBN", self.tbn as f64),
            ("SPEC_LIGHTS", self.lights as f64),
            ("SPEC_TRANSFER", self.transfer as f64),
            ("SPEC_FRAME_FLAGS", self.frame_flags as f64),
            ("SPEC_MATERIAL_FLAGS", self.material_flags as f64),
            ("SPEC_LIGHTING_MODEL", self.lighting_model as f64),
            ("SPEC_LIGHT_KINDS", self.light_kinds as f64),
            ("SPEC_ANISOTROPIC", flag(self.anisotropic)),
        ]
    }
}

#[derive(Debug)]
pub struct Pipelines {
    pub frame_layout: wgpu::BindGroupLayout,
    pub draw_layout: wgpu::BindGroupLayout,
    layout: wgpu::PipelineLayout,
    shader: wgpu::ShaderModule,
    cache: HashMap<PipelineKey, wgpu::RenderPipeline>,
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

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[uniform_entry(0, false, size_of::<FrameUniform>())],
        });
        let draw_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("draw"),
            entries: &[
                uniform_entry(0, true, size_of::<DrawUniform>()),
                texture_entry(1),
                texture_entry(2),
                texture_entry(3),
                wgpu::BindGroupLayoutEntry {
                    binding: 4,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mesh"),
            bind_group_layouts: &[Some(&frame_layout), Some(&draw_layout)],
            immediate_size: 0,
        });
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::mesh_source().into()),
        });
        Self {
            frame_layout,
            draw_layout,
            layout,
            shader,
            cache: HashMap::new(),
        }
    }

    /// Pipelines built so far.
    pub fn len(&self) -> usize {
        self.cache.len()
    }

    pub fn get(&mut self, device: &wgpu::Device, key: PipelineKey) -> &wgpu::RenderPipeline {
        let (layout, shader) = (&self.layout, &self.shader);
        self.cache.entry(key).or_insert_with(|| {
            let constants = key.spec.constants();
            let options = wgpu::PipelineCompilationOptions {
                constants: &constants,
                ..Default::default()
            };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("mesh"),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: shader,
                    entry_point: Some("vs_main"),
                    compilation_options: options.clone(),
                    buffers: &[Some(Vertex::layout())],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: if key.double_sided {
                        None
                    } else {
                        Some(wgpu::Face::Back)
                    },
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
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
                    entry_point: Some(if key.depth_offset {
                        "fs_depth_offset"
                    } else {
                        "fs_main"
                    }),
                    compilation_options: options,
                    targets: &[Some(wgpu::ColorTargetState {
                        format: key.format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat4, Vec3};
    use relief_core::camera::{Camera, Projection};
    use relief_core::{Light, LightingModel, Material, Scene};

    fn scene() -> Scene {
        let projection = Projection::Orthographic {
            height: 2.0,
            near: 0.1,
            far: 10.0,
        };
        Scene::new(Camera::look_at(Vec3::Z, Vec3::ZERO, projection))
    }

    use crate::uniforms::{LIGHT_DIRECTIONAL, LIGHT_POINT, LIGHT_SPOT, OutputTransfer};

    fn overrides() -> Vec<String> {
        let module = naga::front::wgsl::parse_str(&crate::shaders::mesh_source())
            .expect("mesh shader parses");
        module
            .overrides
            .iter()
            .filter_map(|(_, o)| o.name.clone())
            .collect()
    }

    fn spec_of(scene: &Scene, material: &Material) -> ShaderSpec {
        let frame = FrameUniform::new(scene, 1.0, OutputTransfer::EncodeSrgb, false);
        let draw = DrawUniform::new(Mat4::IDENTITY, material, LightingModel::Phong);
        ShaderSpec::new(&frame, &draw, 1)
    }

    #[test]
    fn every_constant_is_an_override_of_the_shader_and_every_override_is_set() {
        let spec = spec_of(&scene(), &Material::default());
        let mut ours: Vec<String> = spec
            .constants()
            .iter()
            .map(|(n, _)| n.to_string())
            .collect();
        let mut shader = overrides();
        ours.sort();
        shader.sort();
        assert_eq!(ours, shader);
    }

    #[test]
    fn constants_are_the_uniforms_values() {
        let mut scene = scene();
        scene.lights = vec![
            Light::point(Vec3::ONE, Vec3::ONE),
            Light::spot(Vec3::Y, -Vec3::Y, 0.2, 0.3, Vec3::ONE),
            Light::directional(-Vec3::Y, Vec3::ONE),
        ];
        let material = Material::default();
        let frame = FrameUniform::new(&scene, 1.0, OutputTransfer::EncodeSrgb, false);
        let draw = DrawUniform::new(Mat4::IDENTITY, &material, LightingModel::Phong);
        let spec = ShaderSpec::new(&frame, &draw, 4);
        assert_eq!(spec.lights, 3);
        // The shader unpacks slot i as (SPEC_LIGHT_KINDS >> 2i) & 3.
        let kinds: Vec<u32> = (0..3).map(|i| (spec.light_kinds >> (2 * i)) & 3).collect();
        assert_eq!(kinds, [LIGHT_POINT, LIGHT_SPOT, LIGHT_DIRECTIONAL]);
        assert_eq!(spec.transfer, OutputTransfer::EncodeSrgb as u32);
        assert_eq!(spec.frame_flags, frame.frame_flags);
        assert_eq!(spec.material_flags, draw.material_flags);
        assert_eq!(spec.lighting_model, draw.lighting_model);
        assert!(spec.anisotropic);
        assert!(!spec_of(&scene, &material).anisotropic);
    }
}
