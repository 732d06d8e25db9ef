//! Broken or hostile files: each must give a one-line error naming the file and the element.

use relief_core::load::{LoadError, LoadOptions, load_model, open};
use serde_json::json;

use crate::builders::{BufferMode, Gltf, Prim, png};
use crate::{load_err, tempdir};

fn quad_doc(prim: Prim) -> Gltf {
    let mut g = Gltf::new();
    let p = prim.write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m }), true);
    g
}

fn message(e: &LoadError) -> String {
    let s = crate::chain(e);
    assert!(!s.contains('\n'), "one line: {s}");
    s
}

#[test]
fn truncated_glb() {
    let dir = tempdir();
    let bytes = quad_doc(Prim::quad()).glb_bytes();
    for cut in [bytes.len() - 10, 30, 12, 7] {
        let path = dir.path().join(format!("cut{cut}.glb"));
        std::fs::write(&path, &bytes[..cut]).unwrap();
        let m = message(&load_err(&path));
        assert!(m.starts_with(&path.display().to_string()), "{m}");
        if cut > 12 {
            assert!(
                m.contains(&format!(
                    "truncated .glb: its header declares {} bytes but the file has {cut}",
                    bytes.len()
                )),
                "{m}"
            );
        } else if cut < 12 {
            assert!(m.contains("not a binary glTF file (7 bytes"), "{m}");
        }
    }
}

#[test]
fn buffer_shorter_than_its_accessors() {
    let dir = tempdir();
    let mut g = quad_doc(Prim::quad());
    // The POSITION accessor (0) claims 40 vertices; its view holds 4.
    g.json["accessors"][0]["count"] = json!(40);
    let m = message(&load_err(&g.write_glb(dir.path(), "short")));
    assert!(
        m.contains("mesh 0 primitive 0: POSITION: accessor 0: 40 elements of 12 bytes"),
        "{m}"
    );
    assert!(m.contains("overrun its buffer view of 48 bytes"), "{m}");

    // A buffer whose data is shorter than its declared length.
    let g = quad_doc(Prim::quad());
    let path = g.write_gltf(dir.path(), "cut", BufferMode::External);
    let bin = dir.path().join("cut.bin");
    let data = std::fs::read(&bin).unwrap();
    std::fs::write(&bin, &data[..20]).unwrap();
    let m = message(&load_err(&path));
    assert!(
        m.contains(&format!(
            "buffer 0: has 20 bytes but declares {}",
            data.len()
        )),
        "{m}"
    );
}

#[test]
fn nothing_to_draw() {
    let dir = tempdir();
    let lines = quad_doc(Prim::quad());
    let mut lines_only = lines.clone();
    lines_only.json["meshes"][0]["primitives"][0]["mode"] = json!(1);
    let mut hidden = lines.clone();
    hidden.json["nodes"][0]["scale"] = json!([0.0, 0.0, 0.0]);
    let mut empty = lines;
    empty.json["scenes"][0]["nodes"] = json!([]);
    // Every corner on one line: triangles, but of no area.
    let flat = quad_doc(Prim {
        positions: vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [3.0, 0.0, 0.0],
        ],
        ..Prim::quad()
    });
    for (name, g) in [
        ("lines", lines_only),
        ("hidden", hidden),
        ("empty", empty),
        ("no-area", flat.clone()),
    ] {
        let path = g.write_glb(dir.path(), name);
        // A model with nothing drawable loads (its lights may serve a scene file), but is
        // refused as the whole scene.
        assert!(load_model(&path, &LoadOptions::default()).is_ok(), "{name}");
        let Err(e) = open(&path, &LoadOptions::default()) else {
            panic!("{name}: opened");
        };
        let m = message(&e);
        assert!(
            m.starts_with(&path.display().to_string()) && m.contains("no triangles to draw"),
            "{name}: {m}"
        );
    }
    // A scene file with no objects, or only such a model, draws nothing either.
    let flat_path = flat.write_glb(dir.path(), "flat");
    for (name, text) in [
        (
            "lights-only.toml",
            String::from("[[lights]]\nkind = \"point\"\nposition = [1, 2, 3]\n"),
        ),
        (
            "flat-model.toml",
            format!(
                "[[objects]]\nmodel = {:?}\n",
                flat_path.file_name().unwrap()
            ),
        ),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let m = message(&open(&path, &LoadOptions::default()).unwrap_err());
        assert!(
            m.starts_with(&path.display().to_string()) && m.contains("no triangles to draw"),
            "{name}: {m}"
        );
    }
}

#[test]
fn indices_out_of_range() {
    let dir = tempdir();
    let prim = Prim {
        indices: Some(vec![0, 1, 7]),
        ..Prim::quad()
    };
    let m = message(&load_err(&quad_doc(prim).write_glb(dir.path(), "idx")));
    assert!(
        m.ends_with(
            "mesh 0 primitive 0: index 7 at position 2 is out of range (mesh has 4 vertices)"
        ),
        "{m}"
    );
}

