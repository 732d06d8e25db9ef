//! A material's UV transform on the GPU: the tangent frame (and so normal mapping and parallax)
//! follows the texture space the maps are sampled in, not the mesh's own UVs.
//!
//! A flat 2×2 quad (mesh T = +X, B = +Y, N = +Z, u along +x, v along +y) seen head-on by an
//! orthographic camera carries a normal or depth map under mirrors, rotations and a non-uniform
//! scale. For each pixel centre the CPU twins (`uv_tangent`, `decode_normal`, `parallax_uv`)
//! shade the same point from the same texels, bilinearly from level 0 (the maps are small
//! enough to be magnified everywhere). Tolerance: 3/255 per channel for at least 98% of the
//! quad's pixels, mean under 0.6/255. A second set of checks does not use the twins at all: the
//! lit flank of a dome faces the light whatever the transform, and in a mirrored copy of it.

mod common;

use std::f32::consts::TAU;
use std::sync::Arc;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use image::RgbaImage;
use relief_core::material::{
    EdgeMode, HeightKind, HeightMap, NormalConvention, NormalEncoding, NormalMap, Parallax,
    ParallaxMethod,
};
use relief_core::shading::parallax::{ParallaxParams, layer_count, parallax_uv};
use relief_core::shading::{decode_normal, mirrored_normal, uv_tangent};
use relief_core::texture::{ColorSpace, Texture, Wrap};
use relief_core::{
    Camera, DebugView, Light, Material, Object, OutputEncoding, Projection, Scene, TbnStrategy,
    primitives,
};
use relief_render::render_to_image;

const SIZE: u32 = 128;
/// Texels per side: under a 3× UV scale the quad still magnifies them (level 0 only).
const TEX: u32 = 32;

/// `uv' = centre + R(deg) · S(scale) · (uv − centre)`: the transform keeps the quad's centre
/// where it is, so the dome of [`dome_map`] stays in the middle of the view.
fn about_centre(deg: f32, scale: Vec2) -> Mat3 {
    Mat3::from_translation(Vec2::splat(0.5))
        * Mat3::from_angle(deg.to_radians())
        * Mat3::from_scale(scale)
        * Mat3::from_translation(Vec2::splat(-0.5))
}

fn cases() -> Vec<(&'static str, Mat3)> {
    vec![
        ("mirror u", about_centre(0.0, Vec2::new(-1.0, 1.0))),
        ("mirror v", about_centre(0.0, Vec2::new(1.0, -1.0))),
        ("rotate 90", about_centre(90.0, Vec2::ONE)),
        ("rotate 180", about_centre(180.0, Vec2::ONE)),
        ("rotate 37", about_centre(37.0, Vec2::ONE)),
        // A non-uniform scale alone leaves T's direction; with a rotation it bends it.
        ("scale 2 x 0.5", about_centre(0.0, Vec2::new(2.0, 0.5))),
        (
            "rotate 30, scale 3 x 1",
            about_centre(30.0, Vec2::new(3.0, 1.0)),
        ),
    ]
}

fn texture(name: &str, f: impl Fn(Vec2) -> Vec3) -> Arc<Texture> {
    let mut bytes = Vec::with_capacity((TEX * TEX * 4) as usize);
    for row in 0..TEX {
        for col in 0..TEX {
            // Row 0 is the top of the image: the largest v.
            let uv = Vec2::new(
                (col as f32 + 0.5) / TEX as f32,
                1.0 - (row as f32 + 0.5) / TEX as f32,
            );
            let e = f(uv) * 255.0;
            bytes.extend([e.x.round() as u8, e.y.round() as u8, e.z.round() as u8, 255]);
        }
    }
    Arc::new(Texture::from_rgba8(name, TEX, TEX, bytes, ColorSpace::Linear).unwrap())
}

/// A seamless field of tilted normals, every direction represented: any error in T, B or w
/// shows somewhere.
fn wavy_map() -> Arc<Texture> {
    texture("wavy", |uv| {
        let n = Vec3::new(0.5 * (TAU * uv.x).sin(), 0.5 * (TAU * uv.y).cos(), 1.0).normalize();
        n * 0.5 + Vec3::splat(0.5)
    })
}

