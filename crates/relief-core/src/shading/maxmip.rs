//! CPU twin of the accelerated march in `relief-render/src/shaders/parallax.wgsl`
//! (`parallax_maxmip`): parallax occlusion mapping that skips, in one step, the layers a
//! maximum mipmap ([`HeightBounds`]) proves the ray cannot hit.
//!
//! It visits a subset of occlusion's layers and stops at the same one, the first below the
//! surface: a layer is skipped only when its depth is above the least depth (greatest height)
//! of the 3 × 3 block of cells around the ray, and the ray moves less than a cell's width
//! (less the sampler's reach) between fetches of the bound. The linear step between the last
//! two layers is occlusion's, so the result is occlusion's.

use glam::{Vec2, Vec3};

use super::parallax::{MAX_PARALLAX_STEPS, ParallaxParams, ParallaxResult, layer_count};
use crate::texture::bounds::HeightBounds;

/// The bound's cells are chosen about this many layers wide: wider cells skip more at once but
/// bound more loosely.
pub const SKIP_LAYERS: f32 = 4.0;

/// Subtracted from every bound: filtered samples (8-bit weights on Mesa, 16-bit floats) may
/// land a little outside the texels they blend.
pub const BOUND_MARGIN: f32 = 1.0 / 512.0;

/// What the march knows of the height map beyond its samples.
#[derive(Debug, Clone, Copy)]
pub struct Skip<'a> {
    /// The height map's per-cell bounds, as uploaded beside it.
    pub bounds: &'a HeightBounds,
    /// The map stores depth (white deep), not height.
    pub height_is_depth: bool,
    /// Mip level the march samples at (`UvGrad::height_lod` in the shader).
    pub lod: f32,
}

/// The level of the bounds the march reads and how many layers one bound covers beyond the
/// point it is fetched at: the twin of the shader's `skip_plan`. `step_texels` is one layer's
/// UV step in texels (longer axis).
pub fn skip_plan(step_texels: f32, lod: f32, levels: u32) -> (u32, f32) {
    // A sample at mip level k blends texels up to about 1.5 · 2^k away from its point.
    let reach = 2.0 * lod.max(0.0).ceil().exp2();
    let want = (SKIP_LAYERS * step_texels + reach).max(2.0).log2().ceil();
    let level = (want as u32).clamp(1, levels.max(1));
    let cell = (level as f32).exp2();
    let most = ((cell - reach) / step_texels.max(1e-6)).floor().max(1.0);
    (level, most)
}

impl Skip<'_> {
    /// Least depth under the bound at `uv`, less the margin.
    fn bound(&self, uv: Vec2, level: u32) -> f32 {
        let [lo, hi] = self.bounds.at(uv, level);
        let least = if self.height_is_depth { lo } else { 1.0 - hi };
        least - BOUND_MARGIN
    }
}

