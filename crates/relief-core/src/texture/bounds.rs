//! Maximum mipmaps (Tevs et al. 2008) of a height map's one channel: for cells of 2^L × 2^L
//! texels, the least and greatest value over the cell and its eight neighbours. A ray segment
//! that starts in a cell and moves less than a cell's width along each axis stays inside that
//! 3 × 3 block, so one fetch bounds every height it can meet: the accelerated march
//! ([`crate::shading::maxmip`]) skips the layers that lie above the bound without sampling them.
//!
//! Rows are in the order the GPU samples them (row 0 at v = 0), and cells wrap as the repeating
//! material sampler does. Level `L` has `max(1, w >> L) × max(1, h >> L)` cells (the GPU's mip
//! sizes, so the chain uploads as one texture's mips); where `w` is not a multiple of 2^L the
//! last cell of a row also takes the remainder, so cells are never narrower than 2^L. The chain
//! starts at L = 1: level 0 would only bound single texels, which the march samples anyway.
//! It is built in a few milliseconds per megatexel, so maps can change at run time.

use glam::Vec2;

use super::{Texels, Texture, VOrigin};

/// One level: cells of `2^(index + 1)` texels.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundsLevel {
    /// Cells across.
    pub width: u32,
    /// Cells down.
    pub height: u32,
    /// `[least, greatest]` raw channel value (0..1) over each cell and its neighbours, row-major.
    pub texels: Vec<[f32; 2]>,
}

/// The chain of [`BoundsLevel`]s of one channel of a texture.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightBounds {
    /// Width of the texture the bounds are of (level 0, in texels).
    pub width: u32,
    /// Height of that texture, in texels.
    pub height: u32,
    /// The channel holds 8-bit data: every bound is a multiple of 1/255 and fits 8 bits exactly.
    pub eight_bit: bool,
    /// `levels[j]` has cells of `2^(j + 1)` texels.
    pub levels: Vec<BoundsLevel>,
}

/// `[least, greatest]` of two ranges.
fn union(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0].min(b[0]), a[1].max(b[1])]
}

/// The children of cell `c` of a level `n` cells wide, in the level below, `below` cells wide:
/// `2c` and `2c + 1`, and for the last cell whatever remains.
fn children(c: u32, n: u32, below: u32) -> std::ops::Range<u32> {
    let end = if c + 1 == n { below } else { 2 * c + 2 };
    (2 * c).min(below - 1)..end.max(2 * c + 1).min(below)
}

/// Cell ranges of one level from the level below (`w × h` ranges).
fn halve(below: &[[f32; 2]], w: u32, h: u32) -> (Vec<[f32; 2]>, u32, u32) {
    let (nw, nh) = ((w >> 1).max(1), (h >> 1).max(1));
    let mut out = Vec::with_capacity((nw * nh) as usize);
    for cy in 0..nh {
        for cx in 0..nw {
            let mut r = [f32::INFINITY, f32::NEG_INFINITY];
            for y in children(cy, nh, h) {
                for x in children(cx, nw, w) {
                    r = union(r, below[(y * w + x) as usize]);
                }
            }
            out.push(r);
        }
    }
    (out, nw, nh)
}

/// Each cell widened by its eight neighbours, wrapping at the edges.
fn dilate(cells: &[[f32; 2]], w: u32, h: u32) -> Vec<[f32; 2]> {
    let at = |x: i64, y: i64| {
        let (x, y) = (x.rem_euclid(w as i64), y.rem_euclid(h as i64));
        cells[(y * w as i64 + x) as usize]
    };
    let mut out = Vec::with_capacity(cells.len());
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let mut r = at(x, y);
            for (dx, dy) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                r = union(r, at(x + dx, y + dy));
            }
            out.push(r);
        }
    }
    out
}

impl HeightBounds {
    /// The bounds of channel `channel` (0–3) of `tex`, as stored (no colour decode: heights are
    /// data).
    pub fn build(tex: &Texture, channel: usize) -> Self {
        let (w, h) = (tex.width, tex.height);
        let mut cells: Vec<[f32; 2]> = Vec::with_capacity((w * h) as usize);
        for gy in 0..h {
            let y = match tex.v_origin {
                VOrigin::Top => gy,
                VOrigin::Bottom => h - 1 - gy,
            };
            for x in 0..w {
                let v = tex.texel_raw(x, y)[channel];
                cells.push([v, v]);
            }
        }
        let (mut cw, mut ch) = (w, h);
        let mut levels = Vec::new();
        loop {
            let (next, nw, nh) = halve(&cells, cw, ch);
            levels.push(BoundsLevel {
                width: nw,
                height: nh,
                texels: dilate(&next, nw, nh),
            });
            (cells, cw, ch) = (next, nw, nh);
            // The GPU's mip chain of a (w/2 × h/2) texture ends at 1 × 1.
            if cw == 1 && ch == 1 {
                break;
            }
        }
        Self {
            width: w,
            height: h,
            eight_bit: matches!(tex.texels, Texels::Rgba8(_)),
            levels,
        }
    }

