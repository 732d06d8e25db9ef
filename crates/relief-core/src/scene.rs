//! What one frame shows: camera, lights, objects and how the image is encoded.

use std::sync::Arc;

use glam::{Mat3, Mat4, UVec2, Vec3, Vec4};
use thiserror::Error;

use crate::camera::Camera;
use crate::light::{Light, MAX_LIGHTS};
use crate::material::{LightingModel, Material};
use crate::mesh::{Mesh, MeshError};

/// Why a scene cannot be rendered as it stands.
#[derive(Debug, Error, PartialEq)]
pub enum SceneError {
    /// More lights than the renderer's fixed-size light array holds.
    #[error("scene has {0} lights; at most {MAX_LIGHTS} are supported")]
    TooManyLights(usize),
    /// An object's mesh fails the mesh checks.
    #[error("object {index} ({name})")]
    Mesh {
        /// The object's position in [`Scene::objects`].
        index: usize,
        /// The object's name.
        name: String,
        /// The failed check.
        source: MeshError,
    },
    /// An object's transform cannot be drawn or its normals transformed.
    #[error(
        "object {index} ({name}): transform is not finite, has an axis scaled below {MIN_AXIS_SCALE} or is not invertible"
    )]
    Transform {
        /// The object's position in [`Scene::objects`].
        index: usize,
        /// The object's name.
        name: String,
    },
    /// An MSAA sample count other than 1 or 4.
    #[error("MSAA sample count {0} is not supported (use 1 or 4)")]
    Msaa(u32),
    /// A shadow map side outside what relief allocates.
    #[error("shadow map size {0} is not supported (use 16 to 8192)")]
    ShadowMapSize(u32),
}

/// The smallest scale of an object's axis: below it, a transform is treated as degenerate.
pub const MIN_AXIS_SCALE: f32 = 1e-6;

/// Whether `m` can place an object (and its normals): finite, every axis at least
/// [`MIN_AXIS_SCALE`] long, and the axes far from coplanar. The last is judged on the
/// determinant relative to the axes' lengths, which is scale-free: a uniform scale of 1e-5
/// passes (each axis is long enough) although its determinant is 1e-15.
pub fn placeable(m: &Mat4) -> bool {
    if !m.is_finite() {
        return false;
    }
    let axes = [m.x_axis, m.y_axis, m.z_axis].map(|a| a.truncate());
    let lengths = axes.map(|a| a.length() as f64);
    if lengths.iter().any(|&l| l < MIN_AXIS_SCALE as f64) {
        return false;
    }
    let det = glam::DMat3::from_cols(axes[0].as_dvec3(), axes[1].as_dvec3(), axes[2].as_dvec3())
        .determinant();
    det.abs() / (lengths[0] * lengths[1] * lengths[2]) >= MIN_AXIS_SCALE as f64
}

/// Where normal mapping is done (the course's two options).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum TbnStrategy {
    /// Build TBN per fragment and bring the sampled normal to world space.
    #[default]
    World,
    /// Bring light and view positions into tangent space per vertex; light in tangent space.
    Tangent,
}

crate::choice!(TbnStrategy, "TBN strategy", {
    World => "world",
    Tangent => "tangent",
});

/// A false-colour view of one shading input instead of the lit image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum DebugView {
    /// The lit image, no debug view.
    #[default]
    None,
    /// Final shading normal (world), `0.5 + 0.5·n`.
    Normals,
    /// World tangent T, `0.5 + 0.5·t`.
    Tangents,
    /// World bitangent `B = w·cross(N, T)`, `0.5 + 0.5·b`.
    Bitangents,
    /// Green where `w = +1`, red where `w = −1` (mirrored UVs).
    Handedness,
    /// `fract(uv)` in red and green.
    Uv,
    /// The interpolated frame's errors: red `|T·N|`, green `1 − |T|`, blue `1 − |N|`, ×4.
    Tbn,
    /// Parallax displacement of the UVs, `0.5 + 10·Δuv` in red and green.
    ParallaxOffset,
    /// Ray-march steps per pixel as a heat map (blue few, red many).
    ParallaxLayers,
    /// What the shadow maps let through: red, green and blue are the first three
    /// shadow-casting lights' visibility (white: reached by all, black: blocked from all).
    ShadowMap,
}

