//! glTF's metallic-roughness materials as relief's Blinn-Phong materials.
//!
//! # PBR → Blinn-Phong
//! relief shades with `albedo · N·L + specular_strength · (N·H)^shininess`. With
//! `r` = roughness, `m` = metallic and `c` = base colour factor:
//!
//! * `shininess = clamp(2 / r⁴ − 2, 1, 1024)`: the Blinn-Phong exponent whose lobe matches a
//!   Beckmann distribution of slope `α = r²` (Walter et al. 2007, `s = 2/α² − 2`).
//! * `specular_strength = clamp(F0 · (shininess + 8) / 8, 0, 1)` with
//!   `F0 = lerp(0.04, mean(c), m)`: normalised Blinn-Phong has a peak of `(s + 8) / 8π · F0`,
//!   and relief's diffuse term, like its lights, already carries glTF's `1/π` (see the light
//!   conversion), which leaves `(s + 8) / 8 · F0`. Smooth dielectrics thus get sharp, bright
//!   highlights and rough ones faint, broad ones, as under a physically based renderer.
//! * `albedo = c · (1 − m / 2)`: a metal has no diffuse reflection, but without the
//!   environment lighting that gives metals their colour a black diffuse term reads as a hole;
//!   half the base colour stands in for it.
//! * The `metallicRoughnessTexture`, occlusion, emission and alpha are not represented: each
//!   is reported in the warnings. A primitive without a material gets relief's default grey,
//!   not glTF's default (fully metallic, fully rough), which Blinn-Phong shows as a flat wash.
//!
//! # Textures
//! `baseColorTexture` becomes the sRGB albedo map (times the factor above), `normalTexture` a
//! linear, OpenGL-convention normal map whose `scale` is the strength. relief's material has
//! one UV set and one UV transform: both come from the normal texture when there is one, else
//! from the base colour texture, and a disagreement is warned about. Samplers other than
//! repeat/linear are warned about (relief's renderer repeats and filters linearly).

use std::collections::BTreeSet;
use std::sync::Arc;

use glam::{Mat3, Vec2, Vec3};
use gltf::texture::{MagFilter, WrappingMode};

use super::LoadError;
use super::gltf::{Ctx, image_name};
use crate::material::{LightingModel, Material, NormalMap};
use crate::texture::{ColorSpace, Texture, VOrigin};

/// A converted material with the UV set its textures read.
#[derive(Debug, Clone)]
pub(crate) struct GltfMaterial {
    pub material: Material,
    pub uv_set: u32,
}

/// Blinn-Phong exponent of a Beckmann lobe of perceptual roughness `r`.
pub(crate) fn shininess_from_roughness(r: f32) -> f32 {
    let r = r.clamp(0.0, 1.0).max(0.05);
    (2.0 / r.powi(4) - 2.0).clamp(1.0, 1024.0)
}

pub(crate) fn specular_from(base: Vec3, metallic: f32, shininess: f32) -> f32 {
    let m = metallic.clamp(0.0, 1.0);
    let f0 = 0.04 + (base.element_sum() / 3.0 - 0.04) * m;
    (f0 * (shininess + 8.0) / 8.0).clamp(0.0, 1.0)
}

/// The images the given meshes' materials sample (base colour and normal textures).
pub(crate) fn used_images<'a>(meshes: impl Iterator<Item = gltf::Mesh<'a>>) -> BTreeSet<usize> {
    let mut out = BTreeSet::new();
    for mesh in meshes {
        for prim in mesh.primitives() {
            let m = prim.material();
            if let Some(t) = m.pbr_metallic_roughness().base_color_texture() {
                out.insert(t.texture().source().index());
            }
            if let Some(t) = m.normal_texture() {
                out.insert(t.texture().source().index());
            }
        }
    }
    out
}

/// A UV transform as glTF writes it: in glTF's UV space, `T · R · S`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct UvTransform {
    pub offset: Vec2,
    pub rotation: f32,
    pub scale: Vec2,
}

impl UvTransform {
    const IDENTITY: Self = Self {
        offset: Vec2::ZERO,
        rotation: 0.0,
        scale: Vec2::ONE,
    };