/// A dome of radius 0.3 (in texture UV) in the middle of the texture, OpenGL convention.
fn dome_map() -> Arc<Texture> {
    texture("dome", |uv| {
        let d = uv - Vec2::splat(0.5);
        let r2 = 0.09 - d.length_squared();
        let n = if r2 > 0.0 {
            Vec3::new(d.x, d.y, r2.sqrt()).normalize()
        } else {
            Vec3::Z
        };
        n * 0.5 + Vec3::splat(0.5)
    })
}

fn normal_material(map: Arc<Texture>, uv_transform: Mat3) -> Material {
    Material {
        albedo: Vec3::ONE,
        ambient: 0.0,
        specular_strength: 0.0,
        normal_map: Some(NormalMap::new(map)),
        uv_transform,
        ..Material::default()
    }
}

fn scene(material: Material, light_direction: Vec3, tbn: TbnStrategy) -> Scene {
    let mut s = Scene::new(Camera::look_at(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
        Projection::Orthographic {
            height: 2.2,
            near: 0.1,
            far: 10.0,
        },
    ));
    s.objects.push(Object::new(
        "quad",
        primitives::quad(2.0, 2.0),
        Mat4::IDENTITY,
        material,
    ));
    s.lights = vec![Light::directional(light_direction, Vec3::ONE)];
    s.settings.msaa = 1;
    s.settings.anisotropy = 1;
    s.settings.output = OutputEncoding::Linear;
    s.settings.tbn = tbn;
    s
}

fn render(scene: &Scene) -> RgbaImage {
    let (_ctx, mut renderer) = common::gpu();
    render_to_image(&mut renderer, scene, SIZE, SIZE).unwrap()
}

/// The world point under pixel `(x, y)`'s centre, if it lies well inside the quad.
fn world_at(x: u32, y: u32) -> Option<Vec2> {
    let p = Vec2::new(
        ((x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0) * 1.1,
        (1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0) * 1.1,
    );
    (p.x.abs() < 0.98 && p.y.abs() < 0.98).then_some(p)
}

/// The texture-space frame (T', B', N) the twins give for the quad's mesh frame.
fn frame(uv_transform: Mat3) -> (Vec3, Vec3, Vec3) {
    let t = uv_tangent(Vec3::Z, Vec4::new(1.0, 0.0, 0.0, 1.0), uv_transform);
    let tn = t.truncate().normalize();
    (tn, t.w * Vec3::Z.cross(tn), Vec3::Z)
}

/// The CPU's world-space shading normal at quad point `p`.
fn expected_normal(tex: &Texture, uv_transform: Mat3, p: Vec2) -> Vec3 {
    expected_normal_wrapped(tex, uv_transform, [Wrap::Repeat; 2], p)
}

/// The texel of `tex` at `uv` under `wrap`, decoded as it is stored.
fn decoded(tex: &Texture, uv: Vec2, wrap: [Wrap; 2]) -> Vec3 {
    let texel = tex.sample_bilinear_wrapped(uv, wrap);
    decode_normal(texel, NormalConvention::OpenGl, NormalEncoding::Xyz, 1.0)
}

/// [`expected_normal`] for a map sampled with `wrap`.
fn expected_normal_wrapped(tex: &Texture, uv_transform: Mat3, wrap: [Wrap; 2], p: Vec2) -> Vec3 {
    let uv = uv_transform.transform_point2((p + Vec2::ONE) * 0.5);
    let n = mirrored_normal(decoded(tex, uv, wrap), uv, wrap);
    let (t, b, nn) = frame(uv_transform);
    (t * n.x + b * n.y + nn * n.z).normalize()
}

/// Counts pixels within 3/255 of `expect` (per channel, the first `channels`) and the mean
/// error; asserts the thresholds.
fn assert_close(what: &str, image: &RgbaImage, channels: usize, expect: impl Fn(Vec2) -> Vec3) {
    let (mut total, mut within, mut sum) = (0usize, 0usize, 0f64);
    let mut worst = (0f32, 0, 0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let Some(p) = world_at(x, y) else { continue };
            let e = expect(p).clamp(Vec3::ZERO, Vec3::ONE) * 255.0;
            let px = image.get_pixel(x, y);
            let err = (0..channels)
                .map(|c| (px[c] as f32 - e[c]).abs())
                .fold(0f32, f32::max);
            total += 1;
            sum += err as f64;
            if err <= 3.0 {
                within += 1;
            }
            if err > worst.0 {
                worst = (err, x, y);
            }
        }
    }
    let share = within as f64 / total as f64;
    let mean = sum / total as f64;
    eprintln!(
        "{what}: {:.2}% within 3/255, mean {mean:.3}/255, worst {} at ({}, {})",
        share * 100.0,
        worst.0,
        worst.1,
        worst.2
    );
    if share < 0.98 || mean >= 0.6 {
        image
            .save(common::output_dir().join(format!("uv-{}-actual.png", what.replace(' ', "_"))))
            .unwrap();
    }
    assert!(
        share >= 0.98,
        "{what}: only {:.2}% of pixels within 3/255 of the CPU (worst {} at ({}, {}))",
        share * 100.0,
        worst.0,
        worst.1,
        worst.2
    );
    assert!(mean < 0.6, "{what}: mean error {mean:.3}/255");
}

