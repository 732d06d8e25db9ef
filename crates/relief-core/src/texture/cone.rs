//! Cone maps (Dummer 2006, "Cone Step Mapping"): for every texel of a depth field, the widest
//! upright cone with its apex on the surface there that no part of the surface enters. A ray
//! inside that cone can move to the cone's side in one step without crossing the surface, so
//! the cone march ([`crate::shading::cone`]) crosses empty space in a few fetches, the fewer
//! the more directly the surface is seen.
//!
//! The cone is conservative, not relaxed (Policarpo & Oliveira 2007): a relaxed cone lets the
//! ray enter the surface once and needs a binary search after, and is baked by casting rays
//! from every texel to every other; the conservative one never passes the surface, so the march
//! needs no search, and it is exact in a fraction of a second per megatexel (a branch and
//! bound over a minimum-depth pyramid instead of all pairs of texels).
//!
//! A cone's ratio is horizontal UV per unit of depth (depth 1 being the map's full range), so
//! it does not depend on the material's height scale. Each mip level gets the cones of its own
//! (averaged) depths, which is the field the march samples there. The ratio is stored as
//! `sqrt(ratio / CONE_MAX)`, rounded down (so a stored cone is never wider than the true one):
//! the square root gives narrow cones, where the march is slow, most of the 8 bits.

use rayon::prelude::*;

use super::{Texels, Texture, TextureRole};

/// The widest cone stored, in UV per unit of depth. A ray's horizontal slope is
/// `height_scale · |V.xy| / V.z`; a cone this wide against a slope of 0.1 (scale 0.1 at 45°)
/// already takes 0.9 of the gap to the surface in one step.
pub const CONE_MAX: f32 = 1.0;

/// Steps of the stored (square-rooted) cone in the formats that are not 8-bit: 1/1024 is exact
/// in a 16-bit float, so rounding down here stays a rounding down on the GPU.
const FINE_STEPS: f32 = 1024.0;

/// The stored value (0..1) of a cone ratio, rounded down to a multiple of `1 / steps`.
pub fn encode_cone(ratio: f32, steps: f32) -> f32 {
    ((ratio / CONE_MAX).clamp(0.0, 1.0).sqrt() * steps).floor() / steps
}

/// The cone ratio of a stored value: the twin of the shader's `decode_cone`.
pub fn decode_cone(stored: f32) -> f32 {
    stored * stored * CONE_MAX
}

/// One mip level: the height channel as the height map's own upload stores it, and the cone.
#[derive(Debug, Clone, PartialEq)]
pub struct ConeLevel {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `[raw height-channel value, stored cone, stored local slope bound]` per texel, rows in
    /// the file's order ([`sampled_cones`] and [`local_bounds`]).
    pub texels: Vec<[f32; 3]>,
}

/// The cone map of one channel of a height (or depth) map, with its whole mip chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ConeMap {
    /// The source channel holds 8-bit data: both values are multiples of 1/255.
    pub eight_bit: bool,
    /// Level 0 first, down to 1 × 1, as the height map's mips.
    pub levels: Vec<ConeLevel>,
}

impl ConeMap {
    /// What building the cone map of a `width × height` map holds at its peak, beside the
    /// texture itself: the depths, the minimum pyramid, both bounds exact and narrowed, and
    /// the stored level, for every mip. Bytes a texel of level 0, measured at 43 (the whole
    /// process of a 2048² bake peaked at 180 MB) and rounded up.
    pub fn working_bytes(width: u32, height: u32) -> u64 {
        crate::budget::with_mips(width as u64 * height as u64 * 48)
    }

    /// The cones of channel `channel` (0–3) of `tex`, read as depth when `height_is_depth`
    /// and as height (white high) otherwise.
    pub fn build(tex: &Texture, channel: usize, height_is_depth: bool) -> Self {
        let eight_bit = matches!(tex.texels, Texels::Rgba8(_));
        let steps = if eight_bit { 255.0 } else { FINE_STEPS };
        let mut levels = Vec::new();
        // The mips the height map itself uploads with, so R is what the other methods sample.
        tex.visit_mip_chain(TextureRole::Height, |width, height, texels| {
            let raw: Vec<f32> = (0..(width * height) as usize)
                .map(|i| texels.raw(i)[channel])
                .collect();
            let depth: Vec<f32> = raw
                .iter()
                .map(|&v| if height_is_depth { v } else { 1.0 - v })
                .collect();
            let (cones, bounds) = exact_cones_and_bounds(&depth, width, height);
            let up = narrowed(&cones, width, height);
            let down = narrowed(&bounds, width, height);
            levels.push(ConeLevel {
                width,
                height,
                texels: raw
                    .iter()
                    .zip(up.into_iter().zip(down))
                    .map(|(&v, (u, d))| [v, encode_cone(u, steps), encode_cone(d, steps)])
                    .collect(),
            });
        });
        Self { eight_bit, levels }
    }