    /// The same mapping in relief's UV space. Relief's `(u, v)` is glTF's `F(u, v) = (u, 1 − v)`
    /// and `F` is its own inverse, so the matrix is `F · M · F`.
    pub(crate) fn to_relief(self) -> Mat3 {
        // glTF's rotation matrix is [[cos, sin], [−sin, cos]]: glam's from_angle(−rotation).
        let m = Mat3::from_translation(self.offset)
            * Mat3::from_angle(-self.rotation)
            * Mat3::from_scale(self.scale);
        let flip = Mat3::from_cols(Vec3::X, Vec3::NEG_Y, Vec3::new(0.0, 1.0, 1.0));
        flip * m * flip
    }
}

/// `KHR_texture_transform` of a texture reference, and the UV set it overrides to.
fn transform_of(ext: Option<&gltf::json::Value>) -> (UvTransform, Option<u32>) {
    let Some(v) = ext else {
        return (UvTransform::IDENTITY, None);
    };
    let pair = |key: &str, default: Vec2| {
        v.get(key)
            .and_then(|a| a.as_array())
            .filter(|a| a.len() == 2)
            .and_then(|a| Some(Vec2::new(a[0].as_f64()? as f32, a[1].as_f64()? as f32)))
            .unwrap_or(default)
    };
    let t = UvTransform {
        offset: pair("offset", Vec2::ZERO),
        rotation: v.get("rotation").and_then(|r| r.as_f64()).unwrap_or(0.0) as f32,
        scale: pair("scale", Vec2::ONE),
    };
    (
        t,
        v.get("texCoord").and_then(|c| c.as_u64()).map(|c| c as u32),
    )
}

pub(crate) fn convert_material(
    ctx: &mut Ctx,
    m: &gltf::Material,
) -> Result<GltfMaterial, LoadError> {
    let Some(index) = m.index() else {
        return Ok(GltfMaterial {
            material: Material::default(),
            uv_set: 0,
        });
    };
    let file = ctx.file.clone();
    let label = match m.name() {
        Some(name) => format!("{file}: material {index} ({})", crate::text::quoted(name)),
        None => format!("{file}: material {index}"),
    };
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, _alpha] = pbr.base_color_factor();
    let base = Vec3::new(r, g, b);
    let metallic = pbr.metallic_factor().clamp(0.0, 1.0);
    let shininess = shininess_from_roughness(pbr.roughness_factor());
    let mut material = Material {
        albedo: base * (1.0 - 0.5 * metallic),
        specular_strength: specular_from(base, metallic, shininess),
        shininess,
        lighting: LightingModel::BlinnPhong,
        double_sided: m.double_sided(),
        ..Material::default()
    };

    let mut albedo_uv = None;
    if let Some(info) = pbr.base_color_texture() {
        let tex = texture(ctx, &info.texture(), ColorSpace::Srgb, &label)?;
        material.albedo_map = Some(tex);
        let ext = info.texture_transform().map(|t| UvTransform {
            offset: t.offset().into(),
            rotation: t.rotation(),
            scale: t.scale().into(),
        });
        let over = info.texture_transform().and_then(|t| t.tex_coord());
        albedo_uv = Some((
            ext.unwrap_or(UvTransform::IDENTITY),
            over.unwrap_or(info.tex_coord()),
        ));
    }
    let mut normal_uv = None;
    if let Some(nt) = m.normal_texture() {
        let tex = texture(ctx, &nt.texture(), ColorSpace::Linear, &label)?;
        let mut map = NormalMap::new(tex);
        map.strength = nt.scale();
        material.normal_map = Some(map);
        let (t, over) = transform_of(nt.extension_value("KHR_texture_transform"));
        normal_uv = Some((t, over.unwrap_or(nt.tex_coord())));
    }
    let (transform, uv_set) = match (normal_uv, albedo_uv) {
        (Some(n), Some(a)) => {
            if n != a {
                ctx.warnings.push(format!(
                    "{label}: base colour and normal textures use different UV sets or transforms; \
                     the normal texture's are used for both"
                ));
            }
            n
        }
        (Some(one), None) | (None, Some(one)) => one,
        (None, None) => (UvTransform::IDENTITY, 0),
    };
    material.uv_transform = transform.to_relief();

    if pbr.metallic_roughness_texture().is_some() {
        ctx.warnings.push(format!(
            "{label}: metallicRoughnessTexture ignored (its factors set shininess and specular)"
        ));
    }
    if m.occlusion_texture().is_some() {
        ctx.warnings
            .push(format!("{label}: occlusion texture ignored"));
    }
    if m.emissive_texture().is_some() || m.emissive_factor() != [0.0; 3] {
        ctx.warnings.push(format!("{label}: emission ignored"));
    }
    if m.alpha_mode() != gltf::material::AlphaMode::Opaque {
        ctx.warnings.push(format!(
            "{label}: alpha mode {:?} drawn opaque",
            m.alpha_mode()
        ));
    }
    if let Some(ext) = m.extensions() {
        for key in ext.keys() {
            ctx.warnings
                .push(format!("{label}: extension {key} ignored"));
        }
    }
    Ok(GltfMaterial { material, uv_set })
}

