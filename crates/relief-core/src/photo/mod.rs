//! A whole Blinn-Phong material from one albedo photo, as Materialize and AwesomeBump make
//! one: heights by frequency separation of the photo's luminance, normals baked from them (the
//! [`crate::bake`] kernel), ambient occlusion and cavity from the heights, specular-strength
//! and gloss maps for Blinn-Phong, optionally a tile-blended albedo, and a scene-file material
//! referencing them all.
//!
//! Every step is a pure function of the photo and the [`PhotoOptions`], with sums in a fixed
//! order, so the same photo gives the same files byte for byte.

mod blur;
pub mod maps;
mod seamless;
mod toml_out;

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::bake::{
    BakeOptions, BitDepth, HeightField, Kernel, NormalField, Wrap, height_to_normal,
};
use crate::material::NormalConvention;
use crate::texture::{ColorSpace, PngLayout, Texels, Texture, TextureError};

pub use maps::shininess;

/// Everything a photo material depends on besides the photo. The defaults were chosen by
/// looking at the results on photographed bricks, wood and stone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhotoOptions {
    /// Weight of the fine band (pores, grain: detail of about 1 texel at 512 across).
    pub fine: f32,
    /// Weight of the medium band (detail of 1 to 4 texels at 512 across).
    pub medium: f32,
    /// Weight of the coarse band (shapes of 4 to 16 texels at 512 across: bricks, planks).
    pub coarse: f32,
    /// Dark is high instead of bright is high.
    pub invert: bool,
    /// Spread of the heights: 1 maps ±2 standard deviations onto [0, 1].
    pub contrast: f32,
    /// Relief depth as a fraction of the width, as `relief bake --depth` (and the material's
    /// parallax height scale).
    pub depth: f32,
    /// Which way the normal map's green channel points.
    pub convention: NormalConvention,
    /// Bits per channel of the normal map.
    pub bits: BitDepth,
    /// Whether the photo tiles (its edges meet), is reflected at its edges, or neither.
    pub wrap: Wrap,
    /// Largest distance the occlusion looks for a horizon, as a fraction of the width.
    pub ao_radius: f32,
    /// How dark occlusion gets: 0 none, 1 full.
    pub ao_strength: f32,
    /// Scale of the cavity measure, as a fraction of the width.
    pub cavity_radius: f32,
    /// Multiplies the cavity.
    pub cavity_gain: f32,
    /// Specular strength of an exposed mid-grey texel (see [`maps::specular`]).
    pub specular: f32,
    /// Gloss of an exposed texel at mid height (see [`maps::gloss`]).
    pub gloss: f32,
    /// Tile-blend the albedo over this fraction of each side (below 0.5), if set.
    pub seamless: Option<f32>,
}

impl Default for PhotoOptions {
    fn default() -> Self {
        Self {
            fine: 0.3,
            medium: 0.7,
            coarse: 1.0,
            invert: false,
            contrast: 1.0,
            depth: 0.02,
            convention: NormalConvention::OpenGl,
            bits: BitDepth::Eight,
            wrap: Wrap::Repeat,
            ao_radius: 0.02,
            ao_strength: 1.0,
            cavity_radius: 0.004,
            cavity_gain: 1.0,
            specular: 0.3,
            gloss: 0.4,
            seamless: None,
        }
    }
}

/// An option out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--{name} {value} must be within {range}")]
pub struct OptionError {
    /// The option's command-line name.
    pub name: &'static str,
    /// The value given.
    pub value: f32,
    /// What it may be.
    pub range: &'static str,
}

impl PhotoOptions {
    /// Refuses values outside what the maps can use (and every non-finite one).
    pub fn check(&self) -> Result<(), OptionError> {
        let within = |name, value: f32, lo: f32, hi: f32, range| {
            if value.is_finite() && (lo..=hi).contains(&value) {
                Ok(())
            } else {
                Err(OptionError { name, value, range })
            }
        };
        within("fine", self.fine, -10.0, 10.0, "-10 to 10")?;
        within("medium", self.medium, -10.0, 10.0, "-10 to 10")?;
        within("coarse", self.coarse, -10.0, 10.0, "-10 to 10")?;
        within("contrast", self.contrast, 0.0, 10.0, "0 to 10")?;
        within("depth", self.depth, 0.0, 1.0, "0 to 1")?;
        within("ao-radius", self.ao_radius, 0.0, 0.5, "0 to 0.5")?;
        within("ao-strength", self.ao_strength, 0.0, 1.0, "0 to 1")?;
        within("cavity-radius", self.cavity_radius, 0.0, 0.5, "0 to 0.5")?;
        within("cavity-gain", self.cavity_gain, 0.0, 100.0, "0 to 100")?;
        within("specular", self.specular, 0.0, 1.0, "0 to 1")?;
        within("gloss", self.gloss, 0.0, 1.0, "0 to 1")?;
        if let Some(b) = self.seamless {
            within("seamless", b, 0.001, 0.49, "0.001 to 0.49")?;
        }
        Ok(())
    }
}

/// The maps made from one photo, all the photo's size.
#[derive(Debug, Clone)]
pub struct PhotoMaterial {
    /// The albedo: the photo itself, or tile-blended.
    pub albedo: Texture,
    /// Perceptual luminance of the albedo.
    pub luminance: Vec<f32>,
    /// Heights in [0, 1].
    pub height: HeightField,
    /// Normals baked from `height` at the options' depth.
    pub normal: NormalField,
    /// Ambient occlusion, 1 = unoccluded.
    pub ao: Vec<f32>,
    /// Cavity, 0 = flat or convex.
    pub cavity: Vec<f32>,
    /// Blinn-Phong specular strength.
    pub specular: Vec<f32>,
    /// Gloss, the exponent being [`shininess`] of it.
    pub gloss: Vec<f32>,
    /// The options it was made with.
    pub options: PhotoOptions,
}

