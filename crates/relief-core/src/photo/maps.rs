//! The maps derived from a photo, each a function of planes of `f32` texels: luminance,
//! band-pass height, horizon-based ambient occlusion, cavity, specular strength and gloss.
//! Sums run in a fixed order (no parallel reductions), so the maps are the same bit for bit
//! whatever the number of threads.

use glam::Vec2;
use rayon::prelude::*;

use super::PhotoOptions;
use super::blur::gaussian;
use crate::color::linear_to_srgb;
use crate::texture::Texture;

/// Perceptual luminance in [0, 1]: Rec. 709 weights on the linear colour, re-encoded as sRGB
/// so that equal steps look equal (as the eye, and an artist's grey conversion, see them).
pub fn luminance(photo: &Texture) -> Vec<f32> {
    let w = photo.width as usize;
    let mut out = vec![0.0; w * photo.height as usize];
    out.par_chunks_mut(w).enumerate().for_each(|(r, row)| {
        for (c, v) in row.iter_mut().enumerate() {
            let t = photo.texel_value(c as u32, r as u32);
            *v = linear_to_srgb(0.2126 * t.x + 0.7152 * t.y + 0.0722 * t.z).clamp(0.0, 1.0);
        }
    });
    out
}

/// The Gaussian widths (σ in texels) between the bands at `w × h`: 1, 4 and 16 texels at
/// 512 texels across (the longer side), in proportion at other sizes, at least half a texel.
pub fn band_sigmas(w: u32, h: u32) -> [f32; 3] {
    let s = w.max(h) as f32 / 512.0;
    [1.0, 4.0, 16.0].map(|k: f32| (k * s).max(0.5))
}

/// Mean and standard deviation, summed in order in `f64`.
pub(crate) fn mean_std(v: &[f32]) -> (f32, f32) {
    let n = v.len().max(1) as f64;
    let mean = v.iter().map(|&x| x as f64).sum::<f64>() / n;
    let var = v.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / n;
    (mean as f32, var.sqrt() as f32)
}

/// Heights in [0, 1] from luminance by frequency separation: with `G(σ)` the blurred
/// luminance `L`, the bands are fine `L − G(σ₁)`, medium `G(σ₁) − G(σ₂)` and coarse
/// `G(σ₂) − G(σ₃)` (σ from [`band_sigmas`]); what is left, `G(σ₃)`, is the photo's lighting
/// and is dropped. `H = Σ weightᵢ · bandᵢ` (negated by `invert`) is then centred and scaled
/// so that ±2 standard deviations span [0, 1] at contrast 1, and clamped.
pub fn band_pass_height(lum: &[f32], w: u32, h: u32, opts: &PhotoOptions) -> Vec<f32> {
    let (wu, hu) = (w as usize, h as usize);
    let [s1, s2, s3] = band_sigmas(w, h);
    let g1 = gaussian(lum, wu, hu, s1, opts.wrap);
    let g2 = gaussian(&g1, wu, hu, (s2 * s2 - s1 * s1).sqrt(), opts.wrap);
    let g3 = gaussian(&g2, wu, hu, (s3 * s3 - s2 * s2).sqrt(), opts.wrap);
    let [wf, wm, wc] = [opts.fine, opts.medium, opts.coarse];
    let sign = if opts.invert { -1.0 } else { 1.0 };
    let raw: Vec<f32> = (0..lum.len())
        .into_par_iter()
        .map(|i| sign * (wf * (lum[i] - g1[i]) + wm * (g1[i] - g2[i]) + wc * (g2[i] - g3[i])))
        .collect();
    let (mean, std) = mean_std(&raw);
    // A featureless photo has no relief: mid-grey, not noise scaled up.
    let scale = if std > 1e-6 {
        opts.contrast / (4.0 * std)
    } else {
        0.0
    };
    raw.par_iter()
        .map(|&v| (0.5 + (v - mean) * scale).clamp(0.0, 1.0))
        .collect()
}

/// The eight directions the horizon is searched along.
fn directions() -> [Vec2; 8] {
    std::array::from_fn(|k| {
        let a = k as f32 * std::f32::consts::FRAC_PI_4;
        Vec2::new(a.cos(), a.sin())
    })
}

