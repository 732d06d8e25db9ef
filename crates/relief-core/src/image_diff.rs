//! Comparing two renders: NVIDIA's FLIP metric plus plain per-channel statistics, the measure
//! golden-image tests and `relief diff` decide by.
//!
//! FLIP models what a viewer notices at a given viewing distance (0 = indistinguishable,
//! 1 = maximal), so a threshold on it tolerates the last-bit differences between GPUs and
//! drivers while still catching a wrong highlight; the channel statistics say how large and
//! how widespread the raw differences are.
//!
//! ```
//! use relief_core::image::{Rgba, RgbaImage};
//! use relief_core::image_diff::diff;
//!
//! let golden = RgbaImage::from_pixel(32, 32, Rgba([200, 120, 40, 255]));
//! let mut render = golden.clone();
//! render.put_pixel(3, 4, Rgba([214, 120, 40, 255]));
//! let d = diff(&golden, &render).unwrap();
//! assert_eq!((d.max_channel, d.differing_pixels), (14, 1));
//! assert!(d.mean_flip < 0.01, "one pixel off by 14/255 is not a visible change");
//! ```

use image::{Rgba, RgbaImage};
use thiserror::Error;

/// Why two images cannot be compared.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum DiffError {
    /// FLIP and the channel statistics compare pixel for pixel: the sizes must agree.
    #[error("the images differ in size: {}×{} and {}×{}", .reference.0, .reference.1, .test.0, .test.1)]
    SizeMismatch {
        /// Width and height of the reference.
        reference: (u32, u32),
        /// Width and height of the image compared with it.
        test: (u32, u32),
    },
}

/// What differs between a reference image and a test image.
#[derive(Debug, Clone)]
pub struct ImageDiff {
    /// Mean of the per-pixel FLIP error: the figure a golden-image limit is usually set on.
    pub mean_flip: f32,
    /// Largest per-pixel FLIP error: the most visible single spot.
    pub max_flip: f32,
    /// Largest absolute difference of any channel (R, G, B or A) of any pixel, out of 255.
    pub max_channel: u8,
    /// Pixels where any channel differs at all.
    pub differing_pixels: u64,
    /// Width × height.
    pub pixels: u64,
    /// The per-pixel FLIP error, row-major, for the heat map.
    pub flip_map: Vec<f32>,
    /// Width and height of both images.
    pub size: (u32, u32),
}

impl ImageDiff {
    /// Share of the pixels that differ, in percent.
    pub fn differing_percent(&self) -> f64 {
        if self.pixels == 0 {
            return 0.0;
        }
        self.differing_pixels as f64 * 100.0 / self.pixels as f64
    }

    /// The FLIP error map in the magma colour map (near-black `(0, 0, 4)` = no visible
    /// difference, through purple and orange to pale yellow = maximal), the way FLIP's own
    /// tool shows it.
    pub fn heat_map(&self) -> RgbaImage {
        let lut = magma();
        let (w, h) = self.size;
        RgbaImage::from_fn(w, h, |x, y| {
            let e = self.flip_map[(y * w + x) as usize];
            let i = (e.clamp(0.0, 1.0) * 255.0).round() as usize;
            let [r, g, b] = lut[i];
            Rgba([r, g, b, 255])
        })
    }
}

/// Compares `test` with `reference`: FLIP over the RGB channels (both read as sRGB, at FLIP's
/// default viewing distance of 67 pixels per degree), channel statistics over RGBA.
pub fn diff(reference: &RgbaImage, test: &RgbaImage) -> Result<ImageDiff, DiffError> {
    if reference.dimensions() != test.dimensions() {
        return Err(DiffError::SizeMismatch {
            reference: reference.dimensions(),
            test: test.dimensions(),
        });
    }
    let (mut max_channel, mut differing_pixels) = (0u8, 0u64);
    for (p, q) in reference.pixels().zip(test.pixels()) {
        let worst = (0..4).map(|i| p[i].abs_diff(q[i])).max().unwrap_or(0);
        max_channel = max_channel.max(worst);
        differing_pixels += u64::from(worst > 0);
    }
    let (flip_map, mean_flip, max_flip) = flip(reference, test);
    Ok(ImageDiff {
        mean_flip,
        max_flip,
        max_channel,
        differing_pixels,
        pixels: u64::from(reference.width()) * u64::from(reference.height()),
        flip_map,
        size: reference.dimensions(),
    })
}

/// Mean FLIP error of `test` against `reference` (0 = identical). Panics unless both are the
/// same size; [`diff`] checks that and says more.
pub fn mean_flip(reference: &RgbaImage, test: &RgbaImage) -> f32 {
    flip(reference, test).1
}

