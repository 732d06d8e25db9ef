//! Procedural surface materials: albedo, height and the normal map baked from that height.
//!
//! Every pattern is a function of `(u, v)` on the unit square that tiles with period 1 (cell
//! counts are integers and noise is periodic, see [`noise`]), evaluated at texel centres, so the
//! textures are seamless at any size. The seed feeds every random choice through a hash and
//! rows are evaluated independently, so the output depends on `(kind, size, seed)` alone, not on
//! thread scheduling.

pub mod noise;
mod params;
mod patterns;

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use rayon::prelude::*;

mod stream;

pub use params::{ParamError, PatternParams, Recipe};
pub use stream::{reserve, stream_bytes, write_pngs, write_pngs_to, write_recipe};

use crate::bake::{BakeOptions, BitDepth, HeightField, Kernel, Wrap, height_to_normal};
use crate::texture::{ColorSpace, PngLayout, Texels, Texture, TextureError};

/// The patterns relief can generate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProceduralKind {
    /// Running-bond bricks with recessed mortar, per-brick colour and chipped edges.
    Bricks,
    /// Square glazed tiles with thin grout.
    Tiles,
    /// Rounded stones in Voronoi cells, with dirt between them.
    Cobblestones,
    /// Brushed steel panels with domed rivets along their seams.
    Rivets,
}

crate::choice!(ProceduralKind, "procedural material", {
    Bricks => "bricks",
    Tiles => "tiles",
    Cobblestones => "cobblestones",
    Rivets => "rivets",
});

impl ProceduralKind {
    /// Depth of the relief (height 0 to 1) in uv units: sets the bake strength at every size,
    /// and is the parallax height scale that matches the baked normals.
    pub fn depth(self) -> f32 {
        match self {
            Self::Bricks => 0.03,
            Self::Tiles => 0.015,
            Self::Cobblestones => 0.04,
            Self::Rivets => 0.02,
        }
    }
}

/// The three maps of one generated material, all the recipe's size.
#[derive(Debug, Clone, PartialEq)]
pub struct ProceduralMaterial {
    /// sRGB colour, RGBA8.
    pub albedo: Texture,
    /// Linear grey heights (1 = top), RGBA16.
    pub height: Texture,
    /// Tangent-space normals baked from `height` (OpenGL convention, RGBA8 unless the recipe
    /// says otherwise), linear.
    pub normal: Texture,
    /// The strength the normals were baked with (derivatives per texel).
    pub strength: f32,
}

/// What a pattern returns at one point: height in [0, 1] and linear albedo.
pub(crate) struct Sample {
    pub height: f32,
    pub albedo: Vec3,
}

/// The pattern of `recipe` at texel `(c, r)` of its `width × height` image (texel centres).
/// The pattern spans the image once whatever its shape, so a non-square image tiles too (its
/// elements are stretched along the longer side: give more of them there to compensate).
fn sampler(recipe: &Recipe) -> impl Fn(u32, u32) -> Sample + Sync + use<> {
    let Recipe {
        kind,
        width,
        height,
        seed,
        params,
        ..
    } = *recipe;
    let pattern = patterns::Pattern::new(kind, seed, params);
    move |c: u32, r: u32| {
        let p = Vec2::new(
            (c as f32 + 0.5) / width as f32,
            (r as f32 + 0.5) / height as f32,
        );
        pattern.sample(p)
    }
}

/// The bake of a material's normals: central differences, tiling, strength by depth (a
/// fraction of the width, as `relief bake --depth` reads it).
fn bake_options(recipe: &Recipe) -> BakeOptions {
    BakeOptions {
        strength: recipe.kind.depth() * recipe.width as f32,
        kernel: Kernel::Central,
        wrap: Wrap::Repeat,
        convention: recipe.convention,
        ..Default::default()
    }
}

/// An albedo texel as stored: sRGB, 8 bits.
#[inline]
fn albedo8(albedo: Vec3) -> [u8; 3] {
    [albedo.x, albedo.y, albedo.z].map(crate::color::linear_to_srgb8)
}

/// Bytes [`generate`] holds at `size`: RGBA8 albedo, RGBA16 height and RGBA8 normal maps,
/// and while it runs the full field of heights and the three normal planes baked from it.
pub fn generated_bytes(size: u32) -> u64 {
    let n = size.max(1) as u64 * size.max(1) as u64;
    n * (4 + 8 + 4) + n * 4 + n * 12
}

/// Generates `kind` at `size × size` texels (at least 1) from `seed`.
pub fn generate(kind: ProceduralKind, size: u32, seed: u64) -> ProceduralMaterial {
    generate_recipe(&Recipe::new(kind, size, seed))
}

/// Generates the material of `recipe`.
pub fn generate_recipe(recipe: &Recipe) -> ProceduralMaterial {
    let recipe = recipe.sized(recipe.width, recipe.height);
    let (kind, seed) = (recipe.kind, recipe.seed);
    let (width, height) = (recipe.width, recipe.height);
    let n = width as usize * height as usize;
    let sample = sampler(&recipe);
    let mut heights = vec![0.0f32; n];
    let mut albedo = vec![0u8; n * 4];
    heights
        .par_chunks_mut(width as usize)
        .zip(albedo.par_chunks_mut(width as usize * 4))
        .enumerate()
        .for_each(|(r, (hrow, arow))| {
            for (c, (h, a)) in hrow.iter_mut().zip(arow.chunks_exact_mut(4)).enumerate() {
                let s = sample(c as u32, r as u32);
                *h = s.height.clamp(0.0, 1.0);
                let [r, g, b] = albedo8(s.albedo);
                a.copy_from_slice(&[r, g, b, 255]);
            }
        });
    let field = HeightField {
        width,
        height,
        data: heights,
    };
    let opts = bake_options(&recipe);
    let normals = height_to_normal(&field, &opts);
    let size = if width == height {
        width.to_string()
    } else {
        format!("{width}x{height}")
    };
    let name = |map: &str| format!("{}-{size}-{seed}-{map}", kind.name());
    let albedo = Texture::from_texels(
        name("albedo"),
        width,
        height,
        Texels::Rgba8(albedo),
        ColorSpace::Srgb,
    )
    .expect("width × height RGBA");
    ProceduralMaterial {
        albedo,
        height: field.to_texture(name("height"), BitDepth::Sixteen),
        normal: normals.to_texture(name("normal"), recipe.bits),
        strength: opts.strength,
    }
}

impl ProceduralMaterial {
    /// Writes `NAME_albedo.png` (sRGB RGB8), `NAME_height.png` (grey 16-bit) and
    /// `NAME_normal.png` (RGB8) into `dir`, all or none of them; returns the paths.
    pub fn save(&self, dir: &Path, name: &str) -> Result<[PathBuf; 3], TextureError> {
        let path = |map: &str| dir.join(format!("{name}_{map}.png"));
        let paths = [path("albedo"), path("height"), path("normal")];
        let bytes = [
            self.albedo.encode_png(PngLayout::Rgb)?,
            self.height.encode_png(PngLayout::Grey)?,
            self.normal.encode_png(PngLayout::Rgb)?,
        ];
        // All three or none: a full disk on the third leaves the first two unwritten.
        crate::texture::write_all_or_none(&paths, &bytes)?;
        Ok(paths)
    }
}
