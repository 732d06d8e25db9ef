//! Every number the shader shares with Rust, defined here once. The shader's constants and its
//! per-draw bindings are not written in the WGSL files: [`prelude`] generates them from these
//! Rust values and [`crate::shaders::mesh_source`] puts them in front of the shader, so the
//! two languages cannot disagree. A test checks the other direction: that the WGSL files
//! declare no constant of their own and use every generated one.

use relief_core::maps::MapSlot;
use relief_core::material::ParallaxMethod;
use relief_core::shading::maxmip::{BOUND_MARGIN, SKIP_LAYERS};
use relief_core::shading::parallax::{MAX_PARALLAX_STEPS, MAX_REFINE_STEPS, SHADOW_SHARPNESS};
use relief_core::shading::shadow::{MAX_SHADOW_VIEWS, MIN_BIAS_COS};
use relief_core::shading::shadow_filter::{
    PCSS_LEVELS, PCSS_MAX_RADIUS, PCSS_SEARCH_TAPS, POISSON_DISK, POISSON_RADIUS,
};
use relief_core::shading::specular_aa::LENGTH_ALLOWANCE;
use relief_core::{DebugView, LightKind, LightingModel, MAX_LIGHTS, ShadowFilter, TbnStrategy};

// The blocker search reads the first PCSS_SEARCH_TAPS of POISSON_DISK, and the shader is
// compiled without bounds checks (`pipeline::mesh_shader`).
const _: () = assert!(PCSS_SEARCH_TAPS as usize <= POISSON_DISK.len());

/// What the fragment shader applies so the stored pixel is right for the target's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum OutputTransfer {
    None = 0,
    /// Target stores raw values but the frame wants sRGB: encode in the shader.
    EncodeSrgb = 1,
    /// Target encodes to sRGB on write but the frame wants raw values: decode first.
    DecodeSrgb = 2,
}

impl OutputTransfer {
    pub const ALL: [Self; 3] = [Self::None, Self::EncodeSrgb, Self::DecodeSrgb];
}

pub const LIGHT_POINT: u32 = 0;
pub const LIGHT_DIRECTIONAL: u32 = 1;
pub const LIGHT_SPOT: u32 = 2;

pub fn light_code(kind: &LightKind) -> u32 {
    match kind {
        LightKind::Point { .. } => LIGHT_POINT,
        LightKind::Directional { .. } => LIGHT_DIRECTIONAL,
        LightKind::Spot { .. } => LIGHT_SPOT,
    }
}

/// Bits of `SPEC_FRAME_FLAGS`.
pub const FRAME_GRAM_SCHMIDT: u32 = 1;
/// The target encodes to sRGB on write (debug views undo that so their values are stored raw).
pub const FRAME_TARGET_SRGB: u32 = 2;

/// Bits of `SPEC_MATERIAL_FLAGS`.
pub const MAT_NORMAL_DIRECTX: u32 = 1;
pub const MAT_NORMAL_XY: u32 = 2;
pub const MAT_HEIGHT_IS_DEPTH: u32 = 4;
pub const MAT_EDGE_CLAMP: u32 = 8;
pub const MAT_DOUBLE_SIDED: u32 = 16;
/// Every map the material samples has the height map's size, so the march's mip level serves
/// them all.
pub const MAT_MAPS_AT_HEIGHT_SIZE: u32 = 64;
/// The albedo factor is exactly white, so the albedo is the map's texel as it is.
pub const MAT_WHITE_ALBEDO: u32 = 128;
/// The normal map's strength is exactly 1.
pub const MAT_UNIT_NORMAL_STRENGTH: u32 = 256;
/// Toksvig's specular anti-aliasing ([`relief_core::shading::specular_aa`]).
pub const MAT_SPECULAR_AA: u32 = 32;
/// A curved silhouette ([`relief_core::shading::silhouette`]): the march bends with the mesh's
/// curvature and discards rays that leave the relief.
pub const MAT_SILHOUETTE: u32 = 512;
/// The specular colour takes part of the albedo (a metal's highlight,
/// [`relief_core::shading::surface::specular_colour`]).
pub const MAT_TINTED_SPECULAR: u32 = 1024;
/// The mesh's vertex colours multiply the albedo (drawn with `vs_colored`).
pub const MAT_VERTEX_COLORS: u32 = 2048;
/// The material is shown unlit ([`relief_core::Material::unlit`]).
pub const MAT_UNLIT: u32 = 4096;
/// The material is a cut-out ([`relief_core::Material::alpha_cutoff`]).
pub const MAT_ALPHA_MASK: u32 = 8192;
/// The material is see-through ([`relief_core::Material::alpha_blend`]): the fragment's alpha
/// is its opacity, and its shadow is a cut-out.
pub const MAT_ALPHA_BLEND: u32 = 16384;
/// The normal map is sampled with mirrored repeat along u ([`relief_core::texture::Wrap::Mirror`]):
/// its normals' x turns over in the reflected copies ([`relief_core::shading::mirrored_normal`]).
pub const MAT_MIRROR_U: u32 = 32768;
/// The same along v, for the normals' y.
pub const MAT_MIRROR_V: u32 = 65536;

