//! Surface descriptions. The GPU twin of a material's numbers is
//! `relief_render::uniforms::DrawUniform`; its maps are listed by [`crate::maps::MapSlot`].

use std::sync::Arc;

use glam::{Mat3, Vec3};

use crate::texture::{Magnification, Texture, Wrap};

/// Which specular term lights the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum LightingModel {
    /// `pow(max(V·R, 0), s)`: cut off sharply once the angle between V and R passes 90°.
    Phong,
    /// `pow(max(N·H, 0), s)` with the halfway vector H: no cut-off.
    #[default]
    BlinnPhong,
}

crate::choice!(LightingModel, "lighting model", {
    Phong => "phong",
    BlinnPhong => "blinn-phong" | "blinn",
});

impl LightingModel {
    /// The model's name as prose and figure labels write it.
    pub fn label(self) -> &'static str {
        match self {
            Self::Phong => "Phong",
            Self::BlinnPhong => "Blinn-Phong",
        }
    }
}

/// Which way a tangent-space normal map's green channel points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum NormalConvention {
    /// Green = +Y = towards +v (OpenGL, Blender, glTF).
    #[default]
    OpenGl,
    /// Green = −Y (DirectX, Unreal, 3ds Max): the green channel is flipped on read.
    DirectX,
}

crate::choice!(NormalConvention, "normal convention", {
    OpenGl => "opengl" | "gl",
    DirectX => "directx" | "dx",
});

/// How a normal map stores its vectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum NormalEncoding {
    /// RGB holds XYZ remapped from [−1, 1] to [0, 1].
    #[default]
    Xyz,
    /// RG holds XY; Z is reconstructed as `sqrt(1 − x² − y²)` (BC5-style maps).
    Xy,
}

crate::choice!(NormalEncoding, "normal encoding", {
    Xyz => "xyz",
    Xy => "xy",
});

/// A tangent-space normal map and how to read it.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalMap {
    /// The texture holding the encoded normals, linear.
    pub texture: Arc<Texture>,
    /// Scales the tangent-space XY before renormalising (glTF's `normalTexture.scale`).
    pub strength: f32,
    /// Which way the green channel points.
    pub convention: NormalConvention,
    /// Whether the texture holds XYZ or only XY.
    pub encoding: NormalEncoding,
}

impl NormalMap {
    /// A normal map read the OpenGL way (green up, XYZ) at full strength.
    pub fn new(texture: Arc<Texture>) -> Self {
        Self {
            texture,
            strength: 1.0,
            convention: NormalConvention::OpenGl,
            encoding: NormalEncoding::Xyz,
        }
    }
}

/// How a normal-mapped surface keeps its highlight from aliasing where the map is minified.
///
/// A mip level's texel stands for many texels of the map; the average of their unit normals is
/// shorter than one the more they disagree. Without anti-aliasing the shader renormalises it and
/// keeps the full-resolution exponent, so a distant or grazing surface shows a few pixel-sized
/// glints, different in every frame, where its texels' highlights would have spread.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum SpecularAa {
    /// The exponent stays as sharp as at full resolution, whatever the mip level.
    Off,
    /// Toksvig (2005): the length `|Nₐ|` of the fetched, filtered normal widens the lobe,
    /// `s' = |Nₐ| / (|Nₐ| + s·(1 − |Nₐ|)) · s`
    /// ([`crate::shading::specular_aa::toksvig_shininess`]), the specular term scaled by
    /// `(s' + 2)/(s + 2)` so the wider lobe reflects the same light. The default: on the
    /// minified floor of `relief compare --specular-aa` it roughly halves the mean FLIP
    /// against a 16× supersampled render and cuts the frame-to-frame flicker, and it leaves
    /// a magnified or flat map's highlight as it was.
    #[default]
    Toksvig,
}

crate::choice!(SpecularAa, "specular anti-aliasing", {
    Off => "off" | "false",
    Toksvig => "toksvig" | "on" | "true",
});

/// Whether white in a height texture means raised or sunken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum HeightKind {
    /// White = high (most texture libraries).
    #[default]
    Height,
    /// White = deep (LearnOpenGL's `bricks2_disp.jpg`).
    Depth,
}

crate::choice!(HeightKind, "height kind", {
    Height => "height",
    Depth => "depth",
});

/// The texture channel a height or depth value is read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Channel {
    /// Height in the red channel: a greyscale height or depth texture.
    #[default]
    R,
    /// Height packed in a normal map's alpha.
    A,
}

crate::choice!(Channel, "channel", {
    R => "r",
    A => "a",
});

