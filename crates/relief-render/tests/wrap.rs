//! A material's sampler (glTF's `wrapS`/`wrapT`, `magFilter`): at a map's edge, repeat filters in
//! the texels of the opposite edge and clamp does not, mirroring reflects the map beyond its
//! edges, and nearest magnification shows each texel as a square, pixel for pixel as the CPU twins (`Texture::sample_bilinear_wrapped`,
//! `Texture::sample_nearest_wrapped`) sample.

mod common;

use std::sync::Arc;

use glam::{Mat3, Vec2, Vec3};
use relief_core::shading::linear_to_srgb;
use relief_core::texture::Wrap;
use relief_core::{ColorSpace, Material, Texture, primitives};
use relief_render::render_to_image;

const SIZE: u32 = 32;

/// Red on the left half, blue on the right: four texels across, one down.
fn halves() -> Arc<Texture> {
    let rgba = [
        [230, 20, 20, 255],
        [230, 20, 20, 255],
        [20, 20, 230, 255],
        [20, 20, 230, 255],
    ];
    Arc::new(Texture::from_rgba8("halves", 4, 1, rgba.concat(), ColorSpace::Srgb).unwrap())
}

fn render(wrap: [Wrap; 2]) -> image::RgbaImage {
    render_uv(wrap, Mat3::IDENTITY)
}

/// The quad with its UVs mapped through `uv_transform` before sampling.
fn render_uv(wrap: [Wrap; 2], uv_transform: Mat3) -> image::RgbaImage {
    let material = Material {
        albedo: Vec3::ONE,
        albedo_map: Some(halves()),
        unlit: true,
        wrap,
        uv_transform,
        ..Material::default()
    };
    let scene = common::quad_filling_view(primitives::quad(2.0, 2.0), material, SIZE);
    let (_ctx, mut renderer) = common::gpu();
    render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap()
}

fn worst_against_twin(image: &image::RgbaImage, wrap: [Wrap; 2]) -> i32 {
    worst_against_twin_uv(image, wrap, Mat3::IDENTITY)
}

fn worst_against_twin_uv(image: &image::RgbaImage, wrap: [Wrap; 2], uv_transform: Mat3) -> i32 {
    let map = halves();
    common::worst_channel(image, |x, y| {
        let (_, uv) = common::quad_pixel(x, y, SIZE);
        let uv = uv_transform.transform_point2(uv);
        let c = map.sample_bilinear_wrapped(uv, wrap);
        let q = |v: f32| (linear_to_srgb(v) * 255.0).round() as u8;
        [q(c.x), q(c.y), q(c.z), 255]
    })
    .0
}

#[test]
fn clamp_keeps_the_opposite_edge_out_and_repeat_lets_it_in() {
    for wrap in [[Wrap::Repeat; 2], [Wrap::Clamp; 2]] {
        let image = render(wrap);
        let err = worst_against_twin(&image, wrap);
        assert!(err <= 2, "{wrap:?}: {err}/255 from the CPU twin");
    }
    // The two differ at the left and right edges, so each check can fail.
    let (repeat, clamp) = (render([Wrap::Repeat; 2]), render([Wrap::Clamp; 2]));
    let edge = |img: &image::RgbaImage| img.get_pixel(0, SIZE / 2)[2] as i32;
    assert!(
        edge(&repeat) > edge(&clamp) + 40,
        "{} against {}",
        edge(&repeat),
        edge(&clamp)
    );
    assert!(worst_against_twin(&clamp, [Wrap::Repeat; 2]) > 40);
}

/// UVs from −0.5 to 1.5 across the quad: mirrored, the map's red left half meets its own
/// reflection at u = 0 (blue, red | red, blue | blue, red); repeated, blue meets red there.
#[test]
fn mirror_reflects_the_map_beyond_its_edges() {
    let spread = Mat3::from_scale_angle_translation(Vec2::splat(2.0), 0.0, Vec2::splat(-0.5));
    let mirror = render_uv([Wrap::Mirror; 2], spread);
    let err = worst_against_twin_uv(&mirror, [Wrap::Mirror; 2], spread);
    assert!(err <= 2, "mirror: {err}/255 from the CPU twin");
    let repeat = render_uv([Wrap::Repeat; 2], spread);
    let err = worst_against_twin_uv(&repeat, [Wrap::Repeat; 2], spread);
    assert!(err <= 2, "repeat: {err}/255 from the CPU twin");
    // Where u runs from −0.5 to 0 (the left quarter) mirroring shows red, repeating blue: the
    // check above fails for either mode rendered as the other.
    assert!(worst_against_twin_uv(&mirror, [Wrap::Repeat; 2], spread) > 40);
    let blue = |img: &image::RgbaImage| img.get_pixel(SIZE / 16, SIZE / 2)[2] as i32;
    assert!(
        blue(&repeat) > blue(&mirror) + 100,
        "{} against {}",
        blue(&repeat),
        blue(&mirror)
    );
}

#[test]
fn nearest_magnification_shows_each_texel_as_a_square_even_with_anisotropy() {
    let map = halves();
    for anisotropy in [1, 16] {
        let material = Material {
            albedo: Vec3::ONE,
            albedo_map: Some(map.clone()),
            unlit: true,
            magnification: relief_core::texture::Magnification::Nearest,
            ..Material::default()
        };
        let mut scene = common::quad_filling_view(primitives::quad(2.0, 2.0), material, SIZE);
        scene.settings.anisotropy = anisotropy;
        let (_ctx, mut renderer) = common::gpu();
        let image = render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap();
        let (err, x, y) = common::worst_channel(&image, |x, y| {
            let (_, uv) = common::quad_pixel(x, y, SIZE);
            let c = map.sample_nearest_wrapped(uv, [Wrap::Repeat; 2]);
            let q = |v: f32| (linear_to_srgb(v) * 255.0).round() as u8;
            [q(c.x), q(c.y), q(c.z), 255]
        });
        assert!(
            err <= 2,
            "anisotropy {anisotropy}: ({x}, {y}) is {err}/255 from the twin"
        );
    }
    // Linear magnification blends across the middle: the check can fail.
    let linear = render([Wrap::Repeat; 2]);
    let mid = |img: &image::RgbaImage| img.get_pixel(SIZE / 2 - 1, SIZE / 2)[2] as i32;
    assert!(
        mid(&linear) > 40,
        "linear is {} blue left of the middle",
        mid(&linear)
    );
}
