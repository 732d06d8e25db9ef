//! Normal mapping on the GPU: the lit side of a known bump, both conventions, both TBN
//! strategies, mirrored UVs and non-uniform scale.

mod common;

use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3, Vec4};
use image::RgbaImage;
use relief_core::material::{NormalConvention, NormalMap};
use relief_core::texture::{ColorSpace, Texture};
use relief_core::{
    Camera, Light, Material, Mesh, Object, OutputEncoding, Projection, Scene, TbnStrategy,
    primitives,
};
use relief_render::render_to_image;

const SIZE: u32 = 128;

/// A dome of radius 0.3 (in UV) in the middle of the texture, as an OpenGL (green = +v) or
/// DirectX (green = −v) tangent-space normal map. Image row 0 is the top (largest v).
fn bump_map(convention: NormalConvention) -> Arc<Texture> {
    let n = 64u32;
    let mut bytes = Vec::new();
    for row in 0..n {
        for col in 0..n {
            let uv = Vec2::new(
                (col as f32 + 0.5) / n as f32,
                1.0 - (row as f32 + 0.5) / n as f32,
            );
            let d = uv - Vec2::splat(0.5);
            let r2 = 0.09 - d.length_squared();
            // Sphere cap: normal along (d, sqrt(r² − |d|²)).
            let mut normal = if r2 > 0.0 {
                Vec3::new(d.x, d.y, r2.sqrt()).normalize()
            } else {
                Vec3::Z
            };
            if convention == NormalConvention::DirectX {
                normal.y = -normal.y;
            }
            let e = (normal * 0.5 + Vec3::splat(0.5)) * 255.0;
            bytes.extend([e.x.round() as u8, e.y.round() as u8, e.z.round() as u8, 255]);
        }
    }
    Arc::new(Texture::from_rgba8("bump", n, n, bytes, ColorSpace::Linear).unwrap())
}

fn bump_material(convention: NormalConvention) -> Material {
    Material {
        albedo: Vec3::splat(0.8),
        ambient: 0.0,
        specular_strength: 0.0,
        normal_map: Some(NormalMap {
            convention,
            ..NormalMap::new(bump_map(convention))
        }),
        ..Material::default()
    }
}

fn front_camera() -> Camera {
    Camera::look_at(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
        Projection::Orthographic {
            height: 2.2,
            near: 0.1,
            far: 10.0,
        },
    )
}

fn render(scene: &Scene) -> RgbaImage {
    let (_ctx, mut renderer) = common::gpu();
    render_to_image(&mut renderer, scene, SIZE, SIZE).unwrap()
}

fn wall(material: Material, light_direction: Vec3, tbn: TbnStrategy) -> Scene {
    let mut s = Scene::new(front_camera());
    s.objects.push(Object::new(
        "wall",
        primitives::quad(2.0, 2.0),
        Mat4::IDENTITY,
        material,
    ));
    s.lights = vec![Light::directional(light_direction, Vec3::ONE)];
    s.settings.msaa = 1;
    s.settings.output = OutputEncoding::Linear;
    s.settings.tbn = tbn;
    s
}

/// Red channel at the pixel over world point `(x, y)` of the quad.
fn at(img: &RgbaImage, x: f32, y: f32) -> i32 {
    let px = ((x / 1.1 * 0.5 + 0.5) * SIZE as f32) as u32;
    let py = ((0.5 - y / 1.1 * 0.5) * SIZE as f32) as u32;
    img.get_pixel(px, py)[0] as i32
}

/// Light travelling towards −x (coming from +x) must light the bump's +x flank; light from
/// above its upper flank. A flipped green channel or cross product turns the second around.
#[test]
fn lit_side_of_a_known_bump_faces_the_light_in_both_conventions_and_strategies() {
    for convention in [NormalConvention::OpenGl, NormalConvention::DirectX] {
        for tbn in [TbnStrategy::World, TbnStrategy::Tangent] {
            // The bump's flanks sit at ±0.4 in world units (UV 0.5 ± 0.2 on a 2-unit quad).
            let from_right = render(&wall(
                bump_material(convention),
                Vec3::new(-1.0, 0.0, -0.6),
                tbn,
            ));
            let (right, left) = (at(&from_right, 0.4, 0.0), at(&from_right, -0.4, 0.0));
            assert!(
                right > left + 60,
                "{convention:?}/{tbn:?}: lit from +x, right flank {right} vs left {left}"
            );
            let from_above = render(&wall(
                bump_material(convention),
                Vec3::new(0.0, -1.0, -0.6),
                tbn,
            ));
            let (top, bottom) = (at(&from_above, 0.0, 0.4), at(&from_above, 0.0, -0.4));
            assert!(
                top > bottom + 60,
                "{convention:?}/{tbn:?}: lit from +y, top flank {top} vs bottom {bottom}"
            );
        }
    }
}

