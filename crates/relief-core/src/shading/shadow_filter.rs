//! CPU twins of the shadow filters of `relief-render/src/shaders/shadow.wgsl`: how a lookup
//! point's position in a layer becomes a visibility in [0, 1] (1 lit). Every filter is built
//! of 2×2 bilinear comparisons (a comparison sampler with linear filtering), the one tap the
//! hardware gives for the price of one fetch.
//!
//! - `pcf3`/`pcf5` ([`shadow_pcf`]): a 3×3 or 5×5 tent of such taps, folded into 4 or 9 taps
//!   whose positions and weights make each one cover what a 2×2 block of the tent would
//!   (Castaño's "optimised PCF", as in The Witness).
//! - `poisson` ([`shadow_poisson`]): [`POISSON_DISK`] turned by an angle per pixel
//!   ([`interleaved_gradient_noise`]), so the kernel's pattern becomes fine noise instead of
//!   repeated banding.
//! - `pcss` ([`shadow_pcss`]): percentage-closer soft shadows (Fernando 2005): a blocker search,
//!   a penumbra from the light's size, then the Poisson filter at that width.
//!
//! `stored(x, y)` is a layer's depth at texel (x, y), coordinates clamped to the layer as the
//! sampler clamps.

use glam::{Vec2, Vec3};

/// Unit-disk offsets of the Poisson filters (best-candidate sampling, so every prefix is
/// spread out too: the blocker search takes the first [`PCSS_SEARCH_TAPS`]).
pub const POISSON_DISK: [[f32; 2]; 16] = [
    [-0.3523, -0.6983],
    [0.3585, 0.9279],
    [0.9463, -0.3028],
    [-0.8617, 0.4796],
    [0.1077, 0.0638],
    [0.4240, -0.8979],
    [-0.9461, -0.2569],
    [0.8809, 0.4392],
    [-0.3123, 0.8789],
    [-0.4214, -0.0819],
    [0.1790, -0.4429],
    [-0.2512, 0.3994],
    [0.5944, 0.0384],
    [0.3909, 0.4606],
    [0.0015, -0.9716],
    [0.6393, -0.5594],
];

/// Radius of the `poisson` filter, in texels.
pub const POISSON_RADIUS: f32 = 3.0;

/// The widest `pcss` filter, in texels: its blocker search covers this radius, and the
/// penumbra is clamped to it.
pub const PCSS_MAX_RADIUS: f32 = 6.0;

/// Taps of the blocker search, per depth level.
pub const PCSS_SEARCH_TAPS: u32 = 8;

/// Depth levels between the receiver and the farthest blocker that still widens the filter,
/// at which the blocker search counts blockers (see [`shadow_pcss`]).
pub const PCSS_LEVELS: u32 = 3;

/// Whether `c` (layer coordinates and depth) lies outside its layer or beyond its far plane,
/// where nothing is known to block the light.
pub fn shadow_outside(c: Vec3) -> bool {
    let unit = 0.0..=1.0;
    !(unit.contains(&c.x) && unit.contains(&c.y) && c.z <= 1.0)
}

/// One hardware tap: the 2×2 texels around `uv` compared with `depth ≤ stored`, blended
/// bilinearly.
pub fn compare_bilinear<F: Fn(u32, u32) -> f32>(
    uv: Vec2,
    depth: f32,
    size: u32,
    stored: &F,
) -> f32 {
    let pass = |x: f32, y: f32| {
        let at = |v: f32| (v.max(0.0) as u32).min(size - 1);
        if depth <= stored(at(x), at(y)) {
            1.0
        } else {
            0.0
        }
    };
    let t = uv * size as f32 - 0.5;
    let (i0, f) = (t.floor(), t - t.floor());
    let c00 = pass(i0.x, i0.y);
    let c10 = pass(i0.x + 1.0, i0.y);
    let c01 = pass(i0.x, i0.y + 1.0);
    let c11 = pass(i0.x + 1.0, i0.y + 1.0);
    let top = c00 + (c10 - c00) * f.x;
    let bottom = c01 + (c11 - c01) * f.x;
    top + (bottom - top) * f.y
}

