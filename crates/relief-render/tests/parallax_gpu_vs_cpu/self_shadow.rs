//! Self-shadowing on the GPU against `parallax_shadow`, its CPU twin, pixel by pixel.
//!
//! The quad is lit by one directional light with no ambient and no specular term, and has no
//! normal map, so every pixel is `albedo · (N·L) · visibility`: a render with self-shadows over
//! the same render without them is the GPU's visibility. The twin marches from the CPU
//! march's hit. Tolerance: 0.03 for at least 95% of the quad's pixels, mean error under 0.005
//! (0.02 for steep parallax); the rest are where the view march stopped one layer apart (see
//! the top of `main.rs`), which moves the shadow ray's start.

use super::*;
use relief_core::shading::parallax::parallax_shadow;

fn lit_scene(method: ParallaxMethod, towards_light: Vec3, shadows: bool) -> Scene {
    let mut s = scene(method, Vec3::new(0.9, 0.5, 1.6), EdgeMode::Repeat);
    let m = &mut s.objects[0].material;
    m.parallax.shadows = shadows;
    m.ambient = 0.0;
    m.specular_strength = 0.0;
    // Bright enough at a low elevation that 8 bits resolve the ratio to under 1%.
    s.lights = vec![Light::directional(-towards_light, Vec3::splat(3.0))];
    s
}

/// `mean`: the largest mean error allowed. Steep parallax stops on whole layers, so where the
/// GPU and the twin stop one layer apart the shadow ray starts a layer apart too, and those
/// pixels differ by much more than the rest.
fn compare(method: ParallaxMethod, towards_light: Vec3, mean_limit: f64) {
    let l = towards_light.normalize();
    let (_ctx, mut renderer) = common::gpu();
    let shadowed = render_to_image(&mut renderer, &lit_scene(method, l, true), W, H).unwrap();
    let s = lit_scene(method, l, false);
    let lit = render_to_image(&mut renderer, &s, W, H).unwrap();
    let params = ParallaxParams::of(&s.objects[0].material);
    let tex = height_texture(&s);
    let depth = |uv| tex.sample_bilinear(uv).x;
    let (mut total, mut within, mut err_sum, mut dark) = (0usize, 0usize, 0f64, 0usize);
    for y in 0..H {
        for x in 0..W {
            let Some(p) = hit(&s, x, y) else { continue };
            let full = lit.get_pixel(x, y)[0] as f32;
            assert!(
                full > 100.0,
                "pixel ({x}, {y}) is too dark to divide by ({full})"
            );
            total += 1;
            let uv = (p.truncate() + Vec2::ONE) * 0.5;
            let v = s.camera.towards_eye(p);
            // The quad's tangent frame is the world's: L in tangent space is L.
            let r = parallax_uv(uv, v, &params, depth);
            let expect = parallax_shadow(r.uv, r.depth, l, &params, depth);
            let gpu = shadowed.get_pixel(x, y)[0] as f32 / full;
            let err = (gpu - expect).abs();
            err_sum += err as f64;
            within += (err <= 0.03) as usize;
            dark += (expect < 0.9) as usize;
        }
    }
    let (share, mean) = (within as f64 / total as f64, err_sum / total as f64);
    assert!(
        dark * 10 > total,
        "{method:?}: the light must darken a tenth of the quad by a tenth ({dark} of {total} pixels)"
    );
    assert!(
        share >= 0.95,
        "{method:?}: only {:.2}% of pixels within 0.03",
        share * 100.0
    );
    assert!(
        mean < mean_limit,
        "{method:?}: mean visibility error {mean:.4}"
    );
    eprintln!(
        "{method:?}: {:.2}% within 0.03, mean {mean:.4}, {dark} of {total} shadowed",
        share * 100.0
    );
}

#[test]
fn occlusion_self_shadows_match_cpu() {
    compare(ParallaxMethod::Occlusion, Vec3::new(-1.0, 0.3, 0.25), 0.005);
}

#[test]
fn steep_self_shadows_match_cpu() {
    compare(ParallaxMethod::Steep, Vec3::new(0.4, -1.0, 0.3), 0.02);
}

#[test]
fn relief_self_shadows_match_cpu() {
    compare(ParallaxMethod::Relief, Vec3::new(1.0, 0.5, 0.3), 0.005);
}