/// A height or depth map driving parallax mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightMap {
    /// The texture holding the heights, linear.
    pub texture: Arc<Texture>,
    /// Whether white means raised or sunken.
    pub kind: HeightKind,
    /// The channel the value is read from.
    pub channel: Channel,
    /// Depth of the relief in UV units (LearnOpenGL's `heightScale`).
    pub scale: f32,
    /// Added to the height before scaling, for the offset methods.
    pub bias: f32,
}

/// How texture coordinates are displaced by the height map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum ParallaxMethod {
    /// No displacement: the height map is loaded but UVs are used as interpolated.
    #[default]
    None,
    /// The course's `uv − V.xy / V.z · h · scale`.
    Offset,
    /// Offset limiting: `uv − V.xy · h · scale`, without the division by V.z.
    OffsetLimited,
    /// Layered ray march.
    Steep,
    /// Parallax occlusion mapping: steep, then a linear step between the last two layers.
    Occlusion,
    /// Relief mapping: steep, then a binary search.
    Relief,
    /// Parallax occlusion mapping with empty-space skipping: a maximum mipmap of the height map
    /// lets the march cross, in one step, layers the ray cannot hit. Occlusion's result.
    MaxMip,
    /// Cone step mapping: each step goes as far as the cone of empty space above the surface
    /// under it reaches ([`crate::texture::cone`], built at upload or by `relief bake --cone`),
    /// then occlusion's linear step. Near occlusion's result in a few fetches.
    Cone,
}

impl ParallaxMethod {
    /// The method a height map gets when its file does not choose one: a model's or a scene
    /// material's height map is there to be seen, and occlusion is the best of the cheap ones.
    pub const FOR_SUPPLIED_HEIGHT: Self = Self::Occlusion;
}

crate::choice!(ParallaxMethod, "parallax method", {
    None => "none",
    Offset => "offset",
    OffsetLimited => "offset-limited",
    Steep => "steep",
    Occlusion => "occlusion",
    Relief => "relief",
    MaxMip => "maxmip" | "max-mip",
    Cone => "cone",
});

/// What happens where displaced coordinates leave the [0, 1]² square.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum EdgeMode {
    /// The texture tiles: keep the fragment.
    #[default]
    Repeat,
    /// A non-tiling surface: discard the fragment, so the silhouette follows the relief.
    Clamp,
}

crate::choice!(EdgeMode, "edge mode", {
    Repeat => "repeat",
    Clamp => "clamp",
});

/// What a layered parallax march does with the mesh's own curvature.
///
/// A march under a flat tangent plane keeps the mesh's silhouette: near the outline of a
/// sphere the ray runs through relief that the curved surface has long left behind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Silhouette {
    /// The surface is taken as its tangent plane: the mesh's own outline.
    #[default]
    Flat,
    /// Curved relief mapping (Oliveira & Policarpo 2005): the per-vertex curvature along T and
    /// B ([`crate::curvature::vertex_curvature`]) bends the surface away from the ray, and a
    /// ray that leaves the relief without hitting it discards its fragment, so the outline
    /// follows the relief. Implies the depth offset.
    Curved,
}

crate::choice!(Silhouette, "silhouette", {
    Flat => "flat" | "off" | "false",
    Curved => "curved" | "clip" | "on" | "true",
});

/// How a material's UVs are displaced by its height map, and what the march does along the way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parallax {
    /// Which displacement the height map drives.
    pub method: ParallaxMethod,
    /// Ray-march layers when looking straight at the surface; the steep methods use more at grazing
    /// angles.
    pub min_layers: f32,
    /// Ray-march layers at grazing angles, the most any fragment takes.
    pub max_layers: f32,
    /// Binary-search steps of relief mapping.
    pub refine_steps: u32,
    /// March towards each light through the height field.
    pub shadows: bool,
    /// What happens where displaced UVs leave the [0, 1]² square.
    pub edge: EdgeMode,
    /// Write the displaced depth so the relief intersects other geometry correctly.
    pub depth_offset: bool,
    /// Whether the march follows the mesh's curvature and clips the silhouette; only in effect
    /// with a layered march ([`Material::effective_parallax`]).
    pub silhouette: Silhouette,
}

impl Default for Parallax {
    fn default() -> Self {
        Self {
            method: ParallaxMethod::None,
            min_layers: 8.0,
            max_layers: 32.0,
            refine_steps: 5,
            shadows: false,
            edge: EdgeMode::Repeat,
            depth_offset: false,
            silhouette: Silhouette::Flat,
        }
    }
}

