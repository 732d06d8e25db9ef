//! CPU twin of the cone march in `relief-render/src/shaders/parallax.wgsl` (`parallax_cone`,
//! `offset_is_exact`): cone step mapping (Dummer 2006) over a cone map
//! ([`crate::texture::cone::ConeMap`]), whose every sample carries the depth, the conservative
//! cone and a local slope bound.
//!
//! **One fetch where it is enough.** Within [`LOCAL_RADIUS`] texels of a texel the surface rises
//! and falls no faster than the local bound `b` (UV per unit depth). A ray starting above depth
//! `D` with horizontal slope `s < b` (UV per unit depth) therefore meets the surface between
//! `D·b/(b + s)` and `D·b/(b − s)`, as long as it stays within the radius. Where that span
//! moves the hit by at most [`CONE_EXACT_TEXELS`], the course's offset `uv − V.xy/V.z · D ·
//! scale` is the answer and the march is skipped: seen from near overhead, that is most of a
//! gently sloping surface (the faces of bricks), which then costs what offset mapping costs.
//!
//! **Cone steps elsewhere.** At each point of the ray above the surface the cone stored under it
//! is empty, so the ray moves to the cone's side in one step: `cone · gap / (cone + s)` of depth,
//! `gap` being the depth still to go to the surface below. Steps are never shorter than
//! [`CONE_MIN_STEP`] of a layer of the layered marches at the same angle, so the march takes at
//! most occlusion's steps and ends beside steep walls (whose cones are narrow) as occlusion
//! does, with occlusion's linear step between the last point above the surface and the first
//! below.

use glam::{Vec2, Vec3};

use super::parallax::{MAX_PARALLAX_STEPS, ParallaxParams, ParallaxResult, layer_count};
use crate::texture::cone::{LOCAL_RADIUS, decode_cone};

/// The shortest step, as a share of one layer of the layered marches at the same angle: at
/// least occlusion's, so the cone march never takes more steps than occlusion mapping would.
pub const CONE_MIN_STEP: f32 = 1.0;

/// How far (texels of the map's level 0) the hit may lie from the course's offset for the one
/// fetch to be taken as the hit.
pub const CONE_EXACT_TEXELS: f32 = 0.5;

/// How far (in depth, 0..1) the hit may lie from the depth under the pixel for the one fetch
/// to be taken as the hit: self-shadowing starts from the hit's depth, and a depth offset
/// writes it.
pub const CONE_EXACT_DEPTH: f32 = 1.0 / 32.0;

/// How far (texels) the ray may travel for the local bound to hold along it: the bound's
/// radius less the texel and a half that the 3 × 3 narrowing and the filter's footprint take.
pub const CONE_LOCAL_REACH: f32 = LOCAL_RADIUS as f32 - 1.5;

/// A cone-map sample at a UV: the sampled depth (0 at the top) in `x`, the stored cone in `y`
/// and the stored local bound in `z` (0..1, as [`crate::texture::cone::encode_cone`] writes
/// them).
pub type ConeSample = Vec3;

/// Whether a ray of horizontal `slope` (UV per unit depth) starting above the sample `t` meets
/// the surface within [`CONE_EXACT_TEXELS`] and [`CONE_EXACT_DEPTH`] of the offset to depth
/// `t.x`. `texels`: the map's larger side. The hit lies in `[D·b/(b + s), D·b/(b − s)]`, a span
/// of `2·D·b·s / (b² − s²)`; the tests are multiplied out, as the shader's (which runs them
/// inside its loop) are.
pub fn offset_is_exact(t: ConeSample, slope: f32, texels: f32) -> bool {
    let b = decode_cone(t.z);
    let room = b * b - slope * slope;
    let span = 2.0 * t.x * b * slope;
    b > slope
        && slope * t.x * b * texels <= CONE_LOCAL_REACH * (b - slope)
        && slope * span * texels <= CONE_EXACT_TEXELS * room
        && span <= CONE_EXACT_DEPTH * room
}

