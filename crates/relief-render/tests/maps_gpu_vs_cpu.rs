//! The occlusion and emissive map slots on the GPU against the CPU reference, pixel by pixel.
//!
//! The quad fills the view exactly ([`common::quad_filling_view`]), so every pixel centre's
//! position and UV are known; the maps are magnified 12×, so the GPU samples their base level
//! and the CPU's bilinear twin ([`Texture::sample_bilinear`]) gives the same value. The CPU
//! shades with [`shade_point`]: occlusion darkens the ambient term only, emission is added.

mod common;

use std::sync::Arc;

use glam::{Vec3, Vec4};
use relief_core::material::OcclusionMap;
use relief_core::shading::{Surface, occlusion_factor, shade_point, to_rgba8};
use relief_core::{ColorSpace, Light, LightingModel, Material, Scene, Texture, primitives};
use relief_render::render_to_image;

const SIZE: u32 = 96;
const MAP: u32 = 8;
/// Per channel, in 8-bit steps, sRGB output (as the lighting test).
const TOLERANCE: i32 = 2;

/// A smooth pattern: texel (x, y) of channel c.
fn pattern(name: &str, space: ColorSpace, f: impl Fn(u32, u32, usize) -> u8) -> Arc<Texture> {
    let mut rgba = Vec::new();
    for y in 0..MAP {
        for x in 0..MAP {
            rgba.extend((0..4).map(|c| if c == 3 { 255 } else { f(x, y, c) }));
        }
    }
    Arc::new(Texture::from_rgba8(name, MAP, MAP, rgba, space).unwrap())
}

fn scene(occlusion: Option<OcclusionMap>, emissive: Vec3, map: Option<Arc<Texture>>) -> Scene {
    let material = Material {
        albedo: Vec3::new(0.7, 0.6, 0.5),
        ambient: 0.5,
        specular_strength: 0.3,
        shininess: 16.0,
        occlusion_map: occlusion,
        emissive,
        emissive_map: map,
        ..Material::default()
    };
    let mut scene = common::quad_filling_view(primitives::quad(2.0, 2.0), material, SIZE);
    scene.lights = vec![Light::point(
        Vec3::new(0.3, -0.2, 1.5),
        Vec3::new(0.4, 0.4, 0.35),
    )];
    scene
}

fn check(scene: &Scene) {
    let (_ctx, mut renderer) = common::gpu();
    let image = render_to_image(&mut renderer, scene, SIZE, SIZE).unwrap();
    let m = &scene.objects[0].material;
    let (err, x, y) = common::worst_channel(&image, |x, y| {
        let (position, uv) = common::quad_pixel(x, y, SIZE);
        let s = Surface {
            position,
            normal: Vec3::Z,
            albedo: m.albedo,
            ambient: m.ambient,
            specular: Vec3::splat(m.specular_strength),
            shininess: m.shininess,
            model: LightingModel::BlinnPhong,
        };
        let occlusion = m.occlusion_map.as_ref().map_or(1.0, |o| {
            occlusion_factor(o.texture.sample_bilinear(uv).x, o.strength)
        });
        let emission = m.emissive
            * m.emissive_map
                .as_ref()
                .map_or(Vec3::ONE, |t| t.sample_bilinear(uv).truncate());
        let c = shade_point(&s, &scene.lights, scene.camera.eye(), occlusion, emission);
        to_rgba8(Vec4::from((c, 1.0)), true)
    });
    assert!(
        err <= TOLERANCE,
        "pixel ({x}, {y}) differs from the CPU reference by {err}/255"
    );
}

fn occlusion_texture() -> Arc<Texture> {
    // R varies in x and y; G and B differ, and must not be read.
    pattern("ao", ColorSpace::Linear, |x, y, c| match c {
        0 => (40 + 25 * x + 5 * y) as u8,
        _ => 0,
    })
}

#[test]
fn occlusion_map_darkens_ambient_as_the_cpu_reference() {
    let occlusion = OcclusionMap {
        texture: occlusion_texture(),
        strength: 0.8,
    };
    check(&scene(Some(occlusion), Vec3::ZERO, None));
}

#[test]
fn emissive_map_and_factor_add_light_as_the_cpu_reference() {
    let glow = pattern("glow", ColorSpace::Srgb, |x, y, c| {
        (20 + 30 * x + 3 * y * c as u32) as u8
    });
    check(&scene(None, Vec3::new(0.5, 0.3, 0.2), Some(glow)));
}

#[test]
fn occlusion_and_emission_together_and_a_factor_without_a_map() {
    let occlusion = OcclusionMap {
        texture: occlusion_texture(),
        strength: 1.0,
    };
    check(&scene(Some(occlusion), Vec3::new(0.05, 0.1, 0.0), None));
}

/// The maps must change the image: the same scene without them differs visibly.
#[test]
fn the_maps_change_the_pixels() {
    let (_ctx, mut renderer) = common::gpu();
    let plain = render_to_image(&mut renderer, &scene(None, Vec3::ZERO, None), SIZE, SIZE).unwrap();
    let occlusion = OcclusionMap {
        texture: occlusion_texture(),
        strength: 1.0,
    };
    let dark = render_to_image(
        &mut renderer,
        &scene(Some(occlusion), Vec3::ZERO, None),
        SIZE,
        SIZE,
    )
    .unwrap();
    let glow = render_to_image(
        &mut renderer,
        &scene(None, Vec3::new(0.3, 0.0, 0.0), None),
        SIZE,
        SIZE,
    )
    .unwrap();
    let (c, d, g) = (
        plain.get_pixel(10, 10),
        dark.get_pixel(10, 10),
        glow.get_pixel(10, 10),
    );
    assert!(d[0] + 20 < c[0], "occlusion: {d:?} vs {c:?}");
    assert!(g[0] > c[0] + 20 && g[1] == c[1], "emission: {g:?} vs {c:?}");
}
