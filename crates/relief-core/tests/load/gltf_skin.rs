//! glTF skins: posed as the nodes stand, into world space, at load.

use glam::{Mat4, Quat, Vec3};
use serde_json::json;

use crate::builders::{Gltf, Prim, edit_glb_json};
use crate::{load, load_err, tempdir};

/// A u16 `VEC4` accessor (joint indices).
fn joints(g: &mut Gltf, data: &[[u16; 4]]) -> usize {
    let bytes: Vec<u8> = data
        .iter()
        .flatten()
        .flat_map(|j| j.to_le_bytes())
        .collect();
    let view = g.view(&bytes);
    g.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5123, "count": data.len(), "type": "VEC4" }),
    )
}

/// A float `MAT4` accessor (inverse bind matrices).
fn matrices(g: &mut Gltf, data: &[Mat4]) -> usize {
    let bytes: Vec<u8> = (data.iter())
        .flat_map(|m| m.to_cols_array())
        .flat_map(f32::to_le_bytes)
        .collect();
    let view = g.view(&bytes);
    g.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5126, "count": data.len(), "type": "MAT4" }),
    )
}

/// Two joints: node A at the origin, its child B at `b` turned by `turn`. The quad's corners
/// hang from them by `weights` (joint 0's, joint 1's); the skinned node is scaled by 10, which
/// glTF says to ignore. `inverse_binds` (joint 0's, joint 1's) default to the identity.
fn skinned_quad(
    dir: &std::path::Path,
    name: &str,
    b: Vec3,
    turn: Quat,
    weights: [[f32; 2]; 4],
    inverse_binds: Option<Vec<Mat4>>,
    joint_list: [u16; 2],
) -> std::path::PathBuf {
    let mut g = Gltf::new();
    let prim = Prim {
        tangents: Some(vec![[1.0, 0.0, 0.0, 1.0]; 4]),
        ..Prim::quad()
    };
    let mut p = prim.write(&mut g);
    let j = joints(&mut g, &[[joint_list[0], joint_list[1], 0, 0]; 4]);
    let w: Vec<f32> = (weights.iter())
        .flat_map(|w| [w[0], w[1], 0.0, 0.0])
        .collect();
    let w = g.floats(&w, "VEC4");
    p["attributes"]["JOINTS_0"] = json!(j);
    p["attributes"]["WEIGHTS_0"] = json!(w);
    let mesh = g.mesh(vec![p]);
    let joint_b = g.node(
        json!({ "translation": b.to_array(), "rotation": turn.to_array() }),
        false,
    );
    let joint_a = g.node(json!({ "children": [joint_b] }), true);
    let mut skin = json!({ "joints": [joint_a, joint_b] });
    if let Some(m) = inverse_binds {
        skin["inverseBindMatrices"] = json!(matrices(&mut g, &m));
    }
    g.json["skins"] = json!([skin]);
    g.node(
        json!({ "mesh": mesh, "skin": 0, "scale": [10.0, 10.0, 10.0] }),
        true,
    );
    g.write_glb(dir, name)
}

fn quad_corners() -> Vec<Vec3> {
    Prim::quad().positions.into_iter().map(Vec3::from).collect()
}

#[test]
fn vertices_follow_their_joints_blended_by_weight() {
    // Joint 1 stands at x = 3 and was bound at x = 1: it moves what hangs from it by +2.
    let binds = vec![
        Mat4::IDENTITY,
        Mat4::from_translation(Vec3::new(-1.0, 0.0, 0.0)),
    ];
    let weights = [[1.0, 0.0], [0.0, 1.0], [0.5, 0.5], [0.0, 2.0]];
    let dir = tempdir();
    let path = skinned_quad(
        dir.path(),
        "pose",
        Vec3::new(3.0, 0.0, 0.0),
        Quat::IDENTITY,
        weights,
        Some(binds),
        [0, 1],
    );
    let scene = load(&path);
    let all = scene.warnings.join("\n");
    assert!(!all.contains("skin"), "{all}");
    let o = &scene.objects[0];
    assert_eq!(
        o.transform,
        Mat4::IDENTITY,
        "the skinned node's scale is ignored"
    );
    let c = quad_corners();
    // Weights of 2 alone are normalised: the corner follows joint 1 wholly.
    let want = [
        c[0],
        c[1] + Vec3::X * 2.0,
        c[2] + Vec3::X,
        c[3] + Vec3::X * 2.0,
    ];
    for (got, want) in o.mesh.positions.iter().zip(want) {
        assert!(got.abs_diff_eq(want, 1e-6), "{got} against {want}");
    }
}

#[test]
fn normals_and_tangents_turn_with_the_joint() {
    let turn = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let dir = tempdir();
    let path = skinned_quad(
        dir.path(),
        "turn",
        Vec3::ZERO,
        turn,
        [[0.0, 1.0]; 4],
        None,
        [0, 1],
    );
    let o = &load(&path).objects[0];
    for n in &o.mesh.normals {
        assert!(n.abs_diff_eq(Vec3::X, 1e-6), "{n}");
    }
    for t in o.mesh.tangents.as_ref().expect("tangents") {
        assert!(t.truncate().abs_diff_eq(Vec3::NEG_Z, 1e-6), "{t}");
        assert_eq!(t.w.abs(), 1.0);
    }
}

