//! Pipeline keys from the domain: what a pipeline is specialised for, read from the material
//! ([`MaterialKey`]) and the frame's settings ([`FrameKey`]), and the one table ([`OVERRIDES`])
//! that turns a key into the shader's `override SPEC_*` constants.
//!
//! Mesa's software rasterisers run both sides of a branch on a uniform value, masked, so every
//! per-frame or per-material choice the shader would branch on is a pipeline constant instead.
//! Uniforms carry only the numbers the shader computes with.

use glam::Vec3;
use relief_core::light::{Attenuation, LightKind};
use relief_core::maps::MapSlot;
use relief_core::material::{EdgeMode, HeightKind, NormalConvention, NormalEncoding};
use relief_core::material::{Material, ParallaxMethod, Silhouette, SpecularAa};
use relief_core::texture::Wrap;
use relief_core::{DebugView, LightingModel, MAX_LIGHTS, Scene, ShadowFilter, TbnStrategy};

use crate::codes::{
    FRAME_GRAM_SCHMIDT, FRAME_TARGET_SRGB, MAT_ALPHA_BLEND, MAT_ALPHA_MASK, MAT_DOUBLE_SIDED,
    MAT_EDGE_CLAMP, MAT_HEIGHT_IS_DEPTH, MAT_MAPS_AT_HEIGHT_SIZE, MAT_MIRROR_U, MAT_MIRROR_V,
    MAT_NORMAL_DIRECTX, MAT_NORMAL_XY, MAT_SILHOUETTE, MAT_SPECULAR_AA, MAT_TINTED_SPECULAR,
    MAT_UNIT_NORMAL_STRENGTH, MAT_UNLIT, MAT_VERTEX_COLORS, MAT_WHITE_ALBEDO, OutputTransfer,
    debug_view_code, light_code, model_code, parallax_code, shadow_filter_code, tbn_code,
};

/// The code paths a material takes, as bevy's `StandardMaterialKey`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MaterialKey {
    /// Effective: `None` without a height map ([`Material::effective_parallax`]).
    pub parallax: ParallaxMethod,
    /// The normal map's convention and encoding, if there is one.
    pub normal_map: Option<(NormalConvention, NormalEncoding)>,
    pub height_kind: HeightKind,
    /// Effective: only with a parallax method.
    pub shadows: bool,
    pub edge: EdgeMode,
    /// Writes the parallax hit's depth (`fs_depth_offset`); effective, like `shadows`.
    pub depth_offset: bool,
    /// Back faces are drawn (and lit with the flipped frame) instead of culled.
    pub double_sided: bool,
    pub lighting: LightingModel,
    pub occlusion_map: bool,
    /// The material emits light (a non-black emissive factor).
    pub emissive: bool,
    /// Effective: `Off` without a normal map ([`Material::effective_specular_aa`]).
    pub specular_aa: SpecularAa,
    /// Every map has the height map's size ([`maps_at_height_size`]).
    pub maps_at_height_size: bool,
    /// The albedo factor (as the lighting model sees it) is exactly white.
    pub white_albedo: bool,
    /// The normal map's strength is exactly 1 (or there is no normal map).
    pub unit_normal_strength: bool,
    /// The specular colour takes part of the albedo (a metal).
    pub tinted_specular: bool,
    /// Shown as its albedo plus emission, without lighting.
    pub unlit: bool,
    /// A cut-out: fragments under the alpha cutoff are discarded, in the shadow pass too.
    pub alpha_mask: bool,
    /// See-through: blended over what is behind, drawn after the opaque draws without
    /// writing depth, a cut-out in the shadow pass.
    pub alpha_blend: bool,
    /// Along u and v: the normal map is sampled mirrored there, so its reflected copies turn
    /// their normals over.
    pub mirrored_normals: [bool; 2],
    /// The mesh's vertex colours multiply the albedo: the one part of the key that comes from
    /// the mesh ([`MaterialKey::with_vertex_colors`]), false from [`MaterialKey::new`].
    pub vertex_colors: bool,
    /// Effective: `Curved` only with a layered march, and then with `depth_offset`; drawn
    /// with `vs_curved`/`fs_curved` and the mesh's curvature buffer.
    pub silhouette: Silhouette,
}

