//! Shadow maps against the analytic shadow of a square occluder over a floor, and no acne on a
//! lit floor at grazing light.
//!
//! The floor is the z = 0 plane seen head-on by an orthographic camera, a 1×1 square floats
//! above it, and each floor pixel's world point is known in closed form. The CPU decides from
//! geometry alone whether the segment from that point to the light crosses the square; the
//! GPU's pixel must agree everywhere except within [`BAND_TEXELS`] shadow-map texels (at the
//! floor point, in world units) of the predicted outline. That band holds what filtering and
//! biasing legitimately move: the 2×2 comparison (one texel), the 3×3 filter's reach (one
//! texel) and the offsets (one to two texels at these angles). Measured on lavapipe and on
//! llvmpipe GL alike: worst disagreement 1.11 texels (directional), 1.72 (spot), 0.95 (point).

mod common;

use glam::{Mat4, UVec2, Vec2, Vec3};
use relief_core::shading::shadow::{ShadowPlan, shadow_texel_world};
use relief_core::shading::{diffuse_term, light_falloff, light_vector};
use relief_core::{
    Camera, Light, Material, Object, OutputEncoding, Scene, ShadowFilter, primitives,
};
use relief_render::render_to_image;

const SIZE: u32 = 192;
const HALF: f32 = 2.0;
const MAP: u32 = 256;
/// Mismatches are allowed only this close to the predicted outline, in shadow-map texels.
const BAND_TEXELS: f32 = 3.0;
/// The occluder: a square of side 1 at this height, centred here.
const HEIGHT: f32 = 0.5;
const CENTRE: Vec2 = Vec2::new(-0.3, 0.2);

fn white() -> Material {
    common::matte_white()
}

fn scene(light: Light, occluder: bool) -> Scene {
    let mut scene = common::floor_from_above(HALF, white());
    if occluder {
        scene.objects.push(Object::new(
            "occluder",
            primitives::quad(1.0, 1.0),
            Mat4::from_translation(CENTRE.extend(HEIGHT)),
            white(),
        ));
    }
    scene.lights = vec![light.with_shadows()];
    scene.settings.msaa = 1;
    scene.settings.output = OutputEncoding::Linear;
    scene.settings.size = UVec2::splat(SIZE);
    scene.settings.shadow_map_size = MAP;
    scene
}

fn floor_point(x: u32, y: u32) -> Vec3 {
    let ndc = Vec2::new(
        (x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0,
        1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0,
    );
    (ndc * HALF).extend(0.0)
}

/// Signed distance from `q` to the occluder square in its plane (negative inside).
fn square_distance(q: Vec2) -> f32 {
    let d = (q - CENTRE).abs() - Vec2::splat(0.5);
    d.max(Vec2::ZERO).length() + d.x.max(d.y).min(0.0)
}

/// Where the ray from floor point `p` towards the light crosses the occluder's plane, and
/// how floor distances scale to that plane (1 for parallel rays).
fn crossing(light: &Light, p: Vec3) -> Option<(Vec2, f32)> {
    let (l, distance) = light_vector(light, p);
    if l.z <= 0.0 {
        return None;
    }
    let t = HEIGHT / l.z;
    if t >= distance {
        return None;
    }
    let q = p + l * t;
    let scale = if distance.is_finite() {
        1.0 - t / distance
    } else {
        1.0
    };
    Some((q.truncate(), scale))
}

struct Outcome {
    predicted_shadow: usize,
    mismatches_outside_band: usize,
    worst_texels: f32,
}

fn check(light: Light) -> Outcome {
    let (_ctx, mut renderer) = common::gpu();
    let s = scene(light, true);
    let image = render_to_image(&mut renderer, &s, SIZE, SIZE).unwrap();
    let plan = ShadowPlan::of(&s);
    let texel = plan.lights[0].as_ref().unwrap().texel;
    let mut out = Outcome {
        predicted_shadow: 0,
        mismatches_outside_band: 0,
        worst_texels: 0.0,
    };
    let mut marked = image.clone();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let p = floor_point(x, y);
            // Pixels that see the occluder itself, and a pixel around them, are not floor.
            if square_distance(p.truncate()) < 2.0 * HALF / SIZE as f32 {
                continue;
            }
            let (l, distance) = light_vector(&light, p);
            let lit = diffuse_term(Vec3::Z, l) * light_falloff(&light, p) * light.color.x;
            if lit < 0.05 {
                continue;
            }
            let Some((q, scale)) = crossing(&light, p) else {
                continue;
            };
            let predicted = square_distance(q) < 0.0;
            out.predicted_shadow += predicted as usize;
            let gpu = image.get_pixel(x, y)[0] as f32 / 255.0;
            let shadowed = gpu < 0.5 * lit;
            if shadowed != predicted {
                let texels = square_distance(q).abs() / scale / shadow_texel_world(texel, distance);
                out.worst_texels = out.worst_texels.max(texels);
                if texels > BAND_TEXELS {
                    out.mismatches_outside_band += 1;
                    marked.put_pixel(x, y, image::Rgba([255, 0, 0, 255]));
                }
            }
        }
    }
    if out.mismatches_outside_band > 0 {
        let path = common::output_dir().join("shadow-outline-mismatch.png");
        marked.save(&path).unwrap();
        eprintln!("mismatches marked red in {}", path.display());
    }
    out
}

