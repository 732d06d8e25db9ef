//! Materials of scene files: colours, maps (files or procedural), parallax settings.

use std::path::PathBuf;
use std::sync::Arc;

use glam::{Mat3, Vec2, Vec3};

use super::LoadError;
use super::scene_ctx::{Ctx, finite, positive};
use super::scene_schema::*;
use crate::material::{HeightMap, Material, NormalMap, OcclusionMap, ParallaxMethod};
use crate::procedural::{self, ProceduralKind};
use crate::texture::{ColorSpace, Texture, VOrigin};

/// Where a material map's texels come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MapSource {
    /// An image file (already resolved against the scene's folder).
    File(PathBuf),
    /// A generated map: `procedural = { kind = "bricks", size = 512, seed = 1 }`.
    Procedural {
        /// The pattern generated.
        kind: ProceduralKind,
        /// Width and height of the generated map in texels.
        size: u32,
        /// Seed of the pattern's randomness, so the same scene gives the same map.
        seed: u64,
    },
}

/// Default depth of a height map, in UV units.
const DEFAULT_HEIGHT_SCALE: f32 = 0.05;
pub(crate) fn material(ctx: &mut Ctx, m: &MaterialSpec, el: &str) -> Result<Material, LoadError> {
    let mut out = Material::default();
    if let Some(a) = m.albedo {
        out.albedo = colour(ctx, el, "albedo", a)?;
    }
    if let Some(s) = m.shininess {
        out.shininess = positive(ctx, el, "shininess", s)?;
    }
    if let Some(s) = m.specular {
        out.specular_strength = unit(ctx, el, "specular", s, f32::MAX)?;
    }
    if let Some(a) = m.ambient {
        out.ambient = unit(ctx, el, "ambient", a, 1.0)?;
    }
    if let Some(l) = m.lighting {
        out.lighting = l;
    }
    if let Some(d) = m.double_sided {
        out.double_sided = d;
    }
    if let Some(u) = m.unlit {
        out.unlit = u;
    }
    if let Some(a) = m.alpha {
        out.alpha = unit(ctx, el, "alpha", a, 1.0)?;
    }
    if let Some(c) = m.alpha_cutoff {
        out.alpha_cutoff = Some(unit(ctx, el, "alpha_cutoff", c, 1.0)?);
    }
    if let Some(b) = m.alpha_blend {
        out.alpha_blend = b;
    }
    if let Some(w) = m.wrap {
        out.wrap = [w; 2];
    }
    if let Some(f) = m.magnification {
        out.magnification = f;
    }
    if let Some(a) = m.specular_aa {
        out.specular_aa = a;
    }
    if let Some(uv) = &m.uv {
        let scale = Vec2::from(finite(ctx, el, "uv.scale", uv.scale.unwrap_or([1.0, 1.0]))?);
        let offset = Vec2::from(finite(
            ctx,
            el,
            "uv.offset",
            uv.offset.unwrap_or([0.0, 0.0]),
        )?);
        let [angle] = finite(ctx, el, "uv.rotate_deg", [uv.rotate_deg.unwrap_or(0.0)])?;
        out.uv_transform = Mat3::from_translation(offset)
            * Mat3::from_angle(angle.to_radians())
            * Mat3::from_scale(scale);
    }
    if let Some(spec) = &m.albedo_map {
        let (source, s) = map_source(ctx, el, "albedo_map", spec)?;
        let cs = s.color_space.unwrap_or(ColorSpace::Srgb);
        out.albedo_map = Some(texture(ctx, el, &source, Slot::Albedo, cs, s.v_origin)?);
    }
    if let Some(spec) = &m.normal_map {
        let (source, s) = map_source(ctx, el, "normal_map", spec)?;
        let mut n = NormalMap::new(texture(
            ctx,
            el,
            &source,
            Slot::Normal,
            ColorSpace::Linear,
            s.v_origin,
        )?);
        if let Some(strength) = s.strength {
            n.strength = finite(ctx, el, "normal_map.strength", [strength])?[0];
        }
        n.convention = s.convention.unwrap_or_default();
        n.encoding = s.encoding.unwrap_or_default();
        out.normal_map = Some(n);
    }
    if let Some(spec) = &m.height_map {
        let (source, s) = map_source(ctx, el, "height_map", spec)?;
        out.height_map = Some(HeightMap {
            texture: texture(
                ctx,
                el,
                &source,
                Slot::Height,
                ColorSpace::Linear,
                s.v_origin,
            )?,
            kind: s.kind.unwrap_or_default(),
            channel: s.channel.unwrap_or_default(),
            scale: finite(
                ctx,
                el,
                "height_map.scale",
                [s.scale.unwrap_or(DEFAULT_HEIGHT_SCALE)],
            )?[0],
            bias: finite(ctx, el, "height_map.bias", [s.bias.unwrap_or(0.0)])?[0],
        });
    }
    if let Some(spec) = &m.occlusion_map {
        let (source, s) = map_source(ctx, el, "occlusion_map", spec)?;
        let strength = s.strength.unwrap_or(1.0);
        out.occlusion_map = Some(OcclusionMap {
            texture: texture(
                ctx,
                el,
                &source,
                Slot::Height,
                ColorSpace::Linear,
                s.v_origin,
            )?,
            strength: unit(ctx, el, "occlusion_map.strength", strength, 1.0)?,
        });
    }
    if let Some(spec) = &m.emissive_map {
        let (source, s) = map_source(ctx, el, "emissive_map", spec)?;
        let cs = s.color_space.unwrap_or(ColorSpace::Srgb);
        out.emissive_map = Some(texture(ctx, el, &source, Slot::Albedo, cs, s.v_origin)?);
        // A map alone glows with its own colour.
        out.emissive = Vec3::ONE;
    }
    if let Some(e) = m.emissive {
        out.emissive = colour(ctx, el, "emissive", e)?;
    }
    if let Some(p) = &m.parallax {
        parallax(ctx, el, p, &mut out)?;
    }
    let chosen = m.parallax.as_ref().is_some_and(|p| p.method.is_some());
    if out.height_map.is_some() && !chosen {
        out.parallax.method = ParallaxMethod::FOR_SUPPLIED_HEIGHT;
        super::log_supplied_height(&format!("{}: {el}", ctx.file));
    }
    Ok(out)
}

