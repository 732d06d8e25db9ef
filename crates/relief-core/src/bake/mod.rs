//! Baking between height maps and tangent-space normal maps.
//!
//! # Frames and units
//! A [`HeightField`] holds `h(x, y)`, nominally in [0, 1], one value per texel, rows stored top
//! row first as in image files. Its axes are the texture's: `x` to the right (+u) and `y` **up**
//! in the image (+v), so `y` grows towards row 0. Derivatives are taken in height units per
//! texel, which makes a bake depend on resolution: the same relief at twice the size needs twice
//! the strength for the same normals.
//!
//! With strength `s`, the OpenGL-convention normal is
//!
//! ```text
//! n = normalize(−s·∂h/∂x, −s·∂h/∂y, 1)
//! ```
//!
//! and a DirectX map stores the same vector with `y` negated. See [`Kernel`] for the derivative
//! estimates, and [`normal_to_height`] for the way back.

mod bands;
mod formats;
mod integrate;
pub mod io;
mod kernel;
mod samples;
mod tilt;

use glam::Vec3;
use rayon::prelude::*;

pub use crate::choice::ParseNameError;
use crate::material::{Channel, HeightKind, NormalConvention};
use crate::shading::height_value;
use crate::texture::{ColorSpace, Texels, Texture, TextureError};

pub(crate) use bands::{BAND_ROWS, BandBaker, band_bytes};
pub use formats::bake_to;
pub use integrate::{IntegrateOptions, IntegratedHeight, normal_to_height};
pub use kernel::{height_to_normal, height_to_normal_into};
pub use tilt::{TiltHistogram, TiltStats, tilt_stats};

/// A scalar field of heights, one `f32` per texel, row 0 at the top of the image.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightField {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// The heights, row by row.
    pub data: Vec<f32>,
}

impl HeightField {
    /// A field from row-by-row heights; fails if the size is zero or the length is not width ×
    /// height.
    pub fn new(width: u32, height: u32, data: Vec<f32>) -> Result<Self, TextureError> {
        let expected = width as usize * height as usize;
        if width == 0 || height == 0 {
            return Err(TextureError::Empty {
                name: "height field".into(),
                width,
                height,
            });
        }
        if data.len() != expected {
            return Err(TextureError::Size {
                name: "height field".into(),
                width,
                height,
                found: data.len(),
                expected,
            });
        }
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// Evaluates `f(column, row)` at every texel, rows in parallel.
    pub fn from_fn(width: u32, height: u32, f: impl Fn(u32, u32) -> f32 + Sync) -> Self {
        let mut data = vec![0.0; width as usize * height as usize];
        data.par_chunks_mut(width.max(1) as usize)
            .enumerate()
            .for_each(|(r, row)| {
                for (c, v) in row.iter_mut().enumerate() {
                    *v = f(c as u32, r as u32);
                }
            });
        Self {
            width,
            height,
            data,
        }
    }

    /// Heights as a shader reads them from `texture` (see [`height_value`]): grey files, whose
    /// texels load as `(l, l, l, a)`, and RGB files read from red give the same field.
    pub fn from_texture(texture: &Texture, kind: HeightKind, channel: Channel) -> Self {
        let (w, h) = (texture.width, texture.height);
        let mut data = vec![0.0; w as usize * h as usize];
        data.par_chunks_mut(w as usize)
            .enumerate()
            .for_each(|(r, row)| {
                for (c, v) in row.iter_mut().enumerate() {
                    *v = height_value(texture.texel_value(c as u32, r as u32), kind, channel);
                }
            });
        Self {
            width: w,
            height: h,
            data,
        }
    }

    /// The height at column `x`, row `y` (row 0 at the top); both must be in range.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> f32 {
        self.data[y as usize * self.width as usize + x as usize]
    }

    /// Smallest and largest value.
    pub fn range(&self) -> (f32, f32) {
        self.data
            .par_iter()
            .fold(
                || (f32::INFINITY, f32::NEG_INFINITY),
                |(lo, hi), &v| (lo.min(v), hi.max(v)),
            )
            .reduce(
                || (f32::INFINITY, f32::NEG_INFINITY),
                |a, b| (a.0.min(b.0), a.1.max(b.1)),
            )
    }

    /// A grey, linear texture of the heights clamped to [0, 1].
    pub fn to_texture(&self, name: impl Into<String>, bits: BitDepth) -> Texture {
        let texels = match bits {
            BitDepth::Eight => Texels::Rgba8(
                self.data
                    .iter()
                    .flat_map(|&v| {
                        let q = quantize8(v);
                        [q, q, q, 255]
                    })
                    .collect(),
            ),
            BitDepth::Sixteen => Texels::Rgba16(
                self.data
                    .iter()
                    .flat_map(|&v| {
                        let q = quantize16(v);
                        [q, q, q, 65535]
                    })
                    .collect(),
            ),
        };
        Texture::from_texels(name, self.width, self.height, texels, ColorSpace::Linear)
            .expect("a height field is never empty and has one value per texel")
    }
}

/// Unit normals as a map stores them (a DirectX field's `y` is already negated), one plane per
/// component, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalField {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// X components, row by row.
    pub x: Vec<f32>,
    /// Y components, row by row.
    pub y: Vec<f32>,
    /// Z components, row by row.
    pub z: Vec<f32>,
}