crate::choice!(DebugView, "debug view", {
    None => "none",
    Normals => "normals",
    Tangents => "tangents",
    Bitangents => "bitangents",
    Handedness => "handedness",
    Uv => "uv",
    Tbn => "tbn",
    ParallaxOffset => "parallax-offset",
    ParallaxLayers => "parallax-layers",
    ShadowMap => "shadow-map",
});

/// How a shadow map is filtered (`relief_core::shading::shadow_filter`): every tap is a 2×2
/// bilinear comparison (percentage-closer filtering).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum ShadowFilter {
    /// One 2×2 comparison: edges one texel wide.
    Hard,
    /// A 3×3 tent in 4 taps, the default: soft enough to hide the map's texels at a small bias.
    #[default]
    Pcf3,
    /// A 5×5 tent in 9 taps: softer and wider, needs more bias.
    Pcf5,
    /// 16 taps on a Poisson disk of 3 texels, turned per pixel: a wider, grainy edge.
    Poisson,
    /// Percentage-closer soft shadows: penumbrae that widen with the distance from the blocker
    /// and the light's `size`, up to 6 texels (32 search taps, 16 filter taps).
    Pcss,
}

crate::choice!(ShadowFilter, "shadow filter", {
    Hard => "hard",
    Pcf3 => "pcf3" | "pcf",
    Pcf5 => "pcf5",
    Poisson => "poisson",
    Pcss => "pcss",
});

impl ShadowFilter {
    /// Texels the filter reads from its centre at most, bilinear footprint included: the
    /// slope bias grows with it.
    pub fn reach(self) -> f32 {
        use crate::shading::shadow_filter::{PCSS_MAX_RADIUS, POISSON_RADIUS};
        match self {
            Self::Hard => 1.0,
            Self::Pcf3 => 2.0,
            Self::Pcf5 => 3.0,
            Self::Poisson => POISSON_RADIUS + 1.0,
            Self::Pcss => PCSS_MAX_RADIUS + 1.0,
        }
    }
}

/// How shaded values become stored pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum OutputEncoding {
    /// Gamma-correct: lighting in linear space, encoded to sRGB on write.
    #[default]
    Srgb,
    /// Values written as computed, like LearnOpenGL's framebuffer without gamma correction.
    Linear,
}

crate::choice!(OutputEncoding, "output encoding", {
    Srgb => "srgb",
    Linear => "linear",
});

/// How a scene is drawn, independent of what is in it: output encoding, MSAA, size, TBN handling
/// and debug view.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    /// Background, in the same space as shaded values (linear when the output is sRGB).
    pub clear_color: Vec4,
    /// How shaded values become stored pixels.
    pub output: OutputEncoding,
    /// 1 or 4.
    pub msaa: u32,
    /// Replaces every material's lighting model when set (`--lighting`).
    pub lighting_override: Option<LightingModel>,
    /// Image size in pixels when the scene decides it (a preset, a scene file).
    pub size: UVec2,
    /// Where the shader builds the TBN frame and does the lighting.
    pub tbn: TbnStrategy,
    /// Re-orthogonalise T against N per fragment (and per vertex for the tangent strategy).
    pub gram_schmidt: bool,
    /// A false-colour view of one shading input instead of the lit image.
    pub debug: DebugView,
    /// Maximum anisotropic filtering (1 = off, up to 16); devices without it filter trilinearly.
    /// Off by default: Mesa's software rasterisers filter anisotropically about 5× slower
    /// (1024² default scene: 3.0 s → 14 s on lavapipe, 97 s on llvmpipe GL, measured).
    pub anisotropy: u16,
    /// How shadow maps are filtered where they are looked up.
    pub shadow_filter: ShadowFilter,
    /// Side of each shadow map layer in texels (a point light takes six layers).
    pub shadow_map_size: u32,
}

