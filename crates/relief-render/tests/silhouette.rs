//! Curved silhouettes on the GPU against the CPU twins.
//!
//! A parallax-occlusion sphere is seen in perspective. The test rasterises the same mesh on
//! the CPU (pixel centres, perspective-correct barycentrics), interpolates what the vertex
//! stage hands the fragment (position, normal, UV-transformed tangent, UV, the mesh's
//! per-vertex curvature), takes the texture density from the pixel's quad neighbour as the
//! shader's `dpdx` does, and runs `relief_core::shading::silhouette::parallax_curved`. The GPU
//! reports the displaced UV through the `parallax-offset` debug view (`0.5 + 10·Δuv`), and a
//! discarded fragment leaves the clear colour (blue 255, where a shaded one has 128).
//!
//! Tolerances: a pixel the CPU says is discarded and the GPU keeps (or the other way round) is
//! allowed only within BOUNDARY_PX pixels of the CPU's own boundary between the two; where both
//! keep it, the offset is within 3/255 for at least 97% of pixels (the existing parallax
//! test's tolerance: layered marches may stop a layer apart where the ray grazes one).

mod common;

use std::sync::Arc;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use image::RgbaImage;
use relief_core::curvature::vertex_curvature;
use relief_core::material::{HeightKind, HeightMap, Parallax, ParallaxMethod, Silhouette};
use relief_core::shading::parallax::ParallaxParams;
use relief_core::shading::silhouette::{CurvedResult, parallax_curved, silhouette_bend};
use relief_core::shading::uv_tangent;
use relief_core::tangents::{bitangent, orthonormalize};
use relief_core::texture::{ColorSpace, Texture};
use relief_core::{
    Camera, DebugView, Light, Material, Mesh, Object, OutputEncoding, Projection, Scene, primitives,
};
use relief_render::render_to_image;

const W: u32 = 256;
const H: u32 = 192;
const TEX: u32 = 64;
/// Height scale in UV units; with the texture repeated 4 × 2 times one UV unit is π/2 world
/// units at the equator, so the relief is 0.126 deep on the unit sphere.
const SCALE: f32 = 0.08;
/// How far (in pixels) from the CPU's boundary between kept and discarded pixels the GPU may
/// disagree with it: the march's last layer before the ray leaves the shell is decided by
/// 8-bit bilinear weights and a derivative per 2 × 2 quad.
const BOUNDARY_PX: i32 = 2;

fn depth_texture(f: impl Fn(Vec2) -> f32) -> Arc<Texture> {
    let mut bytes = Vec::with_capacity((TEX * TEX * 4) as usize);
    for y in 0..TEX {
        for x in 0..TEX {
            let uv = Vec2::new((x as f32 + 0.5) / TEX as f32, (y as f32 + 0.5) / TEX as f32);
            let q = (f(uv).clamp(0.0, 1.0) * 255.0).round() as u8;
            bytes.extend([q, q, q, 255]);
        }
    }
    Arc::new(Texture::from_rgba8("depth", TEX, TEX, bytes, ColorSpace::Linear).unwrap())
}

/// Low frequency, so the mip levels the GPU reads near the outline hold nearly the texels the
/// CPU's base level does.
fn smooth_depth() -> Arc<Texture> {
    use std::f32::consts::TAU;
    depth_texture(|uv| 0.5 + 0.4 * (TAU * uv.x).sin() * (TAU * uv.y).cos())
}

fn scene(mesh: Mesh, camera: Vec3, tex: Arc<Texture>, silhouette: Silhouette) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        camera,
        Vec3::ZERO,
        Projection::Perspective {
            fov_y: 40f32.to_radians(),
            near: 0.1,
            far: 20.0,
        },
    ));
    let material = Material {
        height_map: Some(HeightMap {
            texture: tex,
            kind: HeightKind::Depth,
            channel: Default::default(),
            scale: SCALE,
            bias: 0.0,
        }),
        uv_transform: Mat3::from_scale(Vec2::new(4.0, 2.0)),
        parallax: Parallax {
            method: ParallaxMethod::Occlusion,
            min_layers: 8.0,
            max_layers: 32.0,
            // Depth offset on in both, so only the silhouette differs between them.
            depth_offset: true,
            silhouette,
            ..Parallax::default()
        },
        ..Material::default()
    };
    scene
        .objects
        .push(Object::new("sphere", mesh, Mat4::IDENTITY, material));
    scene.lights = vec![Light::point(Vec3::new(0.0, 1.0, 3.0), Vec3::ONE)];
    scene.settings.msaa = 1;
    scene.settings.anisotropy = 1;
    scene.settings.output = OutputEncoding::Linear;
    scene.settings.clear_color = Vec4::new(0.0, 0.0, 1.0, 1.0);
    scene
}

