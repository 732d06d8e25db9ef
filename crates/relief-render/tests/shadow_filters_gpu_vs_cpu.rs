//! Every shadow filter on the GPU against its CPU twin in `relief_core::shading::shadow_filter`,
//! pixel by pixel.
//!
//! A floor (z = 0) seen head-on by an orthographic camera and a 1×1 square floating over it,
//! under a directional light and a spot. The CPU builds the shadow map the GPU draws from
//! geometry alone (each texel's centre ray meets the square or the floor: the rasteriser's
//! coverage rule), then runs the same lookup point, projection and filter for every floor
//! pixel; the GPU reports its filtered visibility through the `shadow-map` debug view (red,
//! stored raw). Tolerance: 3/255 for at least 99% of the floor's pixels and 0.2 everywhere.
//! What may differ is the rasteriser's fixed-point coverage of texel centres that lie on the
//! square's edge, and the 8-bit weights Mesa's samplers blend a bilinear comparison with.

mod common;

use glam::{Mat4, UVec2, Vec2, Vec3};
use relief_core::shading::light_vector;
use relief_core::shading::shadow::{
    ShadowPlan, shadow_lookup_point, shadow_project, shadow_texel_world,
};
use relief_core::shading::shadow_filter::{PcssLight, shadow_pcf, shadow_pcss, shadow_poisson};
use relief_core::{
    DebugView, Light, Material, Object, OutputEncoding, Scene, ShadowFilter, primitives,
};
use relief_render::render_to_image;

const SIZE: u32 = 128;
const HALF: f32 = 2.0;
/// Coarse enough that a texel spans about a pixel and a half: the filters' footprints show.
const MAP: u32 = 96;
const HEIGHT: f32 = 0.5;
const CENTRE: Vec2 = Vec2::new(-0.3, 0.2);
const TOLERANCE: f32 = 3.0 / 255.0;

fn scene(light: Light, filter: ShadowFilter) -> Scene {
    let m = Material {
        albedo: Vec3::ONE,
        specular_strength: 0.0,
        ..Material::default()
    };
    let mut scene = common::floor_from_above(HALF, m.clone());
    scene.objects.push(Object::new(
        "occluder",
        primitives::quad(1.0, 1.0),
        Mat4::from_translation(CENTRE.extend(HEIGHT)),
        m,
    ));
    scene.lights = vec![light.with_shadows()];
    scene.settings.msaa = 1;
    scene.settings.output = OutputEncoding::Linear;
    scene.settings.debug = DebugView::ShadowMap;
    scene.settings.size = UVec2::splat(SIZE);
    scene.settings.shadow_map_size = MAP;
    scene.settings.shadow_filter = filter;
    scene
}

fn in_square(q: Vec2) -> bool {
    let d = (q - CENTRE).abs();
    d.x <= 0.5 && d.y <= 0.5
}

/// The depth the GPU stores at texel (x, y) of the layer seen through `view`: what the ray
/// through the texel's centre meets first, the square or the floor (1.0: nothing).
fn stored_depth(view: Mat4, x: u32, y: u32) -> f32 {
    let ndc = Vec2::new(
        (x as f32 + 0.5) / MAP as f32 * 2.0 - 1.0,
        1.0 - (y as f32 + 0.5) / MAP as f32 * 2.0,
    );
    let inv = view.inverse();
    let a = inv.project_point3(ndc.extend(0.0));
    let b = inv.project_point3(ndc.extend(1.0));
    let at_height = |z: f32| {
        let t = (z - a.z) / (b.z - a.z);
        (0.0..=1.0).contains(&t).then(|| a + (b - a) * t)
    };
    if let Some(p) = at_height(HEIGHT).filter(|p| in_square(p.truncate())) {
        return view.project_point3(p).z;
    }
    match at_height(0.0) {
        Some(p) if p.x.abs() <= HALF && p.y.abs() <= HALF => view.project_point3(p).z,
        _ => 1.0,
    }
}

struct Compared {
    floor: usize,
    within: usize,
    worst: f32,
    /// Pixels neither fully lit nor fully shadowed, by the CPU.
    penumbra: usize,
}