/// Bytes [`from_photo`] holds for a `w × h` photo besides the photo: about twenty `f32`
/// planes at the peak (blurs, bands, maps and the three normal planes) and the albedo.
pub fn photo_bytes(w: u32, h: u32) -> u64 {
    w as u64 * h as u64 * (20 * 4 + 16)
}

/// Makes every map from `photo` (any texel format; colour read as sRGB unless the texture
/// says linear).
pub fn from_photo(photo: &Texture, options: &PhotoOptions) -> PhotoMaterial {
    let (w, h) = (photo.width, photo.height);
    let albedo = match options.seamless {
        Some(border) => {
            let raw: Vec<f32> = (0..w as usize * h as usize)
                .flat_map(|i| photo.texels.raw(i).to_array())
                .collect();
            let blended = seamless::tile_blend(&raw, w as usize, h as usize, border);
            let bytes = blended
                .par_iter()
                .map(|&v| crate::bake::quantize8(v))
                .collect();
            Texture::from_texels(
                format!("{}-seamless", photo.name),
                w,
                h,
                Texels::Rgba8(bytes),
                photo.color_space,
            )
            .expect("same size as the photo")
        }
        None => photo.clone(),
    };
    let luminance = maps::luminance(&albedo);
    let data = maps::band_pass_height(&luminance, w, h, options);
    let height = HeightField {
        width: w,
        height: h,
        data,
    };
    let normal = height_to_normal(
        &height,
        &BakeOptions {
            strength: options.depth * w as f32,
            kernel: Kernel::Central,
            wrap: options.wrap,
            convention: options.convention,
            invert: false,
        },
    );
    let ao = maps::ambient_occlusion(&height.data, w, h, options);
    let cavity = maps::cavity(&height.data, w, h, options);
    let specular = maps::specular(&luminance, &cavity, options);
    let gloss = maps::gloss(&height.data, &cavity, options);
    PhotoMaterial {
        albedo,
        luminance,
        height,
        normal,
        ao,
        cavity,
        specular,
        gloss,
        options: *options,
    }
}

/// The maps a photo material writes, in order, by the suffix of their file names.
pub const MAP_NAMES: [&str; 7] = [
    "albedo", "height", "normal", "ao", "cavity", "specular", "gloss",
];

/// Where [`PhotoMaterial::save`] writes: `DIR/STEM_MAP.png` for each of [`MAP_NAMES`], then
/// `DIR/STEM.toml`.
pub fn output_paths(dir: &Path, stem: &str) -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = MAP_NAMES
        .iter()
        .map(|m| dir.join(format!("{stem}_{m}.png")))
        .collect();
    paths.push(dir.join(format!("{stem}.toml")));
    paths
}

/// A grey linear 8-bit texture of a plane of values in [0, 1].
fn grey8(name: String, w: u32, h: u32, v: &[f32]) -> Texture {
    let texels = v
        .iter()
        .flat_map(|&x| {
            let q = crate::bake::quantize8(x);
            [q, q, q, 255]
        })
        .collect();
    Texture::from_texels(name, w, h, Texels::Rgba8(texels), ColorSpace::Linear)
        .expect("one value per texel")
}

impl PhotoMaterial {
    /// The maps as textures, in the order of [`MAP_NAMES`]: the height 16-bit, the normal at
    /// the options' bits, the rest 8-bit grey.
    pub fn textures(&self, stem: &str) -> Vec<Texture> {
        let (w, h) = (self.height.width, self.height.height);
        let name = |m: &str| format!("{stem}_{m}");
        vec![
            self.albedo.clone(),
            self.height.to_texture(name("height"), BitDepth::Sixteen),
            self.normal.to_texture(name("normal"), self.options.bits),
            grey8(name("ao"), w, h, &self.ao),
            grey8(name("cavity"), w, h, &self.cavity),
            grey8(name("specular"), w, h, &self.specular),
            grey8(name("gloss"), w, h, &self.gloss),
        ]
    }

    /// Mean specular strength and the shininess of the mean gloss: the scalars the scene
    /// file's material takes (it has no specular or gloss map slot).
    pub fn scalars(&self) -> (f32, f32) {
        (
            maps::mean_std(&self.specular).0,
            shininess(maps::mean_std(&self.gloss).0),
        )
    }

    /// Writes every map and the material file (see [`output_paths`]) into `dir`, all or none;
    /// `source` names the photo in the file's comment. Returns the paths.
    pub fn save(&self, dir: &Path, stem: &str, source: &str) -> Result<Vec<PathBuf>, TextureError> {
        let paths = output_paths(dir, stem);
        let mut bytes = Vec::with_capacity(paths.len());
        for (i, t) in self.textures(stem).iter().enumerate() {
            let layout = if i == 0 || i == 2 {
                PngLayout::Rgb
            } else {
                PngLayout::Grey
            };
            bytes.push(t.encode_png(layout)?);
        }
        bytes.push(toml_out::material_file(self, stem, source).into_bytes());
        crate::texture::write_all_or_none(&paths, &bytes)?;
        Ok(paths)
    }
}