#[test]
fn a_mirroring_joint_keeps_the_triangles_facing_their_normals() {
    let binds = vec![Mat4::IDENTITY, Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0))];
    let dir = tempdir();
    let path = skinned_quad(
        dir.path(),
        "mirror",
        Vec3::ZERO,
        Quat::IDENTITY,
        [[0.0, 1.0]; 4],
        Some(binds),
        [0, 1],
    );
    let o = &load(&path).objects[0];
    let m = &o.mesh;
    for t in m.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
        let face = (b - a).cross(c - a);
        let n = m.normals[t[0] as usize];
        assert!(face.dot(n) > 0.0, "triangle {t:?} faces {face}, normal {n}");
    }
}

#[test]
fn bad_skins_are_errors_naming_the_skin_or_vertex() {
    let dir = tempdir();
    let d = dir.path();
    let id = Quat::IDENTITY;
    let one = [[1.0, 0.0]; 4];
    let cases = [
        (
            skinned_quad(d, "range", Vec3::ZERO, id, one, None, [7, 0]),
            "JOINTS_0: vertex 0 names joint 7 of a skin with 2 joints",
        ),
        (
            skinned_quad(
                d,
                "few",
                Vec3::ZERO,
                id,
                one,
                Some(vec![Mat4::IDENTITY]),
                [0, 1],
            ),
            "skin 0: 1 inverse bind matrix for 2 joints",
        ),
        (
            skinned_quad(
                d,
                "inf",
                Vec3::ZERO,
                id,
                one,
                Some(vec![
                    Mat4::IDENTITY,
                    Mat4::from_scale(Vec3::splat(f32::INFINITY)),
                ]),
                [0, 1],
            ),
            "skin 0: joint 1 (node 0): its matrix is not finite",
        ),
        (
            skinned_quad(
                d,
                "negative",
                Vec3::ZERO,
                id,
                [[-1.0, 0.0]; 4],
                None,
                [0, 1],
            ),
            "WEIGHTS_0: vertex 0 has weight -1",
        ),
    ];
    // Joint indices as floats.
    let floats = skinned_quad(d, "float-joints", Vec3::ZERO, id, one, None, [0, 1]);
    edit_glb_json(&floats, |doc| {
        let joints = doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"].clone();
        doc["accessors"][joints.as_u64().unwrap() as usize]["componentType"] = json!(5126);
    });
    let cases = cases.into_iter().chain([(
        floats,
        "JOINTS_0 (accessor 5) must be unsigned bytes or shorts",
    )]);
    for (path, want) in cases {
        let e = load_err(&path).to_string();
        assert!(e.contains(want), "{e}");
    }
}

#[test]
fn a_skinned_node_without_joints_stands_where_its_node_does() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let p = Prim::quad().write(&mut g);
    let mesh = g.mesh(vec![p]);
    let joint = g.node(json!({}), true);
    g.json["skins"] = json!([{ "joints": [joint] }]);
    g.node(
        json!({ "mesh": mesh, "skin": 0, "scale": [10.0, 10.0, 10.0] }),
        true,
    );
    let scene = load(&g.write_glb(dir.path(), "nojoints"));
    let all = scene.warnings.join("\n");
    assert!(
        all.contains("its node has skin 0, but it has no JOINTS_0/WEIGHTS_0"),
        "{all}"
    );
    let o = &scene.objects[0];
    let world: Vec<Vec3> = (o.mesh.positions.iter())
        .map(|p| o.transform.transform_point3(*p))
        .collect();
    let want: Vec<Vec3> = quad_corners().iter().map(|c| *c * 10.0).collect();
    assert_eq!(world, want);
}

#[test]
fn a_skinned_mesh_without_normals_gets_them_from_its_pose() {
    // Generating normals splits vertices at creases; the joints name the file's vertices, so
    // the pose comes first. A normal map makes the loader generate tangents too.
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&crate::builders::png(1, 1, &[128, 128, 255, 255]));
    let tex = g.texture(img);
    let material = g.material(json!({ "normalTexture": { "index": tex } }));
    let cube_corner = Prim {
        normals: None,
        material: Some(material),
        // Two quads at right angles, sharing an edge: a crease that generation splits.
        positions: vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, -1.0],
            [0.0, 1.0, -1.0],
        ],
        uv0: Some(vec![
            [0.0, 1.0],
            [1.0, 1.0],
            [1.0, 0.0],
            [0.0, 0.0],
            [1.0, 1.0],
            [1.0, 0.0],
        ]),
        indices: Some(vec![0, 1, 2, 0, 2, 3, 4, 0, 3, 4, 3, 5]),
        ..Prim::quad()
    };
    let mut p = cube_corner.write(&mut g);
    let j = joints(&mut g, &[[0, 0, 0, 0]; 6]);
    let w = g.floats(&[1.0, 0.0, 0.0, 0.0].repeat(6), "VEC4");
    p["attributes"]["JOINTS_0"] = json!(j);
    p["attributes"]["WEIGHTS_0"] = json!(w);
    let mesh = g.mesh(vec![p]);
    let turn = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let joint = g.node(json!({ "rotation": turn.to_array() }), true);
    g.json["skins"] = json!([{ "joints": [joint] }]);
    g.node(json!({ "mesh": mesh, "skin": 0 }), true);
    let scene = load(&g.write_glb(dir.path(), "bare"));
    let m = &scene.objects[0].mesh;
    assert!(
        m.positions.len() > 6,
        "the crease was split: {}",
        m.positions.len()
    );
    assert!(m.tangents.is_some());
    // The quad in z = 0 faced +Z; turned a quarter about +Y it faces +X.
    let faces_x = m
        .normals
        .iter()
        .filter(|n| n.abs_diff_eq(Vec3::X, 1e-5))
        .count();
    assert_eq!(faces_x, 4, "{:?}", m.normals);
}
