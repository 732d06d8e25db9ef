//! The TOML schema of scene files, as serde types. Every table denies unknown keys, so a typo
//! is an error naming the key rather than a silently ignored setting. The meaning of each key
//! is documented in `examples/scenes/showcase.toml`.

use std::collections::BTreeMap;
use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use crate::choice::Toggle;
use crate::material::{
    Channel, EdgeMode, HeightKind, LightingModel, NormalConvention, NormalEncoding, ParallaxMethod,
    Silhouette, SpecularAa,
};
use crate::scene::{DebugView, OutputEncoding, ShadowFilter, TbnStrategy};
use crate::texture::{ColorSpace, VOrigin};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneFile {
    pub camera: Option<CameraSpec>,
    pub render: Option<RenderSpec>,
    #[serde(default)]
    pub lights: Vec<LightSpec>,
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialSpec>,
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CameraSpec {
    pub position: [f32; 3],
    #[serde(default)]
    pub target: [f32; 3],
    pub up: Option<[f32; 3]>,
    pub fov_deg: Option<f32>,
    pub ortho_height: Option<f32>,
    pub near: Option<f32>,
    pub far: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RenderSpec {
    pub size: Option<[u32; 2]>,
    pub msaa: Option<u32>,
    pub output: Option<OutputEncoding>,
    pub clear_color: Option<Vec<f32>>,
    pub lighting: Option<LightingModel>,
    pub tbn: Option<TbnStrategy>,
    pub gram_schmidt: Option<bool>,
    pub debug: Option<DebugView>,
    pub shadow_filter: Option<ShadowFilter>,
    pub shadow_map_size: Option<u32>,
}

fn one() -> f32 {
    1.0
}

fn white() -> [f32; 3] {
    [1.0; 3]
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(crate) enum LightSpec {
    Point {
        position: [f32; 3],
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default = "one")]
        intensity: f32,
        attenuation: Option<AttenuationSpec>,
        shadows: Option<Toggle>,
        shadow: Option<ShadowSpec>,
    },
    Directional {
        direction: [f32; 3],
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default = "one")]
        intensity: f32,
        shadows: Option<Toggle>,
        shadow: Option<ShadowSpec>,
    },
    Spot {
        position: [f32; 3],
        direction: Option<[f32; 3]>,
        target: Option<[f32; 3]>,
        inner_deg: f32,
        outer_deg: f32,
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default = "one")]
        intensity: f32,
        attenuation: Option<AttenuationSpec>,
        shadows: Option<Toggle>,
        shadow: Option<ShadowSpec>,
    },
}