/// The smallest and largest shadow map sides accepted.
pub const SHADOW_MAP_SIZES: std::ops::RangeInclusive<u32> = 16..=8192;

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            clear_color: Vec4::new(0.02, 0.02, 0.025, 1.0),
            output: OutputEncoding::Srgb,
            msaa: 4,
            lighting_override: None,
            size: UVec2::new(1024, 768),
            tbn: TbnStrategy::World,
            gram_schmidt: true,
            debug: DebugView::None,
            anisotropy: 1,
            shadow_filter: ShadowFilter::Pcf3,
            shadow_map_size: 1024,
        }
    }
}

/// One mesh placed in the world with its material.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// The name shown in messages and the viewer.
    pub name: String,
    /// The mesh in model space, shared so scenes and presets can clone objects cheaply.
    pub mesh: Arc<Mesh>,
    /// Model → world.
    pub transform: Mat4,
    /// How the mesh's surface is lit.
    pub material: Material,
}

impl Object {
    /// An object from a mesh, its model → world transform and its material.
    pub fn new(name: impl Into<String>, mesh: Mesh, transform: Mat4, material: Material) -> Self {
        Self {
            name: name.into(),
            mesh: Arc::new(mesh),
            transform,
            material,
        }
    }

    /// Normals transform by the inverse-transpose of the model matrix so that they stay
    /// perpendicular to the surface under non-uniform scale; tangents, which lie in the
    /// surface, transform by the model matrix itself.
    pub fn normal_matrix(&self) -> Mat3 {
        Mat3::from_mat4(self.transform).inverse().transpose()
    }
}

/// Everything one image is rendered from: the camera, the lights, the objects and the render
/// settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The viewpoint and projection.
    pub camera: Camera,
    /// The lights, at most [`MAX_LIGHTS`] of them.
    pub lights: Vec<Light>,
    /// The objects drawn.
    pub objects: Vec<Object>,
    /// How the scene is drawn.
    pub settings: RenderSettings,
}

impl Scene {
    /// An empty scene seen through `camera`, with default settings: add objects and lights.
    ///
    /// ```
    /// use relief_core::glam::{Mat4, Vec3};
    /// use relief_core::{Camera, Light, Material, Object, Projection, Scene, primitives};
    ///
    /// let lens = Projection::Perspective { fov_y: 0.8, near: 0.1, far: 20.0 };
    /// let mut scene = Scene::new(Camera::look_at(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO, lens));
    /// let floor = Material::colored(Vec3::splat(0.5));
    /// scene.objects.push(Object::new("floor", primitives::plane(4.0, 1.0), Mat4::IDENTITY, floor));
    /// scene.lights.push(Light::point(Vec3::new(0.0, 2.0, 0.0), Vec3::ONE));
    /// scene.validate()?;
    /// # Ok::<(), relief_core::SceneError>(())
    /// ```
    pub fn new(camera: Camera) -> Self {
        Self {
            camera,
            lights: Vec::new(),
            objects: Vec::new(),
            settings: RenderSettings::default(),
        }
    }

    /// The lighting model an object is shaded with, after any override.
    pub fn lighting_for(&self, material: &Material) -> LightingModel {
        self.settings.lighting_override.unwrap_or(material.lighting)
    }