/// Whether every map of `m` has its height map's width and height: the march's mip level is
/// then every final fetch's too, and the shader works it out once instead of once per map.
fn maps_at_height_size(m: &Material) -> bool {
    let Some(height) = m.map(MapSlot::Height) else {
        return false;
    };
    let size = |t: &relief_core::Texture| (t.width, t.height);
    m.maps()
        .iter()
        .flatten()
        .all(|r| size(r.texture) == size(height.texture))
}

impl MaterialKey {
    /// `lighting` is the model the scene shades the material with ([`Scene::lighting_for`]).
    pub fn new(m: &Material, lighting: LightingModel) -> Self {
        let p = m.effective_parallax();
        Self {
            parallax: p.method,
            normal_map: m.normal_map.as_ref().map(|n| (n.convention, n.encoding)),
            height_kind: m.height_map.as_ref().map_or(HeightKind::Height, |h| h.kind),
            shadows: p.shadows,
            edge: p.edge,
            depth_offset: p.depth_offset,
            double_sided: m.double_sided,
            lighting,
            occlusion_map: m.occlusion_map.is_some(),
            emissive: m.emissive != Vec3::ZERO,
            maps_at_height_size: maps_at_height_size(m),
            // Factors that are exactly one fold out of the shader: a multiply per channel
            // per fragment that changes nothing.
            white_albedo: m.blinn_phong().albedo == Vec3::ONE,
            unit_normal_strength: m.normal_map.as_ref().is_none_or(|n| n.strength == 1.0),
            tinted_specular: m.blinn_phong().specular_from_albedo != 0.0,
            vertex_colors: false,
            unlit: m.unlit,
            alpha_mask: m.alpha_cutoff.is_some(),
            alpha_blend: m.alpha_blend,
            mirrored_normals: m.wrap.map(|w| m.normal_map.is_some() && w == Wrap::Mirror),
            specular_aa: m.effective_specular_aa(),
            silhouette: p.silhouette,
        }
    }

    /// The key for a mesh with vertex colours (`colors`) or without. A curved silhouette takes
    /// the one interstage location the colours would need, so it draws them white.
    pub fn with_vertex_colors(mut self, colors: bool) -> Self {
        self.vertex_colors = colors && self.silhouette != Silhouette::Curved;
        self
    }

    fn flags(&self) -> u32 {
        let mut f = 0;
        if let Some((convention, encoding)) = self.normal_map {
            if convention == NormalConvention::DirectX {
                f |= MAT_NORMAL_DIRECTX;
            }
            if encoding == NormalEncoding::Xy {
                f |= MAT_NORMAL_XY;
            }
        }
        if self.height_kind == HeightKind::Depth {
            f |= MAT_HEIGHT_IS_DEPTH;
        }
        if self.edge == EdgeMode::Clamp {
            f |= MAT_EDGE_CLAMP;
        }
        if self.double_sided {
            f |= MAT_DOUBLE_SIDED;
        }
        if self.maps_at_height_size {
            f |= MAT_MAPS_AT_HEIGHT_SIZE;
        }
        if self.white_albedo {
            f |= MAT_WHITE_ALBEDO;
        }
        if self.unit_normal_strength {
            f |= MAT_UNIT_NORMAL_STRENGTH;
        }
        if self.specular_aa == SpecularAa::Toksvig {
            f |= MAT_SPECULAR_AA;
        }
        if self.silhouette == Silhouette::Curved {
            f |= MAT_SILHOUETTE;
        }
        if self.tinted_specular {
            f |= MAT_TINTED_SPECULAR;
        }
        if self.vertex_colors {
            f |= MAT_VERTEX_COLORS;
        }
        if self.unlit {
            f |= MAT_UNLIT;
        }
        if self.alpha_mask {
            f |= MAT_ALPHA_MASK;
        }
        if self.alpha_blend {
            f |= MAT_ALPHA_BLEND;
        }
        if self.mirrored_normals[0] {
            f |= MAT_MIRROR_U;
        }
        if self.mirrored_normals[1] {
            f |= MAT_MIRROR_V;
        }
        f
    }
}