/// Tap offsets (texels, from the texel-corner origin) and weights along one axis of the
/// folded tent, for fraction `s` of the way across the texel: 2 taps for `width` 3, 3 for 5.
fn tent_taps(s: f32, width: u32) -> Vec<(f32, f32)> {
    if width >= 5 {
        let w = [4.0 - 3.0 * s, 7.0, 1.0 + 3.0 * s];
        vec![
            ((3.0 - 2.0 * s) / w[0] - 2.0, w[0]),
            ((3.0 + s) / w[1], w[1]),
            (s / w[2] + 2.0, w[2]),
        ]
    } else {
        let w = [3.0 - 2.0 * s, 1.0 + 2.0 * s];
        vec![((2.0 - s) / w[0] - 1.0, w[0]), (s / w[1] + 1.0, w[1])]
    }
}

/// Percentage-closer filtering of one layer at `c` (layer coordinates and depth): `width` 1 is
/// one bilinear tap; 3 and 5 are a tent over 3×3 and 5×5 texels taken as 4 and 9 bilinear
/// taps, each placed between two texels at the point where its bilinear weights are the
/// tent's and weighted by their sum. 1 is lit.
pub fn shadow_pcf<F: Fn(u32, u32) -> f32>(c: Vec3, size: u32, width: u32, stored: F) -> f32 {
    if shadow_outside(c) {
        return 1.0;
    }
    if width <= 1 {
        return compare_bilinear(c.truncate(), c.z, size, &stored);
    }
    let n = size as f32;
    let uv = c.truncate() * n;
    let base = (uv + 0.5).floor();
    let st = uv + 0.5 - base;
    // The centre of the texel below and left of the nearest texel corner.
    let origin = base - 0.5;
    let (us, vs) = (tent_taps(st.x, width), tent_taps(st.y, width));
    let mut sum = 0.0;
    for (v, wv) in &vs {
        for (u, wu) in &us {
            let at = (origin + Vec2::new(*u, *v)) / n;
            sum += wu * wv * compare_bilinear(at, c.z, size, &stored);
        }
    }
    let total = if width >= 5 { 144.0 } else { 16.0 };
    sum / total
}

/// Interleaved gradient noise (Jimenez 2014) of a pixel (whole pixel coordinates): a value in
/// [0, 1) that differs between neighbours as much as it can, so a kernel turned by it looks
/// like fine grain instead of a repeated pattern. The same pixel always gets the same value.
pub fn interleaved_gradient_noise(pixel: Vec2) -> f32 {
    let f = (0.06711056 * pixel.x + 0.00583715 * pixel.y).fract();
    (52.982_918 * f).fract()
}

/// [`POISSON_DISK`]'s offset `i` turned by `rot` (cos, sin) and scaled by `radius` texels, in
/// layer coordinates.
pub fn poisson_offset(i: usize, rot: Vec2, radius: f32, size: u32) -> Vec2 {
    let d = Vec2::from(POISSON_DISK[i]);
    Vec2::new(d.x * rot.x - d.y * rot.y, d.x * rot.y + d.y * rot.x) * (radius / size as f32)
}

/// The kernel's turn at a pixel: (cos, sin) of `2π ·` [`interleaved_gradient_noise`].
pub fn shadow_rotation(pixel: Vec2) -> Vec2 {
    let a = std::f32::consts::TAU * interleaved_gradient_noise(pixel);
    Vec2::new(a.cos(), a.sin())
}

/// The 16 taps of [`POISSON_DISK`], `radius` texels, turned by `rot`, at depth `c.z`,
/// averaged.
pub fn poisson_taps<F: Fn(u32, u32) -> f32>(
    c: Vec3,
    rot: Vec2,
    radius: f32,
    size: u32,
    stored: &F,
) -> f32 {
    let sum: f32 = (0..POISSON_DISK.len())
        .map(|i| {
            compare_bilinear(
                c.truncate() + poisson_offset(i, rot, radius, size),
                c.z,
                size,
                stored,
            )
        })
        .sum();
    sum / POISSON_DISK.len() as f32
}

