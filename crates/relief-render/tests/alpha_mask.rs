//! Cut-outs (glTF's `alphaMode: MASK`): where the albedo map's alpha is under the cutoff the
//! surface is not there, neither for the camera nor for the shadow maps.
//!
//! The shadow tests' stage (a floor at z = 0 seen from straight above, orthographically) with
//! a square occluder floating over it, cut out by a checker of alpha: each pixel over the
//! occluder must be the floor's, rendered without the occluder, where the texel under it is
//! cut out, and the opaque occluder's elsewhere.

mod common;

use std::sync::Arc;

use glam::{Mat4, UVec2, Vec2, Vec3};
use relief_core::shading::alpha_masked;
use relief_core::{
    ColorSpace, Light, Material, Object, OutputEncoding, Scene, Texture, primitives,
};
use relief_render::render_to_image;

const SIZE: u32 = 128;
const HALF: f32 = 2.0;
/// Texels of the checker a side; each spans 8 pixels.
const CHECKER: u32 = 4;
const CUTOFF: f32 = 0.5;

/// Alpha of texel (x, y): a checker, or one value everywhere.
fn alpha_map(alpha: impl Fn(u32, u32) -> u8) -> Arc<Texture> {
    let mut rgba = Vec::new();
    for y in 0..CHECKER {
        for x in 0..CHECKER {
            rgba.extend([200, 150, 90, alpha(x, y)]);
        }
    }
    Arc::new(Texture::from_rgba8("cut", CHECKER, CHECKER, rgba, ColorSpace::Srgb).unwrap())
}

fn checker(x: u32, y: u32) -> u8 {
    if (x + y).is_multiple_of(2) { 255 } else { 0 }
}

/// The floor, and over it a 2×2 square textured with `map`: cut out by it if `cut`.
fn scene(map: Option<Arc<Texture>>, cut: bool, light: Light) -> Scene {
    let mut scene = common::floor_from_above(HALF, common::matte_white());
    if let Some(map) = map {
        scene.objects.push(Object::new(
            "occluder",
            primitives::quad(2.0, 2.0),
            Mat4::from_translation(Vec3::new(0.0, 0.0, 0.5)),
            Material {
                albedo_map: Some(map),
                alpha_cutoff: cut.then_some(CUTOFF),
                ..common::matte_white()
            },
        ));
    }
    scene.lights = vec![light];
    scene.settings.msaa = 1;
    scene.settings.output = OutputEncoding::Linear;
    scene.settings.size = UVec2::splat(SIZE);
    scene.settings.shadow_map_size = 512;
    scene
}

fn render(scene: &Scene) -> image::RgbaImage {
    let (_ctx, mut renderer) = common::gpu();
    render_to_image(&mut renderer, scene, SIZE, SIZE).unwrap()
}

fn worst(a: &image::RgbaImage, b: &image::RgbaImage, keep: impl Fn(u32, u32) -> bool) -> i32 {
    let mut worst = 0;
    for (x, y, p) in a.enumerate_pixels() {
        if keep(x, y) {
            let q = b.get_pixel(x, y);
            worst = worst.max(
                (0..3)
                    .map(|i| (p[i] as i32 - q[i] as i32).abs())
                    .max()
                    .unwrap(),
            );
        }
    }
    worst
}

#[test]
fn the_camera_sees_through_the_cut_out_texels() {
    let light = Light::directional(Vec3::new(0.3, 0.2, -1.0), Vec3::ONE);
    let map = alpha_map(checker);
    let cut = render(&scene(Some(map.clone()), true, light));
    let floor = render(&scene(None, false, light));
    let opaque = render(&scene(Some(map.clone()), false, light));
    // The occluder spans pixels 32..96; its texels 16 pixels each.
    let (mut holes, mut solid) = (0, 0);
    let mut worst = 0;
    for (x, y, p) in cut.enumerate_pixels() {
        let (ox, oy) = (x as i32 - 32, y as i32 - 32);
        // Away from the texels' edges, where the filtered alpha crosses the cutoff.
        let inside = (0..64).contains(&ox) && (0..64).contains(&oy);
        if !inside || [ox, oy].iter().any(|o| (o % 16 - 8).abs() > 5) {
            continue;
        }
        // The quad's UVs run along +x and +y (up the image), as its texture's CPU twin reads.
        let uv = Vec2::new(ox as f32 + 0.5, 63.5 - oy as f32) / 64.0;
        let want = if alpha_masked(map.sample_bilinear(uv).w, CUTOFF) {
            holes += 1;
            floor.get_pixel(x, y)
        } else {
            solid += 1;
            opaque.get_pixel(x, y)
        };
        worst = worst.max(
            (0..3)
                .map(|i| (p[i] as i32 - want[i] as i32).abs())
                .max()
                .unwrap(),
        );
    }
    assert!(holes > 100 && solid > 100, "{holes} holes, {solid} solid");
    assert!(
        worst <= 1,
        "{worst}/255 from the floor or the opaque occluder"
    );
    // The opaque occluder differs from the floor where it is solid: the check can fail.
    assert!(worst_of(&opaque, &floor) > 20);
}

fn worst_of(a: &image::RgbaImage, b: &image::RgbaImage) -> i32 {
    worst(a, b, |_, _| true)
}

#[test]
fn a_cut_out_casts_no_shadow_where_it_is_cut() {
    // Tilted, so the occluder's shadow falls beside it, on floor the camera sees.
    let light = Light::directional(Vec3::new(1.0, 0.4, -1.0), Vec3::ONE).with_shadows();
    let floor = render(&scene(None, false, light));
    let beside = |x: u32, _y: u32| x >= 100;
    // Every texel cut: no surface, no shadow, anywhere.
    let gone = render(&scene(Some(alpha_map(|_, _| 0)), true, light));
    assert!(
        worst_of(&gone, &floor) <= 1,
        "a fully cut-out square still shows"
    );
    // Not cut: the square shadows the floor beside it.
    let opaque = render(&scene(Some(alpha_map(|_, _| 0)), false, light));
    let dark = |img: &image::RgbaImage| {
        (img.enumerate_pixels())
            .filter(|&(x, y, p)| {
                beside(x, y) && (p[0] as i32) + 20 < floor.get_pixel(x, y)[0] as i32
            })
            .count()
    };
    let full = dark(&opaque);
    assert!(full > 500, "the opaque square casts {full} shadowed pixels");
    // The checker's shadow has holes: about half of it.
    let half = dark(&render(&scene(Some(alpha_map(checker)), true, light)));
    assert!(
        (0.3..0.7).contains(&(half as f32 / full as f32)),
        "the checker shadows {half} of the opaque square's {full} pixels"
    );
    assert!(worst(&opaque, &floor, |x, y| !beside(x, y) && x < 28) <= 1);
}
