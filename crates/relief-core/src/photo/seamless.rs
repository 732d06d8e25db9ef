//! Making a photo tile by offset-and-blend: near each edge, the photo is cross-faded into a
//! copy of itself shifted by half its size, whose own edges meet seamlessly (they were
//! neighbours in the middle of the photo). Horizontally first, then vertically on the result,
//! so both directions tile. The shifted copy's seam, in the middle, is where it is faded out.

use rayon::prelude::*;

/// The weight of the shifted copy at texel `i` of `n`: 1 on the edge texels, falling smoothly
/// to 0 at `border` texels from the edge.
fn fade(i: usize, n: usize, border: f32) -> f32 {
    let d = (i.min(n - 1 - i)) as f32;
    let t = (1.0 - d / border.max(1.0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// `rgba` (`w × h` texels of 4 channels) made to tile, blending over `border` (a fraction of
/// each side, below one half).
pub fn tile_blend(rgba: &[f32], w: usize, h: usize, border: f32) -> Vec<f32> {
    let bx = border * w as f32;
    let by = border * h as f32;
    let mut across = vec![0.0; rgba.len()];
    across
        .par_chunks_mut(w * 4)
        .enumerate()
        .for_each(|(y, row)| {
            for x in 0..w {
                let a = fade(x, w, bx);
                let xs = (x + w / 2) % w;
                for k in 0..4 {
                    let p = rgba[(y * w + x) * 4 + k];
                    let q = rgba[(y * w + xs) * 4 + k];
                    row[x * 4 + k] = p + (q - p) * a;
                }
            }
        });
    let mut out = vec![0.0; rgba.len()];
    out.par_chunks_mut(w * 4).enumerate().for_each(|(y, row)| {
        let a = fade(y, h, by);
        let ys = (y + h / 2) % h;
        for (i, o) in row.iter_mut().enumerate() {
            let p = across[y * w * 4 + i];
            let q = across[ys * w * 4 + i];
            *o = p + (q - p) * a;
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gradient_becomes_continuous_across_both_edges() {
        let (w, h) = (40, 30);
        let img: Vec<f32> = (0..w * h)
            .flat_map(|i| {
                let (x, y) = ((i % w) as f32 / w as f32, (i / w) as f32 / h as f32);
                [x, y, 0.5, 1.0]
            })
            .collect();
        let t = tile_blend(&img, w, h, 0.2);
        let px = |x: usize, y: usize, k: usize| t[(y * w + x) * 4 + k];
        // Across the wrap the step is no larger than a step inside (the input jumped by ~1).
        for y in 0..h {
            assert!((px(w - 1, y, 0) - px(0, y, 0)).abs() < 0.05, "row {y}");
        }
        for x in 0..w {
            assert!((px(x, h - 1, 1) - px(x, 0, 1)).abs() < 0.05, "column {x}");
        }
        // The middle is the photo's own.
        assert_eq!(
            px(w / 2 - 3, h / 2 + 2, 0),
            img[((h / 2 + 2) * w + w / 2 - 3) * 4]
        );
    }
}
