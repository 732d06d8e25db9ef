//! GPU twins of relief-core's domain types, laid out exactly as the WGSL structs in
//! `shaders/common.wgsl`. They carry only the numbers the shader computes with: every choice
//! between code paths is a pipeline constant ([`crate::keys`]). The `layout` test checks every
//! field offset against naga's reflection of the shader, so a change on one side without the
//! other fails CI.

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec3};
use relief_core::{Light, LightKind, MAX_LIGHTS, Material, Scene};

use crate::codes::light_code;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct LightUniform {
    pub position: [f32; 3],
    /// `LIGHT_*`; the shader takes the kind from the pipeline (`SPEC_LIGHT_KINDS`) instead,
    /// so that its branches fold away, and this word is only filled in for inspection.
    pub kind: u32,
    pub direction: [f32; 3],
    pub cos_inner: f32,
    pub color: [f32; 3],
    pub cos_outer: f32,
    pub attenuation: [f32; 3],
    pub _pad: f32,
}

impl From<&Light> for LightUniform {
    fn from(light: &Light) -> Self {
        let color = light.color.to_array();
        let mut u = Self {
            color,
            kind: light_code(&light.kind),
            attenuation: [1.0, 0.0, 0.0],
            ..Self::zeroed()
        };
        match light.kind {
            LightKind::Point {
                position,
                attenuation,
            } => {
                u.position = position.to_array();
                u.attenuation = [
                    attenuation.constant,
                    attenuation.linear,
                    attenuation.quadratic,
                ];
            }
            LightKind::Directional { direction } => {
                u.direction = direction.normalize_or(Vec3::NEG_Y).to_array();
            }
            LightKind::Spot {
                position,
                direction,
                inner,
                outer,
                attenuation,
            } => {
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

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct FrameUniform {
    pub view_proj: [[f32; 4]; 4],
    /// [`relief_core::Camera::eye`]: the position (w = 1) or, orthographic, the direction
    /// towards the viewer (w = 0).
    pub eye: [f32; 4],
    pub lights: [LightUniform; MAX_LIGHTS],
}

impl FrameUniform {
    pub fn new(scene: &Scene, aspect: f32) -> Self {
        let mut lights = [LightUniform::zeroed(); MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(&scene.lights) {
            *slot = light.into();
        }
        Self {
            view_proj: scene.camera.view_projection(aspect).to_cols_array_2d(),
            eye: scene.camera.eye().to_array(),
            lights,
        }
    }
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct DrawUniform {
    pub model: [[f32; 4]; 4],
    pub normal_matrix: [[f32; 4]; 3],
    pub uv_transform: [[f32; 4]; 3],
    pub albedo: [f32; 4],
    pub emissive: [f32; 3],
    pub occlusion_strength: f32,
    pub ambient: f32,
    pub specular_strength: f32,
    pub shininess: f32,
    pub normal_strength: f32,
    pub height_scale: f32,
    pub height_bias: f32,
    pub min_layers: f32,
    pub max_layers: f32,
    pub refine_steps: u32,
    pub specular_from_albedo: f32,
    pub alpha_cutoff: f32,
    pub _pad2: u32,
}

/// WGSL's `mat3x3<f32>` in a uniform buffer: three columns padded to 16 bytes.
fn mat3_padded(m: Mat3) -> [[f32; 4]; 3] {
    [
        m.x_axis.extend(0.0).to_array(),
        m.y_axis.extend(0.0).to_array(),
        m.z_axis.extend(0.0).to_array(),
    ]
}

impl DrawUniform {
    pub fn new(model: Mat4, material: &Material) -> Self {
        let normal_matrix = Mat3::from_mat4(model).inverse().transpose();
        let p = relief_core::shading::parallax::ParallaxParams::of(material);
        // The material's own parameters, mapped onto the lighting model now.
        let surface = material.blinn_phong();
        Self {
            model: model.to_cols_array_2d(),
            normal_matrix: mat3_padded(normal_matrix),
            uv_transform: mat3_padded(material.uv_transform),
            albedo: surface.albedo.extend(material.alpha).to_array(),
            // A see-through material's shadow is cut where it is more clear than not.
            alpha_cutoff: (material.alpha_cutoff).unwrap_or(if material.alpha_blend {
                0.5
            } else {
                0.0
            }),
            emissive: material.emissive.to_array(),
            occlusion_strength: material.occlusion_map.as_ref().map_or(0.0, |o| o.strength),
            ambient: material.ambient,
            specular_strength: surface.specular_strength,
            specular_from_albedo: surface.specular_from_albedo,
            shininess: surface.shininess,
            normal_strength: material.normal_map.as_ref().map_or(1.0, |n| n.strength),
            height_scale: p.height_scale,
            height_bias: p.height_bias,
            min_layers: p.min_layers,
            max_layers: p.max_layers,
            refine_steps: p.refine_steps,
            ..Self::zeroed()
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
        assert_layout!(m, FrameUniform, "FrameUniform", [view_proj, eye, lights]);
        assert_layout!(
            m,
            DrawUniform,
            "DrawUniform",
            [
                model,
                normal_matrix,
                uv_transform,
                albedo,
                emissive,
                occlusion_strength,
                ambient,
                specular_strength,
                shininess,
                normal_strength,
                height_scale,
                height_bias,
                min_layers,
                max_layers,
                refine_steps,
                specular_from_albedo,
                alpha_cutoff,
                _pad2
            ]
        );
    }

    /// Both directions: every constant of the shader comes from Rust ([`crate::codes`]) with
    /// the Rust value, and every Rust flag or limit is used by the shader files.
    #[test]
    fn constants_match_the_shader_both_ways() {
        use crate::codes::{ConstValue, constants};
        let m = module();
        let rust = constants();
        for (_, c) in m.constants.iter() {
            let Some(name) = c.name.as_deref() else {
                continue;
            };
            let (_, want) = rust
                .iter()
                .find(|(n, _)| n == name)
                .unwrap_or_else(|| panic!("shader constant {name} is not generated from Rust"));
            let literal = |h: naga::Handle<naga::Expression>| match m.global_expressions[h] {
                naga::Expression::Literal(naga::Literal::F32(v)) => v,
                ref e => panic!("{name}: not an f32 literal: {e:?}"),
            };
            let got = match (&m.global_expressions[c.init], want) {
                (naga::Expression::Literal(naga::Literal::U32(v)), _) => ConstValue::U32(*v),
                (naga::Expression::Literal(naga::Literal::F32(v)), _) => ConstValue::F32(*v),
                (naga::Expression::Compose { components, .. }, ConstValue::Vec2s(w)) => {
                    let got: Vec<[f32; 2]> = components
                        .iter()
                        .map(|h| match &m.global_expressions[*h] {
                            naga::Expression::Compose { components: xy, .. } => {
                                [literal(xy[0]), literal(xy[1])]
                            }
                            e => panic!("{name}: not a vec2: {e:?}"),
                        })
                        .collect();
                    assert_eq!(got, w.to_vec(), "{name}");
                    *want
                }
                (e, _) => panic!("{name} is not a literal: {e:?}"),
            };
            assert_eq!(got, *want, "{name}");
        }
        let files: String = crate::shaders::MESH_FILES.iter().map(|(_, s)| *s).collect();
        for (name, _) in &rust {
            assert!(
                m.constants
                    .iter()
                    .any(|(_, c)| c.name.as_deref() == Some(name)),
                "{name} missing from the shader"
            );
            // An enum's codes come as a family; the shader need not name every member.
            let family = [
                "LIGHT_",
                "TRANSFER_",
                "MODEL_",
                "TBN_",
                "DEBUG_",
                "PARALLAX_",
                "SHADOW_FILTER_",
            ]
            .iter()
            .any(|p| name.starts_with(p));
            assert!(
                family || files.contains(name.as_str()),
                "{name} is never used by the shader"
            );
        }
        for (file, src) in crate::shaders::MESH_FILES {
            for line in src.lines() {
                assert!(
                    !line.trim_start().starts_with("const "),
                    "{file} declares its own constant: {line}"
                );
            }
        }
        // The vertex stage hands over one vector towards the light per slot.
        for i in 0..MAX_LIGHTS {
            assert!(
                files.contains(&format!("to_light{i}:")),
                "slot {i} not interpolated"
            );
        }
        assert!(!files.contains(&format!("to_light{MAX_LIGHTS}:")));
    }
}
