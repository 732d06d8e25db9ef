//! glTF's metallic-roughness materials as relief materials.
//!
//! # Parameters
//! A material keeps glTF's own parameters: the base colour factor as `albedo` and
//! `SurfaceParams::MetallicRoughness { metallic, roughness }`; they are mapped onto Blinn-Phong
//! when drawn, as documented in [`crate::shading::surface`].
//!
//! * `occlusionTexture` (R, with its `strength`) darkens the ambient term only, as glTF's
//!   occlusion darkens indirect light only; `emissiveFactor` × `KHR_materials_emissive_strength`
//!   × `emissiveTexture` (sRGB) is added to the lit colour.
//! * `alphaMode: MASK` cuts the surface out where the base colour's alpha (factor times
//!   texture times `COLOR_0`'s alpha) is under `alphaCutoff`; `BLEND` lays the lit
//!   colour over what is behind by that alpha ([`Material::alpha_blend`]).
//! * The `metallicRoughnessTexture` is not represented: it is reported in the warnings. A
//!   primitive without a material gets relief's default grey, not glTF's default (fully
//!   metallic, fully rough), which Blinn-Phong shows as a flat wash.
//!
//! # Textures
//! `baseColorTexture` becomes the sRGB albedo map (times the factor above), `normalTexture` a
//! linear, OpenGL-convention normal map whose `scale` is the strength, `occlusionTexture` the
//! occlusion map and `emissiveTexture` the sRGB emissive map. relief's material has one UV set
//! and one UV transform: both come from the first of the base colour, normal, occlusion and
//! emissive textures the material has. A texture with another transform is not drawn, nor one
//! on another UV set unless the primitive's two sets hold the same UVs; each is warned about.
//! One sampler serves all of a material's maps: the base colour's, with a warning where
//! another texture samples differently.

use std::collections::BTreeSet;
use std::sync::Arc;

use glam::{Mat3, Vec2, Vec3};
use gltf::texture::{MagFilter, WrappingMode};

use super::LoadError;
pub(crate) use super::gltf_ctx::GltfMaterial;
use super::gltf_ctx::{Ctx, OtherSet, image_name};
use super::gltf_data::read_floats;
use crate::maps::MapSlot;
use crate::material::{LightingModel, Material, NormalMap, OcclusionMap, SurfaceParams};
use crate::texture::{ColorSpace, Magnification, Texture, VOrigin, Wrap};