/// A linear RGB colour: finite, and nowhere negative (light is added, never taken away).
fn colour(ctx: &Ctx, el: &str, key: &str, v: [f32; 3]) -> Result<Vec3, LoadError> {
    let v = finite(ctx, el, key, v)?;
    if v.iter().any(|&c| c < 0.0) {
        return Err(ctx.invalid(el, format!("{key} must not be negative, not {v:?}")));
    }
    Ok(v.into())
}

fn unit(ctx: &Ctx, el: &str, key: &str, v: f32, max: f32) -> Result<f32, LoadError> {
    if v.is_finite() && (0.0..=max).contains(&v) {
        Ok(v)
    } else if max == f32::MAX {
        Err(ctx.invalid(
            el,
            format!("{key} must be a finite number, at least 0, not {v}"),
        ))
    } else {
        Err(ctx.invalid(el, format!("{key} must be within 0..={max}, not {v}")))
    }
}

fn parallax(ctx: &Ctx, el: &str, p: &ParallaxSpec, out: &mut Material) -> Result<(), LoadError> {
    let x = &mut out.parallax;
    x.method = p.method.unwrap_or(x.method);
    x.min_layers = p.min_layers.unwrap_or(x.min_layers);
    x.max_layers = p.max_layers.unwrap_or(x.max_layers);
    if !(x.min_layers >= 1.0 && x.min_layers <= x.max_layers && x.max_layers <= 256.0) {
        return Err(ctx.invalid(
            el,
            format!(
                "parallax layers need 1 ≤ min_layers ({}) ≤ max_layers ({}) ≤ 256",
                x.min_layers, x.max_layers
            ),
        ));
    }
    x.refine_steps = p.refine_steps.unwrap_or(x.refine_steps);
    if x.refine_steps > 32 {
        return Err(ctx.invalid(
            el,
            format!("parallax refine_steps {} is over 32", x.refine_steps),
        ));
    }
    x.shadows = p.shadows.map_or(x.shadows, bool::from);
    x.depth_offset = p.depth_offset.unwrap_or(x.depth_offset);
    x.silhouette = p.silhouette.unwrap_or(x.silhouette);
    x.edge = p.edge.unwrap_or(x.edge);
    if x.method != ParallaxMethod::None && out.height_map.is_none() {
        return Err(ctx.invalid(el, "a parallax method needs a height_map"));
    }
    Ok(())
}

/// The fields every map table shares.
struct MapCommon<'s> {
    file: Option<&'s String>,
    procedural: Option<&'s ProceduralSpec>,
}

trait MapSpec: Default {
    fn common(&self) -> MapCommon<'_>;
}

