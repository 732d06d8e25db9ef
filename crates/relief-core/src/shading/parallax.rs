//! CPU twins of `relief-render/src/shaders/parallax.wgsl`, function for function.
//!
//! Everything works on *depth* (0 at the surface, 1 deepest) in tangent space, with `V` the unit
//! vector from the surface towards the eye and `xy` along +u, +v. `depth_at` is the sampled
//! depth map (a height map read as `1 − height`); tests pass analytic fields.

use glam::{Vec2, Vec3};

use crate::material::{HeightMap, Material, ParallaxMethod};

/// Ray marches never take more steps than this, whatever the material asks.
pub const MAX_PARALLAX_STEPS: u32 = 256;

/// Relief mapping's binary search never refines more often than this.
pub const MAX_REFINE_STEPS: u32 = 32;

/// How fast the self-shadow darkens with the light ray's penetration below the surface.
pub const SHADOW_SHARPNESS: f32 = 8.0;

/// The parallax inputs of one material, as the shader's `DrawUniform` carries them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParallaxParams {
    /// Which displacement is applied.
    pub method: ParallaxMethod,
    /// Depth of the relief in UV units (the height map's scale).
    pub height_scale: f32,
    /// Added to the height before scaling, for the offset methods.
    pub height_bias: f32,
    /// Ray-march layers looking straight at the surface.
    pub min_layers: f32,
    /// Ray-march layers at grazing angles.
    pub max_layers: f32,
    /// Binary-search steps of relief mapping.
    pub refine_steps: u32,
}

impl ParallaxParams {
    /// The parameters `material` is drawn with: its effective parallax, and scale and bias 0
    /// without a height map.
    pub fn of(material: &Material) -> Self {
        let (scale, bias) = material
            .height_map
            .as_ref()
            .map_or((0.0, 0.0), |h: &HeightMap| (h.scale, h.bias));
        let p = material.effective_parallax();
        Self {
            method: p.method,
            height_scale: scale,
            height_bias: bias,
            min_layers: p.min_layers,
            max_layers: p.max_layers,
            refine_steps: p.refine_steps,
        }
    }
}

/// Where the view ray lands: displaced UV, the depth of the hit, and the steps it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParallaxResult {
    /// The displaced texture coordinates.
    pub uv: Vec2,
    /// Depth below the top surface at the hit, 0 to 1.
    pub depth: f32,
    /// Ray-march steps taken, for the layers debug view.
    pub steps: f32,
}

/// The course's formula: `uv − V.xy / V.z · (depth · scale + bias)`.
pub fn parallax_offset(
    uv: Vec2,
    v: Vec3,
    p: &ParallaxParams,
    depth_at: impl Fn(Vec2) -> f32,
) -> ParallaxResult {
    let d = depth_at(uv);
    let shift = v.truncate() * ((d * p.height_scale + p.height_bias) / v.z.max(1e-3));
    ParallaxResult {
        uv: uv - shift,
        depth: d,
        steps: 1.0,
    }
}

/// Offset limiting: without the division by `V.z`, the shift never exceeds the depth.
pub fn parallax_offset_limited(
    uv: Vec2,
    v: Vec3,
    p: &ParallaxParams,
    depth_at: impl Fn(Vec2) -> f32,
) -> ParallaxResult {
    let d = depth_at(uv);
    let shift = v.truncate() * (d * p.height_scale + p.height_bias);
    ParallaxResult {
        uv: uv - shift,
        depth: d,
        steps: 1.0,
    }
}

/// A mip level that blends two levels only within a quarter level of halfway between them and
/// is a whole level elsewhere (brilinear filtering): the level the shader's march and its
/// final fetches sample at, since a whole level is a single-level fetch.
pub fn brilinear_lod(lod: f32) -> f32 {
    let whole = lod.floor();
    whole + ((lod - whole - 0.5) * 2.0 + 0.5).clamp(0.0, 1.0)
}

/// More layers at grazing angles, where the ray crosses more texels per layer.
pub fn layer_count(p: &ParallaxParams, cos_angle: f32) -> f32 {
    let t = cos_angle.abs();
    (p.max_layers + (p.min_layers - p.max_layers) * t).clamp(1.0, MAX_PARALLAX_STEPS as f32)
}

