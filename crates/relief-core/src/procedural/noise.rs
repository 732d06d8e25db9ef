//! Small, seeded, periodic noise: every function here tiles over the unit square, which is what
//! makes the generated materials seamless. Lattice coordinates are reduced modulo the period
//! before hashing, so the cell right of the last one is the first.

use glam::Vec2;

/// SplitMix64's finaliser: a cheap hash whose every input bit affects every output bit.
#[inline]
pub fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A value in [0, 1) for lattice point `(x, y)` under `seed` and `salt` (one salt per use, so
/// different layers of one material are independent).
#[inline]
pub fn hash2(x: i64, y: i64, seed: u64, salt: u64) -> f32 {
    let h = mix(seed ^ mix(salt ^ mix((x as u64) ^ mix(y as u64 ^ 0x9e37_79b9_7f4a_7c15))));
    (h >> 40) as f32 / (1u64 << 24) as f32
}

#[inline]
fn quintic(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

/// Value noise in [0, 1] over `p` in the unit square, with `periods` lattice cells across
/// each axis (so it tiles with period 1).
pub fn value_noise(p: Vec2, periods: (u32, u32), seed: u64, salt: u64) -> f32 {
    let (px, py) = (periods.0.max(1) as i64, periods.1.max(1) as i64);
    let (x, y) = (p.x * px as f32, p.y * py as f32);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (quintic(x - x0), quintic(y - y0));
    // The lattice cell and its right and lower neighbours, modulo the period.
    let (x0, x1) = wrapped_pair(x0 as i64, px);
    let (y0, y1) = wrapped_pair(y0 as i64, py);
    let at = |x: i64, y: i64| hash2(x, y, seed, salt);
    let top = at(x0, y0) + (at(x1, y0) - at(x0, y0)) * fx;
    let bottom = at(x0, y1) + (at(x1, y1) - at(x0, y1)) * fx;
    top + (bottom - top) * fy
}

/// `i mod period` in `0..period`; lattice indices are at most a period outside it, which
/// needs no division (the generators' hot loops call this millions of times).
#[inline]
fn wrap(i: i64, period: i64) -> i64 {
    if (0..period).contains(&i) {
        i
    } else if (-period..0).contains(&i) {
        i + period
    } else if (period..2 * period).contains(&i) {
        i - period
    } else {
        i.rem_euclid(period)
    }
}

/// `(i mod period, (i + 1) mod period)`.
#[inline]
fn wrapped_pair(i: i64, period: i64) -> (i64, i64) {
    let i = wrap(i, period);
    (i, if i + 1 == period { 0 } else { i + 1 })
}

/// Fractal sum of `octaves` layers of value noise, each with twice the cells of the one
/// before and half the amplitude, normalised to [0, 1].
pub fn fbm(p: Vec2, base: u32, octaves: u32, seed: u64, salt: u64) -> f32 {
    let (mut sum, mut amp, mut total, mut period) = (0.0, 1.0, 0.0, base.max(1));
    for o in 0..octaves {
        sum += amp * value_noise(p, (period, period), seed, salt.wrapping_add(o as u64));
        total += amp;
        amp *= 0.5;
        period *= 2;
    }
    sum / total
}

/// The shortest vector from `a` to `b` on the unit torus.
#[inline]
pub fn wrap_delta(a: Vec2, b: Vec2) -> Vec2 {
    let d = b - a;
    d - d.round()
}

/// The nearest site of a periodic jittered-grid Voronoi diagram (`cells × cells` sites, one per
/// grid cell, jittered by up to `jitter` of a cell).
#[derive(Debug, Clone, Copy)]
pub struct VoronoiHit {
    /// Index of the nearest site's grid cell, for per-cell randomness.
    pub cell: (i64, i64),
    /// Distance to the nearest site, in uv units.
    pub f1: f32,
    /// Distance to the nearest cell border (the bisector with the next-nearest site).
    pub border: f32,
}

/// The nearest site to `p` (uv units, periodic over [0, 1]²) of the diagram with `cells × cells`
/// sites jittered by `jitter`, placed from `seed`.
pub fn voronoi(p: Vec2, cells: u32, jitter: f32, seed: u64) -> VoronoiHit {
    let n = cells.max(1) as i64;
    let size = 1.0 / n as f32;
    let site = |cx: i64, cy: i64| {
        let (wx, wy) = (wrap(cx, n), wrap(cy, n));
        let j = Vec2::new(hash2(wx, wy, seed, 11), hash2(wx, wy, seed, 12)) - 0.5;
        (
            (Vec2::new(wx as f32, wy as f32) + 0.5 + j * jitter) * size,
            (wx, wy),
        )
    };
    let (gx, gy) = (
        (p.x * n as f32).floor() as i64,
        (p.y * n as f32).floor() as i64,
    );
    let mut sites = [(Vec2::ZERO, (0, 0)); 25];
    let mut k = 0;
    for dy in -2..=2 {
        for dx in -2..=2 {
            let (s, id) = site(gx + dx, gy + dy);
            sites[k] = (wrap_delta(p, s), id);
            k += 1;
        }
    }
    let (mut best, mut best_d) = (0, f32::INFINITY);
    for (i, (d, _)) in sites.iter().enumerate() {
        let l = d.length_squared();
        if l < best_d {
            (best, best_d) = (i, l);
        }
    }
    let a = sites[best].0;
    let mut border = f32::INFINITY;
    for (i, (b, _)) in sites.iter().enumerate() {
        if i == best {
            continue;
        }
        let ab = *b - a;
        let len = ab.length();
        if len > 1e-6 {
            // Distance from p (the origin here) to the bisector of a and b.
            border = border.min((a + *b).dot(ab) * 0.5 / len);
        }
    }
    VoronoiHit {
        cell: sites[best].1,
        f1: best_d.sqrt(),
        border,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_tiles_and_stays_in_range() {
        for i in 0..50 {
            let y = i as f32 / 50.0;
            let a = value_noise(Vec2::new(0.0, y), (5, 3), 7, 1);
            let b = value_noise(Vec2::new(1.0, y), (5, 3), 7, 1);
            assert!((a - b).abs() < 1e-5);
            let f = fbm(Vec2::new(y, 0.3), 4, 5, 9, 2);
            assert!((0.0..=1.0).contains(&f));
        }
    }

    #[test]
    fn voronoi_border_distance_is_zero_between_cells_and_tiles() {
        let a = voronoi(Vec2::new(0.0, 0.37), 6, 0.8, 3);
        let b = voronoi(Vec2::new(1.0, 0.37), 6, 0.8, 3);
        assert_eq!(a.cell, b.cell);
        assert!((a.border - b.border).abs() < 1e-5);
        // Walking across the plane, the nearest cell changes only where the border is near 0.
        let mut last = voronoi(Vec2::new(0.0, 0.5), 6, 0.8, 3);
        for i in 1..2000 {
            let h = voronoi(Vec2::new(i as f32 / 2000.0, 0.5), 6, 0.8, 3);
            if h.cell != last.cell {
                assert!(
                    h.border < 2e-3 && last.border < 2e-3,
                    "{} {}",
                    h.border,
                    last.border
                );
            }
            last = h;
        }
    }
}
