//! See-through materials (glTF's `alphaMode: BLEND`, MTL's `d`): the lit colour goes over what
//! is behind it by its alpha, whatever order the scene lists objects (or a mesh its triangles) in, and its shadow is a
//! cut-out at one half. A vertex colour's alpha multiplies the opacity, in the shadow pass too.
//!
//! The stage is the shadow tests' (a floor at z = 0 seen from straight above, orthographically)
//! with squares floating over it. Each square's lit colour does not depend on what is behind
//! it, so rendering it opaque gives the colour that must be laid over the frame without it:
//! the see-through frame is checked against that composition, pixel by pixel.

mod common;

use glam::{Mat4, UVec2, Vec3};
use relief_core::{Light, Material, Object, OutputEncoding, Scene, primitives};
use relief_render::render_to_image;

const SIZE: u32 = 128;
const HALF: f32 = 2.0;

fn stage(output: OutputEncoding, light: Light) -> Scene {
    let mut scene = common::floor_from_above(HALF, common::matte_white());
    scene.lights = vec![light];
    scene.settings.msaa = 1;
    scene.settings.output = output;
    scene.settings.size = UVec2::splat(SIZE);
    scene.settings.shadow_map_size = 512;
    scene
}

/// A 2×2 square centred at (x, 0, z), lit matte `colour`, opacity `alpha`, blended if `blend`.
fn square(name: &str, x: f32, z: f32, colour: Vec3, alpha: f32, blend: bool) -> Object {
    Object::new(
        name,
        primitives::quad(2.0, 2.0),
        Mat4::from_translation(Vec3::new(x, 0.0, z)),
        Material {
            albedo: colour,
            alpha,
            alpha_blend: blend,
            ..common::matte_white()
        },
    )
}

fn render(scene: &Scene) -> image::RgbaImage {
    let (_ctx, mut renderer) = common::gpu();
    render_to_image(&mut renderer, scene, SIZE, SIZE).unwrap()
}

fn light_above() -> Light {
    Light::directional(Vec3::new(0.3, 0.2, -1.0), Vec3::ONE)
}

/// `over` laid over `under` by `alpha`, in the space blending works in: linear light, which
/// an sRGB target stores encoded.
fn over(under: [u8; 4], over: [u8; 4], alpha: f32, output: OutputEncoding) -> [u8; 4] {
    use relief_core::shading::{linear_to_srgb, srgb_to_linear};
    let srgb = output == OutputEncoding::Srgb;
    let decode = |v: u8| {
        let x = v as f32 / 255.0;
        if srgb { srgb_to_linear(x) } else { x }
    };
    let encode = |x: f32| {
        let y = if srgb { linear_to_srgb(x) } else { x };
        (y * 255.0).round().clamp(0.0, 255.0) as u8
    };
    let mut out = [255; 4];
    for i in 0..3 {
        out[i] = encode(decode(under[i]) * (1.0 - alpha) + decode(over[i]) * alpha);
    }
    out
}

fn worst(image: &image::RgbaImage, expect: impl Fn(u32, u32) -> [u8; 4]) -> i32 {
    common::worst_channel(image, expect).0
}

#[test]
fn a_see_through_square_lays_its_colour_over_the_floor() {
    for output in [OutputEncoding::Linear, OutputEncoding::Srgb] {
        let red = Vec3::new(0.9, 0.15, 0.1);
        let floor = render(&stage(output, light_above()));
        let mut opaque = stage(output, light_above());
        opaque
            .objects
            .push(square("red", 0.0, 0.5, red, 1.0, false));
        let opaque = render(&opaque);
        // Listed before the floor behind it: drawn after it all the same, or the floor would
        // paint over a square that wrote no depth.
        let mut glass = stage(output, light_above());
        glass
            .objects
            .insert(0, square("glass", 0.0, 0.5, red, 0.4, true));
        let glass = render(&glass);
        let expect = |x, y| {
            let (f, q) = (floor.get_pixel(x, y).0, opaque.get_pixel(x, y).0);
            over(f, q, 0.4, output)
        };
        let worst_over = worst(&glass, expect);
        assert!(
            worst_over <= 2,
            "{output:?}: {worst_over}/255 from the square's colour over the floor by 0.4"
        );
        // The check can fail: the frame is neither the floor nor the opaque square.
        assert!(
            worst(&glass, |x, y| floor.get_pixel(x, y).0) > 30,
            "{output:?}"
        );
        assert!(
            worst(&glass, |x, y| opaque.get_pixel(x, y).0) > 30,
            "{output:?}"
        );
    }
}

