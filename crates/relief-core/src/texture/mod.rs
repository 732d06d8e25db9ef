//! Texture data as the CPU holds it, tagged with how its values are to be read.
//!
//! The colour space belongs to the data's role, not its file: albedo is sRGB-encoded colour,
//! while normal, height and depth maps are linear data and must never pass through an sRGB
//! decode (that would bend every normal and lift every height). [`TextureRole`] makes that
//! choice in one place.
//!
//! Texels keep the precision of their file ([`Texels`]): a 16-bit height map quantised to 8 bits
//! shows terraces under parallax mapping, and HDR/EXR data is not in [0, 1] at all.

pub mod bounds;
pub mod cone;
mod error;
mod format;
mod jpeg;
mod load;
mod mip;
pub mod opacity;
mod png;
mod png_read;
mod sampling;

use std::borrow::Cow;

use glam::Vec4;

use crate::color::srgb_to_linear;

pub(crate) use error::write_all_or_none;
pub use error::{ImageFault, TextureError};
pub use format::{Content, FormatError, OutputFormat, SUPPORTED_EXTENSIONS};
pub(crate) use load::{HeaderFault, check_header};
pub use load::{
    ImageHeader, MAX_DECODED_BYTES, MAX_DIMENSION, decode_file, decode_file_admitted, dimensions,
};
pub use mip::MipLevel;
pub use png::PngLayout;
pub(crate) use png::{PngRows, encode_png8, encode_png16, write_png};
pub(crate) use png_read::PngRowReader;
pub use sampling::{Magnification, Wrap};

/// How stored values map to shading values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// sRGB-encoded colour, decoded to linear when sampled (albedo).
    Srgb,
    /// Data used as stored (normals, heights, depths; also LearnOpenGL's albedo, which the
    /// tutorial loads without decoding).
    Linear,
}

crate::choice!(ColorSpace, "colour space", {
    Srgb => "srgb",
    Linear => "linear",
});

/// What a texture is used for; decides its colour space and how its mip levels are filtered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TextureRole {
    /// Colour: sRGB-encoded (floating-point files excepted, which hold linear values already).
    Albedo,
    /// Tangent-space normals: linear, mip levels the unnormalised average of the level above
    /// (their length is what specular anti-aliasing reads).
    Normal,
    /// Height or depth: linear, plain averages.
    Height,
    /// Any other data: linear, plain averages.
    Data,
}

impl TextureRole {
    /// The colour space a texture in this role is stored in: sRGB for albedo, linear for the rest.
    pub fn color_space(self) -> ColorSpace {
        match self {
            Self::Albedo => ColorSpace::Srgb,
            Self::Normal | Self::Height | Self::Data => ColorSpace::Linear,
        }
    }
}

/// Which image row lands at `v = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VOrigin {
    /// relief's convention and OpenGL's: `v = 0` is the bottom row of the image.
    Bottom,
    /// The file's first (top) row at `v = 0`, as LearnOpenGL's loader (no vertical flip) does.
    Top,
}

crate::choice!(VOrigin, "v origin", {
    Bottom => "bottom",
    Top => "top",
});

/// RGBA texel storage, four values per texel, rows top row first as in the file.
#[derive(Debug, Clone, PartialEq)]
pub enum Texels {
    /// 8-bit files (grey, grey+alpha, RGB and RGBA are all widened to RGBA).
    Rgba8(Vec<u8>),
    /// 16-bit files.
    Rgba16(Vec<u16>),
    /// HDR and EXR: linear values, not limited to [0, 1].
    RgbaF32(Vec<f32>),
}

impl Texels {
    /// The number of stored values (four per texel).
    pub fn len(&self) -> usize {
        match self {
            Self::Rgba8(v) => v.len(),
            Self::Rgba16(v) => v.len(),
            Self::RgbaF32(v) => v.len(),
        }
    }

    /// Whether there are no stored values at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Bits per channel as stored: 8, 16 or 32.
    pub fn bits(&self) -> u32 {
        match self {
            Self::Rgba8(_) => 8,
            Self::Rgba16(_) => 16,
            Self::RgbaF32(_) => 32,
        }
    }