fn texture(
    ctx: &mut Ctx,
    tex: &gltf::Texture,
    color_space: ColorSpace,
    label: &str,
) -> Result<Arc<Texture>, LoadError> {
    let sampler = tex.sampler();
    let wraps = [sampler.wrap_s(), sampler.wrap_t()];
    if wraps.iter().any(|w| *w != WrappingMode::Repeat)
        || sampler.mag_filter() == Some(MagFilter::Nearest)
    {
        ctx.warnings.push(format!(
            "{label}: texture {} samples with {:?}/{:?} wrapping and {:?} magnification; \
             relief repeats and filters linearly",
            tex.index(),
            wraps[0],
            wraps[1],
            sampler.mag_filter().unwrap_or(MagFilter::Linear)
        ));
    }
    let image = tex.source();
    let key = (image.index(), color_space);
    if let Some(t) = ctx.textures.get(&key) {
        return Ok(t.clone());
    }
    let name = image_name(&image);
    let decoded = ctx
        .images
        .get(&image.index())
        .ok_or_else(|| LoadError::Image {
            file: ctx.file.clone(),
            image: name.clone(),
            message: "was not decoded".to_owned(),
        })?;
    let t = Arc::new(
        decoded
            .texture(&format!("{} image {name}", ctx.file), color_space)
            .with_v_origin(VOrigin::Bottom),
    );
    ctx.textures.insert(key, t.clone());
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roughness_maps_to_beckmann_shininess() {
        assert_eq!(shininess_from_roughness(1.0), 1.0);
        assert!((shininess_from_roughness(0.5) - 30.0).abs() < 1e-4);
        assert_eq!(shininess_from_roughness(0.0), 1024.0);
        // Dielectric, roughness 0.5: F0 0.04 · 38 / 8.
        assert!((specular_from(Vec3::ONE, 0.0, 30.0) - 0.19).abs() < 1e-6);
        assert_eq!(specular_from(Vec3::ONE, 1.0, 1024.0), 1.0);
    }

    #[test]
    fn texture_transform_is_conjugated_by_the_v_flip() {
        let t = UvTransform {
            offset: Vec2::new(0.5, 0.0),
            rotation: 0.0,
            scale: Vec2::splat(2.0),
        };
        // glTF uv (0.25, 0.25) maps to (1.0, 0.5); in relief's space that is (0.25, 0.75) → (1.0, 0.5).
        let out = t.to_relief().transform_point2(Vec2::new(0.25, 0.75));
        assert!(out.abs_diff_eq(Vec2::new(1.0, 0.5), 1e-6), "{out}");
        // A rotation: glTF's (u, v) → (cos·u + sin·v, −sin·u + cos·v), checked through the flip.
        let r = UvTransform {
            offset: Vec2::ZERO,
            rotation: 0.3,
            scale: Vec2::ONE,
        };
        let g = Vec2::new(0.2, 0.7);
        let want = Vec2::new(
            0.3f32.cos() * g.x + 0.3f32.sin() * g.y,
            -0.3f32.sin() * g.x + 0.3f32.cos() * g.y,
        );
        let flip = |p: Vec2| Vec2::new(p.x, 1.0 - p.y);
        let got = flip(r.to_relief().transform_point2(flip(g)));
        assert!(got.abs_diff_eq(want, 1e-6), "{got} vs {want}");
    }
}
