//! CPU twins of `relief-render/src/shaders/silhouette.wgsl`: curved relief mapping (Oliveira &
//! Policarpo 2005), the layered marches under a surface that curves away from the ray.
//!
//! The flat march compares the ray's depth below the tangent plane with the height field. On a
//! curved mesh the surface itself falls below that plane by the quadric
//! `z(Δu, Δv) = bend_u·Δu² + bend_v·Δv²` (in the march's depth units, 0 to 1 across the
//! relief) at a UV offset `(Δu, Δv)` from the fragment, so the ray's depth *relative to the
//! curved surface* is `layer − z`: it grows while the ray dives, then shrinks as the surface
//! falls away faster than the ray descends. A ray whose relative depth goes back below 0
//! before it met the height field has left the relief shell through its top: near the
//! silhouette, it sees past the object, and the fragment is discarded.
//!
//! Units. The curvature `k` is per world length, the march's depth is in units of the height
//! scale `h` (UV units), and the march moves in UV. With `W` world units per UV unit (the
//! renderer's one figure for the texture's density, the same the depth offset converts the
//! hit's depth with), a UV offset `Δ` is `W·Δ` in world, the surface drops `½·k·(W·Δ)²` world
//! units below its tangent plane, and one unit of march depth is `h·W` world units:
//! `bend = ½·k·W / h` ([`silhouette_bend`]).

use glam::{Vec2, Vec3};

use super::parallax::{
    MAX_PARALLAX_STEPS, MAX_REFINE_STEPS, ParallaxParams, ParallaxResult, layer_count,
};
use crate::material::ParallaxMethod;

/// Where a bent ray lands, or that it left the relief.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvedResult {
    /// The displaced texture coordinates.
    pub uv: Vec2,
    /// Depth of the hit below the curved surface, 0 to 1: what the height field's
    /// self-shadowing starts from.
    pub depth: f32,
    /// Depth of the hit below the fragment's tangent plane, along the straight view ray: what
    /// the hit's world position, and so the depth offset, follows from.
    pub ray_depth: f32,
    /// Ray-march steps taken, for the layers debug view.
    pub steps: f32,
    /// The ray left the relief through its top without meeting the height field.
    pub exits: bool,
}

impl CurvedResult {
    /// The flat march's result for the parts of the shader that do not care about the bend.
    pub fn parallax(&self) -> ParallaxResult {
        ParallaxResult {
            uv: self.uv,
            depth: self.depth,
            steps: self.steps,
        }
    }
}

/// Curvature along T and B in world units from the model's: `along_t`, `along_b` and
/// `along_n` are the lengths the model matrix gives the unit T, B and N (the normal's through
/// the inverse transpose, inverted). A surface offset along T scales by `along_t` and its drop
/// along N by `along_n`, so its curvature scales by `along_n / along_t²`: `1/s` under a
/// uniform scale `s`.
pub fn world_curvature(k: Vec2, along_t: f32, along_b: f32, along_n: f32) -> Vec2 {
    Vec2::new(
        k.x * along_n / (along_t * along_t).max(1e-12),
        k.y * along_n / (along_b * along_b).max(1e-12),
    )
}

/// The quadric's coefficients in march-depth units per UV², from the world curvature `k`, the
/// world length of one UV unit and the height scale (see the module's units).
pub fn silhouette_bend(k: Vec2, world_per_uv: f32, height_scale: f32) -> Vec2 {
    if height_scale <= 0.0 {
        return Vec2::ZERO;
    }
    k * (0.5 * world_per_uv / height_scale)
}

/// How far the curved surface lies below the tangent plane at a UV offset from the fragment.
pub fn curve_depth(offset: Vec2, bend: Vec2) -> f32 {
    bend.dot(offset * offset)
}