/// A square: centre x and height z over the floor, colour and opacity.
type Square = (f32, f32, Vec3, f32);
/// Two overlapping squares, the near one red and half opaque, the far one blue.
const NEAR: Square = (-0.5, 1.0, Vec3::new(0.9, 0.1, 0.1), 0.5);
const FAR: Square = (0.5, 0.5, Vec3::new(0.1, 0.2, 0.9), 0.7);

/// How far `frame` is from [`FAR`] laid over the floor and [`NEAR`] over that (`right`), and
/// from the other order (`wrong`), each composed from opaque renders of the squares alone.
fn far_first_errors(frame: &image::RgbaImage) -> (i32, i32) {
    let output = OutputEncoding::Linear;
    let alone = |(x, z, c, _): Square| {
        let mut s = stage(output, light_above());
        s.objects.push(square("alone", x, z, c, 1.0, false));
        render(&s)
    };
    let floor = render(&stage(output, light_above()));
    let (near_opaque, far_opaque) = (alone(NEAR), alone(FAR));
    let worst_of = |first, second| {
        let mut worst = 0;
        for (x, y, p) in frame.enumerate_pixels() {
            if let Some(want) = compose(&floor, first, second, x, y) {
                let err = (0..3).map(|i| (p[i] as i32 - want[i] as i32).abs()).max();
                worst = worst.max(err.unwrap());
            }
        }
        worst
    };
    let right = worst_of((&far_opaque, FAR.0, FAR.3), (&near_opaque, NEAR.0, NEAR.3));
    let wrong = worst_of((&near_opaque, NEAR.0, NEAR.3), (&far_opaque, FAR.0, FAR.3));
    (right, wrong)
}

#[test]
fn see_through_squares_compose_farthest_first_whatever_their_order() {
    let mut both = stage(OutputEncoding::Linear, light_above());
    for (name, (x, z, c, a)) in [("near", NEAR), ("far", FAR)] {
        both.objects.push(square(name, x, z, c, a, true));
    }
    let (right, wrong) = far_first_errors(&render(&both));
    assert!(
        right <= 2,
        "{right}/255 from the far square under the near one"
    );
    // Where they overlap, the other order gives another colour: the check can fail.
    assert!(wrong > 20, "the two orders differ by only {wrong}/255");
}

/// The same two squares as one see-through mesh, coloured by vertex (COLOR_0's alpha the
/// opacity), the near one's triangles listed first: its triangles are drawn farthest first,
/// as separate objects are.
#[test]
fn the_faces_of_one_see_through_mesh_compose_farthest_first() {
    let mut mesh = relief_core::Mesh::default();
    for (x, z, c, a) in [NEAR, FAR] {
        let mut q = primitives::quad(2.0, 2.0);
        q.colors = Some(vec![c.extend(a); q.vertex_count()]);
        mesh.append(&q, Vec3::new(x, 0.0, z));
    }
    let mut scene = stage(OutputEncoding::Linear, light_above());
    let glass = Material {
        alpha_blend: true,
        ..common::matte_white()
    };
    (scene.objects).push(Object::new("glass", mesh, Mat4::IDENTITY, glass));
    let (right, wrong) = far_first_errors(&render(&scene));
    assert!(
        right <= 2,
        "{right}/255 from the far square under the near one (listed order: {wrong}/255)"
    );
}

/// How much of a square centred at x = `cx` covers pixel (x, y): 1 inside, 0 outside, `None`
/// within a pixel of its edge, where rasterisation decides.
fn coverage(cx: f32, x: u32, y: u32) -> Option<f32> {
    let per_unit = SIZE as f32 / (2.0 * HALF);
    let wx = (x as f32 + 0.5) / per_unit - HALF;
    let wy = HALF - (y as f32 + 0.5) / per_unit;
    let inside = (wx - cx).abs().max(wy.abs());
    let edge = 1.0 / per_unit;
    if (inside - 1.0).abs() < edge {
        None
    } else {
        Some(if inside < 1.0 { 1.0 } else { 0.0 })
    }
}

