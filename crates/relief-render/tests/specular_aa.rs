//! Specular anti-aliasing (Toksvig) on the GPU: a short normal shades as the CPU twins say, a
//! flat map is left alone, and on the minified floor the anti-aliased render is closer to a
//! supersampled reference, and flickers less along a short orbit, than the render without.

mod common;

use std::sync::Arc;

use glam::{Mat4, UVec2, Vec2, Vec3, Vec4};
use relief_core::image_diff::mean_flip;
use relief_core::material::{NormalConvention, NormalEncoding, NormalMap};
use relief_core::orbit::sweep;
use relief_core::shading::specular_aa::{normal_length, toksvig_scale, toksvig_shininess};
use relief_core::shading::{Surface, decode_normal, shade_surface, to_rgba8};
use relief_core::{
    Camera, ColorSpace, Light, LightingModel, Material, Object, OutputEncoding, Projection, Scene,
    SpecularAa, Texture, presets, primitives,
};
use relief_render::{render_supersampled, render_to_image};

const SIZE: u32 = 96;
/// Per channel, in 8-bit steps, sRGB output (as the lighting test).
const TOLERANCE: i32 = 2;
/// A tilted normal 0.64 long, as a mip level stores where its texels' normals spread.
const SHORT_TEXEL: [u8; 4] = [150, 115, 205, 255];

fn quad_scene(texel: [u8; 4], aa: SpecularAa, model: LightingModel) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, 0.0, 4.0),
        Vec3::ZERO,
        Projection::Orthographic {
            height: 2.0,
            near: 0.1,
            far: 10.0,
        },
    ));
    let map = Texture::from_rgba8("n", 8, 8, texel.repeat(64), ColorSpace::Linear).unwrap();
    scene.objects.push(Object::new(
        "quad",
        primitives::quad(2.0, 2.0),
        Mat4::IDENTITY,
        Material {
            albedo: Vec3::new(0.5, 0.45, 0.4),
            ambient: 0.05,
            specular_strength: 0.9,
            shininess: 48.0,
            lighting: model,
            normal_map: Some(NormalMap::new(Arc::new(map))),
            specular_aa: aa,
            ..Material::default()
        },
    ));
    scene.lights = vec![
        Light::point(Vec3::new(0.3, -0.2, 1.2), Vec3::new(0.9, 0.9, 0.8)),
        Light::directional(Vec3::new(-0.2, 0.1, -1.0), Vec3::splat(0.3)),
    ];
    scene.settings.msaa = 1;
    scene.settings.output = OutputEncoding::Srgb;
    scene.settings.size = UVec2::splat(SIZE);
    scene
}

