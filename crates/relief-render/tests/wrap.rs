//! A material's sampler (glTF's `wrapS`/`wrapT`, `magFilter`): at a map's edge, repeat filters in
//! the texels of the opposite edge and clamp does not, and nearest magnification shows each
//! texel as a square, pixel for pixel as the CPU twins (`Texture::sample_bilinear_wrapped`,
//! `Texture::sample_nearest_wrapped`) sample.

mod common;

use std::sync::Arc;

use glam::Vec3;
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
    let material = Material {
        albedo: Vec3::ONE,
        albedo_map: Some(halves()),
        unlit: true,
        wrap,
        ..Material::default()
    };
    let scene = common::quad_filling_view(primitives::quad(2.0, 2.0), material, SIZE);
    let (_ctx, mut renderer) = common::gpu();
    render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap()
}

fn worst_against_twin(image: &image::RgbaImage, wrap: [Wrap; 2]) -> i32 {
    let map = halves();
    common::worst_channel(image, |x, y| {
        let (_, uv) = common::quad_pixel(x, y, SIZE);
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