/// Bindings of the per-draw group (group 1); the maps follow from [`MapSlot::binding`].
pub const DRAW_BINDING: u32 = 0;
pub const SAMPLER_BINDING: u32 = 1;
const _: () = assert!(relief_core::maps::FIRST_MAP_BINDING == SAMPLER_BINDING + 1);
/// The height map's maximum mipmap (`relief_core::texture::bounds`), after the maps: it is no
/// map of its own but derived from the height map at upload.
pub const BOUNDS_BINDING: u32 = relief_core::maps::FIRST_MAP_BINDING + MapSlot::COUNT as u32;

/// The shadow maps' group and its bindings.
pub const SHADOW_GROUP: u32 = 2;
pub const SHADOW_UNIFORM_BINDING: u32 = 0;
pub const SHADOW_MAP_BINDING: u32 = 1;
pub const SHADOW_SAMPLER_BINDING: u32 = 2;

pub fn parallax_code(m: ParallaxMethod) -> u32 {
    match m {
        ParallaxMethod::None => 0,
        ParallaxMethod::Offset => 1,
        ParallaxMethod::OffsetLimited => 2,
        ParallaxMethod::Steep => 3,
        ParallaxMethod::Occlusion => 4,
        ParallaxMethod::Relief => 5,
        ParallaxMethod::MaxMip => 6,
        ParallaxMethod::Cone => 7,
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
        DebugView::ShadowMap => 9,
    }
}

pub fn shadow_filter_code(f: ShadowFilter) -> u32 {
    match f {
        ShadowFilter::Hard => 0,
        ShadowFilter::Pcf3 => 1,
        ShadowFilter::Pcf5 => 2,
        ShadowFilter::Poisson => 3,
        ShadowFilter::Pcss => 4,
    }
}

pub fn tbn_code(t: TbnStrategy) -> u32 {
    match t {
        TbnStrategy::World => 0,
        TbnStrategy::Tangent => 1,
    }
}

pub fn model_code(m: LightingModel) -> u32 {
    match m {
        LightingModel::Phong => 0,
        LightingModel::BlinnPhong => 1,
    }
}

/// A WGSL constant's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConstValue {
    U32(u32),
    F32(f32),
    /// An `array<vec2<f32>, N>`.
    Vec2s(&'static [[f32; 2]]),
}

/// `ParallaxOffset` → `PARALLAX_OFFSET`: the shader's spelling of a Rust variant.
fn screaming(prefix: &str, variant: impl std::fmt::Debug) -> String {
    let mut out = format!("{prefix}_");
    for (i, c) in format!("{variant:?}").chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.push(c.to_ascii_uppercase());
    }
    out
}