#[test]
fn nan_positions() {
    let dir = tempdir();
    let mut prim = Prim::quad();
    prim.positions[1][1] = f32::NAN;
    let m = message(&load_err(&quad_doc(prim).write_glb(dir.path(), "nan")));
    assert!(
        m.ends_with("mesh 0 primitive 0: position of vertex 1 is not finite"),
        "{m}"
    );
}

#[test]
fn uri_escaping_the_asset_folder() {
    let dir = tempdir();
    let inner = dir.path().join("model");
    std::fs::create_dir(&inner).unwrap();
    let g = quad_doc(Prim::quad());
    let path = g.write_gltf(&inner, "esc", BufferMode::External);
    std::fs::rename(inner.join("esc.bin"), dir.path().join("esc.bin")).unwrap();
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    json["buffers"][0]["uri"] = json!("../esc.bin");
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    let m = message(&load_err(&path));
    assert!(m.contains("../esc.bin is outside the asset folder"), "{m}");
    // Allowed explicitly, the same file loads.
    let opts = LoadOptions {
        allow_outside_paths: true,
        ..LoadOptions::default()
    };
    assert_eq!(load_model(&path, &opts).unwrap().objects.len(), 1);

    json["buffers"][0]["uri"] = json!("file:///etc/passwd");
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    let m = message(&load_err(&path));
    assert!(
        m.contains("buffer 0: URI scheme file: is not supported"),
        "{m}"
    );
}

#[test]
fn missing_texture_is_named() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_uri("tex/none.png");
    let tex = g.texture(img);
    let mat =
        g.material(json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": tex } } }));
    let p = Prim {
        material: Some(mat),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m }), true);
    let path = g.write_gltf(dir.path(), "notex", BufferMode::External);
    let m = message(&load_err(&path));
    assert!(
        m.contains("missing texture tex/none.png (looked for "),
        "{m}"
    );
    // An undecodable one names the image too.
    std::fs::create_dir(dir.path().join("tex")).unwrap();
    std::fs::write(dir.path().join("tex/none.png"), b"\x89PNG\r\n\x1a\nbroken").unwrap();
    let m = message(&load_err(&path));
    assert!(m.contains("image 0 (tex/none.png):"), "{m}");
}

#[test]
fn oversized_images_are_refused_before_decoding() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&png(64, 2, &[200; 64 * 2 * 4]));
    let tex = g.texture(img);
    let mat =
        g.material(json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": tex } } }));
    let p = Prim {
        material: Some(mat),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m }), true);
    let path = g.write_glb(dir.path(), "big");
    let opts = LoadOptions {
        max_texture_dim: 32,
        ..LoadOptions::default()
    };
    let m = message(&load_model(&path, &opts).unwrap_err());
    assert!(m.contains("image 0:") && m.contains("limit"), "{m}");
}

#[test]
fn cyclic_and_doubly_parented_nodes() {
    let dir = tempdir();
    let mut g = quad_doc(Prim::quad());
    g.node(json!({ "children": [2] }), false);
    g.node(json!({ "children": [1] }), false);
    let m = message(&load_err(&g.write_glb(dir.path(), "cycle")));
    assert!(
        m.ends_with("node 1: is part of a cycle in the node hierarchy"),
        "{m}"
    );

    let mut g = quad_doc(Prim::quad());
    g.json["nodes"][0]["children"] = json!([0]);
    let m = message(&load_err(&g.write_glb(dir.path(), "self")));
    assert!(m.contains("node 0"), "{m}");

    let mut g = quad_doc(Prim::quad());
    g.node(json!({ "children": [0] }), true);
    g.node(json!({ "children": [0] }), true);
    let m = message(&load_err(&g.write_glb(dir.path(), "two")));
    assert!(
        m.ends_with("node 0: has two parents (nodes 1 and 2)"),
        "{m}"
    );
}

#[test]
fn invalid_documents() {
    let dir = tempdir();
    let path = dir.path().join("junk.gltf");
    std::fs::write(&path, b"{ not json").unwrap();
    assert!(message(&load_err(&path)).contains("invalid glTF JSON"));

    let mut g = quad_doc(Prim::quad());
    g.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99);
    let m = message(&load_err(&g.write_glb(dir.path(), "ref")));
    assert!(
        m.contains("invalid glTF: meshes[0].primitives[0].attributes"),
        "{m}"
    );

    let mut g = quad_doc(Prim::quad());
    g.json["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    let m = message(&load_err(&g.write_glb(dir.path(), "draco")));
    assert!(
        m.ends_with(
            "not supported yet: the glTF extension KHR_draco_mesh_compression (the file requires it)"
        ),
        "{m}"
    );

    let mut g = quad_doc(Prim::quad());
    g.json["accessors"][0]["type"] = json!("VEC2");
    g.json["accessors"][0]["min"] = json!([0, 0]);
    g.json["accessors"][0]["max"] = json!([0, 0]);
    let m = message(&load_err(&g.write_glb(dir.path(), "dims")));
    assert!(
        m.contains("invalid glTF") || m.contains("expected 3 components"),
        "{m}"
    );
}