    /// Everything a renderer would otherwise trip over, reported before any GPU work.
    pub fn validate(&self) -> Result<(), SceneError> {
        if self.lights.len() > MAX_LIGHTS {
            return Err(SceneError::TooManyLights(self.lights.len()));
        }
        if !matches!(self.settings.msaa, 1 | 4) {
            return Err(SceneError::Msaa(self.settings.msaa));
        }
        if !SHADOW_MAP_SIZES.contains(&self.settings.shadow_map_size) {
            return Err(SceneError::ShadowMapSize(self.settings.shadow_map_size));
        }
        for (index, o) in self.objects.iter().enumerate() {
            o.mesh.validate().map_err(|source| SceneError::Mesh {
                index,
                name: o.name.clone(),
                source,
            })?;
            if !placeable(&o.transform) {
                return Err(SceneError::Transform {
                    index,
                    name: o.name.clone(),
                });
            }
        }
        Ok(())
    }

    /// World-space bounds of every object.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        self.objects
            .iter()
            .filter_map(|o| {
                let (lo, hi) = o.mesh.bounds()?;
                let corners = (0..8).map(|i| {
                    let pick = |bit, a: f32, b: f32| if i & bit == 0 { a } else { b };
                    o.transform.transform_point3(Vec3::new(
                        pick(1, lo.x, hi.x),
                        pick(2, lo.y, hi.y),
                        pick(4, lo.z, hi.z),
                    ))
                });
                corners.fold(None, |acc: Option<(Vec3, Vec3)>, p| {
                    Some(acc.map_or((p, p), |(a, b)| (a.min(p), b.max(p))))
                })
            })
            .reduce(|(a, b), (c, d)| (a.min(c), b.max(d)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives;

    #[test]
    fn normal_matrix_keeps_normals_perpendicular_under_non_uniform_scale() {
        let o = Object::new(
            "s",
            primitives::uv_sphere(1.0, 8, 4),
            Mat4::from_scale(Vec3::new(3.0, 1.0, 0.5)),
            Material::default(),
        );
        // A surface tangent t and normal n of the unit sphere at 45° in the XY plane.
        let n = Vec3::new(1.0, 1.0, 0.0).normalize();
        let t = Vec3::new(-1.0, 1.0, 0.0).normalize();
        let tw = o.transform.transform_vector3(t);
        let right = o.normal_matrix() * n;
        let wrong = o.transform.transform_vector3(n);
        assert!(right.dot(tw).abs() < 1e-6);
        assert!(wrong.dot(tw).abs() > 0.5, "the model matrix bends normals");
    }

    #[test]
    fn validation_names_the_object() {
        let mut s = Scene::new(Camera::learnopengl());
        let mut mesh = primitives::quad(1.0, 1.0);
        mesh.indices[0] = 7;
        s.objects.push(Object::new(
            "wall",
            mesh,
            Mat4::IDENTITY,
            Material::default(),
        ));
        let e = s.validate().unwrap_err();
        assert_eq!(e.to_string(), "object 0 (wall)");
        assert_eq!(
            std::error::Error::source(&e).map(|s| s.to_string()),
            Some("index 7 at position 0 is out of range (mesh has 4 vertices)".to_owned())
        );
        s.objects[0].transform = Mat4::from_scale(Vec3::ZERO);
        s.objects[0].mesh = Arc::new(primitives::quad(1.0, 1.0));
        assert!(matches!(s.validate(), Err(SceneError::Transform { .. })));
        // Invertibility agrees with the per-axis minimum, whatever the overall scale.
        for (scale, ok) in [(1e-5, true), (2e-6, true), (5e-7, false), (1e6, true)] {
            s.objects[0].transform = Mat4::from_scale(Vec3::splat(scale));
            assert_eq!(s.validate().is_ok(), ok, "uniform scale {scale}");
        }
        let flat = Mat4::from_cols(Vec4::X, Vec4::X + Vec4::Y * 1e-9, Vec4::Z, Vec4::W);
        assert!(!placeable(&flat), "coplanar axes");
        s.objects.clear();
        s.lights = vec![Light::point(Vec3::ZERO, Vec3::ONE); 9];
        assert_eq!(s.validate(), Err(SceneError::TooManyLights(9)));
    }
}