    /// Level `level` as a texture named `name`: R the height channel, G the stored cone, B a
    /// copy of R, A opaque; 8-bit data as 8 bits, other data as floats. `v_origin` is the
    /// height map's, so the texture samples like it. This is what `relief bake --cone` writes
    /// and what the CPU twin samples.
    pub fn texture(&self, level: usize, name: &str, like: &Texture) -> Texture {
        let l = &self.levels[level];
        let mut t = if self.eight_bit {
            let bytes = l
                .texels
                .iter()
                .flat_map(|t| {
                    let [h, u, d] = t.map(|x| (x * 255.0).round() as u8);
                    [h, u, d, 255]
                })
                .collect();
            Texture::from_rgba8(name, l.width, l.height, bytes, super::ColorSpace::Linear)
        } else {
            let values = l
                .texels
                .iter()
                .flat_map(|&[h, u, d]| [h, u, d, 1.0])
                .collect();
            Texture::from_rgba_f32(name, l.width, l.height, values, super::ColorSpace::Linear)
        }
        .expect("a cone level has as many texels as its size");
        t.v_origin = like.v_origin;
        t
    }
}

/// Minimum depth over cells of 2^k × 2^k texels (the last cell of a row or column taking what
/// remains), level 0 being the depths themselves.
struct Pyramid {
    levels: Vec<(u32, u32, Vec<f32>)>,
}

impl Pyramid {
    fn new(depth: &[f32], w: u32, h: u32) -> Self {
        let mut levels = vec![(w, h, depth.to_vec())];
        while let Some(&(lw, lh, ref cells)) = levels.last() {
            if lw <= 4 && lh <= 4 {
                break;
            }
            let (nw, nh) = (lw.div_ceil(2), lh.div_ceil(2));
            let mut next = vec![f32::INFINITY; (nw * nh) as usize];
            for y in 0..lh {
                for x in 0..lw {
                    let n = &mut next[((y / 2) * nw + x / 2) as usize];
                    *n = n.min(cells[(y * lw + x) as usize]);
                }
            }
            levels.push((nw, nh, next));
        }
        Self { levels }
    }
}

/// Texels from `p` to the nearest texel of `lo..=hi` on a ring of `n` texels (all below `n`).
/// Without a division: this runs for every cell the search opens.
fn ring_gap(p: u32, lo: u32, hi: u32, n: u32) -> u32 {
    if (lo..=hi).contains(&p) {
        return 0;
    }
    let ahead = if lo >= p { lo - p } else { lo + n - p };
    let behind = if p >= hi { p - hi } else { p + n - hi };
    ahead.min(behind)
}

/// `i` wrapped into `0..n`: a comparison where it is already inside, as nearly every index of
/// a small window is (a division per texel and offset was most of the build's time).
#[inline]
fn wrap(i: i64, n: i64) -> usize {
    if (0..n).contains(&i) {
        i as usize
    } else {
        i.rem_euclid(n) as usize
    }
}

/// The conservative cone ratio (UV per unit depth, at most [`CONE_MAX`]) of every texel of a
/// `w × h` depth field that wraps at its edges, as the repeating sampler does:
/// `min |q − p| / (depth(p) − depth(q))` over the texels `q` above `p`, or at most a factor
/// `1 + CELL_SHARE` narrower (see [`CELL_SHARE`]).
pub fn cone_ratios(depth: &[f32], w: u32, h: u32) -> Vec<f32> {
    exact_cones_and_bounds(depth, w, h).0
}