/// Ambient occlusion in [0, 1] (1 = open sky) of a height field whose full range rises by
/// `depth · w` texels (the relief the normal map is baked with), smoothed at the fine band's
/// σ: along 8 directions, at radii 2, 4, 8, … texels up to `radius · w`, the highest horizon
/// angle θ is found; AO is `1 − strength · mean(sin θ)`. Flat ground sees the whole sky; a pit's centre less of it.
pub fn ambient_occlusion(height: &[f32], w: u32, h: u32, opts: &PhotoOptions) -> Vec<f32> {
    let (wi, hi) = (w as isize, h as isize);
    let scale = opts.depth * w as f32;
    let max_r = (opts.ao_radius * w as f32).max(1.0);
    // Occlusion is a matter of the surroundings, not of the grain under the texel: the
    // horizon is searched on heights smoothed as the fine band's σ, from 2 texels out (at 1,
    // every grain of a photo's height would shade its neighbour as a wall does).
    let smooth = gaussian(
        height,
        w as usize,
        h as usize,
        band_sigmas(w, h)[0],
        opts.wrap,
    );
    let height = &smooth[..];
    let mut radii = vec![];
    let mut r = 2.0f32.min(max_r);
    while r <= max_r {
        radii.push(r);
        r *= 2.0;
    }
    let dirs = directions();
    let wrap = opts.wrap;
    let fetch = |x: isize, y: isize| -> f32 {
        let (x, y) = (
            wrap.index(x as i64, wi as usize),
            wrap.index(y as i64, hi as usize),
        );
        height[y * wi as usize + x]
    };
    let mut out = vec![0.0; height.len()];
    out.par_chunks_mut(w as usize)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, o) in row.iter_mut().enumerate() {
                let h0 = height[y * w as usize + x];
                let mut occluded = 0.0;
                for d in &dirs {
                    let mut best = 0.0f32;
                    for &r in &radii {
                        let sx = x as isize + (d.x * r).round() as isize;
                        let sy = y as isize + (d.y * r).round() as isize;
                        best = best.max((fetch(sx, sy) - h0) * scale / r);
                    }
                    // sin(atan(t)) = t / sqrt(1 + t²)
                    occluded += best / (1.0 + best * best).sqrt();
                }
                *o = (1.0 - opts.ao_strength * occluded / dirs.len() as f32).clamp(0.0, 1.0);
            }
        });
    out
}

/// Cavity in [0, 1] (0 = flat or convex): how far a texel lies below the average of its
/// surroundings, `G(σ)·h − h` with `σ = cavity_radius · w` (the Laplacian of the height at that
/// scale, `σ²/2 · ∇²h`), as a slope of the relief (`depth · w` texels per unit) over σ, times
/// `cavity_gain`.
pub fn cavity(height: &[f32], w: u32, h: u32, opts: &PhotoOptions) -> Vec<f32> {
    let sigma = (opts.cavity_radius * w as f32).max(0.5);
    let blurred = gaussian(height, w as usize, h as usize, sigma, opts.wrap);
    let k = opts.cavity_gain * opts.depth * w as f32 / sigma;
    height
        .par_iter()
        .zip(&blurred)
        .map(|(&h, &b)| ((b - h) * k).clamp(0.0, 1.0))
        .collect()
}

/// Specular strength for Blinn-Phong: `specular · (0.5 + L) · (1 − cavity)`, clamped to
/// [0, 1]: bright, exposed texels shine more, crevices (dirt, shadowed pores) less.
pub fn specular(lum: &[f32], cavity: &[f32], opts: &PhotoOptions) -> Vec<f32> {
    lum.par_iter()
        .zip(cavity)
        .map(|(&l, &c)| (opts.specular * (0.5 + l) * (1.0 - c)).clamp(0.0, 1.0))
        .collect()
}

