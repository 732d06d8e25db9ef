//! Parallax mapping on the GPU against its CPU twins, pixel by pixel.
//!
//! A flat quad (T = +X, B = +Y, N = +Z) with an analytic depth map is seen from an oblique
//! perspective camera. For each pixel centre the test intersects the view ray with the quad,
//! runs `relief_core::shading::parallax` on the same texels, and compares the displaced UV the
//! GPU reports through the `parallax-offset` debug view (`0.5 + 10·Δuv` in red and green).
//! Tolerance: 3/255 per channel (Δuv within 0.0012) for at least 98% of the quad's pixels (97%
//! for steep parallax, whose unrefined layers make every boundary a visible step), and
//! every pixel within one layer's UV step of the CPU: a layered march may stop one layer
//! earlier or later where the ray grazes a layer boundary and the GPU's bilinear weights
//! (8-bit on Mesa) round the other way. The mean error must stay under 0.6/255.

#[path = "../common/mod.rs"]
mod common;

use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3, Vec4};
use relief_core::material::{EdgeMode, HeightKind, HeightMap, Parallax, ParallaxMethod};
use relief_core::shading::cone::parallax_cone;
use relief_core::shading::maxmip::{Skip, parallax_maxmip};
use relief_core::shading::parallax::{ParallaxParams, parallax_uv};
use relief_core::texture::bounds::HeightBounds;
use relief_core::texture::cone::ConeMap;
use relief_core::texture::{ColorSpace, Texture};
use relief_core::{
    Camera, DebugView, Light, Material, Object, OutputEncoding, Projection, Scene, primitives,
};
use relief_render::render_to_image;

const W: u32 = 128;
const H: u32 = 96;
/// Small enough that the quad magnifies it everywhere: the CPU twin samples mip level 0.
const TEX: u32 = 64;

fn depth_texture() -> Arc<Texture> {
    let mut bytes = Vec::with_capacity((TEX * TEX * 4) as usize);
    for y in 0..TEX {
        for x in 0..TEX {
            let (u, v) = ((x as f32 + 0.5) / TEX as f32, (y as f32 + 0.5) / TEX as f32);
            let d = 0.5
                + 0.45
                    * (std::f32::consts::TAU * 2.0 * u).sin()
                    * (std::f32::consts::TAU * v).cos();
            let q = (d * 255.0).round() as u8;
            bytes.extend([q, q, q, 255]);
        }
    }
    Arc::new(Texture::from_rgba8("analytic depth", TEX, TEX, bytes, ColorSpace::Linear).unwrap())
}

fn scene(method: ParallaxMethod, camera_pos: Vec3, edge: EdgeMode) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        camera_pos,
        Vec3::ZERO,
        Projection::Perspective {
            fov_y: 50f32.to_radians(),
            near: 0.1,
            far: 20.0,
        },
    ));
    let material = Material {
        height_map: Some(HeightMap {
            texture: depth_texture(),
            kind: HeightKind::Depth,
            channel: Default::default(),
            scale: 0.08,
            bias: 0.0,
        }),
        parallax: Parallax {
            method,
            min_layers: 8.0,
            max_layers: 32.0,
            refine_steps: 6,
            edge,
            ..Parallax::default()
        },
        ..Material::default()
    };
    scene.objects.push(Object::new(
        "quad",
        primitives::quad(2.0, 2.0),
        Mat4::IDENTITY,
        material,
    ));
    scene.lights = vec![Light::point(Vec3::new(0.0, 1.0, 2.0), Vec3::ONE)];
    scene.settings.msaa = 1;
    // The CPU twin samples bilinearly from level 0; anisotropic taps would differ.
    scene.settings.anisotropy = 1;
    scene.settings.output = OutputEncoding::Linear;
    scene.settings.clear_color = Vec4::new(0.0, 0.0, 1.0, 1.0);
    scene
}

/// The test quad's height map, which the CPU twins sample.
fn height_texture(scene: &Scene) -> Arc<Texture> {
    let h = scene.objects[0].material.height_map.as_ref();
    h.expect("the test quad has a height map").texture.clone()
}

/// The world point on the z = 0 plane under pixel `(x, y)`'s centre, if the ray hits the quad.
fn hit(scene: &Scene, x: u32, y: u32) -> Option<Vec3> {
    let inv = scene.camera.view_projection(W as f32 / H as f32).inverse();
    let ndc = Vec2::new(
        (x as f32 + 0.5) / W as f32 * 2.0 - 1.0,
        1.0 - (y as f32 + 0.5) / H as f32 * 2.0,
    );
    let near = inv.project_point3(ndc.extend(0.0));
    let far = inv.project_point3(ndc.extend(1.0));
    let t = near.z / (near.z - far.z);
    let p = near + (far - near) * t;
    (p.x.abs() < 0.98 && p.y.abs() < 0.98).then_some(p)
}