/// The `poisson` filter at `c`, for the pixel `pixel` (whole pixel coordinates): 16 bilinear
/// taps on a disk of [`POISSON_RADIUS`] texels, turned per pixel. 1 is lit.
pub fn shadow_poisson<F: Fn(u32, u32) -> f32>(c: Vec3, size: u32, pixel: Vec2, stored: F) -> f32 {
    if shadow_outside(c) {
        return 1.0;
    }
    poisson_taps(c, shadow_rotation(pixel), POISSON_RADIUS, size, &stored)
}

/// What PCSS needs of the light besides the map: `size` (its radius in world units; for a
/// directional light the tangent of its angular radius), the world size of a texel at the
/// receiver, and the receiver's distance from the light (infinite: directional).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PcssLight {
    /// The light's radius (world units), or a directional light's angular radius as a tangent.
    pub size: f32,
    /// World size of one texel at the receiver ([`super::shadow::shadow_texel_world`]).
    pub texel_world: f32,
    /// Distance from the light to the receiver; infinite for a directional light.
    pub distance: f32,
}

/// How far from the receiver (towards the light) a blocker must be for the penumbra to reach
/// [`PCSS_MAX_RADIUS`] texels: blockers farther still give the widest filter, so the blocker
/// search measures no farther. Penumbra width `w = size · h / (d − h)` for a blocker `h` from
/// a receiver `d` from a light of radius `size` (similar triangles), `w = size · h` for a
/// directional light.
pub fn pcss_reach(light: PcssLight) -> f32 {
    let w = PCSS_MAX_RADIUS * light.texel_world;
    let size = light.size.max(1e-6);
    if light.distance.is_finite() {
        w * light.distance / (size + w)
    } else {
        w / size
    }
}

/// The filter radius in texels for blockers `h` from the receiver on average.
pub fn pcss_radius(light: PcssLight, h: f32) -> f32 {
    let w = if light.distance.is_finite() {
        light.size * h / (light.distance - h).max(1e-6)
    } else {
        light.size * h
    };
    (w / light.texel_world).clamp(1.0, PCSS_MAX_RADIUS)
}

/// Fraction of the blocker search's [`PCSS_SEARCH_TAPS`] taps around `uv` (a disk of
/// [`PCSS_MAX_RADIUS`] texels turned by `rot`) blocked at `depth`.
pub fn pcss_blocked<F: Fn(u32, u32) -> f32>(
    uv: Vec2,
    depth: f32,
    size: u32,
    rot: Vec2,
    stored: &F,
) -> f32 {
    let lit: f32 = (0..PCSS_SEARCH_TAPS as usize)
        .map(|i| {
            let at = uv + poisson_offset(i, rot, PCSS_MAX_RADIUS, size);
            compare_bilinear(at, depth, size, stored)
        })
        .sum();
    1.0 - lit / PCSS_SEARCH_TAPS as f32
}