#[test]
fn garbage_never_panics() {
    // Every prefix and a few bit flips of a valid GLB either load or fail cleanly.
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&png(2, 2, &[90; 16]));
    let tex = g.texture(img);
    let mat = g.material(json!({ "normalTexture": { "index": tex } }));
    let p = Prim {
        material: Some(mat),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m }), true);
    let bytes = g.glb_bytes();
    let path = dir.path().join("g.glb");
    let step = (bytes.len() / 97).max(1);
    for cut in (0..bytes.len()).step_by(step) {
        std::fs::write(&path, &bytes[..cut]).unwrap();
        let _ = load_model(&path, &LoadOptions::default());
    }
    let mut seed = 0x2545_f491_u32;
    for _ in 0..300 {
        let mut b = bytes.clone();
        for _ in 0..4 {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            let i = seed as usize % b.len();
            b[i] ^= 1 << (seed >> 28 & 7);
        }
        std::fs::write(&path, &b).unwrap();
        let _ = load_model(&path, &LoadOptions::default());
    }
}

#[test]
fn unknown_extension_is_refused_by_type() {
    let dir = tempdir();
    let path = dir.path().join("model.fbx");
    std::fs::write(&path, b"whatever").unwrap();
    // A model is one of three types; what a user opens may also be a scene.
    assert!(
        message(&load_err(&path)).ends_with("unknown file type (expected .gltf, .glb or .obj)")
    );
    let e = relief_core::load::open(&path, &LoadOptions::default()).unwrap_err();
    assert!(
        message(&e).ends_with("unknown file type (expected .gltf, .glb, .obj or .toml)"),
        "{e}"
    );
    let scene = dir.path().join("scene.toml");
    std::fs::write(&scene, "[[objects]]\nmodel = \"other.toml\"\n").unwrap();
    std::fs::write(dir.path().join("other.toml"), "").unwrap();
    let e = relief_core::load::open(&scene, &LoadOptions::default()).unwrap_err();
    assert!(
        message(&e).ends_with("other.toml: unknown file type (expected .gltf, .glb or .obj: a scene file cannot be a model)"),
        "{e}"
    );
    let missing = dir.path().join("none.glb");
    assert!(
        message(&load_err(&missing)).starts_with(&format!("cannot read {}", missing.display()))
    );
}

/// Found by fuzzing: the gltf crate unwraps an image's mimeType (for a buffer view image) and
/// its uri (for any other) without its validation checking that they are there.
#[test]
fn images_without_a_mime_type_or_a_source_are_errors() {
    let dir = tempdir();
    let cases = [
        (
            "nomime",
            json!({ "bufferView": 0 }),
            "images[0]: an image in a buffer view needs a mimeType",
        ),
        (
            "nosource",
            json!({ "name": "lost" }),
            "images[0]: has neither a uri nor a bufferView",
        ),
    ];
    for (name, image, want) in cases {
        let mut g = Gltf::new();
        let img = g.image_in_buffer(&png(1, 1, &[255; 4]));
        g.json["images"][img] = image;
        let t = g.texture(img);
        let mat =
            g.material(json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": t } } }));
        let mut prim = Prim::quad();
        prim.material = Some(mat);
        let p = prim.write(&mut g);
        let m = g.mesh(vec![p]);
        g.node(json!({ "mesh": m }), true);
        for path in [
            g.write_glb(dir.path(), name),
            g.write_gltf(dir.path(), name, BufferMode::DataUri),
        ] {
            let m = message(&load_err(&path));
            assert!(
                m.starts_with(&path.display().to_string()) && m.ends_with(want),
                "{m}"
            );
        }
    }
}

#[test]
fn views_past_a_buffers_declared_length_are_errors() {
    // Found by fuzzing: a buffer without byteLength loaded (its views read the BIN chunk) and
    // the GLB written with its tangents then pointed past its own buffer.
    let dir = tempdir();
    let g = quad_doc(Prim::quad());
    let half = g.bin.len() / 2;
    for (name, buffer) in [
        ("none", json!({})),
        ("short", json!({ "byteLength": half })),
    ] {
        let path = dir.path().join(format!("{name}.glb"));
        std::fs::write(&path, g.glb_bytes_declaring(buffer)).unwrap();
        let m = message(&load_err(&path));
        assert!(m.starts_with(&path.display().to_string()), "{m}");
        let declared = if name == "none" { 0 } else { half };
        assert!(
            m.contains(&format!("of buffer 0, which has {declared}")),
            "{name}: {m}"
        );
    }
}
