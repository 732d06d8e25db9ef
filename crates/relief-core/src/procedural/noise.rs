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
    value_noise_with(p, periods, |x, y| hash2(x, y, seed, salt))
}

/// [`value_noise`] with the lattice's values from `at` (wrapped lattice coordinates): hashed
/// there, looked up by [`Lattice`]. One body, so both give the same bits.
#[inline]
fn value_noise_with(p: Vec2, periods: (u32, u32), at: impl Fn(i64, i64) -> f32) -> f32 {
    let (px, py) = (periods.0.max(1) as i64, periods.1.max(1) as i64);
    let (x, y) = (p.x * px as f32, p.y * py as f32);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (quintic(x - x0), quintic(y - y0));
    // The lattice cell and its right and lower neighbours, modulo the period.
    let (x0, x1) = wrapped_pair(x0 as i64, px);
    let (y0, y1) = wrapped_pair(y0 as i64, py);
    let top = at(x0, y0) + (at(x1, y0) - at(x0, y0)) * fx;
    let bottom = at(x0, y1) + (at(x1, y1) - at(x0, y1)) * fx;
    top + (bottom - top) * fy
}

/// One layer of [`value_noise`] with its lattice hashed once: a generator samples each layer
/// at every texel, four lattice values a sample, and a table lookup is a fraction of a hash.
#[derive(Debug, Clone)]
pub struct Lattice {
    periods: (u32, u32),
    values: Vec<f32>,
}

impl Lattice {
    /// The lattice of `value_noise(_, periods, seed, salt)`.
    pub fn new(periods: (u32, u32), seed: u64, salt: u64) -> Self {
        let periods = (periods.0.max(1), periods.1.max(1));
        let values = (0..periods.1 as i64)
            .flat_map(|y| (0..periods.0 as i64).map(move |x| hash2(x, y, seed, salt)))
            .collect();
        Self { periods, values }
    }

    /// `value_noise(p, periods, seed, salt)`, bit for bit.
    #[inline]
    pub fn at(&self, p: Vec2) -> f32 {
        let w = self.periods.0 as usize;
        value_noise_with(p, self.periods, |x, y| {
            self.values[y as usize * w + x as usize]
        })
    }
}

/// [`fbm`] with each octave's lattice hashed once ([`Lattice`]).
#[derive(Debug, Clone)]
pub struct Fbm {
    octaves: Vec<Lattice>,
}

impl Fbm {
    /// The layers of `fbm(_, base, octaves, seed, salt)`.
    pub fn new(base: u32, octaves: u32, seed: u64, salt: u64) -> Self {
        let mut period = base.max(1);
        let octaves = (0..octaves)
            .map(|o| {
                let layer = Lattice::new((period, period), seed, salt.wrapping_add(o as u64));
                period *= 2;
                layer
            })
            .collect();
        Self { octaves }
    }

    /// `fbm(p, base, octaves, seed, salt)`, bit for bit: the same sum in the same order.
    #[inline]
    pub fn at(&self, p: Vec2) -> f32 {
        let (mut sum, mut amp, mut total) = (0.0, 1.0, 0.0);
        for layer in &self.octaves {
            sum += amp * layer.at(p);
            total += amp;
            amp *= 0.5;
        }
        sum / total
    }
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
    voronoi_with(p, n, |wx, wy| site(wx, wy, n, jitter, seed))
}

/// Site of (wrapped) grid cell `(wx, wy)` of an `n × n` diagram.
#[inline]
fn site(wx: i64, wy: i64, n: i64, jitter: f32, seed: u64) -> Vec2 {
    let j = Vec2::new(hash2(wx, wy, seed, 11), hash2(wx, wy, seed, 12)) - 0.5;
    (Vec2::new(wx as f32, wy as f32) + 0.5 + j * jitter) * (1.0 / n as f32)
}

