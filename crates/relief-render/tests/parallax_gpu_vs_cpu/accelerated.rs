//! The accelerated marches beyond matching their twins pixel by pixel: the steps they take on
//! the GPU (through the `parallax-layers` view) against their twins' and occlusion's, and the
//! formats their maps go up in.

use super::*;

/// The `parallax-layers` colour (`steps / max_layers` through the shader's jet map) back to
/// a step count: the nearest of the map's colours.
fn decode_steps(p: &image::Rgba<u8>, max_layers: f32) -> f32 {
    let jet =
        |t: f32| [3.0, 2.0, 1.0].map(|c: f32| (1.5 - (4.0 * t - c).abs()).clamp(0.0, 1.0) * 255.0);
    let t = (0..=1024)
        .map(|k| k as f32 / 1024.0)
        .min_by(|a, b| {
            let d = |t: f32| {
                let c = jet(t);
                (0..3).map(|i| (c[i] - p[i] as f32).powi(2)).sum::<f32>()
            };
            d(*a).total_cmp(&d(*b))
        })
        .unwrap();
    t * max_layers
}

/// Steps per pixel of an accelerated march on the GPU (read back through the
/// `parallax-layers` view) and of its twin, with occlusion's beside them.
struct Steps {
    pixels: usize,
    gpu: f32,
    twin: f32,
    occlusion: f32,
    /// Pixels where the twin took no step (one fetch).
    single: usize,
    /// Pixels where the GPU and the twin differ by a step or more.
    apart: usize,
}

fn steps(
    method: ParallaxMethod,
    camera: Vec3,
    twin: impl Fn(Vec2, Vec3, &ParallaxParams) -> f32,
) -> Steps {
    let (_ctx, mut renderer) = common::gpu();
    let mut s = scene(method, camera, EdgeMode::Repeat);
    s.settings.debug = DebugView::ParallaxLayers;
    let image = render_to_image(&mut renderer, &s, W, H).unwrap();
    let tex = height_texture(&s);
    let params = ParallaxParams::of(&s.objects[0].material);
    let pom_params = ParallaxParams {
        method: ParallaxMethod::Occlusion,
        ..params
    };
    let mut r = Steps {
        pixels: 0,
        gpu: 0.0,
        twin: 0.0,
        occlusion: 0.0,
        single: 0,
        apart: 0,
    };
    for y in 0..H {
        for x in 0..W {
            let Some(p) = hit(&s, x, y) else { continue };
            let uv = (p.truncate() + Vec2::ONE) * 0.5;
            let v = s.camera.towards_eye(p);
            let ours = twin(uv, v, &params);
            let g = decode_steps(image.get_pixel(x, y), params.max_layers);
            r.pixels += 1;
            r.gpu += g;
            r.twin += ours;
            r.single += usize::from(ours == 0.0);
            r.apart += usize::from((g - ours).abs() > 0.5);
            r.occlusion += parallax_uv(uv, v, &pom_params, |uv| tex.sample_bilinear(uv).x).steps;
        }
    }
    let n = r.pixels as f32;
    (r.gpu, r.twin, r.occlusion) = (r.gpu / n, r.twin / n, r.occlusion / n);
    eprintln!(
        "{method:?} steps per pixel: GPU {:.2}, twin {:.2}, occlusion {:.2}; one fetch on {} of {}; {} apart",
        r.gpu, r.twin, r.occlusion, r.single, r.pixels, r.apart
    );
    r
}

/// On the GPU the accelerated march takes the steps its twin takes, and the twin takes fewer
/// than occlusion: the bounds are really read.
#[test]
fn maxmip_takes_its_twins_steps_fewer_than_occlusion() {
    let tex = depth_texture();
    let bounds = HeightBounds::build(&tex, 0);
    let skip = Skip {
        bounds: &bounds,
        height_is_depth: true,
        lod: 0.0,
    };
    let r = steps(
        ParallaxMethod::MaxMip,
        Vec3::new(0.9, 0.5, 1.6),
        |uv, v, params| {
            parallax_maxmip(uv, v, params, Some(&skip), |uv| tex.sample_bilinear(uv).x).steps
        },
    );
    // The GPU's mip level comes from its derivatives, the twin's is 0: where the quad is far,
    // the GPU may read a coarser bound and skip a little less (measured 4.42 against 4.25).
    assert!(
        (r.gpu - r.twin).abs() < 0.05 * r.twin + 0.1,
        "the GPU takes {:.2} steps a pixel, its twin {:.2}",
        r.gpu,
        r.twin
    );
    assert!(
        r.twin < 0.8 * r.occlusion && r.gpu < 0.8 * r.occlusion,
        "{:.2} (GPU) and {:.2} steps a pixel against occlusion's {:.2}: nothing was skipped",
        r.gpu,
        r.twin,
        r.occlusion
    );
}