/// The shading normal itself (`--debug normals`), against the CPU frame, for every transform.
#[test]
fn shading_normal_follows_the_uv_transform() {
    let map = wavy_map();
    for (name, a) in cases() {
        let mut s = scene(
            normal_material(map.clone(), a),
            Vec3::NEG_Z,
            TbnStrategy::World,
        );
        s.settings.debug = DebugView::Normals;
        let img = render(&s);
        assert_close(&format!("normals, {name}"), &img, 3, |p| {
            expected_normal(&map, a, p) * 0.5 + Vec3::splat(0.5)
        });
    }
}

/// Diffuse light from an oblique direction, in both TBN strategies (the tangent strategy
/// brings the light into the transformed frame per vertex).
#[test]
fn lighting_follows_the_uv_transform_in_both_strategies() {
    let map = wavy_map();
    let to_light = Vec3::new(0.6, 0.35, 0.72).normalize();
    for tbn in [TbnStrategy::World, TbnStrategy::Tangent] {
        for (name, a) in cases() {
            let img = render(&scene(normal_material(map.clone(), a), -to_light, tbn));
            assert_close(&format!("diffuse, {tbn:?}, {name}"), &img, 1, |p| {
                Vec3::splat(expected_normal(&map, a, p).dot(to_light).max(0.0))
            });
        }
    }
}

/// Red channel at the pixel over world point `p` of the quad.
fn red_at(img: &RgbaImage, p: Vec2) -> i32 {
    let px = ((p.x / 1.1 * 0.5 + 0.5) * SIZE as f32) as u32;
    let py = ((0.5 - p.y / 1.1 * 0.5) * SIZE as f32) as u32;
    img.get_pixel(px, py)[0] as i32
}

/// Without the twins: a dome stays a dome under any of these transforms (it is centred on the
/// transform's fixed point), so the flank towards the light is the bright one. Before the frame
/// followed the transform, a mirrored or rotated map was lit from the wrong side.
#[test]
fn the_lit_flank_of_a_dome_faces_the_light_whatever_the_transform() {
    let map = dome_map();
    for tbn in [TbnStrategy::World, TbnStrategy::Tangent] {
        for (name, a) in cases() {
            for (axis, light) in [
                (Vec2::X, Vec3::new(-1.0, 0.0, -0.6)),
                (Vec2::Y, Vec3::new(0.0, -1.0, -0.6)),
            ] {
                // The distance from the centre, in world units, that lands 0.2 texture units
                // out (world = 2 × mesh UV; texture offset = A's linear part × mesh offset).
                let stretch = glam::Mat2::from_mat3(a) * axis;
                let d = 0.2 / stretch.length() * 2.0;
                if d > 0.9 {
                    continue;
                }
                let img = render(&scene(normal_material(map.clone(), a), light, tbn));
                let (near, far) = (red_at(&img, axis * d), red_at(&img, -axis * d));
                assert!(
                    near > far + 40,
                    "{tbn:?}, {name}: lit along {axis}: flank facing the light {near}, away {far}"
                );
            }
        }
    }
}