fn compare(light: Light, filter: ShadowFilter) -> Compared {
    let (_ctx, mut renderer) = common::gpu();
    let s = scene(light, filter);
    let image = render_to_image(&mut renderer, &s, SIZE, SIZE).unwrap();
    let plan = ShadowPlan::of(&s);
    let shadow = plan.lights[0].as_ref().unwrap();
    let view = shadow.views[0];
    let map: Vec<f32> = (0..MAP * MAP)
        .map(|i| stored_depth(view, i % MAP, i / MAP))
        .collect();
    let stored = |x: u32, y: u32| map[(y * MAP + x) as usize];
    let st = light.shadow;
    let offsets = Vec3::new(st.bias, st.slope_bias, st.normal_offset);
    let mut out = Compared {
        floor: 0,
        within: 0,
        worst: 0.0,
        penumbra: 0,
    };
    for y in 0..SIZE {
        for x in 0..SIZE {
            let p = Vec3::new(
                ((x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0) * HALF,
                (1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0) * HALF,
                0.0,
            );
            // Pixels that see the square (and one pixel around it) are not floor.
            let d = (p.truncate() - CENTRE).abs() - Vec2::splat(0.5 + 2.0 * HALF / SIZE as f32);
            if d.max_element() < 0.0 {
                continue;
            }
            let (l, distance) = light_vector(&light, p);
            let texel_world = shadow_texel_world(shadow.texel, distance);
            let q = shadow_lookup_point(p, Vec3::Z, l, offsets, texel_world, filter.reach());
            let c = shadow_project(view, q);
            let pixel = Vec2::new(x as f32, y as f32);
            let cpu = match filter {
                ShadowFilter::Hard => shadow_pcf(c, MAP, 1, stored),
                ShadowFilter::Pcf3 => shadow_pcf(c, MAP, 3, stored),
                ShadowFilter::Pcf5 => shadow_pcf(c, MAP, 5, stored),
                ShadowFilter::Poisson => shadow_poisson(c, MAP, pixel, stored),
                ShadowFilter::Pcss => {
                    let light = PcssLight {
                        size: st.size,
                        texel_world,
                        distance,
                    };
                    let depth_at = |s: f32| shadow_project(view, q + l * s).z;
                    shadow_pcss(c, MAP, pixel, light, depth_at, stored)
                }
            };
            let gpu = image.get_pixel(x, y)[0] as f32 / 255.0;
            let err = (gpu - cpu).abs();
            out.floor += 1;
            out.within += (err <= TOLERANCE) as usize;
            out.worst = out.worst.max(err);
            out.penumbra += (cpu > 0.02 && cpu < 0.98) as usize;
        }
    }
    out
}

/// Compares one filter and returns its penumbra's size in pixels.
fn check_one(what: &str, light: Light, filter: ShadowFilter) -> usize {
    let o = compare(light, filter);
    let share = o.within as f32 / o.floor as f32;
    eprintln!(
        "{what}, {filter:?}: {:.2}% within {TOLERANCE:.4}, worst {:.3}, {} penumbra pixels",
        share * 100.0,
        o.worst,
        o.penumbra
    );
    assert!(
        o.floor > 10_000,
        "{what}: the floor fills most of the image"
    );
    assert!(
        share >= 0.99,
        "{what}, {filter:?}: {share} within tolerance"
    );
    assert!(o.worst <= 0.2, "{what}, {filter:?}: worst {}", o.worst);
    o.penumbra
}

fn check(what: &str, light: Light) -> Vec<usize> {
    ShadowFilter::ALL
        .iter()
        .map(|f| check_one(what, light, *f))
        .collect()
}

/// `light` four times as large, for `pcss`.
fn larger(mut light: Light) -> Light {
    light.shadow.size *= 4.0;
    light
}

#[test]
fn every_filter_matches_its_cpu_twin_under_a_directional_light() {
    let p = check(
        "directional",
        Light::directional(Vec3::new(1.2, -0.8, -1.0), Vec3::ONE),
    );
    // hard, pcf3, pcf5, poisson: each softer than the one before it.
    assert!(p[0] < p[1] && p[1] < p[2] && p[2] < p[3], "{p:?}");
    // A larger light widens pcss's penumbra, here past the fixed filters'.
    let light = Light::directional(Vec3::new(1.2, -0.8, -1.0), Vec3::ONE);
    let wide = check_one("directional, 4× larger", larger(light), ShadowFilter::Pcss);
    assert!(wide > p[4] && wide > p[2], "{wide} vs {p:?}");
}

#[test]
fn every_filter_matches_its_cpu_twin_under_a_spot() {
    let p = check(
        "spot",
        Light::spot(
            Vec3::new(1.2, -0.9, 2.0),
            Vec3::new(-1.5, 1.1, -2.0),
            50f32.to_radians(),
            60f32.to_radians(),
            Vec3::ONE,
        ),
    );
    assert!(p[0] < p[1] && p[1] < p[2], "{p:?}");
}