/// The worst channel difference between the GPU's image and the CPU twins' shading.
fn worst_against_cpu(scene: &Scene) -> i32 {
    let (_ctx, mut renderer) = common::gpu();
    let image = render_to_image(&mut renderer, scene, SIZE, SIZE).unwrap();
    let m = &scene.objects[0].material;
    let map = m.normal_map.as_ref().unwrap();
    let texel = Vec4::from_array(map.texture.texel(0, 0).map(|c| c as f32 / 255.0));
    // The quad's frame is the world's: T = +X, B = +Y, N = +Z.
    let normal = decode_normal(texel, map.convention, map.encoding, map.strength);
    let (mut shininess, mut strength) = (m.shininess, m.specular_strength);
    if m.effective_specular_aa() == SpecularAa::Toksvig {
        shininess = toksvig_shininess(m.shininess, normal_length(texel, map.encoding));
        strength *= toksvig_scale(m.shininess, shininess);
    }
    let mut worst = 0;
    for (x, y, px) in image.enumerate_pixels() {
        let ndc = Vec2::new(
            (x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0,
            1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0,
        );
        let s = Surface {
            position: ndc.extend(0.0),
            normal,
            albedo: m.albedo,
            ambient: m.ambient,
            specular: Vec3::splat(strength),
            shininess,
            model: m.lighting,
        };
        let c = shade_surface(&s, &scene.lights, scene.camera.eye());
        let expect = to_rgba8(Vec4::from((c, 1.0)), true);
        for i in 0..3 {
            worst = worst.max((px[i] as i32 - expect[i] as i32).abs());
        }
    }
    worst
}

#[test]
fn a_short_normal_widens_the_highlight_as_the_cpu_twins_say() {
    let texel = Vec4::from_array(SHORT_TEXEL.map(|c| c as f32 / 255.0));
    let len = normal_length(texel, NormalEncoding::Xyz);
    assert!((0.6..0.7).contains(&len), "{len}");
    for model in LightingModel::ALL {
        for aa in SpecularAa::ALL {
            let worst = worst_against_cpu(&quad_scene(SHORT_TEXEL, aa, model));
            assert!(
                worst <= TOLERANCE,
                "{model:?}/{aa:?}: {worst}/255 off the CPU"
            );
        }
    }
    // Toksvig changes this surface: the exponent falls from 48 to about 3.5.
    let (_ctx, mut renderer) = common::gpu();
    let mut render = |aa| {
        let scene = quad_scene(SHORT_TEXEL, aa, LightingModel::BlinnPhong);
        render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap()
    };
    let (off, on) = (render(SpecularAa::Off), render(SpecularAa::Toksvig));
    assert!(
        mean_flip(&off, &on) > 0.05,
        "toksvig left the short normal's highlight alone"
    );
}

#[test]
fn a_flat_map_minified_is_left_alone() {
    let (_ctx, mut renderer) = common::gpu();
    let mut images = Vec::new();
    for aa in SpecularAa::ALL {
        let mut scene = presets::specular_aa_floor(aa);
        let m = &mut scene.objects[0].material;
        let flat = Texture::from_rgba8(
            "flat",
            64,
            64,
            [128, 128, 255, 255].repeat(64 * 64),
            ColorSpace::Linear,
        )
        .unwrap();
        m.normal_map = Some(NormalMap {
            convention: NormalConvention::DirectX,
            ..NormalMap::new(Arc::new(flat))
        });
        images.push(render_to_image(&mut renderer, &scene, 160, 120).unwrap());
    }
    assert_eq!(
        images[0], images[1],
        "a flat map's normals are unit length at every level"
    );
}

/// Mean FLIP between consecutive views of a short orbit.
fn flicker(renderer: &mut relief_render::Renderer, scene: &Scene, w: u32, h: u32) -> f32 {
    let frames: Vec<_> = sweep(&scene.camera, 4, 0.1)
        .into_iter()
        .map(|camera| {
            let mut s = scene.clone();
            s.camera = camera;
            render_to_image(renderer, &s, w, h).unwrap()
        })
        .collect();
    frames
        .windows(2)
        .map(|w| mean_flip(&w[0], &w[1]))
        .sum::<f32>()
        / 3.0
}

#[test]
fn toksvig_is_closer_to_the_supersampled_floor_and_flickers_less() {
    let (w, h) = (160, 120);
    let (_ctx, mut renderer) = common::gpu();
    let off = presets::specular_aa_floor(SpecularAa::Off);
    let on = presets::specular_aa_floor(SpecularAa::Toksvig);
    let reference = render_supersampled(&mut renderer, &off, w, h, 4).unwrap();
    let flip_off = mean_flip(
        &reference,
        &render_to_image(&mut renderer, &off, w, h).unwrap(),
    );
    let flip_on = mean_flip(
        &reference,
        &render_to_image(&mut renderer, &on, w, h).unwrap(),
    );
    eprintln!("mean FLIP vs 16x reference: off {flip_off:.4}, toksvig {flip_on:.4}");
    assert!(
        flip_on < 0.8 * flip_off,
        "toksvig {flip_on:.4} is not clearly closer to the reference than off {flip_off:.4}"
    );
    let (f_off, f_on) = (
        flicker(&mut renderer, &off, w, h),
        flicker(&mut renderer, &on, w, h),
    );
    eprintln!("frame-to-frame FLIP: off {f_off:.4}, toksvig {f_on:.4}");
    assert!(f_on < f_off, "toksvig flickers {f_on:.4}, off {f_off:.4}");
}