    /// Twin of the shader's `height_bound`: the `[least, greatest]` raw value over the cell of
    /// level `level` (cells of 2^level texels, `level` ≥ 1) under `uv` and its neighbours.
    pub fn at(&self, uv: Vec2, level: u32) -> [f32; 2] {
        let j = (level.max(1) as usize - 1).min(self.levels.len() - 1);
        let l = &self.levels[j];
        let cell = (1u32 << (j + 1)) as f32;
        let t = (uv - uv.floor()) * Vec2::new(self.width as f32, self.height as f32) / cell;
        let x = (t.x.floor() as u32).min(l.width - 1);
        let y = (t.y.floor() as u32).min(l.height - 1);
        l.texels[(y * l.width + x) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::ColorSpace;

    fn texture(w: u32, h: u32, f: impl Fn(u32, u32) -> u8) -> Texture {
        let mut bytes = Vec::new();
        for y in 0..h {
            for x in 0..w {
                bytes.extend([f(x, y), 0, 0, 255]);
            }
        }
        let mut t = Texture::from_rgba8("t", w, h, bytes, ColorSpace::Linear).unwrap();
        // Image rows are then the GPU's rows, so texels can be named by (x, y) below.
        t.v_origin = VOrigin::Top;
        t
    }

    /// Every level's bound holds every texel within a cell's width of any point of the cell,
    /// for power-of-two and odd sizes alike, and the chain ends at one cell.
    #[test]
    fn bounds_hold_every_texel_within_a_cell_of_the_point() {
        for (w, h) in [(16, 16), (13, 7), (1, 1), (5, 32)] {
            let tex = texture(w, h, |x, y| ((x * 37 + y * 91) % 251) as u8);
            let b = HeightBounds::build(&tex, 0);
            assert_eq!(b.levels.last().map(|l| (l.width, l.height)), Some((1, 1)));
            for level in 1..=b.levels.len() as u32 {
                let cell = (1 << level) as i64;
                for py in 0..h {
                    for px in 0..w {
                        let uv =
                            Vec2::new((px as f32 + 0.3) / w as f32, (py as f32 + 0.6) / h as f32);
                        let [lo, hi] = b.at(uv, level);
                        for dy in -cell..=cell {
                            for dx in -cell..=cell {
                                let x = (px as i64 + dx).rem_euclid(w as i64) as u32;
                                let y = (py as i64 + dy).rem_euclid(h as i64) as u32;
                                let v = tex.texel_raw(x, y).x;
                                assert!(
                                    lo <= v && v <= hi,
                                    "{w}x{h} level {level} at ({px},{py}): {v} outside [{lo}, {hi}]"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    /// The bounds are tight where the map is flat: a cell far from a raised square bounds only
    /// the floor, one next to it takes the square's height.
    #[test]
    fn bounds_are_tight_away_from_features() {
        let tex = texture(64, 64, |x, y| {
            if (28..36).contains(&x) && (8..16).contains(&y) {
                255
            } else {
                51
            }
        });
        let b = HeightBounds::build(&tex, 0);
        assert_eq!(b.at(Vec2::new(0.05, 0.05), 2), [0.2, 0.2]);
        assert_eq!(b.at(Vec2::new(25.5 / 64.0, 12.5 / 64.0), 2), [0.2, 1.0]);
        // Bottom-origin textures put image row h − 1 at v = 0: the square's bounds move to the
        // mirrored v.
        let mut flipped = tex.clone();
        flipped.v_origin = VOrigin::Bottom;
        let f = HeightBounds::build(&flipped, 0);
        assert_ne!(f.at(Vec2::new(0.45, 0.2), 2), b.at(Vec2::new(0.45, 0.2), 2));
        for (u, v) in [(0.45, 0.2), (0.45, 0.6), (0.1, 0.17)] {
            assert_eq!(
                f.at(Vec2::new(u, 1.0 - v), 2),
                b.at(Vec2::new(u, v), 2),
                "at ({u}, {v})"
            );
        }
    }
}