/// Cone step mapping from `uv` along the tangent-space view vector `v`, on a cone map whose
/// larger side is `texels`; `cone_at` samples it.
pub fn parallax_cone(
    uv: Vec2,
    v: Vec3,
    p: &ParallaxParams,
    texels: f32,
    cone_at: impl Fn(Vec2) -> ConeSample,
) -> ParallaxResult {
    // UV shift from the surface to depth 1 along the view ray.
    let full = v.truncate() * (p.height_scale / v.z.max(1e-3));
    let slope = full.length();
    let min_step = CONE_MIN_STEP / layer_count(p, v.z);
    let (mut d, mut prev_d, mut prev_depth) = (0.0f32, 0.0f32, 0.0f32);
    let mut depth;
    let mut steps = 0u32;
    let exact = loop {
        let t = cone_at(uv - full * d);
        depth = t.x;
        let exact = steps == 0 && offset_is_exact(t, slope, texels);
        if exact || d >= t.x || steps >= MAX_PARALLAX_STEPS {
            break exact;
        }
        prev_d = d;
        prev_depth = t.x;
        let cone = decode_cone(t.y);
        d = (d + (cone * (t.x - d) / (cone + slope)).max(min_step)).min(1.0);
        steps += 1;
    };
    if exact || steps == 0 {
        return ParallaxResult {
            uv: uv - full * depth,
            depth,
            steps: 0.0,
        };
    }
    // Between the last point above the surface and the first at or below it, where the ray
    // meets the straight line through the two sampled depths.
    let after = depth - d;
    let before = prev_depth - prev_d;
    let denom = after - before;
    let w = if denom.abs() > 1e-6 {
        after / denom
    } else {
        0.0
    };
    let hit = d + (prev_d - d) * w;
    ParallaxResult {
        uv: uv - full * hit,
        depth: hit,
        steps: steps as f32,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::ParallaxMethod;
    use crate::shading::parallax::parallax_march;
    use crate::texture::cone::{encode_cone, local_bounds, sampled_cones};

    const N: u32 = 64;

    fn params(method: ParallaxMethod) -> ParallaxParams {
        ParallaxParams {
            method,
            height_scale: 0.1,
            height_bias: 0.0,
            min_layers: 8.0,
            max_layers: 32.0,
            refine_steps: 5,
        }
    }

    /// A depth field on an `N × N` grid with its cones and local bounds, sampled bilinearly
    /// as on the GPU.
    struct Field {
        depth: Vec<f32>,
        cone: Vec<f32>,
        bound: Vec<f32>,
    }

    impl Field {
        fn new(f: impl Fn(f32, f32) -> f32) -> Self {
            let depth: Vec<f32> = (0..N * N)
                .map(|i| {
                    let (x, y) = ((i % N) as f32 + 0.5, (i / N) as f32 + 0.5);
                    f(x / N as f32, y / N as f32)
                })
                .collect();
            let stored = |c: Vec<f32>| c.into_iter().map(|c| encode_cone(c, 255.0)).collect();
            Self {
                cone: stored(sampled_cones(&depth, N, N)),
                bound: stored(local_bounds(&depth, N, N)),
                depth,
            }
        }

        /// Bilinear with wrapping, texel centres at half-integers, as the GPU's sampler.
        fn bilinear(values: &[f32], uv: Vec2) -> f32 {
            let n = N as i64;
            let (x, y) = (uv.x * n as f32 - 0.5, uv.y * n as f32 - 0.5);
            let (x0, y0) = (x.floor(), y.floor());
            let (fx, fy) = (x - x0, y - y0);
            let at = |dx: i64, dy: i64| {
                let xi = (x0 as i64 + dx).rem_euclid(n);
                let yi = (y0 as i64 + dy).rem_euclid(n);
                values[(yi * n + xi) as usize]
            };
            let top = at(0, 0) + (at(1, 0) - at(0, 0)) * fx;
            let bottom = at(0, 1) + (at(1, 1) - at(0, 1)) * fx;
            top + (bottom - top) * fy
        }

        fn sample(&self, uv: Vec2) -> ConeSample {
            Vec3::new(
                Self::bilinear(&self.depth, uv),
                Self::bilinear(&self.cone, uv),
                Self::bilinear(&self.bound, uv),
            )
        }

        fn depth(&self, uv: Vec2) -> f32 {
            Self::bilinear(&self.depth, uv)
        }

        fn march(&self, uv: Vec2, v: Vec3, p: &ParallaxParams) -> ParallaxResult {
            parallax_cone(uv, v, p, N as f32, |uv| self.sample(uv))
        }
    }

    fn bricks() -> Field {
        Field::new(|u, v| {
            // Bricks 32 × 16 texels with 2-texel mortar, their faces gently curved.
            let mortar = (u * 2.0).fract() < 0.0625 || (v * 4.0).fract() < 0.125;
            if mortar {
                0.9
            } else {
                0.06 + 0.03 * (u * 12.0).sin()
            }
        })
    }

    fn views() -> impl Iterator<Item = Vec3> {
        (0..40).map(|k| {
            let a = k as f32 * 0.7;
            let tilt = 0.05 + 0.9 * (k as f32 / 40.0);
            Vec3::new(a.cos() * tilt, a.sin() * tilt, 1.0).normalize()
        })
    }

    fn starts() -> impl Iterator<Item = Vec2> {
        (0..50).map(|k| Vec2::new(k as f32 * 0.0193, k as f32 * 0.0311))
    }

    fn fine(method: ParallaxMethod) -> ParallaxParams {
        ParallaxParams {
            min_layers: 256.0,
            max_layers: 256.0,
            ..params(method)
        }
    }

    /// Straight on, one fetch gives the depth under the pixel, and the UV does not move.
    #[test]
    fn straight_on_one_fetch_is_the_hit() {
        let f = bricks();
        for uv in starts() {
            let r = f.march(uv, Vec3::Z, &params(ParallaxMethod::Cone));
            assert!(r.steps <= 1.0, "{uv}: {} steps", r.steps);
            assert_eq!(r.uv, uv);
            assert!((r.depth - f.depth(uv)).abs() < 1e-5);
        }
    }

    /// Where one fetch is taken as the hit, the hit a fine march finds is within
    /// `CONE_EXACT_TEXELS` of it (and a texel's filtering); and on this field, seen within 45°
    /// of overhead, a good share of the rays take that path.
    #[test]
    fn one_fetch_answers_are_within_the_tolerance() {
        let f = bricks();
        let p = params(ParallaxMethod::Cone);
        let (mut rays, mut single) = (0, 0);
        for v in views() {
            for uv in starts() {
                rays += 1;
                let r = f.march(uv, v, &p);
                if r.steps > 0.0 {
                    continue;
                }
                single += 1;
                let want =
                    parallax_march(uv, v, &fine(ParallaxMethod::Occlusion), |uv| f.depth(uv));
                let off = (r.uv - want.uv).length() * N as f32;
                assert!(
                    off <= CONE_EXACT_TEXELS + 0.25
                        && (r.depth - want.depth).abs() <= CONE_EXACT_DEPTH + 0.01,
                    "{v} from {uv}: one fetch lands {off:.2} texels and {} deep from the hit",
                    (r.depth - want.depth).abs()
                );
            }
        }
        eprintln!("{single} of {rays} rays took one fetch");
        assert!(
            single * 10 > rays,
            "only {single} of {rays} rays took one fetch"
        );
    }

    /// The ray stays above the surface until the hit's last step: the cones are empty, so a
    /// step crosses the surface only where the cone under a point is the neighbouring texel's
    /// (a ray is never exactly on a texel's axis) or where the shortest step forces it.
    #[test]
    fn steps_rarely_cross_the_surface_before_the_hit() {
        let f = bricks();
        let p = params(ParallaxMethod::Cone);
        let (mut rays, mut crossed) = (0, 0);
        for v in views() {
            for uv in starts() {
                let full = v.truncate() * (p.height_scale / v.z);
                let r = f.march(uv, v, &p);
                let along = (r.uv - uv).length() / full.length().max(1e-9);
                assert!(
                    (along - r.depth).abs() < 1e-3 || full.length() < 1e-6,
                    "the hit lies on the ray"
                );
                if r.steps == 0.0 {
                    continue;
                }
                let min_step = CONE_MIN_STEP / layer_count(&p, v.z);
                let end = (r.depth - min_step).max(0.0);
                rays += 1;
                if (0..2000).any(|s| {
                    let d = s as f32 / 2000.0 * end;
                    d > f.depth(uv - full * d) + 1e-6
                }) {
                    crossed += 1;
                }
            }
        }
        assert!(
            crossed * 50 < rays,
            "{crossed} of {rays} rays went below the surface early"
        );
    }

    /// The cone march finds a fine occlusion march's surface about as often as occlusion does,
    /// in fewer fetches (measured: 0.82× occlusion's on this field and these views).
    #[test]
    fn it_hits_where_a_fine_march_does_in_fewer_steps() {
        let f = bricks();
        let (cone, pom) = (
            params(ParallaxMethod::Cone),
            params(ParallaxMethod::Occlusion),
        );
        let (mut n, mut far_cone, mut far_pom, mut steps_cone, mut steps_pom) = (0, 0, 0, 0.0, 0.0);
        for v in views() {
            for uv in starts() {
                let want =
                    parallax_march(uv, v, &fine(ParallaxMethod::Occlusion), |uv| f.depth(uv));
                let r = f.march(uv, v, &cone);
                let o = parallax_march(uv, v, &pom, |uv| f.depth(uv));
                n += 1;
                far_cone += usize::from((r.depth - want.depth).abs() > 0.05);
                far_pom += usize::from((o.depth - want.depth).abs() > 0.05);
                // Both fetch once before their first step.
                steps_cone += r.steps + 1.0;
                steps_pom += o.steps + 1.0;
            }
        }
        assert!(
            far_cone <= far_pom + n / 100,
            "{far_cone} of {n} hits more than 0.05 from the fine march's, occlusion {far_pom}"
        );
        assert!(
            steps_cone < 0.9 * steps_pom,
            "{steps_cone} fetches against occlusion's {steps_pom}"
        );
    }

    /// Narrow cones everywhere (a field of spikes) still end the march: the shortest step
    /// bounds the steps by the layers.
    #[test]
    fn narrow_cones_end_within_the_shortest_steps() {
        let f = Field::new(|u, v| {
            if ((u * N as f32) as u32 + (v * N as f32) as u32).is_multiple_of(2) {
                0.0
            } else {
                1.0
            }
        });
        let p = params(ParallaxMethod::Cone);
        for v in views() {
            let r = f.march(Vec2::new(0.51, 0.52), v, &p);
            let bound = (layer_count(&p, v.z) / CONE_MIN_STEP).ceil() + 1.0;
            assert!(r.steps <= bound, "{} steps, bound {bound}", r.steps);
            assert!(r.uv.is_finite() && (0.0..=1.0).contains(&r.depth));
        }
    }
}