/// Reading a DirectX map as OpenGL turns the bump into a dent from above: the test above
/// would catch a renderer that ignores the convention.
#[test]
fn wrong_convention_inverts_the_vertical_relief() {
    let mut m = bump_material(NormalConvention::DirectX);
    m.normal_map.as_mut().unwrap().convention = NormalConvention::OpenGl;
    let img = render(&wall(m, Vec3::new(0.0, -1.0, -0.6), TbnStrategy::World));
    assert!(at(&img, 0.0, -0.4) > at(&img, 0.0, 0.4) + 60);
}

/// Two quads side by side; the right one's u runs backwards (mirrored UVs), so its tangent
/// is −X and its handedness w = −1. Lit from above, both bumps must stand out (upper flank
/// bright); a lost w would make the right one look pressed in.
#[test]
fn mirrored_uvs_keep_bumps_raised_on_both_halves() {
    let mut mesh = Mesh::default();
    let halves = [(-1.0f32, 0.0f32, false), (0.0, 1.0, true)];
    for (x0, x1, mirrored) in halves {
        let base = mesh.positions.len() as u32;
        let (u0, u1) = if mirrored { (1.0, 0.0) } else { (0.0, 1.0) };
        for (x, u) in [(x0, u0), (x1, u1)] {
            for (y, v) in [(-0.5f32, 0.0f32), (0.5, 1.0)] {
                mesh.positions.push(Vec3::new(x, y, 0.0));
                mesh.uvs.push(Vec2::new(u, v));
                mesh.normals.push(Vec3::Z);
            }
        }
        let t = if mirrored {
            Vec4::new(-1.0, 0.0, 0.0, -1.0)
        } else {
            Vec4::new(1.0, 0.0, 0.0, 1.0)
        };
        mesh.tangents.get_or_insert_with(Vec::new).extend([t; 4]);
        mesh.indices
            .extend([base, base + 2, base + 3, base, base + 3, base + 1]);
    }
    for tbn in [TbnStrategy::World, TbnStrategy::Tangent] {
        let mut s = wall(
            bump_material(NormalConvention::OpenGl),
            Vec3::new(0.0, -1.0, -0.6),
            tbn,
        );
        s.objects[0].mesh = Arc::new(mesh.clone());
        let img = render(&s);
        for centre_x in [-0.5f32, 0.5] {
            // Bump radius 0.3 UV = 0.3 world units horizontally, 0.3 vertically on this 1-unit-tall quad.
            let (top, bottom) = (at(&img, centre_x, 0.2), at(&img, centre_x, -0.2));
            assert!(
                top > bottom + 60,
                "{tbn:?}: bump at x = {centre_x}: top {top}, bottom {bottom}"
            );
        }
        let (l, r) = (at(&img, -0.5, 0.2), at(&img, 0.5, 0.2));
        assert!(
            (l - r).abs() <= 2,
            "{tbn:?}: the two halves must look alike ({l} vs {r})"
        );
    }
}

fn sphere_scene(transform: Mat4, tbn: TbnStrategy) -> Scene {
    let mut material = bump_material(NormalConvention::OpenGl);
    material.specular_strength = 0.4;
    material.ambient = 0.05;
    let mut s = Scene::new(Camera::look_at(
        Vec3::new(0.5, 0.8, 3.5),
        Vec3::ZERO,
        Projection::Perspective {
            fov_y: 40f32.to_radians(),
            near: 0.1,
            far: 20.0,
        },
    ));
    s.objects.push(Object::new(
        "sphere",
        primitives::uv_sphere(1.0, 96, 48),
        transform,
        material,
    ));
    s.lights = vec![
        Light::point(Vec3::new(2.0, 2.0, 2.0), Vec3::splat(0.9)),
        Light::directional(Vec3::new(1.0, -0.3, -0.5), Vec3::splat(0.3)),
    ];
    s.settings.msaa = 1;
    s.settings.tbn = tbn;
    s
}