/// Mirrored repeat (glTF's `MIRRORED_REPEAT`) with the UVs spread over the map and its
/// reflections (uv' from −0.5 to 1.5): the normals, and the light in both strategies, match
/// the twins, which turn a reflected copy's normals over (`mirrored_normal`).
#[test]
fn mirrored_copies_match_the_twins() {
    let spread = about_centre(0.0, Vec2::splat(2.0));
    let wrap = [Wrap::Mirror; 2];
    let to_light = Vec3::new(0.6, 0.35, 0.72).normalize();
    for map in [wavy_map(), dome_map()] {
        let material = Material {
            wrap,
            ..normal_material(map.clone(), spread)
        };
        let mut s = scene(material.clone(), Vec3::NEG_Z, TbnStrategy::World);
        s.settings.debug = DebugView::Normals;
        assert_close(
            &format!("mirrored normals, {}", map.name),
            &render(&s),
            3,
            |p| expected_normal_wrapped(&map, spread, wrap, p) * 0.5 + Vec3::splat(0.5),
        );
        for tbn in [TbnStrategy::World, TbnStrategy::Tangent] {
            let img = render(&scene(material.clone(), -to_light, tbn));
            assert_close(
                &format!("mirrored diffuse, {tbn:?}, {}", map.name),
                &img,
                1,
                |p| {
                    let n = expected_normal_wrapped(&map, spread, wrap, p);
                    Vec3::splat(n.dot(to_light).max(0.0))
                },
            );
        }
        // Normals not turned over would be far off over the reflected copies: the checks
        // above can fail.
        let apart = (0..SIZE * SIZE)
            .filter_map(|i| world_at(i % SIZE, i / SIZE))
            .filter(|&p| {
                let uv = spread.transform_point2((p + Vec2::ONE) * 0.5);
                let n = decoded(&map, uv, wrap);
                (mirrored_normal(n, uv, wrap) - n).abs().max_element() > 0.1
            })
            .count();
        assert!(apart > (SIZE * SIZE / 10) as usize, "{}: {apart}", map.name);
    }
}

/// Without the twins: a mirrored dome is a dome. With the map mirrored and the UVs spread over
/// two copies along one axis, the stored copy and its reflection both have their lit flank
/// towards the light. Sampled mirrored but not turned over, the reflection was lit from the
/// far side.
#[test]
fn a_mirrored_copy_of_a_dome_is_lit_as_a_dome() {
    let map = dome_map();
    for tbn in [TbnStrategy::World, TbnStrategy::Tangent] {
        for (axis, light) in [
            (Vec2::X, Vec3::new(-1.0, 0.0, -0.6)),
            (Vec2::Y, Vec3::new(0.0, -1.0, -0.6)),
        ] {
            // uv' = 2 along the axis: texture 0.5 (the stored dome) lands at world −0.5 and
            // texture 1.5 (its reflection) at world 0.5; a texture offset is a world offset.
            let scale = Vec2::ONE + axis;
            let material = Material {
                wrap: [Wrap::Mirror; 2],
                ..normal_material(map.clone(), Mat3::from_scale(scale))
            };
            let img = render(&scene(material, light, tbn));
            for centre in [-0.5, 0.5] {
                let c = axis * centre;
                let (near, far) = (red_at(&img, c + axis * 0.2), red_at(&img, c - axis * 0.2));
                assert!(
                    near > far + 40,
                    "{tbn:?}, copy at {c}: lit along {axis}: flank facing the light {near}, away {far}"
                );
            }
        }
    }
}

fn depth_texture() -> Arc<Texture> {
    texture("depth", |uv| {
        let d = 0.5 + 0.45 * (TAU * 2.0 * uv.x).sin() * (TAU * uv.y).cos();
        Vec3::splat(d)
    })
}

