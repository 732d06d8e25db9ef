//! Morph targets at their default weights: the node's `weights`, else the mesh's, blend the
//! targets' displacements into the shape that is drawn.

use glam::Vec3;
use serde_json::json;

use crate::builders::{BufferMode, Gltf, Prim};
use crate::{load, load_err, tempdir};

/// A quad with one morph target lifting every corner by (0, 0, 1) and tilting its normals
/// towards +X, drawn by three nodes: the mesh's weight, a node's own, and a node's zero.
#[test]
fn default_weights_blend_the_targets_into_the_shape() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let lift = g.floats(&[0.0, 0.0, 1.0].repeat(4), "VEC3");
    let tilt = g.floats(&[1.0, 0.0, 0.0].repeat(4), "VEC3");
    let mut p = Prim::quad().write(&mut g);
    p["targets"] = json!([{ "POSITION": lift, "NORMAL": tilt }]);
    let m = g.mesh(vec![p]);
    g.json["meshes"][m]["weights"] = json!([0.5]);
    g.node(json!({ "mesh": m, "name": "mesh weights" }), true);
    g.node(
        json!({ "mesh": m, "name": "own weights", "weights": [1.0] }),
        true,
    );
    g.node(json!({ "mesh": m, "name": "rest", "weights": [0.0] }), true);
    let scene = load(&g.write_gltf(dir.path(), "morph", BufferMode::External));
    let by = |name: &str| {
        let o = scene
            .objects
            .iter()
            .find(|o| o.name.contains(name))
            .unwrap();
        (o.mesh.positions[0], o.mesh.normals[0])
    };
    let (p, n) = by("mesh weights");
    assert_eq!(p, Vec3::new(-0.5, -0.5, 0.5));
    assert!(
        n.abs_diff_eq(Vec3::new(0.5, 0.0, 1.0).normalize(), 1e-6),
        "{n}"
    );
    let (p, n) = by("own weights");
    assert_eq!(p, Vec3::new(-0.5, -0.5, 1.0));
    assert!(
        n.abs_diff_eq(Vec3::new(1.0, 0.0, 1.0).normalize(), 1e-6),
        "{n}"
    );
    assert_eq!(by("rest"), (Vec3::new(-0.5, -0.5, 0.0), Vec3::Z));
    assert!(
        scene.warnings.iter().all(|w| !w.contains("morph")),
        "{:?}",
        scene.warnings
    );
}

#[test]
fn a_target_of_the_wrong_length_is_refused() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let short = g.floats(&[0.0, 0.0, 1.0].repeat(3), "VEC3");
    let mut p = Prim::quad().write(&mut g);
    p["targets"] = json!([{ "POSITION": short }]);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m, "weights": [1.0] }), true);
    let e = load_err(&g.write_gltf(dir.path(), "short", BufferMode::External));
    let text = crate::chain(&e);
    assert!(
        text.contains("morph target 0: POSITION has 3 values for 4 vertices"),
        "{text}"
    );
}