/// The images the given meshes' materials sample (base colour, normal, occlusion and emissive
/// textures).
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
            if let Some(t) = m.occlusion_texture() {
                out.insert(t.texture().source().index());
            }
            if let Some(t) = m.emissive_texture() {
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

/// The UV transform and set of a texture reference whose `KHR_texture_transform` the gltf
/// crate reads for us.
fn info_uv(info: &gltf::texture::Info) -> (UvTransform, u32) {
    let ext = info.texture_transform().map(|t| UvTransform {
        offset: t.offset().into(),
        rotation: t.rotation(),
        scale: t.scale().into(),
    });
    let over = info.texture_transform().and_then(|t| t.tex_coord());
    (
        ext.unwrap_or(UvTransform::IDENTITY),
        over.unwrap_or(info.tex_coord()),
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
            other_sets: Vec::new(),
        });
    };
    let file = ctx.file.clone();
    let label = match m.name() {
        Some(name) => format!("{file}: material {index} ({})", crate::text::quoted(name)),
        None => format!("{file}: material {index}"),
    };
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, alpha] = pbr.base_color_factor();
    let base = Vec3::new(r, g, b);
    let mut material = Material {
        albedo: base,
        surface: SurfaceParams::MetallicRoughness {
            metallic: pbr.metallic_factor().clamp(0.0, 1.0),
            roughness: pbr.roughness_factor().clamp(0.0, 1.0),
        },
        lighting: LightingModel::BlinnPhong,
        double_sided: m.double_sided(),
        alpha: alpha.clamp(0.0, 1.0),
        alpha_cutoff: (m.alpha_mode() == gltf::material::AlphaMode::Mask)
            .then(|| m.alpha_cutoff().unwrap_or(0.5)),
        alpha_blend: m.alpha_mode() == gltf::material::AlphaMode::Blend,
        ..Material::default()
    };

    let mut albedo_uv = None;
    if let Some(info) = pbr.base_color_texture() {
        let tex = texture(ctx, &info.texture(), ColorSpace::Srgb)?;
        material.albedo_map = Some(tex);
        albedo_uv = Some(info_uv(&info));
    }
    let mut normal_uv = None;
    if let Some(nt) = m.normal_texture() {
        let tex = texture(ctx, &nt.texture(), ColorSpace::Linear)?;
        let mut map = NormalMap::new(tex);
        map.strength = nt.scale();
        material.normal_map = Some(map);
        let (t, over) = transform_of(nt.extension_value("KHR_texture_transform"));
        normal_uv = Some((t, over.unwrap_or(nt.tex_coord())));
    }
    let mut occlusion_uv = None;
    if let Some(ot) = m.occlusion_texture() {
        let tex = texture(ctx, &ot.texture(), ColorSpace::Linear)?;
        material.occlusion_map = Some(OcclusionMap {
            texture: tex,
            strength: ot.strength().clamp(0.0, 1.0),
        });
        let (t, over) = transform_of(ot.extension_value("KHR_texture_transform"));
        occlusion_uv = Some((t, over.unwrap_or(ot.tex_coord())));
    }
    let strength = m.emissive_strength().unwrap_or(1.0);
    material.emissive = Vec3::from(m.emissive_factor()) * strength;
    if !material.emissive.is_finite() || material.emissive.min_element() < 0.0 {
        ctx.warnings.push(format!(
            "{label}: emission {} is not a finite, non-negative colour: no emission",
            material.emissive
        ));
        material.emissive = Vec3::ZERO;
    }
    let mut emissive_uv = None;
    if let Some(info) = m.emissive_texture() {
        let tex = texture(ctx, &info.texture(), ColorSpace::Srgb)?;
        material.emissive_map = Some(tex);
        emissive_uv = Some(info_uv(&info));
    }
    // One UV mapping per material: the first of these textures gives it, the base colour's
    // first because it shows most. A texture read through another mapping would show its
    // texels in the wrong places, so it is not drawn at all.
    let used = [
        (MapSlot::Albedo, "base colour", albedo_uv),
        (MapSlot::Normal, "normal", normal_uv),
        (MapSlot::Occlusion, "occlusion", occlusion_uv),
        (MapSlot::Emissive, "emissive", emissive_uv),
    ];
    let mut present = used
        .iter()
        .filter_map(|&(slot, name, uv)| Some((slot, name, uv?)));
    let mut other_sets = Vec::new();
    let (transform, uv_set) = match present.next() {
        Some((_, first, uv)) => {
            for (slot, other, (t, set)) in present {
                if t != uv.0 {
                    leave_out(&mut material, slot);
                    ctx.warnings.push(format!(
                        "{label}: its {other} texture's KHR_texture_transform differs from its \
                         {first} texture's; the {other} texture is not drawn (relief reads a \
                         material's maps through one UV transform)"
                    ));
                } else if set != uv.1 {
                    other_sets.push(OtherSet {
                        slot,
                        name: other,
                        set,
                    });
                }
            }
            uv
        }
        None => (UvTransform::IDENTITY, 0),
    };
    material.uv_transform = transform.to_relief();

    if pbr.metallic_roughness_texture().is_some() {
        ctx.warnings.push(format!(
            "{label}: metallicRoughnessTexture ignored (its factors set shininess and specular)"
        ));
    }
    if let Some(ext) = m.extensions() {
        for key in ext.keys() {
            if key == "KHR_materials_unlit" {
                material.unlit = true;
            } else {
                ctx.warnings
                    .push(format!("{label}: extension {key} ignored"));
            }
        }
    }
    let (wrap, magnification, mixed) = material_sampler(m);
    (material.wrap, material.magnification) = (wrap, magnification);
    if mixed {
        ctx.warnings.push(format!(
            "{label}: its textures sample differently; all use the first one's \
             ({wrap:?} wrapping, {magnification:?} magnification)"
        ));
    }
    Ok(GltfMaterial {
        material,
        uv_set,
        other_sets,
    })
}