fn assert_outline(what: &str, light: Light) {
    let o = check(light);
    eprintln!(
        "{what}: {} pixels predicted in shadow, worst mismatch {:.2} texels from the outline",
        o.predicted_shadow, o.worst_texels
    );
    assert!(
        o.predicted_shadow > 1500,
        "{what}: the shadow must fall on the floor"
    );
    assert_eq!(
        o.mismatches_outside_band, 0,
        "{what}: pixels more than {BAND_TEXELS} texels from the outline disagree"
    );
}

#[test]
fn directional_shadow_outline_matches_the_analytic_one() {
    assert_outline(
        "directional",
        Light::directional(Vec3::new(1.2, -0.8, -1.0), Vec3::ONE),
    );
}

#[test]
fn spot_shadow_outline_matches_the_analytic_one() {
    assert_outline(
        "spot",
        Light::spot(
            Vec3::new(1.2, -0.9, 2.0),
            Vec3::new(-1.5, 1.1, -2.0),
            50f32.to_radians(),
            60f32.to_radians(),
            Vec3::ONE,
        ),
    );
}

#[test]
fn point_shadow_outline_matches_the_analytic_one() {
    // The light sits over the square's corner, so the shadow spans several cube faces' views.
    assert_outline("point", Light::point(Vec3::new(0.2, -0.3, 1.4), Vec3::ONE));
}

/// A floor that faces the light is never darkened by its own shadow map, however grazing the
/// light and whichever filter: every pixel with shadows on equals the pixel with them off.
#[test]
fn a_lit_floor_has_no_acne_at_grazing_angles() {
    let (_ctx, mut renderer) = common::gpu();
    let mut lights: Vec<(String, Light)> = [0.0f32, 45.0, 70.0, 80.0, 85.0]
        .iter()
        .map(|deg| {
            let a = deg.to_radians();
            let towards = Vec3::new(a.sin() * 0.8, a.sin() * 0.6, a.cos());
            (
                format!("directional at {deg}°"),
                Light::directional(-towards, Vec3::ONE),
            )
        })
        .collect();
    lights.push((
        "spot at a grazing angle".into(),
        Light::spot(
            Vec3::new(-2.5, 0.0, 0.35),
            Vec3::new(1.0, 0.0, -0.25),
            60f32.to_radians(),
            70f32.to_radians(),
            Vec3::ONE,
        ),
    ));
    lights.push((
        "point just above the floor".into(),
        Light::point(Vec3::new(0.5, 0.3, 0.25), Vec3::ONE),
    ));
    for (what, light) in lights {
        for filter in ShadowFilter::ALL.iter().copied() {
            let mut on = scene(light, false);
            on.settings.shadow_filter = filter;
            let mut off = on.clone();
            off.lights[0].shadow.enabled = false;
            let a = render_to_image(&mut renderer, &on, SIZE, SIZE).unwrap();
            let b = render_to_image(&mut renderer, &off, SIZE, SIZE).unwrap();
            let darkened = a
                .pixels()
                .zip(b.pixels())
                .filter(|(a, b)| (a[0] as i32) < b[0] as i32 - 1)
                .count();
            if darkened > 0 {
                let path = common::output_dir().join("shadow-acne.png");
                a.save(&path).unwrap();
                eprintln!("the darkened image is {}", path.display());
            }
            assert_eq!(darkened, 0, "{what}, {filter:?}: pixels darkened by acne");
            assert!(
                b.pixels().any(|p| p[0] > 10),
                "{what}: the floor must be lit"
            );
        }
    }
}

