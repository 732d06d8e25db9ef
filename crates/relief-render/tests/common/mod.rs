//! Shared by the GPU integration tests: a device on the backend CI asks for, and image
//! comparison against committed reference images.
#![allow(dead_code)]

use std::path::PathBuf;

use image::RgbaImage;
use relief_render::{GpuContext, Renderer};

/// A renderer on the backend named by `WGPU_BACKEND` (CI runs every test on vulkan and on gl).
pub fn gpu() -> (GpuContext, Renderer) {
    let ctx = GpuContext::headless(None).unwrap_or_else(|e| panic!("{e}"));
    let renderer = Renderer::for_context(&ctx);
    (ctx, renderer)
}

pub fn backend_name(ctx: &GpuContext) -> String {
    format!("{:?}", ctx.backend()).to_lowercase()
}

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Where failing tests leave their `-actual` and `-diff` images.
pub fn output_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"));
    let dir = target.join("test-output");
    std::fs::create_dir_all(&dir).expect("create target/test-output");
    dir
}

/// Mean FLIP error between two images (0 = identical, 1 = maximal), and the error map in
/// magma colours: the library's `relief diff`, so tests and users judge alike.
pub fn flip(reference: &RgbaImage, test: &RgbaImage) -> (f32, RgbaImage) {
    let d = relief_core::image_diff::diff(reference, test).expect("images of one size");
    (d.mean_flip, d.heat_map())
}

/// Compares `image` with `tests/reference/NAME.png` by mean FLIP. `RELIEF_UPDATE_REFERENCES=1`
/// rewrites the reference instead; nothing else ever does.
pub fn assert_matches_reference(name: &str, image: &RgbaImage, max_mean_flip: f32) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(format!("{name}.png"));
    if std::env::var("RELIEF_UPDATE_REFERENCES").is_ok_and(|v| v == "1") {
        image.save(&path).expect("write reference");
        eprintln!("updated reference {}", path.display());
        return;
    }
    let reference = image::open(&path)
        .unwrap_or_else(|e| panic!("reference {} missing or unreadable ({e}); create it with RELIEF_UPDATE_REFERENCES=1", path.display()))
        .into_rgba8();
    let out = output_dir();
    let actual_path = out.join(format!("{name}-actual.png"));
    assert_eq!(
        reference.dimensions(),
        image.dimensions(),
        "{name}: size differs from the reference"
    );
    let (mean, diff) = flip(&reference, image);
    if mean > max_mean_flip {
        image.save(&actual_path).expect("write actual");
        diff.save(out.join(format!("{name}-diff.png")))
            .expect("write diff");
        panic!(
            "{name}: mean FLIP {mean:.4} exceeds {max_mean_flip}; see {} and its -diff",
            actual_path.display()
        );
    }
}

/// A matte white material with no ambient term: what a shadow test's receivers reflect is the
/// light that reaches them, nothing else.
pub fn matte_white() -> relief_core::Material {
    relief_core::Material {
        albedo: glam::Vec3::ONE,
        ambient: 0.0,
        specular_strength: 0.0,
        ..relief_core::Material::default()
    }
}

/// The shadow tests' stage: a camera looking straight down −Z (orthographic, `2·half` high)
/// at a floor quad `2·half` wide lying in z = 0 with material `floor`.
pub fn floor_from_above(half: f32, floor: relief_core::Material) -> relief_core::Scene {
    use relief_core::{Camera, Object, Projection, Scene, primitives};
    let mut scene = Scene::new(Camera::look_at(
        glam::Vec3::new(0.0, 0.0, 5.0),
        glam::Vec3::ZERO,
        Projection::Orthographic {
            height: 2.0 * half,
            near: 0.1,
            far: 10.0,
        },
    ));
    scene.objects.push(Object::new(
        "floor",
        primitives::quad(2.0 * half, 2.0 * half),
        glam::Mat4::IDENTITY,
        floor,
    ));
    scene
}

/// The GPU-vs-CPU tests' stage: `mesh` (a 2×2 quad in z = 0) with `material` filling an
/// orthographic view `size` pixels a side exactly, one sRGB-encoded sample per pixel, so
/// every pixel centre's point and UV are known in closed form ([`quad_pixel`]).
pub fn quad_filling_view(
    mesh: relief_core::Mesh,
    material: relief_core::Material,
    size: u32,
) -> relief_core::Scene {
    use relief_core::{Camera, Object, OutputEncoding, Projection, Scene};
    let mut scene = Scene::new(Camera::look_at(
        glam::Vec3::new(0.0, 0.0, 4.0),
        glam::Vec3::ZERO,
        Projection::Orthographic {
            height: 2.0,
            near: 0.1,
            far: 10.0,
        },
    ));
    scene
        .objects
        .push(Object::new("quad", mesh, glam::Mat4::IDENTITY, material));
    scene.settings.msaa = 1;
    scene.settings.output = OutputEncoding::Srgb;
    scene.settings.size = glam::UVec2::splat(size);
    scene
}

/// The point of [`quad_filling_view`]'s quad under pixel `(x, y)`'s centre (z = 0), and its UV.
pub fn quad_pixel(x: u32, y: u32, size: u32) -> (glam::Vec3, glam::Vec2) {
    let ndc = glam::Vec2::new(
        (x as f32 + 0.5) / size as f32 * 2.0 - 1.0,
        1.0 - (y as f32 + 0.5) / size as f32 * 2.0,
    );
    (ndc.extend(0.0), ndc * 0.5 + 0.5)
}

/// The largest difference of any colour channel between `image` and `expect` of each pixel,
/// with the pixel where it is.
pub fn worst_channel(image: &RgbaImage, expect: impl Fn(u32, u32) -> [u8; 4]) -> (i32, u32, u32) {
    let mut worst = (0, 0, 0);
    for (x, y, px) in image.enumerate_pixels() {
        let want = expect(x, y);
        let err = (0..3)
            .map(|i| (px[i] as i32 - want[i] as i32).abs())
            .max()
            .unwrap();
        if err > worst.0 {
            worst = (err, x, y);
        }
    }
    worst
}

/// The stored pixel the CPU reference gives [`quad_filling_view`]'s quad at `position`, where
/// its material `m` has the albedo `factor` (the mapped factor times whatever the fragment
/// multiplies in: texel, vertex colour), lit by `scene`'s lights.
pub fn expected_quad_pixel(
    scene: &relief_core::Scene,
    position: glam::Vec3,
    factor: glam::Vec3,
) -> [u8; 4] {
    use relief_core::shading::{Surface, shade_surface, to_rgba8};
    let m = &scene.objects[0].material;
    let p = m.blinn_phong();
    let albedo = p.albedo * factor;
    let s = Surface {
        position,
        normal: glam::Vec3::Z,
        albedo,
        ambient: m.ambient,
        specular: p.specular_at(albedo),
        shininess: p.shininess,
        model: m.lighting,
    };
    let c = shade_surface(&s, &scene.lights, scene.camera.eye());
    to_rgba8(glam::Vec4::from((c, 1.0)), true)
}
