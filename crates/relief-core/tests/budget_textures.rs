//! An image used in two colour spaces (albedo and normal map) becomes two textures, and the run's
//! budget is charged for both; alone in its own process so no other test charges meanwhile.

#[path = "load/builders.rs"]
mod builders;

use builders::{BufferMode, Gltf, Prim, png};
use relief_core::budget;
use relief_core::load::{LoadOptions, load_model};
use serde_json::json;

/// Writes a quad whose material uses one 64×64 image for the slots in `material`.
fn quad_gltf(
    dir: &std::path::Path,
    name: &str,
    material: impl Fn(usize) -> serde_json::Value,
) -> std::path::PathBuf {
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&png(64, 64, &[128u8; 64 * 64 * 4]));
    let tex = g.texture(img);
    let mat = g.material(material(tex));
    let prim = Prim {
        material: Some(mat),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    g.write_gltf(dir, name, BufferMode::DataUri)
}

/// The bytes loading [`quad_gltf`] charged to the budget.
fn charged(
    dir: &std::path::Path,
    name: &str,
    material: impl Fn(usize) -> serde_json::Value,
) -> u64 {
    let path = quad_gltf(dir, name, material);
    let before = budget::run().used();
    load_model(&path, &LoadOptions::default()).expect("loads");
    budget::run().used() - before
}

#[test]
fn a_second_texture_of_one_image_is_charged_and_can_be_refused() {
    let dir = tempfile::tempdir().unwrap();
    let albedo = |t| json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": t } } });
    let both = |t| {
        json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": t } },
                "normalTexture": { "index": t } })
    };
    let one = charged(dir.path(), "one", albedo);
    let two = charged(dir.path(), "two", both);
    // The second texture holds its RGBA texels and the renderer's copy with mips: at least
    // twice 64 × 64 × 4 bytes more than the image used once.
    assert!(
        two >= one + 2 * 64 * 64 * 4,
        "one slot charged {one} bytes, two slots {two}"
    );

    // A budget with room for the first texture but not the second refuses the load, naming it.
    let limit = budget::run().used() + one + (two - one) / 2;
    budget::run().set_limit(limit);
    let path = quad_gltf(dir.path(), "refused", both);
    let e = load_model(&path, &LoadOptions::default()).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("a second texture of it, as linear data, would need"),
        "{message}"
    );
}