/// `img` shrunk by `factor` on each side, each pixel the mean of its `factor × factor` box:
/// averaged as light (decoded from sRGB and encoded again) when `srgb`, as stored otherwise,
/// so a supersampled render keeps the brightness a larger sensor would have seen. Sides must be
/// multiples of `factor`; a remainder is dropped.
pub fn downsample(img: &RgbaImage, factor: u32, srgb: bool) -> RgbaImage {
    use crate::color::{linear_to_srgb, srgb_to_linear};
    let f = factor.max(1);
    let decode = |v: u8| {
        let x = f32::from(v) / 255.0;
        if srgb { srgb_to_linear(x) } else { x }
    };
    let encode = |x: f32| {
        let x = if srgb { linear_to_srgb(x) } else { x };
        (x.clamp(0.0, 1.0) * 255.0).round() as u8
    };
    RgbaImage::from_fn(img.width() / f, img.height() / f, |x, y| {
        let mut sum = [0f32; 4];
        for dy in 0..f {
            for dx in 0..f {
                let p = img.get_pixel(x * f + dx, y * f + dy);
                for c in 0..3 {
                    sum[c] += decode(p[c]);
                }
                sum[3] += f32::from(p[3]) / 255.0;
            }
        }
        let n = (f * f) as f32;
        Rgba([
            encode(sum[0] / n),
            encode(sum[1] / n),
            encode(sum[2] / n),
            (sum[3] / n * 255.0).round() as u8,
        ])
    })
}

/// The FLIP error map, its mean and its maximum.
fn flip(reference: &RgbaImage, test: &RgbaImage) -> (Vec<f32>, f32, f32) {
    let rgb = |img: &RgbaImage| {
        let data: Vec<u8> = img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
        nv_flip::FlipImageRgb8::with_data(img.width(), img.height(), &data)
    };
    let map = nv_flip::flip(
        rgb(reference),
        rgb(test),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let values = map.to_vec();
    // The pool's maximum is its histogram's, which reads a tiny positive value for a map of
    // zeros; the map itself is exact.
    let max = values.iter().copied().fold(0f32, f32::max);
    let mean = nv_flip::FlipPool::from_image(&map).mean();
    (values, mean, max)
}

/// FLIP's magma colour map as 256 RGB entries.
fn magma() -> Vec<[u8; 3]> {
    let lut = nv_flip::magma_lut().to_vec();
    lut.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_no_difference() {
        let img = RgbaImage::from_fn(16, 8, |x, y| Rgba([x as u8 * 9, y as u8 * 20, 7, 255]));
        let d = diff(&img, &img).unwrap();
        assert_eq!((d.mean_flip, d.max_flip, d.max_channel), (0.0, 0.0, 0));
        assert_eq!((d.differing_pixels, d.pixels), (0, 128));
        assert_eq!(
            d.heat_map().get_pixel(3, 3),
            &Rgba([0, 0, 4, 255]),
            "magma's zero"
        );
    }

    #[test]
    fn a_visible_change_is_counted_and_shows_in_the_heat_map() {
        let a = RgbaImage::from_pixel(32, 32, Rgba([40, 40, 40, 255]));
        let mut b = a.clone();
        for y in 8..16 {
            for x in 8..16 {
                b.put_pixel(x, y, Rgba([240, 240, 240, 255]));
            }
        }
        let d = diff(&a, &b).unwrap();
        assert_eq!((d.max_channel, d.differing_pixels), (200, 64));
        assert!((d.differing_percent() - 6.25).abs() < 1e-9);
        assert!(d.max_flip > 0.5 && d.mean_flip > 0.01, "{d:?}");
        let heat = d.heat_map();
        let hot = heat.get_pixel(12, 12);
        let cold = heat.get_pixel(28, 28);
        assert!(hot[0] > cold[0] + 100, "{hot:?} vs {cold:?}");
    }

    #[test]
    fn alpha_counts_in_the_channel_statistics() {
        let a = RgbaImage::from_pixel(4, 4, Rgba([1, 2, 3, 255]));
        let mut b = a.clone();
        b.put_pixel(0, 0, Rgba([1, 2, 3, 0]));
        let d = diff(&a, &b).unwrap();
        assert_eq!((d.max_channel, d.differing_pixels), (255, 1));
    }

    #[test]
    fn downsampling_averages_light_not_encoded_values() {
        let mut img = RgbaImage::from_pixel(4, 2, Rgba([0, 0, 0, 255]));
        for y in 0..2 {
            img.put_pixel(0, y, Rgba([255, 255, 255, 255]));
            img.put_pixel(2, y, Rgba([255, 255, 255, 255]));
        }
        let srgb = downsample(&img, 2, true);
        assert_eq!(srgb.dimensions(), (2, 1));
        // Half white, half black is linear 0.5: sRGB 188, not 128.
        assert_eq!(srgb.get_pixel(0, 0), &Rgba([188, 188, 188, 255]));
        assert_eq!(
            downsample(&img, 2, false).get_pixel(1, 0),
            &Rgba([128, 128, 128, 255])
        );
    }

    #[test]
    fn sizes_must_match() {
        let a = RgbaImage::new(4, 4);
        let b = RgbaImage::new(4, 5);
        let e = diff(&a, &b).unwrap_err();
        assert_eq!(e.to_string(), "the images differ in size: 4×4 and 4×5");
    }
}