/// The parameters a surface was described with. Loaders keep what their file says; shading
/// maps them onto the lighting model when a draw is prepared
/// ([`crate::shading::surface::blinn_phong_of`]), so another lighting model needs no loader
/// change.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SurfaceParams {
    /// relief's own: `albedo`, `specular_strength` and `shininess` as they are.
    #[default]
    BlinnPhong,
    /// glTF's metallic-roughness: `albedo` is the base colour factor; `specular_strength` and
    /// `shininess` are unused until [`Material::make_blinn_phong`] turns the material into a
    /// Blinn-Phong one (editors call it before changing them).
    MetallicRoughness {
        /// glTF's `metallicFactor`: 0 dielectric, 1 metal.
        metallic: f32,
        /// glTF's `roughnessFactor`: 0 mirror-smooth, 1 fully rough.
        roughness: f32,
    },
}

/// How a surface is lit: its colour, specular response, detail maps and parallax settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Linear RGB; multiplied with the albedo map when there is one.
    pub albedo: Vec3,
    /// sRGB colour texture, multiplied with `albedo`.
    pub albedo_map: Option<Arc<Texture>>,
    /// Ambient term as a fraction of the albedo.
    pub ambient: f32,
    /// Scale of the specular term.
    pub specular_strength: f32,
    /// Specular exponent: higher gives a smaller, sharper highlight.
    pub shininess: f32,
    /// Which specular term lights the surface.
    pub lighting: LightingModel,
    /// Tangent-space normals perturbing the interpolated normal.
    pub normal_map: Option<NormalMap>,
    /// Heights or depths for parallax mapping.
    pub height_map: Option<HeightMap>,
    /// How the height map displaces UVs; only in effect with a height map
    /// ([`Material::effective_parallax`]).
    pub parallax: Parallax,
    /// Applied to UVs before every texture lookup (glTF's `KHR_texture_transform`).
    pub uv_transform: Mat3,
    /// Draw back faces too, lit with the flipped normal (glTF `doubleSided`); otherwise they are culled.
    pub double_sided: bool,
    /// Ambient occlusion (glTF's `occlusionTexture`): darkens the ambient term only.
    pub occlusion_map: Option<OcclusionMap>,
    /// Light the surface gives off, linear RGB, added to the lit colour (glTF's
    /// `emissiveFactor` × `KHR_materials_emissive_strength`); multiplied with the emissive map.
    pub emissive: Vec3,
    /// sRGB colour of the emission (glTF's `emissiveTexture`).
    pub emissive_map: Option<Arc<Texture>>,
    /// Shown as its albedo (times the albedo map and vertex colours) plus its emission, which
    /// no light changes (glTF's `KHR_materials_unlit`: baked lighting, scans, markers).
    pub unlit: bool,
    /// Opacity that multiplies the albedo map's alpha and the mesh's vertex alpha (glTF's
    /// `baseColorFactor` alpha, MTL's `d`); only [`Material::alpha_cutoff`] and
    /// [`Material::alpha_blend`] read it.
    pub alpha: f32,
    /// A cut-out (glTF's `alphaMode: MASK`): where the albedo map's alpha times [`Material::alpha`]
    /// is below the cutoff the surface is not there, for the camera and for shadow maps alike.
    /// `None`: opaque.
    pub alpha_cutoff: Option<f32>,
    /// See-through (glTF's `alphaMode: BLEND`, MTL's `d` under 1): the lit colour goes over
    /// what is behind it by the albedo map's alpha times [`Material::alpha`]. Drawn after
    /// everything opaque, farthest first by its bounds' centre, without writing depth; in
    /// shadow maps it is a cut-out at its [`Material::alpha_cutoff`], else at one half.
    pub alpha_blend: bool,
    /// How every map of the material is sampled beyond its edges, along u and along v (glTF's
    /// sampler `wrapS`/`wrapT`): tiled, or clamped to the edge texels.
    pub wrap: [Wrap; 2],
    /// How every map of the material is filtered when magnified (glTF's sampler `magFilter`).
    pub magnification: Magnification,
    /// How `albedo`, `specular_strength` and `shininess` are to be read.
    pub surface: SurfaceParams,
    /// Specular anti-aliasing of the normal map; only in effect with one
    /// ([`Material::effective_specular_aa`]).
    pub specular_aa: SpecularAa,
}