/// What the fragment stage receives at one pixel, from the CPU's rasteriser.
struct Frag {
    world: Vec3,
    normal: Vec3,
    tangent: Vec4,
    uv: Vec2,
    curvature: Vec2,
    /// World length of one UV unit, as `length(dpdx(world)) / length(dpdx(uv))`.
    world_per_uv: f32,
}

/// Rasterises the scene's one object at pixel centres: front faces, nearest wins.
fn rasterise(scene: &Scene) -> Vec<Option<Frag>> {
    let o = &scene.objects[0];
    let mesh = &o.mesh;
    let vp = scene.camera.view_projection(W as f32 / H as f32);
    let a = o.material.uv_transform;
    let k = vertex_curvature(mesh);
    let tangents = mesh.tangents.as_ref().unwrap();
    let mut depth = vec![f32::INFINITY; (W * H) as usize];
    let mut out: Vec<Option<Frag>> = (0..W * H).map(|_| None).collect();
    let ndc_of = |x: f32, y: f32| Vec2::new(x / W as f32 * 2.0 - 1.0, 1.0 - y / H as f32 * 2.0);
    for tri in mesh.triangles() {
        let clip = tri.map(|i| vp * mesh.positions[i].extend(1.0));
        if clip.iter().any(|c| c.w <= 0.0) {
            continue;
        }
        let ndc = clip.map(|c| c.truncate() / c.w);
        let p = ndc.map(|n| n.truncate());
        let area = (p[1] - p[0]).perp_dot(p[2] - p[0]);
        if area <= 0.0 {
            continue;
        }
        // Perspective-correct barycentrics at an NDC point, extrapolated outside the triangle.
        let bary = |q: Vec2| {
            let b = Vec3::new(
                (p[2] - p[1]).perp_dot(q - p[1]),
                (p[0] - p[2]).perp_dot(q - p[2]),
                (p[1] - p[0]).perp_dot(q - p[0]),
            ) / area;
            let pc = b / Vec3::new(clip[0].w, clip[1].w, clip[2].w);
            (b, pc / (pc.x + pc.y + pc.z))
        };
        let lerp3 = |b: Vec3, f: &dyn Fn(usize) -> Vec3| {
            f(tri[0]) * b.x + f(tri[1]) * b.y + f(tri[2]) * b.z
        };
        let uv_of = |i: usize| (a * mesh.uvs[i].extend(1.0)).truncate();
        let world_uv = |b: Vec3| {
            let uv = uv_of(tri[0]) * b.x + uv_of(tri[1]) * b.y + uv_of(tri[2]) * b.z;
            (lerp3(b, &|i| mesh.positions[i]), uv)
        };
        let lo = p.iter().fold(Vec2::splat(f32::MAX), |m, q| m.min(*q));
        let hi = p.iter().fold(Vec2::splat(f32::MIN), |m, q| m.max(*q));
        let x0 = (((lo.x + 1.0) * 0.5 * W as f32).floor().max(0.0)) as u32;
        let x1 = (((hi.x + 1.0) * 0.5 * W as f32).ceil() as u32).min(W);
        let y0 = (((1.0 - hi.y) * 0.5 * H as f32).floor().max(0.0)) as u32;
        let y1 = (((1.0 - lo.y) * 0.5 * H as f32).ceil() as u32).min(H);
        for y in y0..y1 {
            for x in x0..x1 {
                let (b, pc) = bary(ndc_of(x as f32 + 0.5, y as f32 + 0.5));
                if b.min_element() < 0.0 {
                    continue;
                }
                let z = b.x * ndc[0].z + b.y * ndc[1].z + b.z * ndc[2].z;
                let at = (y * W + x) as usize;
                if z >= depth[at] {
                    continue;
                }
                depth[at] = z;
                // The quad's horizontal pair, as dpdx differences them.
                let xe = (x & !1) as f32 + 0.5;
                let (pa, ua) = world_uv(bary(ndc_of(xe, y as f32 + 0.5)).1);
                let (pb, ub) = world_uv(bary(ndc_of(xe + 1.0, y as f32 + 0.5)).1);
                let (world, uv) = world_uv(pc);
                let t_of = |i: usize| uv_tangent(mesh.normals[i], tangents[i], a);
                let tangent = t_of(tri[0]) * pc.x + t_of(tri[1]) * pc.y + t_of(tri[2]) * pc.z;
                let kk = k[tri[0]] * pc.x + k[tri[1]] * pc.y + k[tri[2]] * pc.z;
                out[at] = Some(Frag {
                    world,
                    normal: lerp3(pc, &|i| mesh.normals[i]),
                    tangent,
                    uv,
                    curvature: kk,
                    world_per_uv: (pb - pa).length() / (ub - ua).length().max(1e-8),
                });
            }
        }
    }
    out
}

