//! GPU twins of relief-core's domain types, laid out exactly as the WGSL structs in
//! `shaders/common.wgsl`. The `layout` test checks every field offset against naga's reflection
//! of the shader, so a change on one side without the other fails CI.

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec3};
use relief_core::material::{
    Channel, EdgeMode, HeightKind, NormalConvention, NormalEncoding, ParallaxMethod,
};
use relief_core::{
    DebugView, Light, LightKind, LightingModel, MAX_LIGHTS, Material, Scene, TbnStrategy,
};

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct LightUniform {
    pub position: [f32; 3],
    pub kind: u32,
    pub direction: [f32; 3],
    pub cos_inner: f32,
    pub color: [f32; 3],
    pub cos_outer: f32,
    pub attenuation: [f32; 3],
    pub _pad: f32,
}

pub const LIGHT_POINT: u32 = 0;
pub const LIGHT_DIRECTIONAL: u32 = 1;
pub const LIGHT_SPOT: u32 = 2;

impl From<&Light> for LightUniform {
    fn from(light: &Light) -> Self {
        let color = light.color.to_array();
        let mut u = Self {
            color,
            attenuation: [1.0, 0.0, 0.0],
            ..Self::zeroed()
        };
        match light.kind {
            LightKind::Point {
                position,
                attenuation,
            } => {
                u.kind = LIGHT_POINT;
                u.position = position.to_array();
                u.attenuation = [
                    attenuation.constant,
                    attenuation.linear,
                    attenuation.quadratic,
                ];
            }
            LightKind::Directional { direction } => {
                u.kind = LIGHT_DIRECTIONAL;
                u.direction = direction.normalize_or(Vec3::NEG_Y).to_array();
            }
            LightKind::Spot {
                position,
                direction,
                inner,
                outer,
                attenuation,
            } => {
                u.kind = LIGHT_SPOT;
                u.position = position.to_array();
                u.direction = direction.normalize_or(Vec3::NEG_Y).to_array();
                u.cos_inner = inner.cos();
                u.cos_outer = outer.cos();
                u.attenuation = [
                    attenuation.constant,
                    attenuation.linear,
                    attenuation.quadratic,
                ];
            }
        }
        u
    }
}

/// What the fragment shader applies so the stored pixel is right for the target's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum OutputTransfer {
    None = 0,
    /// Target stores raw values but the frame wants sRGB: encode in the shader.
    EncodeSrgb = 1,
    /// Target encodes to sRGB on write but the frame wants raw values: decode first.
    DecodeSrgb = 2,
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct FrameUniform {
    pub view_proj: [[f32; 4]; 4],
    pub camera_position: [f32; 3],
    pub light_count: u32,
    pub output_transfer: u32,
    pub debug_view: u32,
    pub tbn_mode: u32,
    pub frame_flags: u32,
    pub lights: [LightUniform; MAX_LIGHTS],
}

pub const FRAME_GRAM_SCHMIDT: u32 = 1;
pub const FRAME_TARGET_SRGB: u32 = 2;