/// An ambient-occlusion map: R holds how much ambient light reaches the point (1 = all).
#[derive(Debug, Clone, PartialEq)]
pub struct OcclusionMap {
    /// The texture holding the occlusion in red, linear.
    pub texture: Arc<Texture>,
    /// glTF's `occlusionTexture.strength`: `1 + strength · (R − 1)`, so 0 turns the map off.
    pub strength: f32,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            albedo: Vec3::splat(0.8),
            albedo_map: None,
            ambient: 0.05,
            specular_strength: 0.5,
            shininess: 32.0,
            lighting: LightingModel::BlinnPhong,
            normal_map: None,
            height_map: None,
            parallax: Parallax::default(),
            uv_transform: Mat3::IDENTITY,
            double_sided: false,
            occlusion_map: None,
            emissive: Vec3::ZERO,
            emissive_map: None,
            unlit: false,
            alpha: 1.0,
            alpha_cutoff: None,
            alpha_blend: false,
            wrap: [Wrap::Repeat; 2],
            magnification: Magnification::Linear,
            surface: SurfaceParams::BlinnPhong,
            specular_aa: SpecularAa::default(),
        }
    }
}

impl Material {
    /// The parallax settings the surface is shaded with, decided here once: without a height
    /// map there is nothing to march through, so no parallax, and self-shadows and the depth
    /// offset need a parallax hit. A curved silhouette needs a layered march (the single
    /// offsets have no ray to bend) and writes the hit's depth, so it turns the depth offset on.
    /// The accelerated marches' bounds (the maximum mipmap, the cone map) are built for maps
    /// that repeat: beyond a clamped or mirrored edge they would bound other texels than the
    /// sampler reads, so such a material takes the march they accelerate, occlusion, which
    /// they agree with.
    pub fn effective_parallax(&self) -> Parallax {
        let mut p = self.parallax;
        if self.height_map.is_none() {
            p.method = ParallaxMethod::None;
        }
        if self.marches_unaccelerated() {
            p.method = ParallaxMethod::Occlusion;
        }
        let marching = p.method != ParallaxMethod::None;
        p.shadows &= marching;
        p.depth_offset &= marching;
        let layered = !matches!(
            p.method,
            ParallaxMethod::None | ParallaxMethod::Offset | ParallaxMethod::OffsetLimited
        );
        if !layered {
            p.silhouette = Silhouette::Flat;
        }
        p.depth_offset |= p.silhouette == Silhouette::Curved;
        p
    }

    /// Whether an accelerated march was asked for on maps that do not repeat, and occlusion is
    /// drawn instead ([`Material::effective_parallax`]).
    pub fn marches_unaccelerated(&self) -> bool {
        let accelerated = matches!(
            self.parallax.method,
            ParallaxMethod::MaxMip | ParallaxMethod::Cone
        );
        accelerated && self.height_map.is_some() && self.wrap != [Wrap::Repeat; 2]
    }

    /// The specular anti-aliasing the surface is shaded with: without a normal map every
    /// fetched normal is the flat one, of length one, so there is nothing to widen.
    pub fn effective_specular_aa(&self) -> SpecularAa {
        if self.normal_map.is_some() {
            self.specular_aa
        } else {
            SpecularAa::Off
        }
    }

    /// The default material with its albedo set to `albedo` (linear RGB).
    pub fn colored(albedo: Vec3) -> Self {
        Self {
            albedo,
            ..Self::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::ColorSpace;

    #[test]
    fn accelerated_marches_fall_back_to_occlusion_on_maps_that_do_not_repeat() {
        let heights = Texture::from_rgba8("h", 2, 2, vec![128; 16], ColorSpace::Linear).unwrap();
        let with = |method, wrap| Material {
            height_map: Some(HeightMap {
                texture: Arc::new(heights.clone()),
                kind: HeightKind::Height,
                channel: Channel::default(),
                scale: 0.05,
                bias: 0.0,
            }),
            parallax: Parallax {
                method,
                ..Parallax::default()
            },
            wrap,
            ..Material::default()
        };
        for method in [ParallaxMethod::MaxMip, ParallaxMethod::Cone] {
            let repeating = with(method, [Wrap::Repeat; 2]);
            assert_eq!(repeating.effective_parallax().method, method);
            assert!(!repeating.marches_unaccelerated());
            for wrap in [[Wrap::Clamp, Wrap::Repeat], [Wrap::Repeat, Wrap::Mirror]] {
                let m = with(method, wrap);
                assert_eq!(
                    m.effective_parallax().method,
                    ParallaxMethod::Occlusion,
                    "{method} {wrap:?}"
                );
                assert!(m.marches_unaccelerated());
            }
        }
        // The other methods read the map as the sampler does, whatever its wrap.
        let relief = with(ParallaxMethod::Relief, [Wrap::Mirror; 2]);
        assert_eq!(relief.effective_parallax().method, ParallaxMethod::Relief);
    }
}