/// The CPU's curved march at every covered pixel, with the undisplaced UV.
fn predict(scene: &Scene) -> Vec<Option<(Vec2, CurvedResult)>> {
    let m = &scene.objects[0].material;
    let tex = m.height_map.as_ref().unwrap().texture.clone();
    let params = ParallaxParams::of(m);
    rasterise(scene)
        .into_iter()
        .map(|f| {
            let f = f?;
            let n = f.normal.normalize();
            let t = orthonormalize(f.tangent.truncate().normalize(), n);
            let b = bitangent(n, t.extend(f.tangent.w.signum()));
            let view = scene.camera.towards_eye(f.world);
            let v = Vec3::new(view.dot(t), view.dot(b), view.dot(n));
            let bend = silhouette_bend(f.curvature, f.world_per_uv, params.height_scale);
            let r = parallax_curved(f.uv, v, &params, bend, |uv| tex.sample_bilinear(uv).x);
            Some((f.uv, r))
        })
        .collect()
}

fn kept(image: &RgbaImage, x: u32, y: u32) -> bool {
    image.get_pixel(x, y)[2] < 200
}

/// Whether some pixel within `r` of (x, y) has the other state in `states`.
fn near_boundary(states: &[Option<bool>], x: u32, y: u32, r: i32) -> bool {
    let me = states[(y * W + x) as usize];
    (-r..=r).any(|dy| {
        (-r..=r).any(|dx| {
            let (nx, ny) = (x as i32 + dx, y as i32 + dy);
            (0..W as i32).contains(&nx)
                && (0..H as i32).contains(&ny)
                && states[(ny as u32 * W + nx as u32) as usize] != me
        })
    })
}

fn render(scene: &Scene, debug: DebugView) -> RgbaImage {
    let (_ctx, mut renderer) = common::gpu();
    let mut s = scene.clone();
    s.settings.debug = debug;
    render_to_image(&mut renderer, &s, W, H).unwrap()
}

#[test]
fn curved_march_matches_cpu_and_discards_where_it_does() {
    let camera = Vec3::new(0.0, 0.6, 3.0);
    let s = scene(
        primitives::uv_sphere(1.0, 64, 32),
        camera,
        smooth_depth(),
        Silhouette::Curved,
    );
    let image = render(&s, DebugView::ParallaxOffset);
    let cpu = predict(&s);
    // Some(true): the CPU keeps the pixel; Some(false): it discards it; None: not covered.
    let states: Vec<Option<bool>> = cpu.iter().map(|r| r.map(|(_, r)| !r.exits)).collect();
    let (mut both, mut within, mut discarded, mut disagree, mut err_sum) = (0, 0, 0, 0, 0.0f64);
    for y in 0..H {
        for x in 0..W {
            let Some((uv, r)) = cpu[(y * W + x) as usize] else {
                continue;
            };
            let gpu_keeps = kept(&image, x, y);
            if r.exits {
                discarded += 1;
            }
            if gpu_keeps == r.exits {
                disagree += 1;
                assert!(
                    near_boundary(&states, x, y, BOUNDARY_PX),
                    "pixel ({x}, {y}): CPU {}, GPU {}, away from the boundary",
                    if r.exits { "discards" } else { "keeps" },
                    if gpu_keeps { "keeps" } else { "discards" },
                );
                continue;
            }
            if r.exits {
                continue;
            }
            let expect =
                (Vec2::splat(0.5) + 10.0 * (r.uv - uv)).clamp(Vec2::ZERO, Vec2::ONE) * 255.0;
            let px = image.get_pixel(x, y);
            let err = (px[0] as f32 - expect.x)
                .abs()
                .max((px[1] as f32 - expect.y).abs());
            both += 1;
            err_sum += err as f64;
            if err <= 3.0 {
                within += 1;
            }
        }
    }
    let share = within as f64 / both as f64;
    eprintln!(
        "{both} kept by both, {:.2}% within 3/255 (mean {:.3}/255); {discarded} discarded by \
         the CPU, {disagree} disagreements near the boundary",
        100.0 * share,
        err_sum / both as f64
    );
    assert!(
        discarded > 200,
        "the outline must lose pixels ({discarded})"
    );
    assert!(share >= 0.97, "only {:.2}% within 3/255", 100.0 * share);
}

