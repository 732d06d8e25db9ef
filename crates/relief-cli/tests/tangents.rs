//! `relief tangents` as a user runs it: reports on primitives, OBJ, glTF and scene files, JSON,
//! `-o out.glb`, one-line errors.

mod common;

use common::{relief, text};

/// Two quads sharing an edge, the right one with mirrored u and no normals.
const MIRRORED_OBJ: &str = "\
v -1 0 0\nv 0 0 0\nv 1 0 0\nv -1 1 0\nv 0 1 0\nv 1 1 0\n\
vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n\
f 1/1 2/2 5/4 4/3\nf 2/2 3/1 6/3 5/4\n";

#[test]
fn a_primitive_reports_counts_and_the_angle_to_its_analytic_tangents() {
    let dir = tempfile::tempdir().unwrap();
    for method in ["mikktspace", "per-triangle"] {
        let o = relief(dir.path(), &["tangents", "torus", "--method", method]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let out = text(&o.stdout);
        for line in [
            "model             torus".to_owned(),
            format!("method            {method}"),
            "vertices          2145".to_owned(),
            "triangles         4096".to_owned(),
            "degenerate faces  0".to_owned(),
            "handedness        +1: 2145  -1: 0".to_owned(),
            "split vertices    0".to_owned(),
            "supplied vs regenerated  median 0.000°".to_owned(),
        ] {
            assert!(out.contains(&line), "{line:?} missing from:\n{out}");
        }
    }
}

#[test]
fn an_obj_with_a_mirrored_seam_is_split() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mirrored.obj"), MIRRORED_OBJ).unwrap();
    let o = relief(dir.path(), &["tangents", "mirrored.obj"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    for line in [
        "vertices          8",
        "handedness        +1: 4  -1: 4",
        "split vertices    2",
        "(the mesh supplied no tangents)",
    ] {
        assert!(out.contains(line), "{line:?} missing from:\n{out}");
    }
}

/// Two meshes: a quad whose tangents are supplied (+X, w = +1, as MikkTSpace makes them) drawn
/// by two nodes, and the same quad without tangents.
const QUADS_GLTF: &str = r#"{
  "asset": {"version": "2.0"},
  "scene": 0, "scenes": [{"nodes": [0, 1, 2]}],
  "nodes": [{"mesh": 0, "name": "left"}, {"mesh": 0, "name": "right", "translation": [3, 0, 0]},
            {"mesh": 1, "name": "bare", "extras": {"kept": "yes"}}],
  "meshes": [
    {"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "TANGENT": 3}, "indices": 4}]},
    {"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 4}]}
  ],
  "buffers": [{"uri": "quads.bin", "byteLength": 204}],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 48},
    {"buffer": 0, "byteOffset": 48, "byteLength": 48},
    {"buffer": 0, "byteOffset": 96, "byteLength": 32},
    {"buffer": 0, "byteOffset": 128, "byteLength": 64},
    {"buffer": 0, "byteOffset": 192, "byteLength": 12}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
    {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
    {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC4"},
    {"bufferView": 4, "componentType": 5123, "count": 6, "type": "SCALAR"}
  ]
}"#;

fn write_quads(dir: &std::path::Path) {
    let positions = [
        [-1.0f32, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 1.0, 0.0],
    ];
    let normals = [[0.0f32, 0.0, 1.0]; 4];
    // glTF UVs: v down the image.
    let uvs = [[0.0f32, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    let tangents = [[1.0f32, 0.0, 0.0, 1.0]; 4];
    let indices: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin = Vec::new();
    bin.extend(positions.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(normals.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(uvs.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(tangents.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    assert_eq!(bin.len(), 204);
    std::fs::write(dir.join("quads.bin"), &bin).unwrap();
    std::fs::write(dir.join("quads.gltf"), QUADS_GLTF).unwrap();
}

#[test]
fn a_gltf_model_reports_each_mesh_and_its_supplied_tangents() {
    let dir = tempfile::tempdir().unwrap();
    write_quads(dir.path());
    let o = relief(dir.path(), &["tangents", "quads.gltf"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    for line in [
        "model             quads.gltf",
        "meshes            2",
        "mesh 1            left, right",
        "supplied          4 vertices, handedness +1: 4  -1: 0",
        "supplied vs regenerated  median 0.000°, p99 0.000°, max 0.000°, handedness mismatches 0 of 4 (100.00% agree)",
        "worst faces       ",
        "mesh 2            bare",
        "(the mesh supplied no tangents)",
    ] {
        assert!(out.contains(line), "{line:?} missing from:\n{out}");
    }
}

#[test]
fn json_has_every_figure_and_nothing_else_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    write_quads(dir.path());
    let o = relief(dir.path(), &["tangents", "quads.gltf", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(v["method"], "mikktspace");
    let meshes = v["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), 2);
    assert_eq!(meshes[0]["objects"], serde_json::json!(["left", "right"]));
    assert_eq!(meshes[0]["triangles"], 2);
    assert_eq!(meshes[0]["handedness"]["positive"], 4);
    let s = &meshes[0]["supplied"];
    assert_eq!(s["handedness_agreement_percent"], 100.0);
    assert_eq!(s["compared"], 4);
    assert!(s["max_deg"].as_f64().unwrap() < 1e-3);
    assert_eq!(s["worst_faces"].as_array().unwrap().len(), 2);
    assert!(meshes[1]["supplied"].is_null());
}

#[test]
fn output_glb_reloads_with_tangents_on_every_mesh() {
    let dir = tempfile::tempdir().unwrap();
    write_quads(dir.path());
    let o = relief(dir.path(), &["tangents", "quads.gltf", "-o", "out.glb"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains(
            "wrote             out.glb (2 primitives with new tangents, 0 with new normals)"
        ),
        "{}",
        text(&o.stdout)
    );
    let o = relief(dir.path(), &["tangents", "out.glb", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for m in v["meshes"].as_array().unwrap() {
        assert_eq!(m["supplied"]["handedness_agreement_percent"], 100.0, "{m}");
        assert!(m["supplied"]["max_deg"].as_f64().unwrap() < 1e-3, "{m}");
    }
    let glb = std::fs::read(dir.path().join("out.glb")).unwrap();
    assert_eq!(&glb[..4], b"glTF");
    let len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let json: serde_json::Value = serde_json::from_slice(&glb[20..20 + len]).unwrap();
    assert_eq!(json["nodes"][2]["extras"]["kept"], "yes");
    assert_eq!(json["nodes"].as_array().unwrap().len(), 3);
}

#[test]
fn a_scene_naming_a_model_and_an_obj_with_a_short_colour_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    write_quads(dir.path());
    std::fs::write(
        dir.path().join("scene.toml"),
        "[[objects]]\nmodel = \"quads.gltf\"\n\n[[objects]]\nprimitive = \"cube\"\n",
    )
    .unwrap();
    let o = relief(dir.path(), &["tangents", "scene.toml"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("meshes            3"),
        "{}",
        text(&o.stdout)
    );
    // `Kd 0.5` is legal MTL (one number for all three channels).
    std::fs::write(dir.path().join("grey.mtl"), "newmtl grey\nKd 0.5\n").unwrap();
    let obj = format!("mtllib grey.mtl\nusemtl grey\n{MIRRORED_OBJ}");
    std::fs::write(dir.path().join("grey.obj"), obj).unwrap();
    let o = relief(dir.path(), &["tangents", "grey.obj"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("split vertices    2"),
        "{}",
        text(&o.stdout)
    );
}

/// Model errors exit with 1 and one line; a bad `--method` is clap's usage error (exit 2).
#[test]
fn bad_models_are_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("flat.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let teapot = "error: \"teapot\" is neither a primitive (quad, plane, cube, sphere, torus) \
                  nor a model file (.gltf, .glb, .obj, .toml)";
    for (args, code, start) in [
        (&["tangents", "teapot"][..], 1, teapot),
        (
            &["tangents", "missing.obj"],
            1,
            "error: cannot read missing.obj: ",
        ),
        (
            &["tangents", "flat.obj", "-o", "out.glb"],
            1,
            "error: -o writes glTF models back as GLB; flat.obj is not a .gltf or .glb file",
        ),
        (
            &["tangents", "cube", "--method", "mikk"],
            2,
            "error: invalid value 'mikk'",
        ),
    ] {
        let o = relief(dir.path(), args);
        assert_eq!(o.status.code(), Some(code), "{args:?}");
        let e = text(&o.stderr);
        assert!(e.starts_with(start), "{args:?}: {e}");
        if code == 1 {
            assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
        }
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}

/// An OBJ without texture coordinates is reported, not refused: its tangents are fallbacks.
#[test]
fn a_model_without_uvs_says_so() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("flat.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let o = relief(dir.path(), &["tangents", "flat.obj"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    for line in [
        "uvs               none: every face is degenerate, tangents are fallbacks",
        "degenerate faces  1",
    ] {
        assert!(out.contains(line), "{line:?} missing from:\n{out}");
    }
}
