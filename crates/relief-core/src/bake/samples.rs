//! Reading a decoded image's texels in place, at its own channels and precision, as
//! [`crate::texture::Texture`] would give them after widening to RGBA: a bake of a large map
//! then never holds an RGBA copy or a float copy of the whole image.

use image::{DynamicImage, GenericImageView};

/// A decoded image's samples, with how many there are per texel.
pub(crate) enum Samples<'a> {
    U8(&'a [u8], usize),
    U16(&'a [u16], usize),
    F32(&'a [f32], usize),
    /// A layout `image` may add one day: read through its generic (8-bit) accessor.
    Other(&'a DynamicImage),
}

impl<'a> Samples<'a> {
    pub(crate) fn of(img: &'a DynamicImage) -> Self {
        match img {
            DynamicImage::ImageLuma8(b) => Self::U8(b.as_raw(), 1),
            DynamicImage::ImageLumaA8(b) => Self::U8(b.as_raw(), 2),
            DynamicImage::ImageRgb8(b) => Self::U8(b.as_raw(), 3),
            DynamicImage::ImageRgba8(b) => Self::U8(b.as_raw(), 4),
            DynamicImage::ImageLuma16(b) => Self::U16(b.as_raw(), 1),
            DynamicImage::ImageLumaA16(b) => Self::U16(b.as_raw(), 2),
            DynamicImage::ImageRgb16(b) => Self::U16(b.as_raw(), 3),
            DynamicImage::ImageRgba16(b) => Self::U16(b.as_raw(), 4),
            DynamicImage::ImageRgb32F(b) => Self::F32(b.as_raw(), 3),
            DynamicImage::ImageRgba32F(b) => Self::F32(b.as_raw(), 4),
            other => Self::Other(other),
        }
    }

    /// Red, green and blue of texel `(row, column)` of a `width`-wide image, normalised to
    /// [0, 1] for integer data (grey read as `(l, l, l)`), exactly as `Texels::raw` reads the
    /// widened texture.
    #[inline]
    pub(crate) fn rgb(&self, width: usize, r: usize, c: usize) -> [f32; 3] {
        #[inline(always)]
        fn pick<T: Copy>(v: &[T], channels: usize, i: usize, f: impl Fn(T) -> f32) -> [f32; 3] {
            let t = &v[i * channels..];
            if channels < 3 {
                let l = f(t[0]);
                [l, l, l]
            } else {
                [f(t[0]), f(t[1]), f(t[2])]
            }
        }
        let i = r * width + c;
        match *self {
            Self::U8(v, ch) => pick(v, ch, i, |s| s as f32 / 255.0),
            Self::U16(v, ch) => pick(v, ch, i, |s| s as f32 / 65535.0),
            Self::F32(v, ch) => pick(v, ch, i, |s| s),
            Self::Other(img) => {
                let p = img.get_pixel(c as u32, r as u32).0;
                [p[0], p[1], p[2]].map(|s| s as f32 / 255.0)
            }
        }
    }

    /// Red of every texel of row `r`: the height a shader reads from a height map.
    pub(crate) fn red_row(&self, width: usize, r: usize, out: &mut [f32]) {
        match *self {
            Self::U8(v, ch) => {
                let row = &v[r * width * ch..][..width * ch];
                for (o, t) in out.iter_mut().zip(row.chunks_exact(ch)) {
                    *o = t[0] as f32 / 255.0;
                }
            }
            Self::U16(v, ch) => {
                let row = &v[r * width * ch..][..width * ch];
                for (o, t) in out.iter_mut().zip(row.chunks_exact(ch)) {
                    *o = t[0] as f32 / 65535.0;
                }
            }
            _ => {
                for (c, o) in out.iter_mut().enumerate() {
                    *o = self.rgb(width, r, c)[0];
                }
            }
        }
    }
}
