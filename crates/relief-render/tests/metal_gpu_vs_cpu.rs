//! Metallic-roughness materials on the GPU against the CPU reference: a metal's highlight
//! takes its base colour, texel by texel ([`relief_core::shading::surface`]).
//!
//! The quad fills the view exactly ([`common::quad_filling_view`]); the albedo map is
//! magnified 12×, so the GPU samples its base level and the CPU's bilinear twin gives the
//! same value.

mod common;

use std::sync::Arc;

use glam::Vec3;
use relief_core::material::SurfaceParams;
use relief_core::{ColorSpace, Light, Material, Scene, Texture, primitives};
use relief_render::render_to_image;

const SIZE: u32 = 96;
const MAP: u32 = 8;
/// Per channel, in 8-bit steps, sRGB output (as the lighting test).
const TOLERANCE: i32 = 2;

fn scene(albedo: Vec3, albedo_map: Option<Arc<Texture>>, metallic: f32) -> Scene {
    let material = Material {
        albedo,
        albedo_map,
        ambient: 0.05,
        surface: SurfaceParams::MetallicRoughness {
            metallic,
            roughness: 0.45,
        },
        ..Material::default()
    };
    let mut scene = common::quad_filling_view(primitives::quad(2.0, 2.0), material, SIZE);
    // Close to the quad, so the highlight is a spot inside it.
    scene.lights = vec![Light::point(Vec3::new(0.2, -0.1, 1.2), Vec3::splat(0.8))];
    scene
}

/// Renders `scene` and checks every pixel against the CPU reference.
fn check(scene: &Scene) -> image::RgbaImage {
    let (_ctx, mut renderer) = common::gpu();
    let image = render_to_image(&mut renderer, scene, SIZE, SIZE).unwrap();
    let m = &scene.objects[0].material;
    let (err, x, y) = common::worst_channel(&image, |x, y| {
        let (position, uv) = common::quad_pixel(x, y, SIZE);
        let texel = (m.albedo_map.as_ref()).map_or(Vec3::ONE, |t| t.sample_bilinear(uv).truncate());
        common::expected_quad_pixel(scene, position, texel)
    });
    assert!(
        err <= TOLERANCE,
        "pixel ({x}, {y}) differs from the CPU reference by {err}/255"
    );
    image
}

/// glTF's default material is fully metallic: a red one must stay red in its highlight,
/// where a grey specular term would add green and blue (the white sheen of plastic).
#[test]
fn a_red_metal_has_a_red_highlight() {
    let image = check(&scene(Vec3::new(0.8, 0.0, 0.0), None, 1.0));
    let brightest = image.pixels().map(|p| p[0]).max().unwrap();
    let darkest = image.pixels().map(|p| p[0]).min().unwrap();
    assert!(
        brightest >= darkest + 60,
        "no highlight: red {darkest}..{brightest}"
    );
    let stray = image.pixels().map(|p| p[1].max(p[2])).max().unwrap();
    assert_eq!(stray, 0, "green or blue in a red metal's highlight");
}

/// Each texel of the albedo map tints the highlight over it, and half-metallic materials mix
/// the dielectric's grey F0 with the base colour.
#[test]
fn textured_metals_match_the_cpu_reference() {
    let mut rgba = Vec::new();
    for y in 0..MAP {
        for x in 0..MAP {
            rgba.extend([
                40 + 25 * x as u8,
                230 - 20 * y as u8,
                60 + 12 * (x + y) as u8,
                255,
            ]);
        }
    }
    let map = Arc::new(Texture::from_rgba8("albedo", MAP, MAP, rgba, ColorSpace::Srgb).unwrap());
    for metallic in [1.0, 0.5] {
        check(&scene(
            Vec3::new(1.0, 0.9, 0.7),
            Some(map.clone()),
            metallic,
        ));
    }
}