fn parallax_scene(method: ParallaxMethod, uv_transform: Mat3) -> Scene {
    let material = Material {
        height_map: Some(HeightMap {
            texture: depth_texture(),
            kind: HeightKind::Depth,
            channel: Default::default(),
            scale: 0.03,
            bias: 0.0,
        }),
        parallax: Parallax {
            method,
            min_layers: 8.0,
            max_layers: 32.0,
            refine_steps: 6,
            edge: EdgeMode::Repeat,
            ..Parallax::default()
        },
        uv_transform,
        ..Material::default()
    };
    let mut s = scene(material, Vec3::NEG_Z, TbnStrategy::World);
    // Oblique, so the view vector has a large in-plane part; still orthographic.
    s.camera = Camera::look_at(
        Vec3::new(1.6, 0.9, 2.0),
        Vec3::ZERO,
        Projection::Orthographic {
            height: 2.2,
            near: 0.1,
            far: 10.0,
        },
    );
    s.settings.debug = DebugView::ParallaxOffset;
    s
}

/// The parallax view vector's tangent-space components follow the transform: the displaced UV
/// (`--debug parallax-offset`, `0.5 + 10·Δuv'`) matches the twin run in the transformed frame,
/// and the displacement points away from the eye in texture space, `−A·v_xy`.
#[test]
fn parallax_displacement_follows_a_rotated_transform() {
    let a = about_centre(90.0, Vec2::ONE) * about_centre(-25.0, Vec2::new(1.0, 1.0));
    for method in [ParallaxMethod::Offset, ParallaxMethod::Occlusion] {
        let s = parallax_scene(method, a);
        let img = render(&s);
        let params = ParallaxParams::of(&s.objects[0].material);
        let tex = depth_texture();
        let (t, b, n) = frame(a);
        let view = s.camera.view_projection(1.0);
        let inv = view.inverse();
        // Orthographic: the view vector is the same everywhere, towards the camera.
        let eye = s.camera.towards_eye(Vec3::ZERO);
        let (mut total, mut within, mut sum) = (0usize, 0usize, 0f64);
        let mut mean_offset = Vec2::ZERO;
        for y in 0..SIZE {
            for x in 0..SIZE {
                let ndc = Vec2::new(
                    (x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0,
                    1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0,
                );
                let near = inv.project_point3(ndc.extend(0.0));
                let far = inv.project_point3(ndc.extend(1.0));
                let p = near + (far - near) * (near.z / (near.z - far.z));
                if p.x.abs() > 0.95 || p.y.abs() > 0.95 {
                    continue;
                }
                let to_eye = s.camera.towards_eye(p);
                let v = Vec3::new(to_eye.dot(t), to_eye.dot(b), to_eye.dot(n));
                let uv = a.transform_point2((p.truncate() + Vec2::ONE) * 0.5);
                let r = parallax_uv(uv, v, &params, |uv| tex.sample_bilinear(uv).x);
                let expect =
                    (Vec2::splat(0.5) + 10.0 * (r.uv - uv)).clamp(Vec2::ZERO, Vec2::ONE) * 255.0;
                let px = img.get_pixel(x, y);
                let got = Vec2::new(px[0] as f32, px[1] as f32);
                mean_offset += got / 255.0 - Vec2::splat(0.5);
                let err = (got - expect).abs().max_element();
                let one_step =
                    (v.truncate() / v.z * params.height_scale / layer_count(&params, v.z)).length()
                        * 2550.0;
                assert!(
                    err <= 3.0 + one_step,
                    "{method:?}: pixel ({x}, {y}) off by {err}/255"
                );
                total += 1;
                sum += err as f64;
                if err <= 3.0 {
                    within += 1;
                }
            }
        }
        let share = within as f64 / total as f64;
        eprintln!(
            "parallax {method:?}: {:.2}% within 3/255 over {total} pixels, mean {:.3}/255",
            share * 100.0,
            sum / total as f64
        );
        assert!(
            total > 4000,
            "the quad must fill much of the view ({total})"
        );
        assert!(
            share >= 0.98,
            "{method:?}: {:.2}% within 3/255",
            share * 100.0
        );
        // The eye sits towards +x, +y in world terms; the offset runs away from it, through
        // the transform's linear part.
        let away = (glam::Mat2::from_mat3(a) * -eye.truncate()).normalize();
        let dir = mean_offset.normalize();
        assert!(
            dir.dot(away) > 0.95,
            "{method:?}: mean displacement {dir} should run along {away}"
        );
    }
}