fn compare(method: ParallaxMethod) {
    let (_ctx, mut renderer) = common::gpu();
    let mut s = scene(method, Vec3::new(0.9, 0.5, 1.6), EdgeMode::Repeat);
    s.settings.debug = DebugView::ParallaxOffset;
    let image = render_to_image(&mut renderer, &s, W, H).unwrap();
    let params = ParallaxParams::of(&s.objects[0].material);
    let tex = height_texture(&s);
    // The accelerated march's twin reads the same maximum mipmap the uploader builds.
    let bounds = HeightBounds::build(&tex, 0);
    let skip = Skip {
        bounds: &bounds,
        height_is_depth: true,
        lod: 0.0,
    };
    // The cone march's twin samples the cone map the uploader builds (level 0: the quad
    // magnifies it everywhere).
    let cones = ConeMap::build(&tex, 0, true).texture(0, "cones", &tex);
    let (mut total, mut count, mut outliers, mut err_sum) = (0usize, 0usize, 0usize, 0f64);
    for y in 0..H {
        for x in 0..W {
            let Some(p) = hit(&s, x, y) else { continue };
            total += 1;
            let uv = (p.truncate() + Vec2::ONE) * 0.5;
            let v = s.camera.towards_eye(p);
            let depth = |uv| tex.sample_bilinear(uv).x;
            let r = match method {
                ParallaxMethod::MaxMip => parallax_maxmip(uv, v, &params, Some(&skip), depth),
                ParallaxMethod::Cone => parallax_cone(uv, v, &params, TEX as f32, |uv| {
                    cones.sample_bilinear(uv).truncate()
                }),
                _ => parallax_uv(uv, v, &params, depth),
            };
            let expect =
                (Vec2::splat(0.5) + 10.0 * (r.uv - uv)).clamp(Vec2::ZERO, Vec2::ONE) * 255.0;
            let px = image.get_pixel(x, y);
            let err = (px[0] as f32 - expect.x)
                .abs()
                .max((px[1] as f32 - expect.y).abs());
            err_sum += err as f64;
            let layers = relief_core::shading::parallax::layer_count(&params, v.z);
            let one_step =
                (v.truncate() / v.z * params.height_scale / layers).length() * 10.0 * 255.0;
            if err <= 3.0 {
                count += 1;
            } else {
                assert!(
                    err <= one_step + 3.0,
                    "{method:?}: pixel ({x}, {y}) off by {err}/255, more than one layer ({one_step:.1})"
                );
                outliers += 1;
            }
        }
    }
    assert!(
        total > (W * H / 3) as usize,
        "the quad must cover much of the view ({total} pixels)"
    );
    let within = count as f64 / total as f64;
    let mean = err_sum / total as f64;
    assert!(
        within >= 0.98,
        "{method:?}: only {:.2}% of pixels within 3/255 ({outliers} outliers)",
        within * 100.0
    );
    assert!(mean < 0.6, "{method:?}: mean error {mean:.3}/255");
    eprintln!(
        "{method:?}: {:.2}% within 3/255, mean {mean:.3}/255",
        within * 100.0
    );
}

#[test]
fn offset_matches_cpu() {
    compare(ParallaxMethod::Offset);
}

#[test]
fn offset_limited_matches_cpu() {
    compare(ParallaxMethod::OffsetLimited);
}

#[test]
fn steep_matches_cpu() {
    compare(ParallaxMethod::Steep);
}

#[test]
fn occlusion_matches_cpu() {
    compare(ParallaxMethod::Occlusion);
}

#[test]
fn relief_matches_cpu() {
    compare(ParallaxMethod::Relief);
}

#[test]
fn maxmip_matches_cpu() {
    compare(ParallaxMethod::MaxMip);
}

#[test]
fn cone_matches_cpu() {
    compare(ParallaxMethod::Cone);
}