/// [`cone_ratios`] and the local bounds before [`local_bounds`] narrows them, in one pass: the
/// window the local bound scans also gives the cone its first estimate.
fn exact_cones_and_bounds(depth: &[f32], w: u32, h: u32) -> (Vec<f32>, Vec<f32>) {
    assert_eq!(depth.len(), (w * h) as usize, "a depth per texel");
    let pyramid = Pyramid::new(depth, w, h);
    let shallowest = depth.iter().copied().fold(f32::INFINITY, f32::min);
    let r = LOCAL_RADIUS as i64;
    // Ring distances (texels) of the window's offsets, so small maps that wrap within the
    // window measure as the full scan does.
    let ring = |d: i64, n: u32| {
        let a = d.unsigned_abs() % n as u64;
        a.min(n as u64 - a) as f32
    };
    let offsets: Vec<(i64, i64, f32)> = (-r..=r)
        .flat_map(|dy| (-r..=r).map(move |dx| (dx, dy)))
        .map(|(dx, dy)| {
            let (u, v) = (ring(dx, w) / w as f32, ring(dy, h) / h as f32);
            (dx, dy, (u * u + v * v).sqrt())
        })
        .collect();
    (0..w * h)
        .into_par_iter()
        .map(|i| {
            let (px, py) = (i % w, i / w);
            let dp = depth[i as usize];
            let (mut up, mut local) = (CONE_MAX, CONE_MAX);
            for &(dx, dy, dist) in &offsets {
                let x = wrap(px as i64 + dx, w as i64);
                let y = wrap(py as i64 + dy, h as i64);
                let dq = depth[y * w as usize + x];
                // A product to compare, a division only for a new least.
                let dd = dp - dq;
                if dd > 0.0 && dist < up * dd {
                    up = dist / dd;
                }
                if dist < local * dd.abs() {
                    local = dist / dd.abs();
                }
            }
            (cone_at(&pyramid, px, py, dp, shallowest, up), local)
        })
        .unzip()
}

/// Each texel narrowed to the narrowest of its 3 × 3 block, wrapping at the edges.
fn narrowed(exact: &[f32], w: u32, h: u32) -> Vec<f32> {
    let (wi, hi) = (w as i64, h as i64);
    let at = |x: i64, y: i64| exact[wrap(y, hi) * w as usize + wrap(x, wi)];
    (0..wi * hi)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % wi, i / wi);
            let mut c = f32::INFINITY;
            for dy in -1..=1 {
                for dx in -1..=1 {
                    c = c.min(at(x + dx, y + dy));
                }
            }
            c
        })
        .collect()
}

/// The cones a bilinear sampler may be given: each texel's [`cone_ratios`] narrowed to the
/// narrowest of its 3 × 3 block. A filtered sample blends the four texels around its point, and
/// the texel cones hold at the texels' centres only: at a point on the slope from a plateau's
/// edge down into a pit, the plateau's wide cone would blend in and carry the ray through the
/// slope. With every texel at most as wide as its neighbours, any blend is at most as wide as
/// the narrowest of the four, whose cone reaches the point from less than a texel away.
pub fn sampled_cones(depth: &[f32], w: u32, h: u32) -> Vec<f32> {
    narrowed(&cone_ratios(depth, w, h), w, h)
}

/// Texels within which [`local_bounds`] holds.
pub const LOCAL_RADIUS: u32 = 4;

/// For every texel `p`, the least `|q − p| / |depth(q) − depth(p)|` (UV per unit depth, at most
/// [`CONE_MAX`]) over the texels `q` within [`LOCAL_RADIUS`] texels along each axis, narrowed
/// to the least of its 3 × 3 block as [`sampled_cones`] is. Within that reach the surface
/// neither rises nor falls faster than the bound, so a ray that stays within it can be told
/// where it meets the surface from one fetch: seen from near overhead, most of a gently
/// sloping surface needs no march at all.
pub fn local_bounds(depth: &[f32], w: u32, h: u32) -> Vec<f32> {
    narrowed(&exact_cones_and_bounds(depth, w, h).1, w, h)
}