/// A light's shadow-map offsets, in texels, and its size for `pcss`, in world units
/// (`relief_core::ShadowSettings`).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ShadowSpec {
    pub bias: Option<f32>,
    pub slope_bias: Option<f32>,
    pub normal_offset: Option<f32>,
    pub size: Option<f32>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AttenuationSpec {
    #[serde(default = "one")]
    pub constant: f32,
    #[serde(default)]
    pub linear: f32,
    #[serde(default)]
    pub quadratic: f32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MaterialSpec {
    pub albedo: Option<[f32; 3]>,
    pub albedo_map: Option<StrOr<AlbedoMapSpec>>,
    pub normal_map: Option<StrOr<NormalMapSpec>>,
    pub height_map: Option<StrOr<HeightMapSpec>>,
    pub occlusion_map: Option<StrOr<OcclusionMapSpec>>,
    pub emissive_map: Option<StrOr<AlbedoMapSpec>>,
    pub emissive: Option<[f32; 3]>,
    pub parallax: Option<ParallaxSpec>,
    pub lighting: Option<LightingModel>,
    pub shininess: Option<f32>,
    pub specular: Option<f32>,
    pub ambient: Option<f32>,
    pub double_sided: Option<bool>,
    pub unlit: Option<bool>,
    pub alpha: Option<f32>,
    pub alpha_cutoff: Option<f32>,
    pub alpha_blend: Option<bool>,
    pub wrap: Option<crate::texture::Wrap>,
    pub magnification: Option<crate::texture::Magnification>,
    pub uv: Option<UvSpec>,
    pub specular_aa: Option<SpecularAa>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ProceduralSpec {
    pub kind: String,
    #[serde(default = "default_procedural_size")]
    pub size: u32,
    #[serde(default = "default_seed")]
    pub seed: u64,
}

fn default_procedural_size() -> u32 {
    512
}

fn default_seed() -> u64 {
    1
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AlbedoMapSpec {
    pub file: Option<String>,
    pub procedural: Option<ProceduralSpec>,
    pub color_space: Option<ColorSpace>,
    pub v_origin: Option<VOrigin>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct NormalMapSpec {
    pub file: Option<String>,
    pub procedural: Option<ProceduralSpec>,
    pub strength: Option<f32>,
    pub convention: Option<NormalConvention>,
    pub encoding: Option<NormalEncoding>,
    pub v_origin: Option<VOrigin>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HeightMapSpec {
    pub file: Option<String>,
    pub procedural: Option<ProceduralSpec>,
    pub kind: Option<HeightKind>,
    pub channel: Option<Channel>,
    pub scale: Option<f32>,
    pub bias: Option<f32>,
    pub v_origin: Option<VOrigin>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct OcclusionMapSpec {
    pub file: Option<String>,
    pub procedural: Option<ProceduralSpec>,
    pub strength: Option<f32>,
    pub v_origin: Option<VOrigin>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ParallaxSpec {
    pub method: Option<ParallaxMethod>,
    pub min_layers: Option<f32>,
    pub max_layers: Option<f32>,
    pub refine_steps: Option<u32>,
    pub shadows: Option<Toggle>,
    pub edge: Option<EdgeMode>,
    pub depth_offset: Option<bool>,
    pub silhouette: Option<Silhouette>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct UvSpec {
    pub scale: Option<[f32; 2]>,
    pub offset: Option<[f32; 2]>,
    pub rotate_deg: Option<f32>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum PrimitiveSpec {
    Quad,
    Plane,
    Cube,
    Sphere,
    Torus,
}

impl PrimitiveSpec {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Quad => "quad",
            Self::Plane => "plane",
            Self::Cube => "cube",
            Self::Sphere => "sphere",
            Self::Torus => "torus",
        }
    }

    /// The parameters the primitive takes.
    pub(crate) fn parameters(self) -> &'static [&'static str] {
        match self {
            Self::Quad => &["width", "height"],
            Self::Plane => &["size", "repeat"],
            Self::Cube => &["size"],
            Self::Sphere => &["radius", "segments", "rings"],
            Self::Torus => &["major_radius", "minor_radius", "segments", "sides"],
        }
    }
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub(crate) enum ScaleSpec {
    Uniform(f32),
    Axes([f32; 3]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ObjectSpec {
    pub name: Option<String>,
    pub primitive: Option<PrimitiveSpec>,
    pub model: Option<String>,
    pub width: Option<f32>,
    pub height: Option<f32>,
    pub size: Option<f32>,
    pub repeat: Option<f32>,
    pub radius: Option<f32>,
    pub segments: Option<u32>,
    pub rings: Option<u32>,
    pub major_radius: Option<f32>,
    pub minor_radius: Option<f32>,
    pub sides: Option<u32>,
    /// A material's name or a table: an inline material on a primitive, a map from the
    /// model's material names to materials' names on a model (see `scene_object_material`).
    pub material: Option<toml::Spanned<toml::Value>>,
    pub translate: Option<[f32; 3]>,
    pub rotate_deg: Option<[f32; 3]>,
    pub scale: Option<ScaleSpec>,
    /// A glTF model's animation, by name (a string) or index (a number); see `time`.
    pub animation: Option<toml::Value>,
    /// Seconds into the model's animation to pose it at.
    pub time: Option<f32>,
}

impl ObjectSpec {
    /// The primitive parameters that were given, by name.
    pub(crate) fn given_parameters(&self) -> Vec<&'static str> {
        let f = |name, set: bool| set.then_some(name);
        [
            f("width", self.width.is_some()),
            f("height", self.height.is_some()),
            f("size", self.size.is_some()),
            f("repeat", self.repeat.is_some()),
            f("radius", self.radius.is_some()),
            f("segments", self.segments.is_some()),
            f("rings", self.rings.is_some()),
            f("major_radius", self.major_radius.is_some()),
            f("minor_radius", self.minor_radius.is_some()),
            f("sides", self.sides.is_some()),
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}

/// A value written either as a string (a file, or a material's name) or as a table.
///
/// Written by hand rather than as an untagged enum so that an error inside the table (an
/// unknown key) keeps its own message instead of "did not match any variant".
#[derive(Debug)]
pub(crate) enum StrOr<T> {
    Str(String),
    Table(T),
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for StrOr<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = StrOr<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a string or a table")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Self::Value, E> {
                Ok(StrOr::Str(s.to_owned()))
            }
            fn visit_map<M: MapAccess<'de>>(self, map: M) -> Result<Self::Value, M::Error> {
                T::deserialize(de::value::MapAccessDeserializer::new(map)).map(StrOr::Table)
            }
        }
        d.deserialize_any(V(PhantomData))
    }
}