/// Parallax occlusion mapping with empty-space skipping. Without `skip` no layer is skipped
/// and the march is occlusion's.
pub fn parallax_maxmip(
    uv: Vec2,
    v: Vec3,
    p: &ParallaxParams,
    skip: Option<&Skip>,
    depth_at: impl Fn(Vec2) -> f32,
) -> ParallaxResult {
    let layers = layer_count(p, v.z);
    let layer_depth = 1.0 / layers;
    let full = v.truncate() * (p.height_scale / v.z.max(1e-3));
    let delta = full * layer_depth;
    let plan = skip.map(|s| {
        let size = Vec2::new(s.bounds.width as f32, s.bounds.height as f32);
        let step = (delta * size).abs().max_element();
        skip_plan(step, s.lod, s.bounds.levels.len() as u32)
    });
    let (mut i, mut cur_layer, mut cur_uv) = (0.0f32, 0.0f32, uv);
    let mut cur_depth = depth_at(cur_uv);
    let mut prev_depth = cur_depth;
    let mut last = 1.0f32;
    let mut steps = 0u32;
    // The bound fetched last and the last layer it covers: one fetch serves every layer
    // within `most` of where it was taken.
    let (mut bound, mut covered) = (0.0f32, -1.0f32);
    while !(cur_layer >= cur_depth || steps >= MAX_PARALLAX_STEPS || cur_layer >= 1.0) {
        let mut n = 1.0;
        if let (Some(s), Some((level, most))) = (skip, plan) {
            if i >= covered {
                bound = s.bound(cur_uv, level);
                covered = i + most;
            }
            // Layers above the bound cannot hit: the first that may is
            // ceil((bound − layer) / thickness) on; every layer skipped is one the bound covers.
            n = ((bound - cur_layer) / layer_depth)
                .ceil()
                .clamp(1.0, covered - i + 1.0);
        }
        prev_depth = cur_depth;
        i += n;
        last = n;
        cur_layer = i * layer_depth;
        cur_uv = uv - i * delta;
        cur_depth = depth_at(cur_uv);
        steps += 1;
    }
    if steps == 0 {
        return ParallaxResult {
            uv: cur_uv,
            depth: cur_layer,
            steps: 0.0,
        };
    }
    if last > 1.0 {
        // The layer above the hit was skipped, so never sampled.
        prev_depth = depth_at(cur_uv + delta);
    }
    super::parallax::occlusion_step(
        cur_uv,
        delta,
        cur_layer,
        layer_depth,
        cur_depth,
        prev_depth,
        steps,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::ParallaxMethod;
    use crate::shading::parallax::parallax_march;
    use crate::texture::{ColorSpace, Texture};

    const N: u32 = 128;

    /// A depth map (white deep) of a few raised blocks on a deep floor, with a ramp: much
    /// empty space above the floor, and walls to hit.
    fn blocks() -> Texture {
        let mut bytes = Vec::new();
        for y in 0..N {
            for x in 0..N {
                let block = (x / 16 + y / 16) % 3 == 0;
                let d = if block { (40 + x % 16 * 4) as u8 } else { 230 };
                bytes.extend([d, d, d, 255]);
            }
        }
        Texture::from_rgba8("blocks", N, N, bytes, ColorSpace::Linear).unwrap()
    }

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

    /// Over many views and points, the accelerated march lands where occlusion does (up to the
    /// rounding of where a layer's UV is computed) and takes fewer steps overall.
    #[test]
    fn skipping_keeps_occlusions_hit_with_fewer_steps() {
        let tex = blocks();
        let bounds = HeightBounds::build(&tex, 0);
        let skip = Skip {
            bounds: &bounds,
            height_is_depth: true,
            lod: 0.0,
        };
        let depth = |uv: Vec2| tex.sample_bilinear(uv).x;
        let (mut ours, mut theirs, mut worst) = (0.0, 0.0, 0.0f32);
        for a in 0..12 {
            let t = (5.0 + a as f32 * 6.5f32).to_radians();
            let phi = a as f32 * 0.7;
            let v = Vec3::new(t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos());
            for k in 0..200 {
                let uv = Vec2::new((k as f32 * 0.137).fract(), (k as f32 * 0.291).fract());
                let pom = parallax_march(uv, v, &params(ParallaxMethod::Occlusion), depth);
                let fast =
                    parallax_maxmip(uv, v, &params(ParallaxMethod::MaxMip), Some(&skip), depth);
                worst = worst.max((pom.uv - fast.uv).length());
                ours += fast.steps;
                theirs += pom.steps;
            }
        }
        assert!(
            worst < 1e-4,
            "the accelerated hit is {worst} from occlusion's"
        );
        assert!(
            ours < 0.8 * theirs,
            "{ours} steps against occlusion's {theirs}: the blocks' floor should be skipped"
        );
    }

    /// Without bounds nothing is skipped: the march is occlusion's, step for step.
    #[test]
    fn without_bounds_it_is_occlusion() {
        let tex = blocks();
        let depth = |uv: Vec2| tex.sample_bilinear(uv).x;
        let v = Vec3::new(0.5, 0.2, 0.8).normalize();
        for k in 0..50 {
            let uv = Vec2::new(k as f32 / 50.0, 0.3);
            let pom = parallax_march(uv, v, &params(ParallaxMethod::Occlusion), depth);
            let plain = parallax_maxmip(uv, v, &params(ParallaxMethod::MaxMip), None, depth);
            assert_eq!(pom.steps, plain.steps);
            assert!((pom.uv - plain.uv).length() < 1e-5);
        }
    }

    #[test]
    fn one_step_never_leaves_the_block_the_bound_covers() {
        for (step, lod) in [
            (0.3, 0.0),
            (5.0, 0.0),
            (5.0, 2.4),
            (300.0, 0.0),
            (0.01, 6.0),
        ] {
            let (level, most) = skip_plan(step, lod, 10);
            let reach = 2.0 * f32::exp2(lod.ceil());
            let cell = f32::exp2(level as f32);
            assert!(most >= 1.0);
            assert!(
                most == 1.0 || most * step + reach <= cell,
                "step {step} lod {lod}: {most} layers of {step} texels in a {cell}-texel cell"
            );
        }
    }
}