/// Branch and bound from the estimate `first`: a cell is opened only if its shallowest texel is above `p` and could give
/// a narrower cone than the best so far (its nearest point over its shallowest depth).
fn cone_at(pyramid: &Pyramid, px: u32, py: u32, dp: f32, shallowest: f32, first: f32) -> f32 {
    let (w, h, _) = pyramid.levels[0];
    let (du, dv) = (1.0 / w as f32, 1.0 / h as f32);
    // `first`: the narrowest cone among the nearby texels, which most often is the answer and
    // otherwise prunes most of the pyramid.
    let mut best = first.min(CONE_MAX);
    if dp <= shallowest {
        return best;
    }
    let gap = |k: usize, cx: u32, cy: u32| {
        let (x0, y0) = (cx << k, cy << k);
        let x1 = ((cx + 1) << k).min(w) - 1;
        let y1 = ((cy + 1) << k).min(h) - 1;
        let gx = ring_gap(px, x0, x1, w) as f32 * du;
        let gy = ring_gap(py, y0, y1, h) as f32 * dv;
        (gx * gx + gy * gy).sqrt()
    };
    let top = pyramid.levels.len() - 1;
    let (tw, th, _) = pyramid.levels[top];
    // A depth-first search holds at most the top level's cells and three siblings a level
    // below them: a fixed stack, no allocation per texel. Each entry carries its gap.
    let mut stack = [(0usize, 0u32, 0u32, 0f32); STACK];
    let mut len = 0;
    let mut top_cells = [(0f32, 0u32, 0u32); TOP_CELLS];
    let mut n = 0;
    for cy in 0..th {
        for cx in 0..tw {
            top_cells[n] = (gap(top, cx, cy), cx, cy);
            n += 1;
        }
    }
    let top_cells = &mut top_cells[..n];
    top_cells.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
    for &(g, x, y) in top_cells.iter() {
        stack[len] = (top, x, y, g);
        len += 1;
    }
    while len > 0 {
        len -= 1;
        let (k, cx, cy, d) = stack[len];
        let (lw, _, ref cells) = pyramid.levels[k];
        let m = cells[(cy * lw + cx) as usize];
        if m >= dp || d >= best * (dp - m) {
            continue;
        }
        // A texel, or a cell small beside its distance: its nearest point over its highest
        // is within a factor 1 + CELL_SHARE of the cell's own least ratio, and never above it.
        let (cw, ch) = ((1u32 << k) as f32 * du, (1u32 << k) as f32 * dv);
        if k == 0 || (cw * cw + ch * ch).sqrt() <= CELL_SHARE * d {
            best = d / (dp - m);
            continue;
        }
        // Children nearest last, so that they are opened first and narrow the bound early.
        let mut children = [(f32::INFINITY, 0u32, 0u32); 4];
        let mut c = 0;
        let (bw, bh, _) = pyramid.levels[k - 1];
        for (x, y) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let (x, y) = (2 * cx + x, 2 * cy + y);
            if x < bw && y < bh {
                children[c] = (gap(k - 1, x, y), x, y);
                c += 1;
            }
        }
        let children = &mut children[..c];
        children.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
        for &(g, x, y) in children.iter() {
            stack[len] = (k - 1, x, y, g);
            len += 1;
        }
    }
    best
}

/// A cell whose diagonal is at most this share of its distance from the texel is taken whole
/// (its nearest point over its highest), not opened: a cone comes out at most 1 + CELL_SHARE
/// times narrower than exact, never wider. A narrower cone only costs steps (and never more
/// than occlusion's, see `shading::cone::CONE_MIN_STEP`), while opening every cell a smooth
/// field's cone reaches is what the build's time goes on: a 2048² map of long gentle slopes
/// took 20 s exact, 12 s at a share of 0.5 and 8 s at 1 (2 threads).
pub const CELL_SHARE: f32 = 1.0;

/// Cells of the pyramid's top level at most (it stops at 4 × 4).
const TOP_CELLS: usize = 16;