    /// Texel `i` as stored, normalised to [0, 1] for integer data, without any colour decode.
    #[inline]
    pub fn raw(&self, i: usize) -> Vec4 {
        let j = i * 4;
        match self {
            Self::Rgba8(v) => {
                Vec4::new(
                    v[j] as f32,
                    v[j + 1] as f32,
                    v[j + 2] as f32,
                    v[j + 3] as f32,
                ) / 255.0
            }
            Self::Rgba16(v) => {
                Vec4::new(
                    v[j] as f32,
                    v[j + 1] as f32,
                    v[j + 2] as f32,
                    v[j + 3] as f32,
                ) / 65535.0
            }
            Self::RgbaF32(v) => Vec4::new(v[j], v[j + 1], v[j + 2], v[j + 3]),
        }
    }
}

/// An RGBA image tagged with its colour space and v origin.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// The name shown in messages: the file path for loaded textures.
    pub name: String,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// The RGBA values, row by row, four per texel.
    pub texels: Texels,
    /// How the stored values map to shading values.
    pub color_space: ColorSpace,
    /// Which image row lands at `v = 0`: the bottom (relief's convention) or, as LearnOpenGL's
    /// loader has it, the top.
    pub v_origin: VOrigin,
}

impl Texture {
    /// Checks that `texels` holds exactly `width × height` RGBA texels.
    pub fn from_texels(
        name: impl Into<String>,
        width: u32,
        height: u32,
        texels: Texels,
        color_space: ColorSpace,
    ) -> Result<Self, TextureError> {
        let name = name.into();
        if width == 0 || height == 0 {
            return Err(TextureError::Empty {
                name,
                width,
                height,
            });
        }
        let expected = width as usize * height as usize * 4;
        if texels.len() != expected {
            return Err(TextureError::Size {
                name,
                width,
                height,
                found: texels.len(),
                expected,
            });
        }
        Ok(Self {
            name,
            width,
            height,
            texels,
            color_space,
            v_origin: VOrigin::Bottom,
        })
    }

    /// An 8-bit texture from RGBA bytes, row by row; fails if the size is zero or the length does
    /// not match.
    pub fn from_rgba8(
        name: impl Into<String>,
        width: u32,
        height: u32,
        rgba8: Vec<u8>,
        color_space: ColorSpace,
    ) -> Result<Self, TextureError> {
        Self::from_texels(name, width, height, Texels::Rgba8(rgba8), color_space)
    }

    /// A 16-bit texture from RGBA values, row by row; fails if the size is zero or the length does
    /// not match.
    pub fn from_rgba16(
        name: impl Into<String>,
        width: u32,
        height: u32,
        rgba16: Vec<u16>,
        color_space: ColorSpace,
    ) -> Result<Self, TextureError> {
        Self::from_texels(name, width, height, Texels::Rgba16(rgba16), color_space)
    }

    /// A floating-point texture from RGBA values, row by row; fails if the size is zero or the
    /// length does not match.
    pub fn from_rgba_f32(
        name: impl Into<String>,
        width: u32,
        height: u32,
        rgba: Vec<f32>,
        color_space: ColorSpace,
    ) -> Result<Self, TextureError> {
        Self::from_texels(name, width, height, Texels::RgbaF32(rgba), color_space)
    }

    /// A 1×1 texture of one colour, given as stored bytes.
    pub fn solid(name: impl Into<String>, rgba: [u8; 4], color_space: ColorSpace) -> Self {
        Self {
            name: name.into(),
            width: 1,
            height: 1,
            texels: Texels::Rgba8(rgba.to_vec()),
            color_space,
            v_origin: VOrigin::Bottom,
        }
    }

    /// The same texture with row `v = 0` taken from `v_origin` instead of the bottom.
    pub fn with_v_origin(mut self, v_origin: VOrigin) -> Self {
        self.v_origin = v_origin;
        self
    }

    /// The stored RGBA8 bytes, for 8-bit textures only (the renderer's upload path for them).
    pub fn rgba8(&self) -> Option<&[u8]> {
        match &self.texels {
            Texels::Rgba8(v) => Some(v),
            _ => None,
        }
    }