impl MapSpec for AlbedoMapSpec {
    fn common(&self) -> MapCommon<'_> {
        MapCommon {
            file: self.file.as_ref(),
            procedural: self.procedural.as_ref(),
        }
    }
}
impl MapSpec for NormalMapSpec {
    fn common(&self) -> MapCommon<'_> {
        MapCommon {
            file: self.file.as_ref(),
            procedural: self.procedural.as_ref(),
        }
    }
}
impl MapSpec for OcclusionMapSpec {
    fn common(&self) -> MapCommon<'_> {
        MapCommon {
            file: self.file.as_ref(),
            procedural: self.procedural.as_ref(),
        }
    }
}
impl MapSpec for HeightMapSpec {
    fn common(&self) -> MapCommon<'_> {
        MapCommon {
            file: self.file.as_ref(),
            procedural: self.procedural.as_ref(),
        }
    }
}

/// The source of a map and its table (a bare string is a file with default settings).
fn map_source<'s, T: MapSpec + Clone>(
    ctx: &Ctx,
    el: &str,
    key: &str,
    spec: &'s StrOr<T>,
) -> Result<(MapSource, std::borrow::Cow<'s, T>), LoadError> {
    let (file, table) = match spec {
        StrOr::Str(f) => (Some(f.as_str()), std::borrow::Cow::Owned(T::default())),
        StrOr::Table(t) => (
            t.common().file.map(String::as_str),
            std::borrow::Cow::Borrowed(t),
        ),
    };
    let procedural = match table.common().procedural {
        Some(p) => {
            let kind: ProceduralKind = p
                .kind
                .parse()
                .map_err(|e| ctx.invalid(el, format!("{key}: {e}")))?;
            if p.size == 0 || p.size > ctx.opts.max_texture_dim {
                return Err(ctx.invalid(
                    el,
                    format!(
                        "{key}: procedural size {} must be within 1..={}",
                        p.size, ctx.opts.max_texture_dim
                    ),
                ));
            }
            Some((kind, p.size, p.seed))
        }
        None => None,
    };
    let source = match (file, procedural) {
        (Some(f), None) => MapSource::File(ctx.root.resolve(ctx.path, f, "texture")?),
        (None, Some((kind, size, seed))) => MapSource::Procedural { kind, size, seed },
        (Some(_), Some(_)) => {
            return Err(ctx.invalid(el, format!("{key}: give file or procedural, not both")));
        }
        (None, None) => {
            return Err(ctx.invalid(el, format!("{key} needs a file or a procedural source")));
        }
    };
    Ok((source, table))
}

/// Which of a procedural material's maps a material slot takes: an emissive map takes the
/// albedo, an occlusion map the height (low ground, where the light is occluded, is dark).
#[derive(Debug, Clone, Copy)]
enum Slot {
    Albedo,
    Normal,
    Height,
}

fn texture(
    ctx: &mut Ctx,
    el: &str,
    source: &MapSource,
    slot: Slot,
    color_space: ColorSpace,
    v_origin: Option<VOrigin>,
) -> Result<Arc<Texture>, LoadError> {
    let tex = match source {
        MapSource::File(path) => {
            ctx.images
                .decode_all(&[(path.clone(), ctx.file.clone())], &ctx.root, ctx.opts)?;
            let by = ctx.file.clone();
            ctx.images
                .texture(path, color_space, &by)?
                .ok_or_else(|| ctx.invalid(el, "texture was not decoded"))?
        }
        &MapSource::Procedural { kind, size, seed } => {
            // One generation serves the albedo, normal and height slots that name it.
            let generated = ctx
                .procedural
                .entry((kind, size, seed))
                .or_insert_with(|| Arc::new(procedural::generate(kind, size, seed)));
            Arc::new(match slot {
                Slot::Albedo => generated.albedo.clone(),
                Slot::Normal => generated.normal.clone(),
                Slot::Height => generated.height.clone(),
            })
        }
    };
    Ok(match v_origin {
        Some(VOrigin::Top) => Arc::new((*tex).clone().with_v_origin(VOrigin::Top)),
        _ => tex,
    })
}

/// The procedural maps `m` names, for the budget to count before any is generated. Names and
/// sizes that would be refused are left out: [`material`] reports those.
pub(crate) fn procedural_uses(m: &MaterialSpec, out: &mut Vec<super::admit::ProceduralUse>) {
    fn push<T: MapSpec>(
        spec: &Option<StrOr<T>>,
        texel_bytes: u64,
        out: &mut Vec<super::admit::ProceduralUse>,
    ) {
        let Some(StrOr::Table(t)) = spec else {
            return;
        };
        let Some(p) = t.common().procedural else {
            return;
        };
        if let Ok(kind) = p.kind.parse::<ProceduralKind>()
            && (1..=crate::texture::MAX_DIMENSION).contains(&p.size)
        {
            out.push(super::admit::ProceduralUse {
                kind,
                size: p.size,
                seed: p.seed,
                texel_bytes,
            });
        }
    }
    push(&m.albedo_map, 4, out);
    push(&m.normal_map, 4, out);
    push(&m.height_map, 8, out);
}