/// Every constant of the shader, by name.
pub fn constants() -> Vec<(String, ConstValue)> {
    use ConstValue::{F32, U32};
    let mut out: Vec<(String, ConstValue)> = [
        ("MAX_LIGHTS", U32(MAX_LIGHTS as u32)),
        ("LIGHT_POINT", U32(LIGHT_POINT)),
        ("LIGHT_DIRECTIONAL", U32(LIGHT_DIRECTIONAL)),
        ("LIGHT_SPOT", U32(LIGHT_SPOT)),
        ("FRAME_GRAM_SCHMIDT", U32(FRAME_GRAM_SCHMIDT)),
        ("FRAME_TARGET_SRGB", U32(FRAME_TARGET_SRGB)),
        ("MAT_NORMAL_DIRECTX", U32(MAT_NORMAL_DIRECTX)),
        ("MAT_NORMAL_XY", U32(MAT_NORMAL_XY)),
        ("MAT_HEIGHT_IS_DEPTH", U32(MAT_HEIGHT_IS_DEPTH)),
        ("MAT_EDGE_CLAMP", U32(MAT_EDGE_CLAMP)),
        ("MAT_DOUBLE_SIDED", U32(MAT_DOUBLE_SIDED)),
        ("MAT_MAPS_AT_HEIGHT_SIZE", U32(MAT_MAPS_AT_HEIGHT_SIZE)),
        ("MAT_WHITE_ALBEDO", U32(MAT_WHITE_ALBEDO)),
        ("MAT_UNIT_NORMAL_STRENGTH", U32(MAT_UNIT_NORMAL_STRENGTH)),
        ("MAT_SPECULAR_AA", U32(MAT_SPECULAR_AA)),
        ("MAT_SILHOUETTE", U32(MAT_SILHOUETTE)),
        ("MAT_TINTED_SPECULAR", U32(MAT_TINTED_SPECULAR)),
        ("MAT_VERTEX_COLORS", U32(MAT_VERTEX_COLORS)),
        ("MAT_UNLIT", U32(MAT_UNLIT)),
        ("MAT_ALPHA_MASK", U32(MAT_ALPHA_MASK)),
        ("MAT_ALPHA_BLEND", U32(MAT_ALPHA_BLEND)),
        ("MAT_MIRROR_U", U32(MAT_MIRROR_U)),
        ("MAT_MIRROR_V", U32(MAT_MIRROR_V)),
        ("LENGTH_ALLOWANCE", F32(LENGTH_ALLOWANCE)),
        ("MAX_PARALLAX_STEPS", U32(MAX_PARALLAX_STEPS)),
        ("MAX_REFINE_STEPS", U32(MAX_REFINE_STEPS)),
        ("SHADOW_SHARPNESS", F32(SHADOW_SHARPNESS)),
        ("MAX_SHADOW_VIEWS", U32(MAX_SHADOW_VIEWS as u32)),
        ("MIN_BIAS_COS", F32(MIN_BIAS_COS)),
        ("SKIP_LAYERS", F32(SKIP_LAYERS)),
        ("BOUND_MARGIN", F32(BOUND_MARGIN)),
        ("CONE_MAX", F32(relief_core::texture::cone::CONE_MAX)),
        (
            "CONE_MIN_STEP",
            F32(relief_core::shading::cone::CONE_MIN_STEP),
        ),
        (
            "CONE_EXACT_TEXELS",
            F32(relief_core::shading::cone::CONE_EXACT_TEXELS),
        ),
        (
            "CONE_EXACT_DEPTH",
            F32(relief_core::shading::cone::CONE_EXACT_DEPTH),
        ),
        (
            "CONE_LOCAL_REACH",
            F32(relief_core::shading::cone::CONE_LOCAL_REACH),
        ),
        ("POISSON_DISK", ConstValue::Vec2s(&POISSON_DISK)),
        ("POISSON_TAPS", U32(POISSON_DISK.len() as u32)),
        ("POISSON_RADIUS", F32(POISSON_RADIUS)),
        ("PCSS_MAX_RADIUS", F32(PCSS_MAX_RADIUS)),
        ("PCSS_SEARCH_TAPS", U32(PCSS_SEARCH_TAPS)),
        ("PCSS_LEVELS", U32(PCSS_LEVELS)),
    ]
    .into_iter()
    .map(|(n, v)| (n.to_owned(), v))
    .collect();
    for t in OutputTransfer::ALL {
        out.push((screaming("TRANSFER", t), U32(t as u32)));
    }
    for m in LightingModel::ALL.iter().copied() {
        out.push((screaming("MODEL", m), U32(model_code(m))));
    }
    for t in TbnStrategy::ALL.iter().copied() {
        out.push((screaming("TBN", t), U32(tbn_code(t))));
    }
    for d in DebugView::ALL.iter().copied() {
        out.push((screaming("DEBUG", d), U32(debug_view_code(d))));
    }
    for p in ParallaxMethod::ALL.iter().copied() {
        out.push((screaming("PARALLAX", p), U32(parallax_code(p))));
    }
    for f in ShadowFilter::ALL.iter().copied() {
        out.push((screaming("SHADOW_FILTER", f), U32(shadow_filter_code(f))));
    }
    out
}

