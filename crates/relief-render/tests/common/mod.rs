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