/// Gloss in [0, 1]: `gloss · (0.75 + 0.5 · height) · (1 − cavity)`, clamped: tops polished by
/// wear are glossier, cavities rough. A gloss `g` stands for the Blinn-Phong exponent
/// [`shininess`]`(g)`.
pub fn gloss(height: &[f32], cavity: &[f32], opts: &PhotoOptions) -> Vec<f32> {
    height
        .par_iter()
        .zip(cavity)
        .map(|(&h, &c)| (opts.gloss * (0.75 + 0.5 * h) * (1.0 - c)).clamp(0.0, 1.0))
        .collect()
}

/// The Blinn-Phong exponent a gloss value stands for: `2^(1 + 9g)`, 2 (matte) to 1024.
pub fn shininess(g: f32) -> f32 {
    (1.0 + 9.0 * g.clamp(0.0, 1.0)).exp2()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> PhotoOptions {
        PhotoOptions::default()
    }

    #[test]
    fn flat_height_sees_the_whole_sky_and_has_no_cavity() {
        let flat = vec![0.4; 32 * 24];
        let ao = ambient_occlusion(&flat, 32, 24, &opts());
        assert!(ao.iter().all(|&v| v == 1.0));
        let c = cavity(&flat, 32, 24, &opts());
        assert!(c.iter().all(|&v| v == 0.0));
    }

    #[test]
    fn a_pit_is_occluded_and_concave_at_its_centre() {
        let (w, h) = (64u32, 64u32);
        let pit: Vec<f32> = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32 - 32.0, (i / w) as f32 - 32.0);
                1.0 - (-(x * x + y * y) / 18.0).exp()
            })
            .collect();
        let o = PhotoOptions {
            depth: 0.05,
            ..opts()
        };
        let ao = ambient_occlusion(&pit, w, h, &o);
        let c = cavity(&pit, w, h, &o);
        let centre = (32 * w + 32) as usize;
        let far = (4 * w + 4) as usize;
        assert!(ao[centre] < 0.9, "{}", ao[centre]);
        assert!(ao[far] > 0.99, "{}", ao[far]);
        assert!(c[centre] > 0.1 && c[far] < 0.01, "{} {}", c[centre], c[far]);
        // Occlusion falls towards the bottom of the pit.
        let ring = (32 * w + 36) as usize;
        assert!(ao[centre] < ao[ring] && ao[ring] < ao[far]);
    }

    #[test]
    fn band_pass_keeps_detail_drops_lighting_and_inverts() {
        let (w, h) = (128u32, 128u32);
        // Fine stripes under a strong left-to-right lighting gradient.
        let lum: Vec<f32> = (0..w * h)
            .map(|i| {
                let x = (i % w) as f32;
                0.2 + 0.5 * x / w as f32 + 0.1 * (x * std::f32::consts::PI / 2.0).sin()
            })
            .collect();
        let o = PhotoOptions {
            wrap: crate::bake::Wrap::Clamp,
            ..opts()
        };
        let hgt = band_pass_height(&lum, w, h, &o);
        // The gradient is gone: the left and right quarters have the same mean height.
        let quarter = |a: u32, b: u32| {
            let v: Vec<f32> = (0..w * h)
                .filter(|i| (a..b).contains(&(i % w)))
                .map(|i| hgt[i as usize])
                .collect();
            mean_std(&v).0
        };
        assert!((quarter(16, 48) - quarter(80, 112)).abs() < 0.05);
        // The stripes remain: bright columns are high.
        let row = &hgt[64 * w as usize..65 * w as usize];
        assert!(row[61] > row[63] + 0.2, "{} {}", row[61], row[63]);
        let inv = band_pass_height(&lum, w, h, &PhotoOptions { invert: true, ..o });
        assert!(inv[64 * w as usize + 61] < inv[64 * w as usize + 63]);
        // No detail, no relief.
        let flat = band_pass_height(&vec![0.3; 64], 8, 8, &o);
        assert!(flat.iter().all(|&v| v == 0.5));
    }

    #[test]
    fn gloss_maps_to_the_documented_exponents() {
        assert_eq!(shininess(0.0), 2.0);
        assert_eq!(shininess(1.0), 1024.0);
        assert!((shininess(0.5) - 45.25).abs() < 0.1);
    }
}