impl FrameUniform {
    pub fn new(scene: &Scene, aspect: f32, transfer: OutputTransfer, target_srgb: bool) -> Self {
        let mut lights = [LightUniform::zeroed(); MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(&scene.lights) {
            *slot = light.into();
        }
        let s = &scene.settings;
        Self {
            view_proj: scene.camera.view_projection(aspect).to_cols_array_2d(),
            camera_position: scene.camera.position.to_array(),
            light_count: scene.lights.len().min(MAX_LIGHTS) as u32,
            output_transfer: transfer as u32,
            debug_view: debug_view_code(s.debug),
            tbn_mode: match s.tbn {
                TbnStrategy::World => 0,
                TbnStrategy::Tangent => 1,
            },
            frame_flags: if s.gram_schmidt {
                FRAME_GRAM_SCHMIDT
            } else {
                0
            } | if target_srgb { FRAME_TARGET_SRGB } else { 0 },
            lights,
        }
    }
}

pub fn debug_view_code(d: DebugView) -> u32 {
    match d {
        DebugView::None => 0,
        DebugView::Normals => 1,
        DebugView::Tangents => 2,
        DebugView::Bitangents => 3,
        DebugView::Handedness => 4,
        DebugView::Uv => 5,
        DebugView::Tbn => 6,
        DebugView::ParallaxOffset => 7,
        DebugView::ParallaxLayers => 8,
    }
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct DrawUniform {
    pub model: [[f32; 4]; 4],
    pub normal_matrix: [[f32; 4]; 3],
    pub uv_transform: [[f32; 4]; 3],
    pub albedo: [f32; 4],
    pub ambient: f32,
    pub specular_strength: f32,
    pub shininess: f32,
    pub lighting_model: u32,
    pub normal_strength: f32,
    pub material_flags: u32,
    pub height_scale: f32,
    pub height_bias: f32,
    pub parallax_method: u32,
    pub min_layers: f32,
    pub max_layers: f32,
    pub refine_steps: u32,
}

pub const MAT_NORMAL_MAP: u32 = 1;
pub const MAT_NORMAL_DIRECTX: u32 = 2;
pub const MAT_NORMAL_XY: u32 = 4;
pub const MAT_HEIGHT_MAP: u32 = 8;
pub const MAT_HEIGHT_IS_DEPTH: u32 = 16;
pub const MAT_HEIGHT_IN_ALPHA: u32 = 32;
pub const MAT_PARALLAX_SHADOWS: u32 = 64;
pub const MAT_EDGE_CLAMP: u32 = 128;
pub const MAT_DEPTH_OFFSET: u32 = 256;
pub const MAT_DOUBLE_SIDED: u32 = 512;

/// WGSL's `mat3x3<f32>` in a uniform buffer: three columns padded to 16 bytes.
fn mat3_padded(m: Mat3) -> [[f32; 4]; 3] {
    [
        m.x_axis.extend(0.0).to_array(),
        m.y_axis.extend(0.0).to_array(),
        m.z_axis.extend(0.0).to_array(),
    ]
}

pub fn parallax_code(m: ParallaxMethod) -> u32 {
    match m {
        ParallaxMethod::None => 0,
        ParallaxMethod::Offset => 1,
        ParallaxMethod::OffsetLimited => 2,
        ParallaxMethod::Steep => 3,
        ParallaxMethod::Occlusion => 4,
        ParallaxMethod::Relief => 5,
    }
}

impl DrawUniform {
    pub fn new(model: Mat4, material: &Material, lighting: LightingModel) -> Self {
        let normal_matrix = Mat3::from_mat4(model).inverse().transpose();
        let mut flags = 0;
        let mut set = |cond: bool, flag: u32| {
            if cond {
                flags |= flag;
            }
        };
        if let Some(n) = &material.normal_map {
            set(true, MAT_NORMAL_MAP);
            set(
                n.convention == NormalConvention::DirectX,
                MAT_NORMAL_DIRECTX,
            );
            set(n.encoding == NormalEncoding::Xy, MAT_NORMAL_XY);
        }
        let (mut height_scale, mut height_bias) = (0.0, 0.0);
        if let Some(h) = &material.height_map {
            set(true, MAT_HEIGHT_MAP);
            set(h.kind == HeightKind::Depth, MAT_HEIGHT_IS_DEPTH);
            set(h.channel == Channel::A, MAT_HEIGHT_IN_ALPHA);
            height_scale = h.scale;
            height_bias = h.bias;
        }
        let p = &material.parallax;
        set(p.shadows, MAT_PARALLAX_SHADOWS);
        set(p.edge == EdgeMode::Clamp, MAT_EDGE_CLAMP);
        set(p.depth_offset, MAT_DEPTH_OFFSET);
        set(material.double_sided, MAT_DOUBLE_SIDED);
        Self {
            model: model.to_cols_array_2d(),
            normal_matrix: mat3_padded(normal_matrix),
            uv_transform: mat3_padded(material.uv_transform),
            albedo: material.albedo.extend(1.0).to_array(),
            ambient: material.ambient,
            specular_strength: material.specular_strength,
            shininess: material.shininess,
            lighting_model: match lighting {
                LightingModel::Phong => 0,
                LightingModel::BlinnPhong => 1,
            },
            normal_strength: material.normal_map.as_ref().map_or(1.0, |n| n.strength),
            material_flags: flags,
            height_scale,
            height_bias,
            // Without a height map there is nothing to march through.
            parallax_method: if material.height_map.is_some() {
                parallax_code(p.method)
            } else {
                0
            },
            min_layers: p.min_layers,
            max_layers: p.max_layers,
            refine_steps: p.refine_steps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    fn module() -> naga::Module {
        naga::front::wgsl::parse_str(&crate::shaders::mesh_source()).expect("mesh shader parses")
    }

    /// Offsets of every member of WGSL struct `name`, and its size.
    fn wgsl_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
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

    macro_rules! assert_layout {
        ($module:expr, $ty:ty, $name:literal, [$($field:ident),* $(,)?]) => {{
            let (members, span) = wgsl_layout(&$module, $name);
            let rust: Vec<(String, u32)> =
                vec![$((stringify!($field).to_owned(), offset_of!($ty, $field) as u32)),*];
            assert_eq!(members, rust, "{} field offsets differ from the WGSL struct", $name);
            assert_eq!(span as usize, size_of::<$ty>(), "{} size differs from the WGSL struct", $name);
        }};
    }

    #[test]
    fn layouts_match_the_shader() {
        let m = module();
        assert_layout!(
            m,
            LightUniform,
            "LightUniform",
            [
                position,
                kind,
                direction,
                cos_inner,
                color,
                cos_outer,
                attenuation,
                _pad
            ]
        );
        assert_layout!(
            m,
            FrameUniform,
            "FrameUniform",
            [
                view_proj,
                camera_position,
                light_count,
                output_transfer,
                debug_view,
                tbn_mode,
                frame_flags,
                lights
            ]
        );
        assert_layout!(
            m,
            DrawUniform,
            "DrawUniform",
            [
                model,
                normal_matrix,
                uv_transform,
                albedo,
                ambient,
                specular_strength,
                shininess,
                lighting_model,
                normal_strength,
                material_flags,
                height_scale,
                height_bias,
                parallax_method,
                min_layers,
                max_layers,
                refine_steps
            ]
        );
    }

    /// Every flag and enum code the Rust side writes must equal the shader's constant.
    #[test]
    fn constants_match_the_shader() {
        let m = module();
        let value = |name: &str| -> u32 {
            let (_, c) = m
                .constants
                .iter()
                .find(|(_, c)| c.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("constant {name} not in the shader"));
            match m.global_expressions[c.init] {
                naga::Expression::Literal(naga::Literal::U32(v)) => v,
                ref e => panic!("{name} is not a u32 literal: {e:?}"),
            }
        };
        let pairs: &[(&str, u32)] = &[
            ("MAX_LIGHTS", MAX_LIGHTS as u32),
            ("LIGHT_POINT", LIGHT_POINT),
            ("LIGHT_DIRECTIONAL", LIGHT_DIRECTIONAL),
            ("LIGHT_SPOT", LIGHT_SPOT),
            ("TRANSFER_NONE", OutputTransfer::None as u32),
            ("TRANSFER_ENCODE_SRGB", OutputTransfer::EncodeSrgb as u32),
            ("TRANSFER_DECODE_SRGB", OutputTransfer::DecodeSrgb as u32),
            ("FRAME_GRAM_SCHMIDT", FRAME_GRAM_SCHMIDT),
            ("FRAME_TARGET_SRGB", FRAME_TARGET_SRGB),
            ("MAT_NORMAL_MAP", MAT_NORMAL_MAP),
            ("MAT_NORMAL_DIRECTX", MAT_NORMAL_DIRECTX),
            ("MAT_NORMAL_XY", MAT_NORMAL_XY),
            ("MAT_HEIGHT_MAP", MAT_HEIGHT_MAP),
            ("MAT_HEIGHT_IS_DEPTH", MAT_HEIGHT_IS_DEPTH),
            ("MAT_HEIGHT_IN_ALPHA", MAT_HEIGHT_IN_ALPHA),
            ("MAT_PARALLAX_SHADOWS", MAT_PARALLAX_SHADOWS),
            ("MAT_EDGE_CLAMP", MAT_EDGE_CLAMP),
            ("MAT_DEPTH_OFFSET", MAT_DEPTH_OFFSET),
            ("MAT_DOUBLE_SIDED", MAT_DOUBLE_SIDED),
            ("DEBUG_NORMALS", debug_view_code(DebugView::Normals)),
            ("DEBUG_TBN", debug_view_code(DebugView::Tbn)),
            (
                "DEBUG_PARALLAX_LAYERS",
                debug_view_code(DebugView::ParallaxLayers),
            ),
        ];
        for &(name, rust) in pairs {
            assert_eq!(value(name), rust, "{name}");
        }
    }
}