/// The sites of one [`voronoi`] diagram placed once: each sample visits 25 of them.
#[derive(Debug, Clone)]
pub struct VoronoiSites {
    n: i64,
    jitter: f32,
    seed: u64,
    /// Row by row; empty above [`VoronoiSites::MAX_TABLE`] cells a side, where sites are
    /// placed as they are visited instead.
    sites: Vec<Vec2>,
}

impl VoronoiSites {
    /// The most cells a side whose sites are tabled (the patterns' own limit on counts).
    pub const MAX_TABLE: u32 = 1024;

    /// The sites of `voronoi(_, cells, jitter, seed)`.
    pub fn new(cells: u32, jitter: f32, seed: u64) -> Self {
        let n = cells.max(1) as i64;
        let sites = if cells <= Self::MAX_TABLE {
            (0..n)
                .flat_map(|wy| (0..n).map(move |wx| site(wx, wy, n, jitter, seed)))
                .collect()
        } else {
            Vec::new()
        };
        Self {
            n,
            jitter,
            seed,
            sites,
        }
    }

    /// `voronoi(p, cells, jitter, seed)`, bit for bit.
    #[inline]
    pub fn at(&self, p: Vec2) -> VoronoiHit {
        let n = self.n;
        voronoi_with(p, n, |wx, wy| {
            self.sites
                .get((wy * n + wx) as usize)
                .copied()
                .unwrap_or_else(|| site(wx, wy, n, self.jitter, self.seed))
        })
    }
}

/// [`voronoi`] with each wrapped cell's site from `site_at`.
#[inline]
fn voronoi_with(p: Vec2, n: i64, site_at: impl Fn(i64, i64) -> Vec2) -> VoronoiHit {
    let site = |cx: i64, cy: i64| {
        let (wx, wy) = (wrap(cx, n), wrap(cy, n));
        (site_at(wx, wy), (wx, wy))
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

    /// The tables give the hashed functions' bits, over the square and past its edges (where
    /// the lattice wraps), for odd and even periods.
    #[test]
    fn tables_give_the_same_bits_as_hashing() {
        let points = (0..4000).map(|i| {
            let t = i as f32 * 0.618_034;
            Vec2::new(t.fract() * 1.5 - 0.25, (t * 0.377).fract() * 1.5 - 0.25)
        });
        let layers = [((5, 3), 1), ((160, 160), 40), ((4, 700), 90), ((1, 1), 7)];
        let lattices: Vec<_> = layers
            .iter()
            .map(|&(periods, salt)| (Lattice::new(periods, 9, salt), periods, salt))
            .collect();
        let fbms = [(24, 5, 30), (6, 3, 80), (1, 2, 3)]
            .map(|(b, o, salt)| (Fbm::new(b, o, 9, salt), b, o, salt));
        let sites =
            [(7, 0.85), (33, 0.85), (1, 0.5)].map(|(c, j)| (VoronoiSites::new(c, j, 9), c, j));
        for p in points {
            for (l, periods, salt) in &lattices {
                assert_eq!(
                    l.at(p).to_bits(),
                    value_noise(p, *periods, 9, *salt).to_bits(),
                    "{p}"
                );
            }
            for (f, b, o, salt) in &fbms {
                assert_eq!(f.at(p).to_bits(), fbm(p, *b, *o, 9, *salt).to_bits(), "{p}");
            }
            for (v, c, j) in &sites {
                let (a, b) = (v.at(p), voronoi(p, *c, *j, 9));
                assert_eq!(a.cell, b.cell);
                assert_eq!(
                    (a.f1.to_bits(), a.border.to_bits()),
                    (b.f1.to_bits(), b.border.to_bits())
                );
            }
        }
        // Past the tabled size sites are placed as visited, with the same answer.
        let wide = VoronoiSites::new(VoronoiSites::MAX_TABLE + 1, 0.85, 9);
        let p = Vec2::new(0.3, 0.7);
        let (a, b) = (wide.at(p), voronoi(p, VoronoiSites::MAX_TABLE + 1, 0.85, 9));
        assert_eq!((a.cell, a.f1.to_bits()), (b.cell, b.f1.to_bits()));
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