/// Pixel (x, y) of `first`'s square laid over `floor` by its alpha, then `second`'s over that;
/// `None` on either square's edge.
fn compose(
    floor: &image::RgbaImage,
    first: (&image::RgbaImage, f32, f32),
    second: (&image::RgbaImage, f32, f32),
    x: u32,
    y: u32,
) -> Option<[u8; 4]> {
    let output = OutputEncoding::Linear;
    let a1 = first.2 * coverage(first.1, x, y)?;
    let a2 = second.2 * coverage(second.1, x, y)?;
    let under = over(
        floor.get_pixel(x, y).0,
        first.0.get_pixel(x, y).0,
        a1,
        output,
    );
    Some(over(under, second.0.get_pixel(x, y).0, a2, output))
}

#[test]
fn a_see_through_square_shadows_as_a_cut_out_at_one_half() {
    // Tilted, so the square's shadow falls beside it, on floor the camera sees.
    let light = Light::directional(Vec3::new(1.0, 0.4, -1.0), Vec3::ONE).with_shadows();
    let output = OutputEncoding::Linear;
    let beside = |x: u32, _y: u32| x >= 100;
    let with = |alpha: f32, blend: bool| {
        let mut s = stage(output, light);
        s.objects
            .push(square("square", 0.0, 0.5, Vec3::ONE, alpha, blend));
        render(&s)
    };
    let floor = render(&stage(output, light));
    let opaque = with(1.0, false);
    let differs_beside = |a: &image::RgbaImage, b: &image::RgbaImage| {
        (a.enumerate_pixels())
            .filter(|&(x, y, p)| {
                beside(x, y) && (p[0] as i32 - b.get_pixel(x, y)[0] as i32).abs() > 20
            })
            .count()
    };
    let shadowed = differs_beside(&opaque, &floor);
    assert!(
        shadowed > 200,
        "the opaque square's shadow: {shadowed} pixels"
    );
    let faint = with(0.3, true);
    assert_eq!(
        differs_beside(&faint, &floor),
        0,
        "alpha 0.3 casts no shadow"
    );
    let dense = with(0.8, true);
    assert_eq!(
        differs_beside(&dense, &opaque),
        0,
        "alpha 0.8 casts the opaque square's shadow"
    );
}

/// `square` with vertex colours of white and opacity `alpha` at every corner.
fn with_vertex_alpha(mut o: Object, alpha: f32) -> Object {
    let mesh = std::sync::Arc::make_mut(&mut o.mesh);
    mesh.colors = Some(vec![Vec3::ONE.extend(alpha); mesh.vertex_count()]);
    o
}

#[test]
fn a_vertex_colours_alpha_is_opacity_for_the_camera_and_the_light() {
    let output = OutputEncoding::Linear;
    let red = Vec3::new(0.9, 0.15, 0.1);
    let scene_with = |o: Object, light: Light| {
        let mut s = stage(output, light);
        s.objects.push(o);
        render(&s)
    };
    // Blended: a vertex alpha of 0.4 is the material's 0.4.
    let by_material = scene_with(square("glass", 0.0, 0.5, red, 0.4, true), light_above());
    let by_vertex = scene_with(
        with_vertex_alpha(square("glass", 0.0, 0.5, red, 1.0, true), 0.4),
        light_above(),
    );
    let err = worst(&by_vertex, |x, y| by_material.get_pixel(x, y).0);
    assert!(err <= 1, "{err}/255 between vertex and material opacity");
    let opaque = scene_with(square("red", 0.0, 0.5, red, 1.0, false), light_above());
    assert!(worst(&by_vertex, |x, y| opaque.get_pixel(x, y).0) > 30);
    // A cut-out whose corners are all clear: gone, and so is its shadow.
    let light = Light::directional(Vec3::new(1.0, 0.4, -1.0), Vec3::ONE).with_shadows();
    let floor = render(&stage(output, light));
    let mut cut = with_vertex_alpha(square("cut", 0.0, 0.5, Vec3::ONE, 1.0, false), 0.0);
    cut.material.alpha_cutoff = Some(0.5);
    let gone = scene_with(cut.clone(), light);
    let err = worst(&gone, |x, y| floor.get_pixel(x, y).0);
    assert!(
        err <= 1,
        "a clear cut-out still shows by {err}/255, or shadows"
    );
    // The same square opaque at its corners shows and shadows: the check can fail.
    let shown = scene_with(with_vertex_alpha(cut.clone(), 1.0), light);
    assert!(worst(&shown, |x, y| floor.get_pixel(x, y).0) > 30);
}
