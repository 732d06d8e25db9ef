//! The GPU's lighting against the CPU reference, pixel by pixel.
//!
//! A quad fills an orthographic view exactly, so every pixel centre's world position, normal
//! and UV are known in closed form; the CPU twins in `relief_core::shading` shade that point
//! and the GPU's stored pixel must agree within 2/255 per channel for sRGB output and 4/255 for
//! linear output. Measured on Mesa (lavapipe, llvmpipe GL): worst 1/255 for sRGB; for linear,
//! 1/255 with uniform-driven branches and 4/255 (Phong, in the brightest highlight) once the
//! pipelines are specialised, where the JIT's pow/exp approximations show through unencoded.

mod common;

use glam::{Mat4, UVec2, Vec2, Vec3, Vec4};
use relief_core::shading::{Surface, shade_surface, to_rgba8};
use relief_core::{
    Attenuation, Camera, Light, LightingModel, Material, Object, OutputEncoding, Projection, Scene,
    primitives,
};
use relief_render::render_to_image;

const SIZE: u32 = 96;
const HALF: f32 = 1.0;
/// Per channel, in 8-bit steps: sRGB output, linear output.
const TOLERANCE_SRGB: i32 = 2;
const TOLERANCE_LINEAR: i32 = 4;

fn analytic_scene(model: LightingModel, output: OutputEncoding) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, 0.0, 4.0),
        Vec3::ZERO,
        Projection::Orthographic {
            height: 2.0 * HALF,
            near: 0.1,
            far: 10.0,
        },
    ));
    scene.objects.push(Object::new(
        "quad",
        primitives::quad(2.0 * HALF, 2.0 * HALF),
        Mat4::IDENTITY,
        Material {
            albedo: Vec3::new(0.8, 0.5, 0.3),
            ambient: 0.08,
            specular_strength: 0.6,
            shininess: 12.0,
            lighting: model,
            ..Material::default()
        },
    ));
    scene.lights = vec![
        Light::point(Vec3::new(0.4, 0.3, 0.6), Vec3::new(1.0, 0.9, 0.8)).with_attenuation(
            Attenuation {
                constant: 1.0,
                linear: 0.2,
                quadratic: 0.3,
            },
        ),
        Light::spot(
            Vec3::new(-0.5, -0.4, 1.2),
            Vec3::new(0.2, 0.1, -1.0),
            0.3,
            0.5,
            Vec3::new(0.3, 0.5, 0.9),
        ),
        Light::directional(Vec3::new(-0.3, 0.6, -1.0), Vec3::new(0.15, 0.1, 0.05)),
    ];
    scene.settings.msaa = 1;
    scene.settings.output = output;
    scene.settings.size = UVec2::splat(SIZE);
    scene
}

/// World position of pixel `(x, y)`'s centre on the quad.
fn pixel_position(x: u32, y: u32) -> Vec3 {
    let ndc = Vec2::new(
        (x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0,
        1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0,
    );
    (ndc * HALF).extend(0.0)
}

fn check(model: LightingModel, output: OutputEncoding) {
    let (_ctx, mut renderer) = common::gpu();
    let scene = analytic_scene(model, output);
    let image = render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap();
    let m = &scene.objects[0].material;
    let mut worst = (0, 0, 0);
    for (x, y, px) in image.enumerate_pixels() {
        let s = Surface {
            position: pixel_position(x, y),
            normal: Vec3::Z,
            albedo: m.albedo,
            ambient: m.ambient,
            specular: Vec3::splat(m.specular_strength),
            shininess: m.shininess,
            model,
        };
        let c = shade_surface(&s, &scene.lights, scene.camera.eye());
        let expect = to_rgba8(Vec4::from((c, 1.0)), output == OutputEncoding::Srgb);
        let err = (0..3)
            .map(|i| (px[i] as i32 - expect[i] as i32).abs())
            .max()
            .unwrap();
        if err > worst.0 {
            worst = (err, x, y);
        }
    }
    let tolerance = if output == OutputEncoding::Srgb {
        TOLERANCE_SRGB
    } else {
        TOLERANCE_LINEAR
    };
    assert!(
        worst.0 <= tolerance,
        "{model:?}/{output:?}: pixel ({}, {}) differs from the CPU reference by {}/255",
        worst.1,
        worst.2,
        worst.0
    );
}

#[test]
fn blinn_phong_matches_cpu_reference_srgb() {
    check(LightingModel::BlinnPhong, OutputEncoding::Srgb);
}

#[test]
fn phong_matches_cpu_reference_srgb() {
    check(LightingModel::Phong, OutputEncoding::Srgb);
}

#[test]
fn blinn_phong_matches_cpu_reference_linear() {
    check(LightingModel::BlinnPhong, OutputEncoding::Linear);
}

#[test]
fn phong_matches_cpu_reference_linear() {
    check(LightingModel::Phong, OutputEncoding::Linear);
}

/// The course's `frag_pos − light_pos` would leave this quad black apart from ambient: a light
/// in front of it must brighten the pixel under it well above the ambient level.
#[test]
fn light_in_front_lights_the_surface() {
    let (_ctx, mut renderer) = common::gpu();
    let mut scene = analytic_scene(LightingModel::BlinnPhong, OutputEncoding::Linear);
    scene.lights = vec![Light::point(Vec3::new(0.0, 0.0, 0.5), Vec3::ONE)];
    let image = render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap();
    let centre = image.get_pixel(SIZE / 2, SIZE / 2);
    let ambient = (0.08 * 0.8 * 255.0) as u8;
    assert!(
        centre[0] > 200,
        "lit centre is {centre:?}, ambient alone would be {ambient}"
    );
}

/// An orthographic camera's rays are parallel, so V is the same at every point, as a
/// directional light's L is: a flat quad under a directional light then has one colour, its
/// highlight included, however close the camera stands. A view vector taken towards the
/// camera's position instead moves the highlight across the quad; in perspective it does
/// move, which shows the check can fail.
#[test]
fn an_orthographic_view_sees_a_flat_quad_under_a_directional_light_as_one_colour() {
    let (_ctx, mut renderer) = common::gpu();
    let mut spread = |projection| {
        let mut scene = analytic_scene(LightingModel::BlinnPhong, OutputEncoding::Linear);
        // Close to the quad, where a position-based V would swing by ±45° across it.
        scene.camera = Camera::look_at(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO, projection);
        // Tilted so that the highlight's peak is not where V is symmetric.
        scene.lights = vec![Light::directional(Vec3::new(0.3, -0.2, -1.0), Vec3::ONE)];
        let image = render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap();
        let (lo, hi) = image
            .pixels()
            .fold((255u8, 0u8), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])));
        hi - lo
    };
    let ortho = spread(Projection::Orthographic {
        height: 2.0 * HALF,
        near: 0.1,
        far: 10.0,
    });
    assert!(
        ortho <= 1,
        "orthographic: green spans {ortho}/255 across the quad"
    );
    let perspective = spread(Projection::Perspective {
        fov_y: 90f32.to_radians(),
        near: 0.1,
        far: 10.0,
    });
    assert!(
        perspective >= 20,
        "perspective: green spans only {perspective}/255 across the quad"
    );
}