/// Occlusion's last step: between the layer the march stopped at (`cur_*`, below the surface)
/// and the one before it (`prev_depth`, above), the point where the ray meets the straight line
/// joining the two sampled depths. Shared by occlusion and the max-mip march, whose result is
/// occlusion's.
pub(crate) fn occlusion_step(
    cur_uv: Vec2,
    delta: Vec2,
    cur_layer: f32,
    layer_depth: f32,
    cur_depth: f32,
    prev_depth: f32,
    steps: u32,
) -> ParallaxResult {
    let prev_uv = cur_uv + delta;
    let after = cur_depth - cur_layer;
    let before = prev_depth - cur_layer + layer_depth;
    let denom = after - before;
    let w = if denom.abs() > 1e-6 {
        after / denom
    } else {
        0.0
    };
    ParallaxResult {
        uv: cur_uv.lerp(prev_uv, w),
        depth: cur_layer + (cur_layer - layer_depth - cur_layer) * w,
        steps: steps as f32,
    }
}

/// Steep parallax, then occlusion's linear step or relief's binary search.
pub fn parallax_march(
    uv: Vec2,
    v: Vec3,
    p: &ParallaxParams,
    depth_at: impl Fn(Vec2) -> f32,
) -> ParallaxResult {
    let layers = layer_count(p, v.z);
    let layer_depth = 1.0 / layers;
    let full = v.truncate() * (p.height_scale / v.z.max(1e-3));
    let delta = full * layer_depth;
    let (mut cur_uv, mut cur_layer) = (uv, 0.0f32);
    let mut cur_depth = depth_at(cur_uv);
    // Carried from the march so that occlusion's interpolation needs no extra fetch.
    let mut prev_depth = cur_depth;
    let mut steps = 0u32;
    while !(cur_layer >= cur_depth || steps >= MAX_PARALLAX_STEPS || cur_layer >= 1.0) {
        prev_depth = cur_depth;
        cur_uv -= delta;
        cur_depth = depth_at(cur_uv);
        cur_layer += layer_depth;
        steps += 1;
    }
    if p.method == ParallaxMethod::Occlusion && steps > 0 {
        return occlusion_step(
            cur_uv,
            delta,
            cur_layer,
            layer_depth,
            cur_depth,
            prev_depth,
            steps,
        );
    }
    if p.method == ParallaxMethod::Relief && steps > 0 {
        let (mut lo_uv, mut lo_layer) = (cur_uv + delta, cur_layer - layer_depth);
        let (mut hi_uv, mut hi_layer) = (cur_uv, cur_layer);
        for _ in 0..p.refine_steps.min(MAX_REFINE_STEPS) {
            let mid_uv = 0.5 * (lo_uv + hi_uv);
            let mid_layer = 0.5 * (lo_layer + hi_layer);
            if mid_layer >= depth_at(mid_uv) {
                (hi_uv, hi_layer) = (mid_uv, mid_layer);
            } else {
                (lo_uv, lo_layer) = (mid_uv, mid_layer);
            }
        }
        return ParallaxResult {
            uv: hi_uv,
            depth: hi_layer,
            steps: (steps + p.refine_steps) as f32,
        };
    }
    ParallaxResult {
        uv: cur_uv,
        depth: cur_layer,
        steps: steps as f32,
    }
}

/// Dispatches on the method, as the shader's `parallax_uv` does.
pub fn parallax_uv(
    uv: Vec2,
    v: Vec3,
    p: &ParallaxParams,
    depth_at: impl Fn(Vec2) -> f32,
) -> ParallaxResult {
    match p.method {
        ParallaxMethod::None => ParallaxResult {
            uv,
            depth: 0.0,
            steps: 0.0,
        },
        ParallaxMethod::Offset => parallax_offset(uv, v, p, depth_at),
        ParallaxMethod::OffsetLimited => parallax_offset_limited(uv, v, p, depth_at),
        ParallaxMethod::Steep | ParallaxMethod::Occlusion | ParallaxMethod::Relief => {
            parallax_march(uv, v, p, depth_at)
        }
        // Without the height map's bounds the accelerated march skips nothing and is occlusion
        // (`maxmip::tests::without_bounds_it_is_occlusion`); its twin with the bounds is
        // `maxmip::parallax_maxmip`, which imports this module, not the other way round.
        // The cone march needs its cone map, which a depth sampler does not carry: its twin is
        // `cone::parallax_cone`. Given only depths it is the march it approximates.
        ParallaxMethod::MaxMip | ParallaxMethod::Cone => {
            let occlusion = ParallaxParams {
                method: ParallaxMethod::Occlusion,
                ..*p
            };
            parallax_march(uv, v, &occlusion, depth_at)
        }
    }
}