/// The code paths a frame takes: its settings, its lights' kinds and its target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FrameKey {
    pub lights: u32,
    /// Two bits per light slot: its `LIGHT_*` kind.
    pub light_kinds: u32,
    /// Bit `i`: light slot `i` falls off with distance (its attenuation is not
    /// [`Attenuation::NONE`](relief_core::light::Attenuation::NONE)).
    pub attenuated: u32,
    /// Bit `i`: light slot `i`'s colour is exactly white.
    pub white_lights: u32,
    pub transfer: OutputTransfer,
    pub target_srgb: bool,
    pub debug: DebugView,
    pub tbn: TbnStrategy,
    pub gram_schmidt: bool,
    /// The material sampler filters anisotropically.
    pub anisotropic: bool,
    /// Bit `i`: light slot `i` casts shadows ([`relief_core::shading::shadow::shadow_casters`]).
    pub shadow_maps: u32,
    /// How shadow maps are filtered.
    pub shadow_filter: ShadowFilter,
}

const _: () = assert!(
    2 * MAX_LIGHTS <= 32,
    "light kinds are packed two bits a slot"
);

impl FrameKey {
    pub fn new(scene: &Scene, transfer: OutputTransfer, target_srgb: bool) -> Self {
        let lights = &scene.lights[..scene.lights.len().min(MAX_LIGHTS)];
        let s = &scene.settings;
        Self {
            lights: lights.len() as u32,
            light_kinds: lights
                .iter()
                .enumerate()
                .fold(0, |bits, (i, l)| bits | (light_code(&l.kind) << (2 * i))),
            attenuated: lights
                .iter()
                .enumerate()
                .filter(|(_, l)| falls_off(&l.kind))
                .fold(0, |bits, (i, _)| bits | (1 << i)),
            white_lights: lights
                .iter()
                .enumerate()
                .filter(|(_, l)| l.color == Vec3::ONE)
                .fold(0, |bits, (i, _)| bits | (1 << i)),
            transfer,
            target_srgb,
            debug: s.debug,
            tbn: s.tbn,
            gram_schmidt: s.gram_schmidt,
            anisotropic: s.anisotropy > 1,
            shadow_maps: relief_core::shading::shadow::shadow_casters(scene),
            shadow_filter: s.shadow_filter,
        }
    }

    fn flags(&self) -> u32 {
        (if self.gram_schmidt {
            FRAME_GRAM_SCHMIDT
        } else {
            0
        }) | if self.target_srgb {
            FRAME_TARGET_SRGB
        } else {
            0
        }
    }
}

/// Whether a light's distance attenuation changes anything: without it the shader skips the
/// distance and the division per fragment (the result, `1 / max(1, 1e-6)`, is exactly 1).
fn falls_off(kind: &LightKind) -> bool {
    match kind {
        LightKind::Point { attenuation, .. } | LightKind::Spot { attenuation, .. } => {
            *attenuation != Attenuation::NONE
        }
        LightKind::Directional { .. } => false,
    }
}

/// Everything one shader specialisation depends on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShaderKey {
    pub frame: FrameKey,
    pub material: MaterialKey,
}