fn covered(image: &RgbaImage) -> usize {
    image.pixels().filter(|p| p[2] < 200).count()
}

/// A relief at a constant depth `d` is the sphere shrunk by `d · SCALE · W` world units: the
/// curved silhouette loses a band that wide around the outline, as the CPU predicts, and a
/// flat one keeps the mesh's outline.
#[test]
fn the_outline_shrinks_by_the_relief_depth() {
    let d = 0.75;
    let camera = Vec3::new(0.0, 0.0, 3.2);
    let tex = depth_texture(|_| d);
    let mesh = primitives::uv_sphere(1.0, 96, 48);
    let flat = scene(mesh.clone(), camera, tex.clone(), Silhouette::Flat);
    let curved = scene(mesh, camera, tex, Silhouette::Curved);
    let (off, on) = (
        render(&flat, DebugView::ParallaxOffset),
        render(&curved, DebugView::ParallaxOffset),
    );
    let cpu = predict(&curved);
    let cpu_mesh = cpu.iter().filter(|r| r.is_some()).count();
    let cpu_on = cpu
        .iter()
        .filter(|r| r.is_some_and(|(_, r)| !r.exits))
        .count();
    let (gpu_off, gpu_on) = (covered(&off), covered(&on));
    // The band on the middle row, each side: the outline moves in by the relief's depth.
    let row = |img: &RgbaImage| (0..W).filter(|&x| kept(img, x, H / 2)).count() as f32;
    let band = (row(&off) - row(&on)) / 2.0;
    let px_per_world = H as f32 / (2.0 * camera.z * 20f32.to_radians().tan());
    let expected = d * SCALE * std::f32::consts::FRAC_PI_2 * px_per_world;
    eprintln!(
        "covered: flat {gpu_off} (CPU {cpu_mesh}), curved {gpu_on} (CPU {cpu_on}); band on the \
         middle row {band:.1} px, relief depth {expected:.1} px"
    );
    let perimeter = 2.0 * std::f32::consts::PI * (gpu_off as f32 / std::f32::consts::PI).sqrt();
    assert!(
        // Pixel centres on a shared edge go to one triangle by the GPU's fill rule.
        (gpu_off as f32 - cpu_mesh as f32).abs() <= 0.03 * perimeter,
        "the flat sphere covers {gpu_off} pixels, the CPU's mesh {cpu_mesh}"
    );
    assert!(
        (gpu_on as f32 - cpu_on as f32).abs() <= BOUNDARY_PX as f32 * 0.5 * perimeter,
        "curved coverage {gpu_on} against the CPU's {cpu_on}"
    );
    let lost = (gpu_off - gpu_on) as f32;
    assert!(
        lost > 0.5 * expected * perimeter && lost < 1.5 * expected * perimeter,
        "lost {lost} pixels, a band of {expected:.1} px around {perimeter:.0} would be {:.0}",
        expected * perimeter
    );
    assert!(
        (band - expected).abs() <= 0.3 * expected + 1.0,
        "band {band} px, expected {expected} px"
    );
}

/// A plane has no curvature: its curved silhouette renders what the flat one does, bit for
/// bit, lit and in the offset view.
#[test]
fn a_plane_is_unchanged_bit_for_bit() {
    let camera = Vec3::new(0.9, 0.5, 1.6);
    let quad = primitives::quad(2.0, 2.0);
    let mut flat = scene(quad.clone(), camera, smooth_depth(), Silhouette::Flat);
    let mut curved = scene(quad, camera, smooth_depth(), Silhouette::Curved);
    for s in [&mut flat, &mut curved] {
        s.objects[0].material.uv_transform = Mat3::IDENTITY;
    }
    for debug in [DebugView::None, DebugView::ParallaxOffset] {
        let (a, b) = (render(&flat, debug), render(&curved, debug));
        let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
        assert!(covered(&a) > (W * H / 4) as usize);
        assert_eq!(differing, 0, "{debug:?}: {differing} pixels differ");
    }
}
