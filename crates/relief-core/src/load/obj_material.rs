//! An MTL material as a relief material: colours, maps and their options, as the OBJ loader's
//! module documentation lists them.

use std::path::Path;
use std::sync::Arc;

use glam::Mat3;

use super::images::FileImages;
use super::mtl::{MapKind, MapRef, MtlMaterial};
use super::paths::AssetRoot;
use super::{LoadError, Warnings};
use crate::material::{Channel, HeightKind, HeightMap, Material, NormalMap};
use crate::texture::ColorSpace;
use crate::texture::opacity::{self, MaskChannel};

/// Height (UV units) of a `bump` map at `-bm 1`.
const BUMP_HEIGHT_SCALE: f32 = 0.05;

pub(super) fn convert(
    m: &MtlMaterial,
    mtl_path: &Path,
    root: &AssetRoot,
    images: &mut FileImages,
    warnings: &mut Warnings,
) -> Result<Material, LoadError> {
    let label = format!(
        "{}: material {}",
        mtl_path.display(),
        crate::text::quoted(&m.name)
    );
    let mut material = Material::default();
    if let Some(kd) = m.kd {
        material.albedo = kd;
    }
    if let Some(ks) = m.ks {
        material.specular_strength = ks.element_sum() / 3.0;
    }
    if matches!(m.illum, Some(0 | 1)) {
        material.specular_strength = 0.0;
    }
    if let Some(ns) = m.ns {
        material.shininess = ns.clamp(1.0, 1024.0);
    }
    if let Some(d) = m.opacity.filter(|d| *d < 1.0) {
        material.alpha = d.max(0.0);
        material.alpha_blend = true;
    }
    let mut albedo_uv = None;
    let mut normal_uv = None;
    let mut bump_height = None;
    let mut opacity = None;
    for map in &m.maps {
        let at = |what: &str| {
            format!(
                "{label}: line {}: {} {}: {what}",
                map.line,
                crate::text::quoted(&map.keyword),
                crate::text::quoted(&map.file)
            )
        };
        if map.kind == MapKind::Unsupported {
            warnings.push(at("map not supported, ignored"));
            continue;
        }
        let path = root.resolve(mtl_path, &map.file.replace('\\', "/"), "texture")?;
        let by = mtl_path.display().to_string();
        let uv = uv_matrix(map);
        match map.kind {
            MapKind::Diffuse => {
                material.albedo_map = images.texture(&path, ColorSpace::Srgb, &by)?;
                albedo_uv = Some(uv);
            }
            MapKind::Normal => {
                material.normal_map = normal_map(images, &path, map, &by)?;
                normal_uv = Some(uv);
            }
            MapKind::Bump => {
                let looks_normal = images.decoded(&path).is_some_and(|d| {
                    let [r, g, b, _] = d.mean();
                    b > 0.7 && (r - 0.5).abs() < 0.15 && (g - 0.5).abs() < 0.15
                });
                if looks_normal && material.normal_map.is_none() {
                    warnings.push(at(
                        "looks like a tangent-space normal map (bluish); used as one",
                    ));
                    material.normal_map = normal_map(images, &path, map, &by)?;
                    normal_uv = Some(uv);
                } else {
                    bump_height = height_map(
                        images,
                        &path,
                        map,
                        BUMP_HEIGHT_SCALE * map.bump_multiplier.unwrap_or(1.0),
                        &by,
                    )?;
                }
            }
            MapKind::Displacement => {
                material.height_map = height_map(images, &path, map, BUMP_HEIGHT_SCALE, &by)?;
            }
            MapKind::Opacity => {
                opacity = images
                    .texture(&path, ColorSpace::Linear, &by)?
                    .map(|t| (t, map.channel, path.clone()));
            }
            MapKind::Unsupported => {}
        }
    }
    if let Some((mask, channel, path)) = opacity {
        let channel = match channel {
            Some('r') => MaskChannel::Channel(0),
            Some('g') => MaskChannel::Channel(1),
            Some('b') => MaskChannel::Channel(2),
            Some('m') => MaskChannel::Channel(3),
            Some(_) => MaskChannel::Luminance,
            None => MaskChannel::guess(&mask),
        };
        // The new map: the albedo's texels (four 8-bit values where there is none).
        let bytes = material
            .albedo_map
            .as_ref()
            .map_or(mask.width as u64 * mask.height as u64 * 4, |a| {
                a.width as u64 * a.height as u64 * a.texels.bits() as u64 / 2
            });
        crate::budget::run()
            .charge(bytes, || {
                format!(
                    "{label}: the albedo map with the opacity of {}",
                    path.display()
                )
            })
            .map_err(|e| LoadError::Image {
                file: mtl_path.display().to_string(),
                image: path.display().to_string(),
                message: e.to_string(),
            })?;
        let albedo = opacity::with_opacity(material.albedo_map.as_deref(), &mask, channel);
        material.albedo_map = Some(Arc::new(albedo));
        // A mask is most often foliage or a fence, which a cut-out draws in any order; an
        // opacity below one (`d`) asks for blending, and the map's values then blend too.
        if !material.alpha_blend {
            material.alpha_cutoff = Some(0.5);
        }
    }
    if material.height_map.is_none() {
        material.height_map = bump_height;
    }
    material.uv_transform = match (normal_uv, albedo_uv) {
        (Some(n), Some(a)) if n != a => {
            warnings.push(format!(
                "{label}: albedo and normal maps have different -o/-s; the normal map's are used"
            ));
            n
        }
        (Some(one), _) | (None, Some(one)) => one,
        (None, None) => Mat3::IDENTITY,
    };
    Ok(material)
}

fn uv_matrix(map: &MapRef) -> Mat3 {
    Mat3::from_translation(map.offset) * Mat3::from_scale(map.scale)
}

fn normal_map(
    images: &mut FileImages,
    path: &Path,
    map: &MapRef,
    by: &str,
) -> Result<Option<NormalMap>, LoadError> {
    let Some(t) = images.texture(path, ColorSpace::Linear, by)? else {
        return Ok(None);
    };
    let mut n = NormalMap::new(t);
    n.strength = map.bump_multiplier.unwrap_or(1.0);
    Ok(Some(n))
}

fn height_map(
    images: &mut FileImages,
    path: &Path,
    map: &MapRef,
    scale: f32,
    by: &str,
) -> Result<Option<HeightMap>, LoadError> {
    let Some(texture) = images.texture(path, ColorSpace::Linear, by)? else {
        return Ok(None);
    };
    Ok(Some(HeightMap {
        texture,
        kind: HeightKind::Height,
        channel: if map.channel == Some('m') {
            Channel::A
        } else {
            Channel::R
        },
        scale,
        bias: 0.0,
    }))
}