/// The layered march (steep, occlusion or relief; the max-mip march is occlusion's here, its
/// bounds knowing nothing of the bend) under the surface bent by `bend`. The arithmetic is the
/// flat [`super::parallax::parallax_march`]'s with the bend subtracted from the ray's depth
/// wherever it meets the height field, so a zero bend gives the flat march's result exactly.
pub fn parallax_curved(
    uv: Vec2,
    v: Vec3,
    p: &ParallaxParams,
    bend: Vec2,
    depth_at: impl Fn(Vec2) -> f32,
) -> CurvedResult {
    let layers = layer_count(p, v.z);
    let layer_depth = 1.0 / layers;
    let full = v.truncate() * (p.height_scale / v.z.max(1e-3));
    let delta = full * layer_depth;
    let (mut cur_uv, mut cur_layer) = (uv, 0.0f32);
    let mut cur_depth = depth_at(cur_uv);
    let mut prev_depth = cur_depth;
    // The bend where the ray is now and where it was a layer ago.
    let mut cur_bend = 0.0f32;
    let mut prev_bend = 0.0f32;
    let mut steps = 0u32;
    let mut exits = false;
    loop {
        let rel = cur_layer - cur_bend;
        if rel >= cur_depth || steps >= MAX_PARALLAX_STEPS || rel >= 1.0 {
            break;
        }
        if rel < 0.0 {
            exits = true;
            break;
        }
        prev_depth = cur_depth;
        prev_bend = cur_bend;
        cur_uv -= delta;
        cur_depth = depth_at(cur_uv);
        cur_layer += layer_depth;
        cur_bend = curve_depth(uv - cur_uv, bend);
        steps += 1;
    }
    let method = match p.method {
        ParallaxMethod::MaxMip | ParallaxMethod::Cone => ParallaxMethod::Occlusion,
        m => m,
    };
    let (mut hit_uv, mut ray_depth) = (cur_uv, cur_layer);
    let mut taken = steps;
    if !exits && method == ParallaxMethod::Occlusion && steps > 0 {
        let prev_uv = cur_uv + delta;
        let after = cur_depth - cur_layer + cur_bend;
        let before = prev_depth - cur_layer + layer_depth + prev_bend;
        let denom = after - before;
        let w = if denom.abs() > 1e-6 {
            after / denom
        } else {
            0.0
        };
        hit_uv = cur_uv.lerp(prev_uv, w);
        ray_depth = cur_layer + (cur_layer - layer_depth - cur_layer) * w;
    }
    if !exits && method == ParallaxMethod::Relief && steps > 0 {
        let (mut lo_uv, mut lo_layer) = (cur_uv + delta, cur_layer - layer_depth);
        let (mut hi_uv, mut hi_layer) = (cur_uv, cur_layer);
        for _ in 0..p.refine_steps.min(MAX_REFINE_STEPS) {
            let mid_uv = 0.5 * (lo_uv + hi_uv);
            let mid_layer = 0.5 * (lo_layer + hi_layer);
            if mid_layer - curve_depth(uv - mid_uv, bend) >= depth_at(mid_uv) {
                (hi_uv, hi_layer) = (mid_uv, mid_layer);
            } else {
                (lo_uv, lo_layer) = (mid_uv, mid_layer);
            }
        }
        (hit_uv, ray_depth) = (hi_uv, hi_layer);
        taken = steps + p.refine_steps;
    }
    CurvedResult {
        uv: hit_uv,
        depth: ray_depth - curve_depth(uv - hit_uv, bend),
        ray_depth,
        steps: taken as f32,
        exits,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::parallax::parallax_march;

    fn params(method: ParallaxMethod) -> ParallaxParams {
        ParallaxParams {
            method,
            height_scale: 0.05,
            height_bias: 0.0,
            min_layers: 8.0,
            max_layers: 32.0,
            refine_steps: 6,
        }
    }

    fn wavy(uv: Vec2) -> f32 {
        0.5 + 0.45 * (uv.x * 40.0).sin() * (uv.y * 17.0).cos()
    }

    const LAYERED: [ParallaxMethod; 3] = [
        ParallaxMethod::Steep,
        ParallaxMethod::Occlusion,
        ParallaxMethod::Relief,
    ];

    /// Without a bend the curved march is the flat one, bit for bit: a plane with the option on
    /// renders what it did without.
    #[test]
    fn zero_bend_is_the_flat_march_exactly() {
        for method in LAYERED {
            let p = params(method);
            for deg in [0.0f32, 20.0, 45.0, 70.0, 85.0] {
                for az in [0.0f32, 1.0, 2.5, 4.0] {
                    let r = deg.to_radians();
                    let v = Vec3::new(r.sin() * az.cos(), r.sin() * az.sin(), r.cos());
                    let uv = Vec2::new(0.31, 0.62);
                    let flat = parallax_march(uv, v, &p, wavy);
                    let curved = parallax_curved(uv, v, &p, Vec2::ZERO, wavy);
                    assert!(!curved.exits);
                    assert_eq!(curved.parallax(), flat, "{method:?} at {deg}°, {az}");
                    assert_eq!(curved.ray_depth.to_bits(), flat.depth.to_bits());
                }
            }
        }
    }

    /// Over a floor at depth `d` under the bend `b`, the ray's depth relative to the curved
    /// surface at march depth ℓ is `ℓ − b·(ℓ·s)²`, with `s` the UV shift per unit of depth; it
    /// peaks at `1/(4·b·s²)`. Below `d`, the ray never reaches the floor and leaves through the
    /// top; well above it, it hits the floor. Checked on both sides of the boundary.
    #[test]
    fn rays_leave_through_the_top_where_the_floor_curves_away() {
        let d = 0.5;
        let floor = |_: Vec2| d;
        for method in LAYERED {
            let p = params(method);
            let bend = Vec2::splat(40.0);
            for deg in [30.0f32, 60.0, 75.0, 80.0, 84.0, 86.0, 88.0] {
                let r = deg.to_radians();
                let v = Vec3::new(r.sin(), 0.0, r.cos());
                let s = v.x / v.z * p.height_scale;
                // ℓ − bend·s²·ℓ² peaks at 1/(4·bend·s²): below d, the floor is never reached.
                let peak = 1.0 / (4.0 * bend.x * s * s);
                let res = parallax_curved(Vec2::splat(0.5), v, &p, bend, floor);
                if peak < 0.8 * d {
                    assert!(res.exits, "{method:?} at {deg}°: peak {peak}");
                } else if peak > 1.3 * d {
                    assert!(!res.exits, "{method:?} at {deg}°: peak {peak}");
                    assert!((res.depth - d).abs() < 0.05 || method == ParallaxMethod::Steep);
                }
            }
        }
    }

    #[test]
    fn a_bend_makes_the_ray_hit_later_and_shallower() {
        let p = params(ParallaxMethod::Occlusion);
        let v = Vec3::new(0.6, 0.0, 0.8);
        let floor = |_: Vec2| 0.5;
        let flat = parallax_curved(Vec2::splat(0.5), v, &p, Vec2::ZERO, floor);
        let bent = parallax_curved(Vec2::splat(0.5), v, &p, Vec2::splat(200.0), floor);
        assert!(!bent.exits);
        // The floor fell away with the surface, so the ray travels further to reach it...
        assert!(bent.ray_depth > flat.ray_depth + 1e-3);
        // ...and meets it at the same depth below the curved surface.
        assert!((bent.depth - 0.5).abs() < 1e-3, "{bent:?}");
    }

    #[test]
    fn units_follow_curvature_density_and_scale() {
        // A sphere of radius 2 (k = 0.5) textured at 3 world units per UV with a height scale
        // of 0.05: a UV offset of 0.1 is 0.3 world units, the surface drops ½·0.5·0.09 =
        // 0.0225 world units there, and one depth unit is 0.05·3 = 0.15 world units.
        let bend = silhouette_bend(Vec2::splat(0.5), 3.0, 0.05);
        let z = curve_depth(Vec2::new(0.1, 0.0), bend);
        assert!((z - 0.0225 / 0.15).abs() < 1e-6, "{z}");
        assert_eq!(silhouette_bend(Vec2::ONE, 3.0, 0.0), Vec2::ZERO);
        // Doubling the model's scale halves the curvature; stretching only the normal scales it.
        assert_eq!(
            world_curvature(Vec2::new(1.0, 0.5), 2.0, 2.0, 2.0),
            Vec2::new(0.5, 0.25)
        );
        assert_eq!(world_curvature(Vec2::ONE, 1.0, 1.0, 3.0), Vec2::splat(3.0));
    }
}