/// `gm`'s material as `prim` can draw it: without the maps whose UVs it lacks. A map on
/// another UV set stays where that set holds the same UVs as the material's own (exporters often
/// write one set twice); elsewhere it would show its texels in the wrong places.
pub(crate) fn primitive_material(
    ctx: &mut Ctx,
    prim: &gltf::Primitive,
    gm: &GltfMaterial,
    element: &str,
) -> Material {
    let mut material = gm.material.clone();
    let uvs = |ctx: &Ctx, set: u32| {
        let acc = prim.get(&gltf::Semantic::TexCoords(set))?;
        read_floats::<2>(&acc, &ctx.buffers).ok()
    };
    if prim.get(&gltf::Semantic::TexCoords(gm.uv_set)).is_none() {
        let mut dropped = false;
        for slot in MapSlot::ALL {
            dropped |= leave_out(&mut material, slot);
        }
        if dropped {
            ctx.warnings.push(format!(
                "{}: {element}: no TEXCOORD_{} for its material's textures; textures ignored",
                ctx.file, gm.uv_set
            ));
        }
        return material;
    }
    // Read only where a map needs the comparison: most materials use one set.
    let own = if gm.other_sets.is_empty() {
        None
    } else {
        uvs(ctx, gm.uv_set)
    };
    for other in &gm.other_sets {
        if own.is_some() && uvs(ctx, other.set) == own {
            continue;
        }
        leave_out(&mut material, other.slot);
        ctx.warnings.push(format!(
            "{}: {element}: its material's {} texture reads TEXCOORD_{}, its other textures \
             TEXCOORD_{}; the {} texture is not drawn (relief reads a material's maps through \
             one UV set)",
            ctx.file, other.name, other.set, gm.uv_set, other.name
        ));
    }
    material
}

/// Takes `slot`'s map out of `material`, and with the emissive map its emission: glTF's factor
/// scales the texture, and alone it would light the whole surface.
fn leave_out(material: &mut Material, slot: MapSlot) -> bool {
    let had = material.remove_map(slot);
    if slot == MapSlot::Emissive && had {
        material.emissive = Vec3::ZERO;
    }
    had
}

/// The wrapping and magnification of `m`'s textures, the base colour's first (one sampler
/// serves a relief material's maps), and whether any other texture of it samples differently.
fn material_sampler(m: &gltf::Material) -> ([Wrap; 2], Magnification, bool) {
    let pbr = m.pbr_metallic_roughness();
    let textures = [
        pbr.base_color_texture().map(|t| t.texture()),
        m.normal_texture().map(|t| t.texture()),
        m.occlusion_texture().map(|t| t.texture()),
        m.emissive_texture().map(|t| t.texture()),
    ];
    let of = |w: WrappingMode| match w {
        WrappingMode::ClampToEdge => Wrap::Clamp,
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::MirroredRepeat => Wrap::Mirror,
    };
    let magnification = |f: Option<MagFilter>| match f {
        Some(MagFilter::Nearest) => Magnification::Nearest,
        Some(MagFilter::Linear) | None => Magnification::Linear,
    };
    let samplers: Vec<([Wrap; 2], Magnification)> = (textures.iter().flatten())
        .map(|t| {
            let s = t.sampler();
            let wrap = [of(s.wrap_s()), of(s.wrap_t())];
            (wrap, magnification(s.mag_filter()))
        })
        .collect();
    let first = (samplers.first().copied()).unwrap_or(([Wrap::Repeat; 2], Magnification::Linear));
    (first.0, first.1, samplers.iter().any(|s| *s != first))
}

fn texture(
    ctx: &mut Ctx,
    tex: &gltf::Texture,
    color_space: ColorSpace,
) -> Result<Arc<Texture>, LoadError> {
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
    let t = decoded
        .texture(&format!("{} image {name}", ctx.file), color_space)
        .map_err(|e| LoadError::Image {
            file: ctx.file.clone(),
            image: name.clone(),
            message: e.to_string(),
        })?;
    let t = Arc::new(t.with_v_origin(VOrigin::Bottom));
    ctx.textures.insert(key, t.clone());
    Ok(t)
}

/// The name a scene file uses to override a glTF material.
pub(crate) fn gltf_material_name(m: &gltf::Material) -> String {
    match (m.name(), m.index()) {
        (Some(name), _) => name.to_owned(),
        (None, Some(i)) => format!("material {i}"),
        (None, None) => "default".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