/// The cone march takes its twin's steps on the GPU, one fetch does on part of the quad, and
/// it takes fewer steps than occlusion.
#[test]
fn cone_takes_its_twins_steps_fewer_than_occlusion() {
    let tex = depth_texture();
    let cones = ConeMap::build(&tex, 0, true).texture(0, "cones", &tex);
    let r = steps(
        ParallaxMethod::Cone,
        Vec3::new(0.3, 0.2, 2.0),
        |uv, v, params| {
            parallax_cone(uv, v, params, TEX as f32, |uv| {
                cones.sample_bilinear(uv).truncate()
            })
            .steps
        },
    );
    // 8-bit filtering may tip a pixel over a decision the twin takes the other way.
    assert!(
        (r.gpu - r.twin).abs() < 0.05 * r.twin + 0.1 && r.apart * 50 < r.pixels,
        "the GPU takes {:.2} steps a pixel, its twin {:.2} ({} of {} pixels apart)",
        r.gpu,
        r.twin,
        r.apart,
        r.pixels
    );
    // Measured: a tenth of this steep field, 0.36× occlusion's steps.
    assert!(
        r.single * 20 > r.pixels,
        "one fetch on only {} of {} pixels",
        r.single,
        r.pixels
    );
    assert!(
        r.twin < 0.8 * r.occlusion,
        "{:.2} steps a pixel against occlusion's {:.2}",
        r.twin,
        r.occlusion
    );
}

/// A 16-bit height map's cone map goes up as 16-bit floats (8-bit maps as RGBA8): the same
/// depths at 16 bits displace as at 8 within the parallax-offset view's rounding. And a height
/// packed in alpha gets the cone map of alpha, not of red.
#[test]
fn a_sixteen_bit_cone_map_displaces_as_the_eight_bit_one() {
    use relief_core::material::Channel;
    let (_ctx, mut renderer) = common::gpu();
    let eight = depth_texture();
    let relief_core::texture::Texels::Rgba8(bytes) = &eight.texels else {
        unreachable!("built as RGBA8")
    };
    let wide: Vec<u16> = bytes.iter().map(|&b| b as u16 * 257).collect();
    let sixteen =
        Arc::new(Texture::from_rgba16("16-bit depth", TEX, TEX, wide, ColorSpace::Linear).unwrap());
    // The depths in alpha, a constant in red: reading the wrong channel shows.
    let packed = in_alpha(&eight, [40, 0, 0]);
    let render = |renderer: &mut relief_render::Renderer, texture, channel| {
        offsets(
            renderer,
            ParallaxMethod::Cone,
            Vec3::new(0.9, 0.5, 1.6),
            texture,
            channel,
        )
    };
    let a = render(&mut renderer, eight, Channel::R);
    let b = render(&mut renderer, sixteen, Channel::R);
    let c = render(&mut renderer, packed, Channel::A);
    let worst = |x: &image::RgbaImage, y: &image::RgbaImage| {
        x.pixels()
            .zip(y.pixels())
            .map(|(p, q)| (0..3).map(|i| p[i].abs_diff(q[i])).max().unwrap())
            .max()
            .unwrap()
    };
    let close = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).all(|i| p[i].abs_diff(q[i]) <= 3))
        .count();
    assert!(
        close as f64 >= 0.98 * a.pixels().len() as f64,
        "16-bit cones displace differently: {close} of {} pixels within 3/255 (worst {})",
        a.pixels().len(),
        worst(&a, &b)
    );
    assert_eq!(
        worst(&a, &c),
        0,
        "the cone map of a packed channel is not the height's"
    );
}