/// The per-fragment world-space strategy and the per-vertex tangent-space strategy must agree:
/// on a sphere and on a rotated, non-uniformly scaled one, mean FLIP ≤ 0.03. (Tangent space
/// interpolates light and view positions linearly across each triangle in a frame that turns
/// from vertex to vertex, so it is not bit-identical on curved meshes; on a flat wall it is.)
#[test]
fn both_tbn_strategies_give_the_same_image() {
    let transforms = [
        ("sphere", Mat4::IDENTITY),
        (
            "scaled sphere",
            Mat4::from_rotation_z(0.5)
                * Mat4::from_rotation_x(-0.3)
                * Mat4::from_scale(Vec3::new(1.3, 0.6, 0.9)),
        ),
    ];
    for (name, t) in transforms {
        let world = render(&sphere_scene(t, TbnStrategy::World));
        let tangent = render(&sphere_scene(t, TbnStrategy::Tangent));
        let (mean, diff) = common::flip(&world, &tangent);
        if mean > 0.03 {
            let out = common::output_dir();
            world
                .save(out.join(format!("tbn-{name}-world-actual.png")))
                .unwrap();
            tangent
                .save(out.join(format!("tbn-{name}-tangent-actual.png")))
                .unwrap();
            diff.save(out.join(format!("tbn-{name}-diff.png"))).unwrap();
        }
        assert!(
            mean <= 0.03,
            "{name}: world vs tangent strategy mean FLIP {mean:.4}"
        );
        let (mean_flat, _) = common::flip(
            &render(&wall(
                bump_material(NormalConvention::OpenGl),
                Vec3::new(-1.0, -0.5, -0.6),
                TbnStrategy::World,
            )),
            &render(&wall(
                bump_material(NormalConvention::OpenGl),
                Vec3::new(-1.0, -0.5, -0.6),
                TbnStrategy::Tangent,
            )),
        );
        assert!(
            mean_flat < 0.002,
            "flat wall: strategies differ by mean FLIP {mean_flat}"
        );
    }
}

/// Under non-uniform scale the normal must go through the inverse-transpose: the lit
/// ellipsoid's brightest point faces the light. Using the model matrix for normals instead
/// moves the highlight; checked by comparing with the CPU-shaded expectation at that pixel.
#[test]
fn non_uniform_scale_uses_the_inverse_transpose() {
    let mut s = Scene::new(Camera::look_at(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::ZERO,
        Projection::Orthographic {
            height: 4.0,
            near: 0.1,
            far: 20.0,
        },
    ));
    let scale = Mat4::from_scale(Vec3::new(1.8, 0.6, 1.0));
    s.objects.push(Object::new(
        "ellipsoid",
        primitives::uv_sphere(1.0, 128, 64),
        scale,
        Material {
            ambient: 0.0,
            specular_strength: 0.0,
            albedo: Vec3::ONE,
            ..Material::default()
        },
    ));
    let l = Vec3::new(1.0, 1.0, 1.0).normalize();
    s.lights = vec![Light::directional(-l, Vec3::ONE)];
    s.settings.msaa = 1;
    s.settings.output = OutputEncoding::Linear;
    let img = render(&s);
    // At the pixel over ellipsoid point p, the true normal is normalize(p / s²).
    let radii = Vec3::new(1.8, 0.6, 1.0);
    for (x, y) in [(0.9f32, 0.3f32), (-0.6, 0.2), (1.2, -0.2)] {
        let (ux, uy) = (x / radii.x, y / radii.y);
        let uz = (1.0 - ux * ux - uy * uy).sqrt();
        let p = Vec3::new(x, y, uz * radii.z);
        let n = (p / (radii * radii)).normalize();
        let expect = (n.dot(l).max(0.0) * 255.0).round() as i32;
        let px = ((x / 2.0 * 0.5 + 0.5) * SIZE as f32) as u32;
        let py = ((0.5 - y / 2.0 * 0.5) * SIZE as f32) as u32;
        let got = img.get_pixel(px, py)[0] as i32;
        assert!(
            (got - expect).abs() <= 8,
            "at ({x}, {y}): got {got}, inverse-transpose gives {expect}"
        );
    }
}