/// Percentage-closer soft shadows at `c` for the pixel `pixel`. The comparison sampler gives
/// no depths, only whether a depth passes, so the blocker search measures the blockers'
/// average distance from the receiver by counting: at the receiver's own depth and at
/// [`PCSS_LEVELS`] depths `depth_at(s)` of points `s` towards the light (the midpoints of
/// [0, [`pcss_reach`]] in equal steps), [`PCSS_SEARCH_TAPS`] taps over [`PCSS_MAX_RADIUS`]
/// texels count what is blocked. A blocker `h` away is blocked at every level below `h`, so
/// the step times the sum of the levels' counts over the receiver's count is the average `h`
/// (a midpoint sum of ∫ P(blocker beyond s) ds). Nothing blocked: lit, no filter. Otherwise
/// the Poisson filter at [`pcss_radius`]. `depth_at(s)` is the layer depth of the lookup point
/// moved `s` towards the light (same layer coordinates: the move is along the light's ray).
pub fn shadow_pcss<F: Fn(u32, u32) -> f32, D: Fn(f32) -> f32>(
    c: Vec3,
    size: u32,
    pixel: Vec2,
    light: PcssLight,
    depth_at: D,
    stored: F,
) -> f32 {
    if shadow_outside(c) {
        return 1.0;
    }
    let rot = shadow_rotation(pixel);
    let blocked = |depth: f32| pcss_blocked(c.truncate(), depth, size, rot, &stored);
    let near = blocked(c.z);
    if near <= 0.0 {
        return 1.0;
    }
    let reach = pcss_reach(light);
    let step = reach / PCSS_LEVELS as f32;
    let far: f32 = (0..PCSS_LEVELS)
        .map(|k| blocked(depth_at((k as f32 + 0.5) * step)))
        .sum();
    let h = (step * far / near).min(reach);
    poisson_taps(c, rot, pcss_radius(light, h), size, &stored)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The old, unfolded form of the tent: `width`² bilinear taps one texel apart weighted by
    /// the binomial-like weights the folding reproduces.
    fn unfolded<F: Fn(u32, u32) -> f32>(c: Vec3, size: u32, width: u32, stored: F) -> f32 {
        let w: &[f32] = if width == 3 {
            &[1.0, 2.0, 1.0]
        } else {
            &[1.0, 3.0, 4.0, 3.0, 1.0]
        };
        let total: f32 = w.iter().sum();
        let half = (w.len() as f32 - 1.0) * 0.5;
        let mut sum = 0.0;
        for (j, wj) in w.iter().enumerate() {
            for (i, wi) in w.iter().enumerate() {
                let o = (Vec2::new(i as f32, j as f32) - half) / size as f32;
                sum += wi * wj * compare_bilinear(c.truncate() + o, c.z, size, &stored);
            }
        }
        sum / (total * total)
    }

    #[test]
    fn the_folded_tent_is_the_weighted_grid_of_bilinear_taps() {
        let size = 32;
        let stored = |x: u32, y: u32| ((x * 7 + y * 13) % 11) as f32 / 10.0;
        for k in 0..200 {
            let c = Vec3::new(
                0.2 + 0.6 * ((k * 37) % 101) as f32 / 101.0,
                0.2 + 0.6 * ((k * 53) % 97) as f32 / 97.0,
                0.45,
            );
            for width in [3, 5] {
                let folded = shadow_pcf(c, size, width, stored);
                let grid = unfolded(c, size, width, stored);
                assert!(
                    (folded - grid).abs() < 1e-5,
                    "{c} width {width}: {folded} vs {grid}"
                );
            }
        }
    }

    #[test]
    fn pcf_weights_sum_to_one_and_edges_blend() {
        let size = 16;
        let all_far = |_, _| 1.0;
        for w in [1, 3, 5] {
            let lit = shadow_pcf(Vec3::new(0.37, 0.61, 0.5), size, w, all_far);
            assert!((lit - 1.0).abs() < 1e-6, "width {w}: {lit}");
            let dark = shadow_pcf(Vec3::new(0.37, 0.61, 0.5), size, w, |_, _| 0.2);
            assert_eq!(dark, 0.0);
        }
        // An occluder over the left half.
        let half = |x: u32, _| if x < 8 { 0.2 } else { 1.0 };
        let at = |u: f32, w| shadow_pcf(Vec3::new(u, 0.5, 0.5), size, w, half);
        assert_eq!(at(0.5, 1), 0.5, "exactly between texels 7 and 8");
        assert_eq!(at(0.25, 3), 0.0);
        assert_eq!(at(0.75, 3), 1.0);
        assert!((at(0.5, 3) - 0.5).abs() < 1e-6);
        assert!((at(0.5, 5) - 0.5).abs() < 1e-6);
        assert!(at(0.47, 5) < at(0.5, 5) && at(0.5, 5) < at(0.53, 5));
        // Outside the layer nothing is known to block.
        assert_eq!(shadow_pcf(Vec3::new(1.2, 0.5, 0.5), size, 3, half), 1.0);
        assert_eq!(shadow_pcf(Vec3::new(0.1, 0.5, 1.5), size, 3, half), 1.0);
    }

    #[test]
    fn the_noise_is_deterministic_and_spread() {
        let a = interleaved_gradient_noise(Vec2::new(10.0, 20.0));
        assert_eq!(a, interleaved_gradient_noise(Vec2::new(10.0, 20.0)));
        let values: Vec<f32> = (0..64)
            .map(|i| interleaved_gradient_noise(Vec2::new((i % 8) as f32, (i / 8) as f32)))
            .collect();
        assert!(values.iter().all(|v| (0.0..1.0).contains(v)));
        let mean = values.iter().sum::<f32>() / 64.0;
        assert!((mean - 0.5).abs() < 0.1, "{mean}");
        for w in values.windows(2) {
            assert_ne!(w[0], w[1]);
        }
        let r = shadow_rotation(Vec2::new(3.0, 4.0));
        assert!((r.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn poisson_blends_a_wider_edge_than_pcf3() {
        let size = 64;
        let half = |x: u32, _| if x < 32 { 0.2 } else { 1.0 };
        let at = |u: f32| shadow_poisson(Vec3::new(u, 0.5, 0.5), size, Vec2::new(5.0, 7.0), half);
        assert_eq!(at(0.25), 0.0);
        assert_eq!(at(0.75), 1.0);
        // 2.5 texels from the edge: pcf3 has settled, the 3-texel disk has not.
        let near = 0.5 + 2.5 / 64.0;
        assert_eq!(shadow_pcf(Vec3::new(near, 0.5, 0.5), size, 3, half), 1.0);
        assert!(at(near) < 1.0 && at(near) > 0.5, "{}", at(near));
        assert_eq!(at(1.5), 1.0, "outside the layer");
    }

    #[test]
    fn pcss_penumbrae_widen_with_the_blockers_distance() {
        let size = 256;
        // A blocker over the left half at depth `blocker`, the receiver at 0.8; the depth of a
        // point `s` towards a directional light is 0.8 − s (one unit of depth per unit).
        let light = PcssLight {
            size: 0.1,
            texel_world: 0.01,
            distance: f32::INFINITY,
        };
        let edge = |blocker: f32| {
            let stored = move |x: u32, _| if x < 128 { blocker } else { 1.0 };
            // Visibility 2 texels into the lit side.
            let u = 0.5 + 2.0 / 256.0;
            shadow_pcss(
                Vec3::new(u, 0.5, 0.8),
                size,
                Vec2::new(3.0, 9.0),
                light,
                |s| 0.8 - s,
                stored,
            )
        };
        let contact = edge(0.79);
        let far = edge(0.2);
        assert!(
            contact > 0.95,
            "a blocker touching the receiver: hard, {contact}"
        );
        assert!(far < 0.9, "a far blocker: a wide penumbra, {far}");
        let lit = |_, _| 1.0;
        let open = shadow_pcss(
            Vec3::new(0.5, 0.5, 0.8),
            size,
            Vec2::ZERO,
            light,
            |s| 0.8 - s,
            lit,
        );
        assert_eq!(open, 1.0);
        assert_eq!(pcss_radius(light, 0.0), 1.0);
        assert_eq!(pcss_radius(light, 100.0), PCSS_MAX_RADIUS);
        let reach = pcss_reach(light);
        assert!((pcss_radius(light, reach) - PCSS_MAX_RADIUS).abs() < 1e-3);
        let point = PcssLight {
            distance: 4.0,
            ..light
        };
        let reach = pcss_reach(point);
        assert!(reach < 4.0 && (pcss_radius(point, reach) - PCSS_MAX_RADIUS).abs() < 1e-3);
    }
}
