//! Separable Gaussian blur of one `f32` plane, tiling, mirrored or clamped at the edges: an exact kernel
//! for small widths (where three boxes would be a poor Gaussian), three box passes for large
//! ones (whose cost does not grow with the width). Rows are blurred in parallel but each in a
//! fixed order, so the result does not depend on the number of threads.

use rayon::prelude::*;

use crate::bake::Wrap;

/// Above this σ (texels) three box passes replace the exact kernel.
const EXACT_SIGMA: f32 = 3.0;

/// `src` (`w × h`, row by row) blurred with a Gaussian of standard deviation `sigma` texels.
pub(crate) fn gaussian(src: &[f32], w: usize, h: usize, sigma: f32, wrap: Wrap) -> Vec<f32> {
    if sigma <= 0.0 || src.is_empty() {
        return src.to_vec();
    }
    let rows = blur_rows(src, w, sigma, wrap);
    let t = transpose(&rows, w, h);
    let cols = blur_rows(&t, h, sigma, wrap);
    transpose(&cols, h, w)
}

fn transpose(src: &[f32], w: usize, h: usize) -> Vec<f32> {
    let mut out = vec![0.0; src.len()];
    out.par_chunks_mut(h).enumerate().for_each(|(c, col)| {
        for (r, v) in col.iter_mut().enumerate() {
            *v = src[r * w + c];
        }
    });
    out
}

/// The index `i` (possibly outside `0..n`) stands for.
#[inline]
fn at(i: isize, n: usize, wrap: Wrap) -> usize {
    wrap.index(i as i64, n)
}

fn blur_rows(src: &[f32], w: usize, sigma: f32, wrap: Wrap) -> Vec<f32> {
    let mut out = vec![0.0; src.len()];
    if sigma <= EXACT_SIGMA {
        let r = (3.0 * sigma).ceil() as isize;
        let weights: Vec<f32> = (-r..=r)
            .map(|k| (-(k * k) as f32 / (2.0 * sigma * sigma)).exp())
            .collect();
        let total: f32 = weights.iter().sum();
        out.par_chunks_mut(w)
            .zip(src.par_chunks(w))
            .for_each(|(o, row)| {
                for (x, v) in o.iter_mut().enumerate() {
                    let mut s = 0.0;
                    for (k, wt) in (-r..=r).zip(&weights) {
                        s += wt * row[at(x as isize + k, w, wrap)];
                    }
                    *v = s / total;
                }
            });
        return out;
    }
    let radii = box_radii(sigma);
    out.par_chunks_mut(w)
        .zip(src.par_chunks(w))
        .for_each(|(o, row)| {
            let mut a = row.to_vec();
            let mut b = vec![0.0; w];
            for &r in &radii {
                box_row(&a, &mut b, r, wrap);
                std::mem::swap(&mut a, &mut b);
            }
            o.copy_from_slice(&a);
        });
    out
}

/// Radii of three boxes whose succession has variance `sigma²` (as near as odd widths allow).
fn box_radii(sigma: f32) -> [isize; 3] {
    let n = 3.0f32;
    let ideal = (12.0 * sigma * sigma / n + 1.0).sqrt();
    let mut lower = ideal.floor() as isize;
    if lower % 2 == 0 {
        lower -= 1;
    }
    let upper = lower + 2;
    let l = lower as f32;
    let m = ((12.0 * sigma * sigma - n * l * l - 4.0 * n * l - 3.0 * n) / (-4.0 * l - 4.0)).round()
        as isize;
    std::array::from_fn(|i| {
        let width = if (i as isize) < m { lower } else { upper };
        (width - 1) / 2
    })
}

/// One box of radius `r` along a row, with a running sum (in `f64`, so that its drift along a
/// 16384-texel row stays far below a 16-bit step).
fn box_row(src: &[f32], out: &mut [f32], r: isize, wrap: Wrap) {
    let n = src.len();
    let width = (2 * r + 1) as f64;
    let mut sum: f64 = (-r..=r).map(|k| src[at(k, n, wrap)] as f64).sum();
    for (x, o) in out.iter_mut().enumerate() {
        *o = (sum / width) as f32;
        let x = x as isize;
        sum += src[at(x + r + 1, n, wrap)] as f64 - src[at(x - r, n, wrap)] as f64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_keeps_constants_and_the_mean_and_spreads_an_impulse() {
        let (w, h) = (40, 30);
        for sigma in [0.7, 2.5, 6.0] {
            let flat = gaussian(&vec![0.25; w * h], w, h, sigma, Wrap::Repeat);
            assert!(flat.iter().all(|v| (v - 0.25).abs() < 1e-5), "σ {sigma}");
            let mut dot = vec![0.0; w * h];
            dot[15 * w + 20] = 1.0;
            let b = gaussian(&dot, w, h, sigma, Wrap::Repeat);
            let total: f32 = b.iter().sum();
            assert!((total - 1.0).abs() < 1e-4, "σ {sigma}: {total}");
            // Spread as a Gaussian of that σ: the variance along x is σ² (boxes within 10%).
            let var: f32 = (0..w * h)
                .map(|i| b[i] * ((i % w) as f32 - 20.0).powi(2))
                .sum();
            assert!(
                (var / (sigma * sigma) - 1.0).abs() < 0.12,
                "σ {sigma}: {var}"
            );
        }
    }

    /// A mirrored image is the repeating tiling of itself reflected into a field twice as wide
    /// and high: blurred mirrored, it is that field's repeating blur, to the bit.
    #[test]
    fn mirrored_blur_is_the_blur_of_the_reflected_tiling() {
        let (w, h) = (13, 9);
        let src: Vec<f32> = (0..w * h)
            .map(|i| ((i * 7919) % 101) as f32 / 100.0)
            .collect();
        let reflect = |i: usize, n: usize| if i < n { i } else { 2 * n - 1 - i };
        let field: Vec<f32> = (0..4 * w * h)
            .map(|i| src[reflect(i / (2 * w), h) * w + reflect(i % (2 * w), w)])
            .collect();
        for sigma in [0.7, 2.5, 6.0] {
            let mirrored = gaussian(&src, w, h, sigma, Wrap::Mirror);
            let tiled = gaussian(&field, 2 * w, 2 * h, sigma, Wrap::Repeat);
            for y in 0..h {
                for x in 0..w {
                    let (a, b) = (mirrored[y * w + x], tiled[y * 2 * w + x]);
                    assert_eq!(a.to_bits(), b.to_bits(), "σ {sigma} ({x}, {y}): {a} {b}");
                }
            }
            assert_ne!(
                mirrored,
                gaussian(&src, w, h, sigma, Wrap::Clamp),
                "σ {sigma}"
            );
        }
    }
}
