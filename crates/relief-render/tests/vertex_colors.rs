//! Vertex colours on the GPU against the CPU reference: they multiply the albedo (glTF's
//! `COLOR_0`), and nothing else.
//!
//! The quad fills the view exactly ([`common::quad_filling_view`]). Its corner colours are
//! an affine function of the position, so the rasteriser's interpolation over either triangle
//! gives that function at every pixel centre, which the CPU evaluates directly.

mod common;

use glam::{Vec3, Vec4};
use relief_core::material::SurfaceParams;
use relief_core::shading::to_rgba8;
use relief_core::{Light, Material, Scene, primitives};
use relief_render::render_to_image;

const SIZE: u32 = 96;
/// Per channel, in 8-bit steps, sRGB output (as the lighting test).
const TOLERANCE: i32 = 2;

fn color_at(p: Vec3) -> Vec3 {
    Vec3::new(
        0.5 + 0.4 * p.x,
        0.55 + 0.35 * p.y,
        0.8 - 0.3 * p.x + 0.1 * p.y,
    )
}

fn scene(material: Material) -> Scene {
    let mut mesh = primitives::quad(2.0, 2.0);
    mesh.colors = Some(
        mesh.positions
            .iter()
            .map(|&p| color_at(p).extend(1.0))
            .collect(),
    );
    let mut scene = common::quad_filling_view(mesh, material, SIZE);
    scene.lights = vec![Light::point(Vec3::new(0.3, -0.2, 1.3), Vec3::splat(0.9))];
    scene
}

/// The worst channel difference from the CPU reference, where the vertex colour multiplies the
/// albedo (times `weight`: 1 where the colours are drawn, 0 where they are not).
fn worst(scene: &Scene, weight: f32) -> (i32, u32, u32) {
    let (_ctx, mut renderer) = common::gpu();
    let image = render_to_image(&mut renderer, scene, SIZE, SIZE).unwrap();
    common::worst_channel(&image, |x, y| {
        let (position, _) = common::quad_pixel(x, y, SIZE);
        let factor = Vec3::ONE.lerp(color_at(position), weight);
        common::expected_quad_pixel(scene, position, factor)
    })
}

#[test]
fn vertex_colours_multiply_the_albedo_and_leave_the_highlight_grey() {
    let plastic = Material {
        albedo: Vec3::new(0.9, 0.8, 0.7),
        ambient: 0.1,
        specular_strength: 0.5,
        shininess: 24.0,
        ..Material::default()
    };
    let (err, x, y) = worst(&scene(plastic.clone()), 1.0);
    assert!(
        err <= TOLERANCE,
        "pixel ({x}, {y}) is {err}/255 from the CPU reference"
    );
    // The check can fail: drawn white, the same quad is far from the coloured reference.
    let mut white = scene(plastic);
    std::sync::Arc::make_mut(&mut white.objects[0].mesh).colors = None;
    let (err, ..) = worst(&white, 1.0);
    assert!(
        err > 20,
        "white is only {err}/255 from the coloured reference"
    );
}

/// A metal's base colour includes its vertex colour, so its highlight takes that too.
#[test]
fn a_metal_s_highlight_takes_its_vertex_colour() {
    let metal = Material {
        albedo: Vec3::ONE,
        ambient: 0.05,
        surface: SurfaceParams::MetallicRoughness {
            metallic: 1.0,
            roughness: 0.5,
        },
        ..Material::default()
    };
    let (err, x, y) = worst(&scene(metal), 1.0);
    assert!(
        err <= TOLERANCE,
        "pixel ({x}, {y}) is {err}/255 from the CPU reference"
    );
}

/// An unlit material (glTF's `KHR_materials_unlit`) shows its albedo times its vertex colours,
/// whatever the lights: the light here would brighten a lit one well past it.
#[test]
fn an_unlit_material_shows_its_albedo_times_its_vertex_colours() {
    let scene = scene(Material {
        albedo: Vec3::new(0.9, 0.8, 0.7),
        unlit: true,
        ..Material::default()
    });
    let (_ctx, mut renderer) = common::gpu();
    let image = render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap();
    let albedo = scene.objects[0].material.albedo;
    let (worst, ..) = common::worst_channel(&image, |x, y| {
        let (position, _) = common::quad_pixel(x, y, SIZE);
        to_rgba8(Vec4::from((albedo * color_at(position), 1.0)), true)
    });
    assert!(worst <= TOLERANCE, "{worst}/255 from the albedo");
}
