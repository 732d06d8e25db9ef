//! Mip levels computed on the CPU, filtered according to what the texels mean.
//!
//! A GPU's own mip generation averages stored values: right for data, wrong for sRGB colour
//! (averaging encoded values darkens every edge between light and dark). Normals are averaged as
//! vectors in [−1, 1]³ and kept unnormalised: the average of unit vectors is shorter than one
//! the more they disagree, which is what specular anti-aliasing reads
//! ([`crate::shading::specular_aa`], where the choice is explained); the shader normalises
//! after the fetch, so the relief neither dims nor flattens.

use std::sync::OnceLock;

use glam::{Vec3, Vec4};
use rayon::prelude::*;

use super::{ColorSpace, Texels, Texture, TextureRole};
use crate::color::{linear_to_srgb, srgb_to_linear};

/// One level of a mip chain, in the storage format of the level above it.
#[derive(Debug, Clone, PartialEq)]
pub struct MipLevel {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// The level's RGBA values, row by row.
    pub texels: Texels,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Filter {
    /// Average the stored values.
    Plain,
    /// Decode RGB to linear, average, encode again; alpha is averaged as stored.
    Srgb,
    /// Decode RGB to vectors in [−1, 1]³, average, encode again unnormalised (no shorter
    /// than [`MIN_NORMAL_LENGTH`]).
    Normal,
}

/// The shortest averaged normal a level stores. Where a texel's normals cancel (opposite
/// slopes), the average's direction would be lost in 8-bit rounding: it is kept this long, along
/// its own direction, or straight out where it has none. Toksvig's exponent there is about
/// `s/(16 s)`, a fully spread lobe, as it should be.
pub const MIN_NORMAL_LENGTH: f32 = 1.0 / 16.0;

fn filter_for(color_space: ColorSpace, role: TextureRole) -> Filter {
    match (role, color_space) {
        (TextureRole::Normal, _) => Filter::Normal,
        (_, ColorSpace::Srgb) => Filter::Srgb,
        (_, ColorSpace::Linear) => Filter::Plain,
    }
}

impl Texture {
    /// Every mip level from the base (level 0, a copy of this texture) down to 1×1, each half
    /// the size of the one before (rounded down, at least 1). Odd sizes fold their last row or
    /// column into the box of the texel beside it, so every source texel is counted.
    ///
    /// `role` chooses the filter: normal maps average their vectors and keep the shortened
    /// average (its length measures the spread, see [`crate::shading::specular_aa`]), sRGB
    /// colour is averaged in linear space, anything else as stored.
    pub fn mip_chain(&self, role: TextureRole) -> Vec<MipLevel> {
        let mut levels = Vec::new();
        self.visit_mip_chain(role, |width, height, texels| {
            levels.push(MipLevel {
                width,
                height,
                texels: texels.clone(),
            })
        });
        levels
    }

    /// Calls `visit(width, height, texels)` with each level of [`Texture::mip_chain`] in turn,
    /// level 0 being this texture's own texels. Each level is computed from the one before and
    /// dropped after the next, so an uploader holds two levels at a time instead of the chain
    /// plus a copy of the base: for a 4096² RGBA8 texture, 85 MiB less at the peak.
    pub fn visit_mip_chain(&self, role: TextureRole, mut visit: impl FnMut(u32, u32, &Texels)) {
        let filter = filter_for(self.color_space, role);
        visit(self.width, self.height, &self.texels);
        let mut prev: Option<MipLevel> = None;
        loop {
            let (texels, w, h) = match &prev {
                Some(l) => (&l.texels, l.width, l.height),
                None => (&self.texels, self.width, self.height),
            };
            if w == 1 && h == 1 {
                return;
            }
            let next = half(texels, w, h, filter);
            visit(next.width, next.height, &next.texels);
            prev = Some(next);
        }
    }