/// The WGSL put in front of the shader files: every constant of [`constants`] and the
/// per-draw group's bindings, one texture per [`MapSlot`].
pub fn prelude() -> String {
    let mut s = String::from("// Generated from relief-render/src/codes.rs: do not edit.\n");
    for (name, value) in constants() {
        match value {
            ConstValue::U32(v) => s += &format!("const {name}: u32 = {v}u;\n"),
            ConstValue::F32(v) => s += &format!("const {name}: f32 = {v:?};\n"),
            ConstValue::Vec2s(v) => {
                let items: Vec<String> = v
                    .iter()
                    .map(|[x, y]| format!("vec2<f32>({x:?}, {y:?})"))
                    .collect();
                let ty = format!("array<vec2<f32>, {}>", v.len());
                s += &format!("const {name}: {ty} = {ty}({});\n", items.join(", "));
            }
        }
    }
    s += &format!("@group(1) @binding({DRAW_BINDING}) var<uniform> draw: DrawUniform;\n");
    s += &format!("@group(1) @binding({SAMPLER_BINDING}) var material_sampler: sampler;\n");
    for slot in MapSlot::ALL {
        s += &format!(
            "@group(1) @binding({}) var {}: texture_2d<f32>;\n",
            slot.binding(),
            slot.shader_name()
        );
    }
    s += &format!(
        "@group({SHADOW_GROUP}) @binding({SHADOW_UNIFORM_BINDING}) var<uniform> shadow: ShadowUniform;\n"
    );
    s += &format!(
        "@group({SHADOW_GROUP}) @binding({SHADOW_MAP_BINDING}) var shadow_map: texture_depth_2d_array;\n"
    );
    s += &format!(
        "@group({SHADOW_GROUP}) @binding({SHADOW_SAMPLER_BINDING}) var shadow_sampler: sampler_comparison;\n"
    );
    s += &format!("@group(1) @binding({BOUNDS_BINDING}) var height_bounds: texture_2d<f32>;\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variant_names_become_the_shaders_spelling() {
        assert_eq!(
            screaming("PARALLAX", ParallaxMethod::OffsetLimited),
            "PARALLAX_OFFSET_LIMITED"
        );
        assert_eq!(
            screaming("MODEL", LightingModel::BlinnPhong),
            "MODEL_BLINN_PHONG"
        );
        assert_eq!(
            screaming("TRANSFER", OutputTransfer::EncodeSrgb),
            "TRANSFER_ENCODE_SRGB"
        );
    }

    #[test]
    fn codes_are_distinct_within_each_family() {
        let all = constants();
        for prefix in [
            "LIGHT_",
            "TRANSFER_",
            "MODEL_",
            "TBN_",
            "DEBUG_",
            "PARALLAX_",
            "SHADOW_FILTER_",
        ] {
            let mut codes: Vec<u32> = all
                .iter()
                .filter(|(n, _)| n.starts_with(prefix))
                .filter_map(|(_, v)| match v {
                    ConstValue::U32(v) => Some(*v),
                    _ => None,
                })
                .collect();
            let n = codes.len();
            codes.sort();
            codes.dedup();
            assert_eq!(codes.len(), n, "{prefix}* codes repeat");
        }
        let mut names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
        names.sort();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n, "a constant is generated twice");
    }
}