/// One `override` constant of the shader and its value for a key.
pub type Override = (&'static str, fn(&FrameKey, &MaterialKey) -> f64);

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// How every key reaches the shader: one row per `override` of `common.wgsl` (a test checks
/// that the names are exactly the shader's).
pub const OVERRIDES: &[Override] = &[
    ("SPEC_PARALLAX", |_, m| parallax_code(m.parallax) as f64),
    ("SPEC_NORMAL_MAP", |_, m| flag(m.normal_map.is_some())),
    ("SPEC_SHADOWS", |_, m| flag(m.shadows)),
    ("SPEC_MATERIAL_FLAGS", |_, m| m.flags() as f64),
    ("SPEC_LIGHTING_MODEL", |_, m| model_code(m.lighting) as f64),
    ("SPEC_OCCLUSION_MAP", |_, m| flag(m.occlusion_map)),
    ("SPEC_EMISSIVE", |_, m| flag(m.emissive)),
    ("SPEC_DEBUG", |f, _| debug_view_code(f.debug) as f64),
    ("SPEC_TBN", |f, _| tbn_code(f.tbn) as f64),
    ("SPEC_LIGHTS", |f, _| f.lights as f64),
    ("SPEC_LIGHT_KINDS", |f, _| f.light_kinds as f64),
    ("SPEC_LIGHT_ATTENUATED", |f, _| f.attenuated as f64),
    ("SPEC_LIGHT_WHITE", |f, _| f.white_lights as f64),
    ("SPEC_TRANSFER", |f, _| f.transfer as u32 as f64),
    ("SPEC_FRAME_FLAGS", |f, _| f.flags() as f64),
    ("SPEC_ANISOTROPIC", |f, _| flag(f.anisotropic)),
    ("SPEC_SHADOW_MAPS", |f, _| f.shadow_maps as f64),
    ("SPEC_SHADOW_FILTER", |f, _| {
        shadow_filter_code(f.shadow_filter) as f64
    }),
    ("SPEC_SHADOW_REACH", |f, _| f.shadow_filter.reach() as f64),
];

impl ShaderKey {
    /// The shader's override constants for this key.
    pub fn constants(&self) -> Vec<(&'static str, f64)> {
        OVERRIDES
            .iter()
            .map(|(name, value)| (*name, value(&self.frame, &self.material)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codes::{LIGHT_DIRECTIONAL, LIGHT_POINT, LIGHT_SPOT};
    use glam::Vec3;
    use relief_core::camera::{Camera, Projection};
    use relief_core::{ColorSpace, material::HeightMap};
    use relief_core::{Light, Texture};
    use std::sync::Arc;

    fn scene() -> Scene {
        let projection = Projection::Orthographic {
            height: 2.0,
            near: 0.1,
            far: 10.0,
        };
        Scene::new(Camera::look_at(Vec3::Z, Vec3::ZERO, projection))
    }

    fn overrides() -> Vec<String> {
        let module = naga::front::wgsl::parse_str(&crate::shaders::mesh_source())
            .expect("mesh shader parses");
        module
            .overrides
            .iter()
            .filter_map(|(_, o)| o.name.clone())
            .collect()
    }

    #[test]
    fn the_table_sets_every_override_of_the_shader_once() {
        let mut ours: Vec<String> = OVERRIDES.iter().map(|(n, _)| n.to_string()).collect();
        let mut shader = overrides();
        ours.sort();
        shader.sort();
        assert_eq!(ours, shader);
    }

    #[test]
    fn frame_key_packs_light_kinds_in_slot_order() {
        let mut scene = scene();
        scene.lights = vec![
            Light::point(Vec3::ONE, Vec3::ONE),
            Light::spot(Vec3::Y, -Vec3::Y, 0.2, 0.3, Vec3::ONE),
            Light::directional(-Vec3::Y, Vec3::ONE),
        ];
        scene.settings.anisotropy = 4;
        let key = FrameKey::new(&scene, OutputTransfer::EncodeSrgb, false);
        assert_eq!(key.lights, 3);
        // The shader unpacks slot i as (SPEC_LIGHT_KINDS >> 2i) & 3.
        let kinds: Vec<u32> = (0..3).map(|i| (key.light_kinds >> (2 * i)) & 3).collect();
        assert_eq!(kinds, [LIGHT_POINT, LIGHT_SPOT, LIGHT_DIRECTIONAL]);
        assert!(key.anisotropic);
        scene.settings.anisotropy = 1;
        assert!(!FrameKey::new(&scene, OutputTransfer::None, false).anisotropic);
    }

    #[test]
    fn maps_share_the_height_lod_only_at_the_height_maps_size() {
        let tex = |w, h| {
            Arc::new(
                Texture::from_rgba8("t", w, h, vec![0; (4 * w * h) as usize], ColorSpace::Linear)
                    .unwrap(),
            )
        };
        let mut m = Material {
            albedo_map: Some(tex(4, 4)),
            ..Material::default()
        };
        assert!(!maps_at_height_size(&m), "no height map, no shared level");
        m.height_map = Some(HeightMap {
            texture: tex(4, 4),
            kind: HeightKind::Height,
            channel: Default::default(),
            scale: 0.1,
            bias: 0.0,
        });
        assert!(maps_at_height_size(&m));
        m.albedo_map = Some(tex(8, 4));
        assert!(
            !maps_at_height_size(&m),
            "an albedo of another size has its own level"
        );
    }

    #[test]
    fn parallax_and_its_shadows_need_a_height_map() {
        let mut m = Material::default();
        m.parallax.method = ParallaxMethod::Occlusion;
        m.parallax.shadows = true;
        m.parallax.depth_offset = true;
        let key = MaterialKey::new(&m, LightingModel::Phong);
        assert_eq!(key.parallax, ParallaxMethod::None);
        assert!(!key.shadows && !key.depth_offset);
        m.height_map = Some(HeightMap {
            texture: Arc::new(Texture::solid("h", [0; 4], ColorSpace::Linear)),
            kind: HeightKind::Depth,
            channel: Default::default(),
            scale: 0.1,
            bias: 0.0,
        });
        let key = MaterialKey::new(&m, LightingModel::Phong);
        assert_eq!(key.parallax, ParallaxMethod::Occlusion);
        assert!(key.shadows && key.depth_offset);
        let frame = FrameKey::new(&scene(), OutputTransfer::None, false);
        let constants = ShaderKey {
            frame,
            material: key,
        }
        .constants();
        let get = |n: &str| constants.iter().find(|(k, _)| *k == n).unwrap().1;
        assert_eq!(
            get("SPEC_PARALLAX"),
            parallax_code(ParallaxMethod::Occlusion) as f64
        );
        assert_eq!(get("SPEC_SHADOWS"), 1.0);
        // The only map is the height map, so every map has its size; without a normal map
        // its strength is the neutral 1.
        assert_eq!(
            get("SPEC_MATERIAL_FLAGS"),
            (MAT_HEIGHT_IS_DEPTH | MAT_MAPS_AT_HEIGHT_SIZE | MAT_UNIT_NORMAL_STRENGTH) as f64
        );
        assert_eq!(
            get("SPEC_LIGHTING_MODEL"),
            model_code(LightingModel::Phong) as f64
        );
    }

    #[test]
    fn a_curved_silhouette_needs_a_layered_march_and_writes_depth() {
        let mut m = Material {
            height_map: Some(HeightMap {
                texture: Arc::new(Texture::solid("h", [0; 4], ColorSpace::Linear)),
                kind: HeightKind::Height,
                channel: Default::default(),
                scale: 0.1,
                bias: 0.0,
            }),
            ..Material::default()
        };
        m.parallax.silhouette = Silhouette::Curved;
        for method in ParallaxMethod::ALL.iter().copied() {
            m.parallax.method = method;
            let key = MaterialKey::new(&m, LightingModel::BlinnPhong);
            let layered = !matches!(
                method,
                ParallaxMethod::None | ParallaxMethod::Offset | ParallaxMethod::OffsetLimited
            );
            assert_eq!(key.silhouette == Silhouette::Curved, layered, "{method:?}");
            assert_eq!(key.flags() & MAT_SILHOUETTE != 0, layered, "{method:?}");
            if layered {
                assert!(
                    key.depth_offset,
                    "{method:?}: the clipped relief writes its depth"
                );
            }
        }
        // The curved silhouette's vertex stage takes the location colours would need.
        m.parallax.method = ParallaxMethod::Occlusion;
        let key = MaterialKey::new(&m, LightingModel::BlinnPhong).with_vertex_colors(true);
        assert!(!key.vertex_colors && key.flags() & MAT_VERTEX_COLORS == 0);
        m.parallax.silhouette = Silhouette::Flat;
        let key = MaterialKey::new(&m, LightingModel::BlinnPhong);
        assert!(key.flags() & MAT_SILHOUETTE == 0 && !key.depth_offset);
        assert!(!key.vertex_colors, "a material alone has no vertex colours");
        let key = key.with_vertex_colors(true);
        assert!(key.vertex_colors && key.flags() & MAT_VERTEX_COLORS != 0);
    }

    #[test]
    fn emission_and_occlusion_are_keyed_by_what_the_material_has() {
        let mut m = Material::default();
        let key = MaterialKey::new(&m, LightingModel::BlinnPhong);
        assert!(!key.emissive && !key.occlusion_map);
        m.emissive = Vec3::new(0.0, 0.1, 0.0);
        m.occlusion_map = Some(relief_core::material::OcclusionMap {
            texture: Arc::new(Texture::solid("ao", [255; 4], ColorSpace::Linear)),
            strength: 1.0,
        });
        let key = MaterialKey::new(&m, LightingModel::BlinnPhong);
        assert!(key.emissive && key.occlusion_map);
    }
}