    /// Halves the texture until neither side exceeds `max_dim`, for a device whose texture limit
    /// is smaller than the image; returns whether it had to. Filtered as [`Texture::mip_chain`].
    pub fn downsample_to_fit(&mut self, max_dim: u32, role: TextureRole) -> bool {
        let max_dim = max_dim.max(1);
        if self.width <= max_dim && self.height <= max_dim {
            return false;
        }
        let (w0, h0) = (self.width, self.height);
        let filter = filter_for(self.color_space, role);
        while self.width > max_dim || self.height > max_dim {
            let next = half(&self.texels, self.width, self.height, filter);
            (self.width, self.height, self.texels) = (next.width, next.height, next.texels);
        }
        log::warn!(
            "texture {} is {w0}×{h0}, more than the device's {max_dim}: downsampled to {}×{}",
            self.name,
            self.width,
            self.height
        );
        true
    }
}

fn half(texels: &Texels, w: u32, h: u32, filter: Filter) -> MipLevel {
    let (ow, oh) = ((w / 2).max(1), (h / 2).max(1));
    let texels = match texels {
        Texels::Rgba8(v) => Texels::Rgba8(downsample(v, w, h, ow, oh, filter)),
        Texels::Rgba16(v) => Texels::Rgba16(downsample(v, w, h, ow, oh, filter)),
        Texels::RgbaF32(v) => Texels::RgbaF32(downsample(v, w, h, ow, oh, filter)),
    };
    MipLevel {
        width: ow,
        height: oh,
        texels,
    }
}

/// A stored channel value.
trait Chan: Copy + Send + Sync + Default {
    fn to_unit(self) -> f32;
    fn from_unit(c: f32) -> Self;
    fn srgb_decode(self) -> f32 {
        srgb_to_linear(self.to_unit())
    }
}

impl Chan for u8 {
    #[inline]
    fn to_unit(self) -> f32 {
        self as f32 / 255.0
    }
    #[inline]
    fn from_unit(c: f32) -> Self {
        (c.clamp(0.0, 1.0) * 255.0).round() as u8
    }
    #[inline]
    fn srgb_decode(self) -> f32 {
        static LUT: OnceLock<[f32; 256]> = OnceLock::new();
        LUT.get_or_init(|| std::array::from_fn(|i| srgb_to_linear(i as f32 / 255.0)))[self as usize]
    }
}

impl Chan for u16 {
    #[inline]
    fn to_unit(self) -> f32 {
        self as f32 / 65535.0
    }
    #[inline]
    fn from_unit(c: f32) -> Self {
        (c.clamp(0.0, 1.0) * 65535.0).round() as u16
    }
}

impl Chan for f32 {
    #[inline]
    fn to_unit(self) -> f32 {
        self
    }
    #[inline]
    fn from_unit(c: f32) -> Self {
        c
    }
}

fn downsample<T: Chan>(src: &[T], w: u32, h: u32, ow: u32, oh: u32, filter: Filter) -> Vec<T> {
    let (w, h, ow, oh) = (w as usize, h as usize, ow as usize, oh as usize);
    let span = |o: usize, n: usize, on: usize| {
        let a = o * n / on;
        let b = ((o + 1) * n / on).max(a + 1);
        a..b
    };
    let mut out = vec![T::default(); ow * oh * 4];
    out.par_chunks_mut(ow * 4)
        .enumerate()
        .for_each(|(oy, row)| {
            let ys = span(oy, h, oh);
            for (ox, texel) in row.chunks_exact_mut(4).enumerate() {
                let xs = span(ox, w, ow);
                let mut sum = Vec4::ZERO;
                for y in ys.clone() {
                    for x in xs.clone() {
                        let j = (y * w + x) * 4;
                        let c = &src[j..j + 4];
                        sum += match filter {
                            Filter::Plain => Vec4::new(
                                c[0].to_unit(),
                                c[1].to_unit(),
                                c[2].to_unit(),
                                c[3].to_unit(),
                            ),
                            Filter::Srgb => Vec4::new(
                                c[0].srgb_decode(),
                                c[1].srgb_decode(),
                                c[2].srgb_decode(),
                                c[3].to_unit(),
                            ),
                            Filter::Normal => Vec4::new(
                                c[0].to_unit() * 2.0 - 1.0,
                                c[1].to_unit() * 2.0 - 1.0,
                                c[2].to_unit() * 2.0 - 1.0,
                                c[3].to_unit(),
                            ),
                        };
                    }
                }
                let avg = sum / (ys.len() * xs.len()) as f32;
                let stored = match filter {
                    Filter::Plain => avg,
                    Filter::Srgb => Vec4::new(
                        linear_to_srgb(avg.x),
                        linear_to_srgb(avg.y),
                        linear_to_srgb(avg.z),
                        avg.w,
                    ),
                    Filter::Normal => {
                        let v = avg.truncate();
                        let n = if v.length() >= MIN_NORMAL_LENGTH {
                            v
                        } else {
                            // Opposite normals cancel: the least wrong answer is a fully spread
                            // lobe around the average's direction, or around the flat normal.
                            v.try_normalize().unwrap_or(Vec3::Z) * MIN_NORMAL_LENGTH
                        };
                        (n * 0.5 + 0.5).extend(avg.w)
                    }
                };
                for (t, c) in texel.iter_mut().zip(stored.to_array()) {
                    *t = T::from_unit(c);
                }
            }
        });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker(a: [u8; 4], b: [u8; 4], space: ColorSpace) -> Texture {
        let mut v = Vec::new();
        for i in 0..4 {
            v.extend_from_slice(if i % 3 == 0 { &a } else { &b });
        }
        Texture::from_rgba8("c", 2, 2, v, space).unwrap()
    }

    #[test]
    fn srgb_colour_averages_in_linear_space_and_data_as_stored() {
        let t = checker([0, 0, 0, 255], [255, 255, 255, 255], ColorSpace::Srgb);
        let m = t.mip_chain(TextureRole::Albedo);
        assert_eq!(m.len(), 2);
        // Half black and half white is linear 0.5, which sRGB stores as 188, not 128.
        assert_eq!(m[1].texels, Texels::Rgba8(vec![188, 188, 188, 255]));
        let d = checker([0, 0, 0, 255], [255, 255, 255, 255], ColorSpace::Linear);
        assert_eq!(
            d.mip_chain(TextureRole::Data)[1].texels,
            Texels::Rgba8(vec![128, 128, 128, 255])
        );
    }

    #[test]
    fn chain_reaches_one_texel_and_counts_odd_edges() {
        let t = Texture::from_rgba16(
            "o",
            5,
            3,
            (0..60).map(|i| i as u16 * 1000).collect(),
            ColorSpace::Linear,
        )
        .unwrap();
        let m = t.mip_chain(TextureRole::Data);
        let sizes: Vec<_> = m.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, [(5, 3), (2, 1), (1, 1)]);
        // Red of texel i is 4000·i. Level 1 boxes: columns 0..2 (mean i 5.5) and 2..5 (mean i 8).
        let Texels::Rgba16(one) = &m[1].texels else {
            panic!("storage changed")
        };
        assert_eq!((one[0], one[4]), (22000, 32000));
        let Texels::Rgba16(last) = &m[2].texels else {
            panic!("storage changed")
        };
        assert_eq!(last[0], 27000);
    }

    #[test]
    fn downsample_to_fit_halves_until_it_fits() {
        let mut t = Texture::from_rgba8("big", 16, 4, vec![7; 256], ColorSpace::Linear).unwrap();
        assert!(!t.downsample_to_fit(16, TextureRole::Data));
        assert!(t.downsample_to_fit(5, TextureRole::Data));
        assert_eq!((t.width, t.height), (4, 1));
        assert_eq!(t.texel(3, 0), [7; 4]);
    }
}