/// The search's stack: the top level's cells, then at most three more entries a level.
const STACK: usize = TOP_CELLS + 3 * 32;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::ColorSpace;

    /// Every pair of texels, the definition itself.
    fn brute_force(depth: &[f32], w: u32, h: u32) -> Vec<f32> {
        (0..w * h)
            .map(|i| {
                let (px, py) = (i % w, i / w);
                let dp = depth[i as usize];
                let mut best = CONE_MAX;
                for j in 0..w * h {
                    let dq = depth[j as usize];
                    if dq < dp {
                        let gx = ring_gap(px, j % w, j % w, w) as f32 / w as f32;
                        let gy = ring_gap(py, j / w, j / w, h) as f32 / h as f32;
                        best = best.min((gx * gx + gy * gy).sqrt() / (dp - dq));
                    }
                }
                best
            })
            .collect()
    }

    fn field(w: u32, h: u32, seed: u32) -> Vec<f32> {
        let mut s = seed.wrapping_mul(2_654_435_761).wrapping_add(1);
        (0..w * h)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 17;
                s ^= s << 5;
                // Plateaus, pits and spikes, on 8-bit steps as maps are.
                ((s % 9) as f32 * 28.0).min(255.0).round() / 255.0
            })
            .collect()
    }

    #[test]
    fn branch_and_bound_gives_the_pairwise_minimum_or_a_little_less() {
        for (w, h, seed) in [(16, 16, 1), (13, 7, 2), (1, 1, 3), (5, 32, 4), (33, 17, 5)] {
            let d = field(w, h, seed);
            let (fast, slow) = (cone_ratios(&d, w, h), brute_force(&d, w, h));
            let mut narrower = 0;
            for (i, (a, b)) in fast.iter().zip(&slow).enumerate() {
                // Never wider (the bound's product and the ratio's quotient may round apart by
                // an ulp), and at most 1 + CELL_SHARE narrower.
                assert!(
                    *a <= b * (1.0 + 1e-6) && *a >= b / (1.0 + CELL_SHARE) * (1.0 - 1e-6),
                    "{w}x{h} texel {i}: {a} against {b}"
                );
                narrower += usize::from(*a < b * (1.0 - 1e-6));
            }
            eprintln!(
                "{w}x{h}: {narrower} of {} cones narrower than exact",
                fast.len()
            );
        }
    }

    #[test]
    fn a_pit_beside_a_wall_gets_the_wall_s_slope_and_a_plateau_the_widest_cone() {
        // A flat floor at depth 1 with one texel-wide column reaching the top at x = 8.
        let (w, h) = (32, 1);
        let d: Vec<f32> = (0..w).map(|x| if x == 8 { 0.0 } else { 1.0 }).collect();
        let c = cone_ratios(&d, w, h);
        assert_eq!(c[8], CONE_MAX, "the top sees nothing above it");
        // 3 texels from the column, depth 1 below its top.
        assert!((c[11] - 3.0 / 32.0).abs() < 1e-6, "{}", c[11]);
        // The field wraps: x = 31 is 9 texels from the column the short way round.
        assert!((c[31] - 9.0 / 32.0).abs() < 1e-6, "{}", c[31]);
    }

    #[test]
    fn stored_cones_round_down_and_decode_back() {
        for c in [0.0, 1e-4, 0.003, 0.1, 0.5, 0.999, 1.0, 7.0] {
            for steps in [255.0, FINE_STEPS] {
                let back = decode_cone(encode_cone(c, steps));
                assert!(back <= c.min(CONE_MAX) + 1e-6, "{c} came back as {back}");
                let next = decode_cone(encode_cone(c, steps) + 1.0 / steps);
                assert!(
                    next > c.min(CONE_MAX) - 1e-6 || c >= CONE_MAX,
                    "{c}: {next}"
                );
            }
        }
    }

    #[test]
    fn the_map_keeps_the_height_channel_and_its_mips() {
        let bytes: Vec<u8> = (0..8 * 4)
            .flat_map(|i| [0, (i * 8) as u8, 0, 255])
            .collect();
        let tex = Texture::from_rgba8("h", 8, 4, bytes, ColorSpace::Linear).unwrap();
        let map = ConeMap::build(&tex, 1, false);
        assert!(map.eight_bit);
        let sizes: Vec<_> = map.levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, [(8, 4), (4, 2), (2, 1), (1, 1)]);
        let chain = tex.mip_chain(TextureRole::Height);
        for (l, m) in map.levels.iter().zip(&chain) {
            for (i, t) in l.texels.iter().enumerate() {
                assert_eq!(t[0], m.texels.raw(i).y);
            }
        }
        let depth: Vec<f32> = (0..32).map(|i| 1.0 - (i * 8) as f32 / 255.0).collect();
        let cones = sampled_cones(&depth, 8, 4);
        for (t, c) in map.levels[0].texels.iter().zip(&cones) {
            assert_eq!(t[1], encode_cone(*c, 255.0));
        }
        let bounds = local_bounds(&depth, 8, 4);
        let baked = map.texture(0, "cone", &tex);
        let [g, b] = [cones[31], bounds[31]].map(|c| (encode_cone(c, 255.0) * 255.0).round() as u8);
        assert_eq!(baked.texel(7, 3), [248, g, b, 255]);
        assert_eq!(baked.v_origin, tex.v_origin);
    }
}