    /// RGBA8 bytes whatever the storage: borrowed for 8-bit data, rounded otherwise.
    pub fn to_rgba8(&self) -> Cow<'_, [u8]> {
        match &self.texels {
            Texels::Rgba8(v) => Cow::Borrowed(v),
            Texels::Rgba16(v) => Cow::Owned(v.iter().map(|&c| u16_to_u8(c)).collect()),
            Texels::RgbaF32(v) => Cow::Owned(v.iter().map(|&c| unit_to_u8(c)).collect()),
        }
    }

    #[inline]
    fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// The stored value of texel `(x, y)` rounded to 8 bits, `y` counted from the top row.
    pub fn texel(&self, x: u32, y: u32) -> [u8; 4] {
        let j = self.index(x, y) * 4;
        match &self.texels {
            Texels::Rgba8(v) => [v[j], v[j + 1], v[j + 2], v[j + 3]],
            Texels::Rgba16(v) => [v[j], v[j + 1], v[j + 2], v[j + 3]].map(u16_to_u8),
            Texels::RgbaF32(v) => [v[j], v[j + 1], v[j + 2], v[j + 3]].map(unit_to_u8),
        }
    }

    /// Texel `(x, y)` as stored, normalised to [0, 1] at full precision, with no colour decode:
    /// what data maps (normals, heights) are read as.
    pub fn texel_raw(&self, x: u32, y: u32) -> Vec4 {
        self.texels.raw(self.index(x, y))
    }

    /// The value a shader would read for texel `(x, y)`: linear, in [0, 1] for integer data.
    pub fn texel_value(&self, x: u32, y: u32) -> Vec4 {
        let c = self.texel_raw(x, y);
        match self.color_space {
            ColorSpace::Srgb => Vec4::new(
                srgb_to_linear(c.x),
                srgb_to_linear(c.y),
                srgb_to_linear(c.z),
                c.w,
            ),
            ColorSpace::Linear => c,
        }
    }
}

#[inline]
/// A 16-bit channel rounded to 8 bits, as [`Texture::to_rgba8`] does.
pub fn u16_to_u8(c: u16) -> u8 {
    ((c as u32 * 255 + 32767) / 65535) as u8
}

#[inline]
/// A [0, 1] float channel rounded to 8 bits (clamped), as [`Texture::to_rgba8`] does.
pub fn unit_to_u8(c: f32) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_wrong_sizes_and_empty_images() {
        let e = Texture::from_rgba8("t", 2, 2, vec![0; 15], ColorSpace::Linear).unwrap_err();
        assert_eq!(
            e.to_string(),
            "texture t: 15 values for 2×2 RGBA, expected 16"
        );
        let e = Texture::from_rgba8("t", 0, 2, vec![], ColorSpace::Linear).unwrap_err();
        assert_eq!(e.to_string(), "texture t is empty (0×2)");
        let e = Texture::from_rgba16("t", 1, 1, vec![0; 3], ColorSpace::Linear).unwrap_err();
        assert_eq!(
            e.to_string(),
            "texture t: 3 values for 1×1 RGBA, expected 4"
        );
    }

    #[test]
    fn srgb_decodes_and_linear_does_not() {
        let s = Texture::solid("s", [188, 188, 188, 255], ColorSpace::Srgb);
        let l = Texture::solid("l", [188, 188, 188, 255], ColorSpace::Linear);
        assert!((s.texel_value(0, 0).x - 0.5).abs() < 0.003);
        assert!((l.texel_value(0, 0).x - 188.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn sixteen_bit_texels_keep_precision_and_round_to_eight() {
        let t =
            Texture::from_rgba16("t", 1, 1, vec![0, 257, 65535, 1000], ColorSpace::Linear).unwrap();
        assert_eq!(t.texel(0, 0), [0, 1, 255, 4]);
        assert_eq!(t.texel_raw(0, 0).w, 1000.0 / 65535.0);
        assert!(t.rgba8().is_none());
        assert_eq!(&*t.to_rgba8(), &[0, 1, 255, 4]);
    }

    #[test]
    fn roles_decide_colour_spaces() {
        assert_eq!(TextureRole::Albedo.color_space(), ColorSpace::Srgb);
        for role in [TextureRole::Normal, TextureRole::Height, TextureRole::Data] {
            assert_eq!(role.color_space(), ColorSpace::Linear);
        }
    }

    #[test]
    fn v_origin_decides_which_row_is_at_the_bottom() {
        // Row 0 (top of the file) black, row 1 white.
        let t = Texture::from_rgba8(
            "rows",
            1,
            2,
            vec![0, 0, 0, 255, 255, 255, 255, 255],
            ColorSpace::Linear,
        )
        .unwrap();
        let bottom = glam::Vec2::new(0.5, 0.25);
        assert_eq!(t.sample_bilinear(bottom).x, 1.0);
        assert_eq!(
            t.clone()
                .with_v_origin(VOrigin::Top)
                .sample_bilinear(bottom)
                .x,
            0.0
        );
    }
}