/// Self-shadowing from the hit at (`uv`, `depth`) towards the tangent-space light direction
/// `l`: 1 lit, 0 fully shadowed, soft in between.
pub fn parallax_shadow(
    uv: Vec2,
    depth: f32,
    l: Vec3,
    p: &ParallaxParams,
    depth_at: impl Fn(Vec2) -> f32,
) -> f32 {
    if l.z <= 0.0 {
        return 0.0;
    }
    if depth <= 1e-4 {
        return 1.0;
    }
    // Layers as thick as the view march's: a hit near the surface, as most are, is a step or
    // two from leaving the height field.
    let steps = (layer_count(p, l.z) * depth).ceil().max(1.0);
    let layer_depth = depth / steps;
    let delta = l.truncate() / l.z * p.height_scale * layer_depth;
    // Step i of the ray (1, 2, ...) is r = steps − i layers below the top, at depth
    // r · layer_depth, and its penetration weighs r / steps (1 at the hit, 0 at the top).
    // Counting r down, r reaches 0 exactly where the ray leaves the height field.
    let weight = SHADOW_SHARPNESS / steps;
    let (mut cur_uv, mut r) = (uv + delta, steps - 1.0);
    let mut worst = 0.0f32;
    // The most any step can darken: its penetration is at most its own layer's depth (depths
    // count from 0, the top), and the layer and the weight both fall along the ray, so once
    // r² · layer_depth · weight is no more than the worst so far, no later step changes the
    // answer.
    let most = layer_depth * weight;
    // As the shader's: a count bounds the march whatever r holds (for finite input r ends it
    // first).
    let mut taken = 0;
    while !(r <= 0.0 || worst >= 1.0 || r * r * most <= worst || taken >= MAX_PARALLAX_STEPS) {
        taken += 1;
        // Nothing stands above the top: a float map's height over 1 shadows as the top does.
        let d = depth_at(cur_uv).max(0.0);
        let cur_layer = r * layer_depth;
        if d < cur_layer {
            worst = worst.max((cur_layer - d) * r * weight);
        }
        cur_uv += delta;
        r -= 1.0;
    }
    1.0 - worst.clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {

    #[test]
    fn brilinear_lod_is_whole_away_from_halfway_and_continuous() {
        for (lod, want) in [
            (0.0, 0.0),
            (0.2, 0.0),
            (0.25, 0.0),
            (0.5, 0.5),
            (0.75, 1.0),
            (0.9, 1.0),
            (2.1, 2.0),
            (2.6, 2.7),
        ] {
            assert!(
                (brilinear_lod(lod) - want).abs() < 1e-5,
                "{lod} gave {}",
                brilinear_lod(lod)
            );
        }
        let mut last = brilinear_lod(0.0);
        for k in 1..=400 {
            let v = brilinear_lod(k as f32 * 0.01);
            assert!(
                v >= last && v - last <= 0.021,
                "jump at {}",
                k as f32 * 0.01
            );
            last = v;
        }
    }
    use super::*;

    /// A raised square: depth 0 (surface) inside [0.4, 0.6]², depth 1 elsewhere.
    fn raised_square(uv: Vec2) -> f32 {
        let inside = (0.4..=0.6).contains(&uv.x) && (0.4..=0.6).contains(&uv.y);
        if inside { 0.0 } else { 1.0 }
    }

    fn params(method: ParallaxMethod) -> ParallaxParams {
        ParallaxParams {
            method,
            height_scale: 0.1,
            height_bias: 0.0,
            min_layers: 8.0,
            max_layers: 32.0,
            refine_steps: 8,
        }
    }

    fn view(deg_from_normal: f32) -> Vec3 {
        let r = deg_from_normal.to_radians();
        Vec3::new(r.sin(), 0.0, r.cos())
    }

    #[test]
    fn offset_is_the_course_formula() {
        let p = ParallaxParams {
            height_bias: -0.02,
            ..params(ParallaxMethod::Offset)
        };
        let v = Vec3::new(0.3, -0.2, 0.5).normalize();
        let uv = Vec2::new(0.2, 0.7);
        let r = parallax_offset(uv, v, &p, |_| 0.75);
        let expect = uv - v.truncate() / v.z * (0.75 * 0.1 - 0.02);
        assert!(r.uv.abs_diff_eq(expect, 1e-7));
        let limited = parallax_offset_limited(uv, v, &p, |_| 0.75);
        assert!(
            limited
                .uv
                .abs_diff_eq(uv - v.truncate() * (0.75 * 0.1 - 0.02), 1e-7)
        );
    }

    /// Looking at 60° from the normal onto the floor (depth 1) just outside the raised square, the
    /// true hit lies `scale · tan 60°` back along the view's x; occlusion and relief find it to
    /// within a small fraction of a layer's UV step, steep to within one step.
    #[test]
    fn layered_methods_find_the_true_floor_intersection() {
        let v = view(60.0);
        let uv = Vec2::new(0.8, 0.5);
        let truth = uv - Vec2::new(0.1 * 60f32.to_radians().tan(), 0.0);
        for (method, tol) in [
            (ParallaxMethod::Steep, 0.1 * 1.733 / 8.0 + 1e-5),
            (ParallaxMethod::Occlusion, 1e-4),
            (ParallaxMethod::Relief, 1e-4),
        ] {
            let p = params(method);
            let r = parallax_march(uv, v, &p, raised_square);
            let err = (r.uv - truth).length();
            assert!(
                err <= tol,
                "{method:?}: hit {:?}, truth {truth:?}, error {err}",
                r.uv
            );
            assert!((r.depth - 1.0).abs() < 1e-4 || method == ParallaxMethod::Steep);
        }
    }

    /// The ray enters the raised square's wall: the hit is on the wall, at the square's edge.
    #[test]
    fn relief_finds_the_wall_of_a_step() {
        let v = view(45.0);
        // From the floor just right of the square, looking back towards it (V.x < 0 moves uv +x).
        let v = Vec3::new(-v.x, 0.0, v.z);
        let uv = Vec2::new(0.56, 0.5);
        let p = params(ParallaxMethod::Relief);
        let r = parallax_march(uv, v, &p, raised_square);
        // Inside the square the surface is at depth 0: the ray hits at once.
        assert_eq!(r.uv, uv);
        let outside = Vec2::new(0.35, 0.5);
        let r = parallax_march(outside, v, &p, raised_square);
        // Marching +x from 0.35, the ray would reach depth 1 at 0.45 but meets the wall at 0.4.
        assert!((r.uv.x - 0.4).abs() < 0.1 / 8.0, "hit at {:?}", r.uv);
        assert!(
            r.depth < 0.55,
            "the wall is hit above the floor, at depth {}",
            r.depth
        );
    }

    #[test]
    fn grazing_views_stay_finite_for_every_method() {
        for method in ParallaxMethod::ALL
            .into_iter()
            .filter(|m| *m != ParallaxMethod::None)
        {
            for z in [1.0, 0.1, 1e-3, 1e-6, 0.0] {
                let v = Vec3::new((1.0f32 - z * z).sqrt(), 0.0, z);
                let r = parallax_uv(Vec2::splat(0.5), v, &params(method), |uv| {
                    (uv.x * 40.0).sin() * 0.5 + 0.5
                });
                assert!(
                    r.uv.is_finite() && r.depth.is_finite(),
                    "{method:?} at V.z = {z}: {r:?}"
                );
            }
        }
    }

    /// A low light from +x over the raised square shadows the floor on the −x side, over about
    /// `scale / tan(elevation)` in UV, and leaves the +x side lit.
    #[test]
    fn raised_square_casts_its_shadow_away_from_the_light() {
        let p = params(ParallaxMethod::Occlusion);
        let elevation = 30f32.to_radians();
        let l = Vec3::new(elevation.cos(), 0.0, elevation.sin());
        let shadow_len = 0.1 / elevation.tan();
        let lit_at = |x: f32| parallax_shadow(Vec2::new(x, 0.5), 1.0, l, &p, raised_square);
        assert!(
            lit_at(0.4 - 0.3 * shadow_len) < 0.05,
            "just beside the square must be dark"
        );
        assert!(
            lit_at(0.4 - 1.3 * shadow_len) > 0.95,
            "beyond the shadow's length must be lit"
        );
        assert!(lit_at(0.65) > 0.95, "the side facing the light must be lit");
        // Light below the horizon: everything is in shadow.
        assert_eq!(
            parallax_shadow(
                Vec2::splat(0.2),
                1.0,
                Vec3::new(1.0, 0.0, -0.1),
                &p,
                raised_square
            ),
            0.0
        );
    }
}
