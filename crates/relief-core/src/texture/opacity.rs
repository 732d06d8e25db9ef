//! An opacity mask given as a map of its own (MTL's `map_d`) folded into an albedo map's alpha,
//! which is where the renderer reads opacity: one fetch serves colour and coverage.

use glam::Vec2;

use super::{ColorSpace, Texels, Texture, VOrigin};

/// Where a mask keeps its opacity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MaskChannel {
    /// One channel: 0–3 for R, G, B, A.
    Channel(usize),
    /// Rec. 709 luminance of R, G and B: a grey mask's one value, whichever channel.
    Luminance,
}

impl MaskChannel {
    /// The channel an opacity map is read from when its statement names none: its alpha when
    /// it has any below opaque (an albedo image with holes named as its own mask), else its
    /// luminance (a grey mask).
    pub fn guess(mask: &Texture) -> Self {
        let translucent =
            (0..mask.height).any(|y| (0..mask.width).any(|x| mask.texel_raw(x, y).w < 1.0));
        if translucent {
            Self::Channel(3)
        } else {
            Self::Luminance
        }
    }
}

/// `albedo` (white at the mask's size when there is none) with its alpha replaced by the
/// opacity of `mask` under each texel's centre. The two maps share the material's UVs, so
/// the mask is sampled bilinearly at the same UV whatever the two sizes.
pub fn with_opacity(albedo: Option<&Texture>, mask: &Texture, channel: MaskChannel) -> Texture {
    let white;
    let albedo = match albedo {
        Some(a) => a,
        None => {
            white = Texture::from_rgba8(
                format!("{} (opacity)", mask.name),
                mask.width,
                mask.height,
                vec![255; mask.width as usize * mask.height as usize * 4],
                ColorSpace::Srgb,
            )
            .expect("the mask's size is not empty")
            .with_v_origin(mask.v_origin);
            &white
        }
    };
    let (w, h) = (albedo.width, albedo.height);
    let opacity = |i: usize| {
        let (x, y) = ((i % w as usize) as f32, (i / w as usize) as f32);
        let down = (y + 0.5) / h as f32;
        let v = match albedo.v_origin {
            VOrigin::Bottom => 1.0 - down,
            VOrigin::Top => down,
        };
        let m = mask.sample_bilinear(Vec2::new((x + 0.5) / w as f32, v));
        let a = match channel {
            MaskChannel::Channel(c) => m[c.min(3)],
            MaskChannel::Luminance => 0.2126 * m.x + 0.7152 * m.y + 0.0722 * m.z,
        };
        a.clamp(0.0, 1.0)
    };
    let texels = match &albedo.texels {
        Texels::Rgba8(v) => {
            let mut v = v.clone();
            for (i, t) in v.chunks_exact_mut(4).enumerate() {
                t[3] = (opacity(i) * 255.0).round() as u8;
            }
            Texels::Rgba8(v)
        }
        Texels::Rgba16(v) => {
            let mut v = v.clone();
            for (i, t) in v.chunks_exact_mut(4).enumerate() {
                t[3] = (opacity(i) * 65535.0).round() as u16;
            }
            Texels::Rgba16(v)
        }
        Texels::RgbaF32(v) => {
            let mut v = v.clone();
            for (i, t) in v.chunks_exact_mut(4).enumerate() {
                t[3] = opacity(i);
            }
            Texels::RgbaF32(v)
        }
    };
    Texture {
        name: format!("{} with opacity from {}", albedo.name, mask.name),
        width: w,
        height: h,
        texels,
        color_space: albedo.color_space,
        v_origin: albedo.v_origin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(name: &str, w: u32, h: u32, f: impl Fn(u32, u32) -> u8) -> Texture {
        let mut rgba = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let g = f(x, y);
                rgba.extend([g, g, g, 255]);
            }
        }
        Texture::from_rgba8(name, w, h, rgba, ColorSpace::Linear).unwrap()
    }

    #[test]
    fn a_grey_mask_becomes_the_albedo_alpha_and_keeps_its_colour() {
        let albedo =
            Texture::from_rgba8("a", 2, 2, [10, 20, 30, 255].repeat(4), ColorSpace::Srgb).unwrap();
        // Left column clear, right column opaque.
        let mask = grey("m", 2, 2, |x, _| if x == 0 { 0 } else { 255 });
        assert_eq!(MaskChannel::guess(&mask), MaskChannel::Luminance);
        let out = with_opacity(Some(&albedo), &mask, MaskChannel::guess(&mask));
        assert_eq!(out.color_space, ColorSpace::Srgb);
        // Texel centres of a same-size mask fall on its texels: no blur.
        assert_eq!(out.texel(0, 0), [10, 20, 30, 0]);
        assert_eq!(out.texel(1, 1), [10, 20, 30, 255]);
    }

    #[test]
    fn a_mask_of_another_size_is_sampled_where_each_texel_lies() {
        // A 4×1 albedo over a 2×1 mask: texels 0 and 3 sit at the mask's texel centres'
        // quarter points, between them the halfway values.
        let albedo = grey("a", 4, 1, |_, _| 100);
        let mask = grey("m", 2, 1, |x, _| if x == 0 { 0 } else { 200 });
        let out = with_opacity(Some(&albedo), &mask, MaskChannel::Channel(0));
        let alpha: Vec<u8> = (0..4).map(|x| out.texel(x, 0)[3]).collect();
        // u = 0.125: wraps between texel 1 (200) and texel 0 (0), a quarter of the way: 50.
        assert_eq!(alpha, [50, 50, 150, 150]);
    }

    #[test]
    fn an_image_with_holes_is_read_by_its_alpha_and_no_albedo_means_white() {
        let mut rgba = [200, 100, 50, 255].repeat(2);
        rgba[7] = 0;
        let mask = Texture::from_rgba8("leaf", 2, 1, rgba, ColorSpace::Srgb).unwrap();
        assert_eq!(MaskChannel::guess(&mask), MaskChannel::Channel(3));
        let out = with_opacity(None, &mask, MaskChannel::guess(&mask));
        assert_eq!(out.texel(0, 0), [255, 255, 255, 255]);
        assert_eq!(out.texel(1, 0), [255, 255, 255, 0]);
        assert_eq!((out.width, out.height), (2, 1));
    }
}