/// With `clamp`, fragments whose displaced UV leaves [0,1]² show the (blue) background along the
/// quad's edges; with `repeat` they keep the surface.
#[test]
fn edge_clamp_discards_and_repeat_keeps() {
    let (_ctx, mut renderer) = common::gpu();
    let mut count_background = |edge| {
        let mut s = scene(ParallaxMethod::Occlusion, Vec3::new(1.2, 0.0, 1.2), edge);
        s.objects[0].mesh = Arc::new(primitives::quad(2.0, 2.0));
        let img = render_to_image(&mut renderer, &s, W, H).unwrap();
        // Only pixels whose undisplaced point lies on the quad count.
        (0..H)
            .flat_map(|y| (0..W).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                hit(&s, x, y).is_some() && *img.get_pixel(x, y) == image::Rgba([0, 0, 255, 255])
            })
            .count()
    };
    let clamped = count_background(EdgeMode::Clamp);
    let repeated = count_background(EdgeMode::Repeat);
    assert!(
        clamped > 20,
        "clamp must discard displaced fragments near the edge (got {clamped})"
    );
    assert_eq!(repeated, 0, "repeat must keep every fragment");
}

/// Grazing views (V.z → 0) give no NaN, black or background speckle inside the quad for any
/// method: every pixel on the quad is lit at least at the ambient level.
#[test]
fn grazing_views_have_no_black_speckle() {
    let (_ctx, mut renderer) = common::gpu();
    for method in ParallaxMethod::ALL
        .into_iter()
        .filter(|m| *m != ParallaxMethod::None)
    {
        let mut s = scene(method, Vec3::new(0.0, -3.0, 0.08), EdgeMode::Repeat);
        s.settings.output = OutputEncoding::Linear;
        let img = render_to_image(&mut renderer, &s, W, H).unwrap();
        let ambient_floor = (0.05 * 0.8 * 255.0 * 0.9) as u8;
        let mut bad = 0;
        for y in 0..H {
            for x in 0..W {
                if hit(&s, x, y).is_none() {
                    continue;
                }
                let p = img.get_pixel(x, y);
                if p[0] < ambient_floor || *p == image::Rgba([0, 0, 255, 255]) {
                    bad += 1;
                }
            }
        }
        assert_eq!(
            bad, 0,
            "{method:?}: {bad} black or missing pixels at a grazing view"
        );
    }
}

/// The depths of `depth` (an RGBA8 texture's red) in alpha, `rgb` in the other channels.
fn in_alpha(depth: &Texture, rgb: [u8; 3]) -> Arc<Texture> {
    let relief_core::texture::Texels::Rgba8(bytes) = &depth.texels else {
        unreachable!("built as RGBA8")
    };
    let [r, g, b] = rgb;
    let packed = bytes
        .chunks_exact(4)
        .flat_map(|p| [r, g, b, p[0]])
        .collect();
    Arc::new(Texture::from_rgba8("packed", TEX, TEX, packed, ColorSpace::Linear).unwrap())
}

/// The `parallax-offset` view of the quad under `method` with its heights from `channel` of
/// `texture`.
fn offsets(
    renderer: &mut relief_render::Renderer,
    method: ParallaxMethod,
    camera: Vec3,
    texture: Arc<Texture>,
    channel: relief_core::material::Channel,
) -> image::RgbaImage {
    let mut s = scene(method, camera, EdgeMode::Repeat);
    let h = s.objects[0].material.height_map.as_mut().unwrap();
    h.texture = texture;
    h.channel = channel;
    s.settings.debug = DebugView::ParallaxOffset;
    render_to_image(renderer, &s, W, H).unwrap()
}

/// Height packed in a normal map's alpha (channel A) displaces exactly as the same heights in
/// the red channel of their own map: the uploader moves the chosen channel into the one-channel
/// texture the march reads. The red channel of the packed texture holds other values, so
/// reading the wrong channel shows.
#[test]
fn height_in_alpha_displaces_like_height_in_red() {
    use relief_core::material::Channel;
    let (_ctx, mut renderer) = common::gpu();
    let red = depth_texture();
    // Alpha takes the depths; red, green, blue a flat-ish normal unrelated to them.
    let packed = in_alpha(&red, [128, 128, 255]);
    let render = |renderer: &mut relief_render::Renderer, texture, channel| {
        let camera = Vec3::new(1.0, 0.4, 1.4);
        offsets(
            renderer,
            ParallaxMethod::Occlusion,
            camera,
            texture,
            channel,
        )
    };
    let from_red = render(&mut renderer, red, Channel::R);
    let from_alpha = render(&mut renderer, packed.clone(), Channel::A);
    let from_wrong = render(&mut renderer, packed, Channel::R);
    assert!(from_red == from_alpha, "alpha heights displace differently");
    assert!(
        from_red != from_wrong,
        "the packed texture's red channel must displace differently (else the test is blind)"
    );
}

// The accelerated marches' own tests: their steps, and their maps' formats.
mod accelerated;
mod self_shadow;