/// A light's switch turns its shadow off, and a shadow only ever darkens.
#[test]
fn shadows_turn_off_per_light_and_change_nothing_else() {
    let (_ctx, mut renderer) = common::gpu();
    let light = Light::directional(Vec3::new(1.2, -0.8, -1.0), Vec3::ONE);
    let mut on = scene(light, true);
    let mut off = on.clone();
    off.lights[0].shadow.enabled = false;
    let a = render_to_image(&mut renderer, &on, SIZE, SIZE).unwrap();
    let b = render_to_image(&mut renderer, &off, SIZE, SIZE).unwrap();
    let darker = a
        .pixels()
        .zip(b.pixels())
        .filter(|(a, b)| (a[0] as i32) + 8 < b[0] as i32)
        .count();
    assert!(darker > 1000, "the occluder's shadow: {darker} pixels");
    let brighter = a
        .pixels()
        .zip(b.pixels())
        .filter(|(a, b)| a[0] as i32 > b[0] as i32 + 1)
        .count();
    assert_eq!(brighter, 0, "a shadow only ever darkens");
    on.lights.clear();
    assert!(ShadowPlan::of(&on).lights.is_empty());
}

/// The shadow maps are kept between frames while nothing they hold changes: a renderer that
/// drew one scene and then another (the light moved, then the occluder, then only the camera)
/// must give exactly what a fresh renderer gives for each, never a stale shadow.
#[test]
fn kept_shadow_maps_follow_every_change_of_lights_and_casters() {
    let (_ctx, mut reused) = common::gpu();
    let first = scene(
        Light::directional(Vec3::new(1.2, -0.8, -1.0), Vec3::ONE),
        true,
    );
    let mut light_moved = first.clone();
    light_moved.lights[0] =
        Light::directional(Vec3::new(-1.0, 0.9, -1.0), Vec3::ONE).with_shadows();
    let mut occluder_moved = light_moved.clone();
    occluder_moved.objects[1].transform = Mat4::from_translation(Vec3::new(0.6, -0.5, HEIGHT));
    let mut camera_moved = occluder_moved.clone();
    camera_moved.camera = Camera::look_at(
        Vec3::new(0.3, -0.2, 5.0),
        Vec3::new(0.3, -0.2, 0.0),
        camera_moved.camera.projection,
    );
    let mut previous = None;
    for (what, s, changed) in [
        ("first", &first, true),
        ("light moved", &light_moved, true),
        ("occluder moved", &occluder_moved, true),
        ("camera moved", &camera_moved, true),
        ("nothing moved", &camera_moved, false),
    ] {
        let kept = render_to_image(&mut reused, s, SIZE, SIZE).unwrap();
        let (_ctx, mut fresh) = common::gpu();
        let want = render_to_image(&mut fresh, s, SIZE, SIZE).unwrap();
        let differ = kept
            .pixels()
            .zip(want.pixels())
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differ, 0,
            "{what}: {differ} pixels differ from a fresh renderer's"
        );
        if let Some(p) = previous.replace(kept.clone()) {
            assert_eq!(
                p != kept,
                changed,
                "{what}: the image should change exactly when the scene does"
            );
        }
    }
}