impl NormalField {
    /// The vector at column `x`, row `y` (row 0 at the top); both must be in range.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Vec3 {
        let i = y as usize * self.width as usize + x as usize;
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// The stored vectors of a normal map, `rgb · 2 − 1`, without renormalising (so that
    /// quantisation and non-unit maps stay visible to whoever asks).
    pub fn from_texture(texture: &Texture) -> Self {
        let n = texture.width as usize * texture.height as usize;
        let (mut x, mut y, mut z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        x.par_iter_mut()
            .zip(&mut y)
            .zip(&mut z)
            .enumerate()
            .for_each(|(i, ((x, y), z))| {
                let t = texture.texels.raw(i) * 2.0 - 1.0;
                (*x, *y, *z) = (t.x, t.y, t.z);
            });
        Self {
            width: texture.width,
            height: texture.height,
            x,
            y,
            z,
        }
    }

    /// Interleaved RGB samples of the encoded normals (`n · 0.5 + 0.5`), rows in parallel.
    pub fn encode_rgb8(&self) -> Vec<u8> {
        self.encode_rgb(quantize8)
    }

    /// Interleaved 16-bit RGB samples of the encoded normals, like [`NormalField::encode_rgb8`]
    /// with finer steps.
    pub fn encode_rgb16(&self) -> Vec<u16> {
        self.encode_rgb(quantize16)
    }

    fn encode_rgb<T: Copy + Default + Send>(&self, q: impl Fn(f32) -> T + Sync) -> Vec<T> {
        let w = self.width as usize;
        let mut out = vec![T::default(); w * self.height as usize * 3];
        out.par_chunks_mut(w * 3).enumerate().for_each(|(r, row)| {
            let base = r * w;
            for (c, px) in row.chunks_exact_mut(3).enumerate() {
                let i = base + c;
                px[0] = q(self.x[i] * 0.5 + 0.5);
                px[1] = q(self.y[i] * 0.5 + 0.5);
                px[2] = q(self.z[i] * 0.5 + 0.5);
            }
        });
        out
    }

    /// A linear RGBA texture of the encoded normals.
    pub fn to_texture(&self, name: impl Into<String>, bits: BitDepth) -> Texture {
        let widen = |rgb: &[u8]| -> Vec<u8> {
            rgb.chunks_exact(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect()
        };
        let texels = match bits {
            BitDepth::Eight => Texels::Rgba8(widen(&self.encode_rgb8())),
            BitDepth::Sixteen => Texels::Rgba16(
                self.encode_rgb16()
                    .chunks_exact(3)
                    .flat_map(|p| [p[0], p[1], p[2], 65535])
                    .collect(),
            ),
        };
        Texture::from_texels(name, self.width, self.height, texels, ColorSpace::Linear)
            .expect("a normal field has one vector per texel")
    }
}

#[inline]
pub(crate) fn quantize8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

#[inline]
pub(crate) fn quantize16(v: f32) -> u16 {
    (v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16
}

/// Bits per channel of a written map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum BitDepth {
    /// 8 bits: the common format, enough for most normal maps.
    #[default]
    Eight,
    /// 16 bits: avoids banding on gentle slopes.
    Sixteen,
}

/// How `∂h/∂x` and `∂h/∂y` are estimated from the 3×3 neighbourhood, all scaled so that a
/// linear ramp rising by `k` per texel gives exactly `k`. Writing rows as up (`y + 1`, the row
/// above in the image), middle and down:
///
/// ```text
/// ∂h/∂x = a·(up[x+1] − up[x−1]) + b·(mid[x+1] − mid[x−1]) + a·(down[x+1] − down[x−1])
/// ∂h/∂y = a·(up[x−1] − down[x−1]) + b·(up[x] − down[x]) + a·(up[x+1] − down[x+1])
/// ```
///
/// with `(a, b)` = `(0, 1/2)` central, `(1/8, 2/8)` Sobel, `(3/32, 10/32)` Scharr. The wider
/// kernels smooth across the edge direction, which hides noise and JPEG blocks; central keeps
/// one-texel detail, and [`normal_to_height`] undoes it exactly (for periods of four texels
/// and more).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Kernel {
    /// Central differences: sharpest, and inverted exactly by [`normal_to_height`].
    #[default]
    Central,
    /// Sobel: smooths across the edge direction, hiding noise and JPEG blocks.
    Sobel,
    /// Scharr: smooths like Sobel with better rotational symmetry.
    Scharr,
}

impl Kernel {
    pub(crate) fn weights(self) -> (f32, f32) {
        match self {
            Self::Central => (0.0, 0.5),
            Self::Sobel => (1.0 / 8.0, 2.0 / 8.0),
            Self::Scharr => (3.0 / 32.0, 10.0 / 32.0),
        }
    }
}

crate::choice!(Kernel, "kernel", {
    Central => "central",
    Sobel => "sobel",
    Scharr => "scharr",
});

pub use crate::texture::Wrap;

/// Parses `opengl`/`gl` and `directx`/`dx`.
pub fn parse_convention(s: &str) -> Result<NormalConvention, ParseNameError> {
    s.parse()
}

/// Everything a height-to-normal bake depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakeOptions {
    /// `s` in `normalize(−s·∂h/∂x, −s·∂h/∂y, 1)`, with derivatives per texel.
    pub strength: f32,
    /// How the derivatives are estimated.
    pub kernel: Kernel,
    /// What lies beyond the image's edges.
    pub wrap: Wrap,
    /// Which way the written green channel points.
    pub convention: NormalConvention,
    /// Treat the input as depth (`1 − h`): white is low.
    pub invert: bool,
}

impl Default for BakeOptions {
    fn default() -> Self {
        Self {
            strength: 1.0,
            kernel: Kernel::Central,
            wrap: Wrap::Repeat,
            convention: NormalConvention::OpenGl,
            invert: false,
        }
    }
}
