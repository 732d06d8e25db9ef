//! Scene files and models rendered through the binary, checked by their pixels.

mod common;

use common::{ok, relief, stderr};

use std::path::Path;

/// `phong-cutoff` written as a scene file renders the same pixels as the preset itself.
#[test]
fn scene_file_round_trip_matches_the_equivalent_preset() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("cutoff.toml"),
        r#"
[camera]
position = [0.0, 1.0, 4.0]
target = [0.0, 0.0, -1.0]
fov_deg = 50
near = 0.1
far = 50.0

[render]
size = [160, 120]
msaa = 4
output = "srgb"
clear_color = [0.02, 0.02, 0.025]

[[lights]]
kind = "point"
position = [0.0, 0.35, 0.0]

[materials.floor]
albedo = [0.25, 0.25, 0.25]
ambient = 0.05
specular = 0.6
shininess = 1
lighting = "phong"

[[objects]]
name = "floor"
primitive = "plane"
size = 20
repeat = 10
material = "floor"
"#,
    )
    .unwrap();
    ok(&relief(
        dir.path(),
        &["render", "cutoff.toml", "-o", "file.png"],
    ));
    ok(&relief(
        dir.path(),
        &[
            "render",
            "--preset",
            "phong-cutoff",
            "--lighting",
            "phong",
            "--size",
            "160x120",
            "-o",
            "preset.png",
        ],
    ));
    let a = image::open(dir.path().join("file.png"))
        .unwrap()
        .into_rgba8();
    let b = image::open(dir.path().join("preset.png"))
        .unwrap()
        .into_rgba8();
    assert_eq!(a.dimensions(), b.dimensions());
    let worst = a
        .pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..3).map(move |i| p[i].abs_diff(q[i])))
        .max()
        .unwrap();
    assert!(
        worst <= 1,
        "scene file and preset differ by up to {worst}/255"
    );
}

/// A glTF written here (one red quad facing the camera, no lights) renders with an auto-framed
/// camera and the default light rig: the centre is red and lit, the corners are background.
#[test]
fn gltf_model_renders_its_base_colour_with_a_default_camera_and_lights() {
    let dir = tempfile::tempdir().unwrap();
    let positions: [[f32; 3]; 4] = [
        [-1.0, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 1.0, 0.0],
    ];
    let normals = [[0.0f32, 0.0, 1.0]; 4];
    let indices: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin = Vec::new();
    bin.extend(positions.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(normals.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.path().join("quad.bin"), &bin).unwrap();
    let gltf = r#"{
      "asset": {"version": "2.0"},
      "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.05, 0.05, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.6}}],
      "buffers": [{"uri": "quad.bin", "byteLength": 108}],
      "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 48},
        {"buffer": 0, "byteOffset": 48, "byteLength": 48},
        {"buffer": 0, "byteOffset": 96, "byteLength": 12}
      ],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}
      ]
    }"#;
    std::fs::write(dir.path().join("quad.gltf"), gltf).unwrap();
    ok(&relief(
        dir.path(),
        &["render", "quad.gltf", "--size", "96x96", "-o", "quad.png"],
    ));
    let img = image::open(dir.path().join("quad.png"))
        .unwrap()
        .into_rgba8();
    let c = img.get_pixel(48, 48);
    assert!(
        c[0] > 60 && c[0] as u32 > 3 * c[1] as u32 && c[0] as u32 > 3 * c[2] as u32,
        "centre {c:?} is not lit red"
    );
    let corner = img.get_pixel(1, 1);
    assert!(corner[0] < 40, "corner {corner:?} should be background");
}

/// The showcase scene in `examples/` loads and renders, using only procedural materials.
#[test]
fn example_scene_renders() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes/showcase.toml");
    ok(&relief(
        dir.path(),
        &[
            "render",
            scene.to_str().unwrap(),
            "--size",
            "128x72",
            "-o",
            "s.png",
        ],
    ));
    let img = image::open(dir.path().join("s.png")).unwrap().into_rgba8();
    assert_eq!(img.dimensions(), (128, 72));
    let distinct: std::collections::HashSet<_> = img.pixels().map(|p| p.0).collect();
    assert!(
        distinct.len() > 500,
        "a rendered scene has many colours, got {}",
        distinct.len()
    );
}

/// A scene whose texture path leaves its folder is refused unless allowed.
#[test]
fn paths_outside_the_scene_folder_need_permission() {
    let dir = tempfile::tempdir().unwrap();
    let inner = dir.path().join("scene");
    std::fs::create_dir(&inner).unwrap();
    image::RgbaImage::from_pixel(4, 4, image::Rgba([200, 100, 50, 255]))
        .save(dir.path().join("outside.png"))
        .unwrap();
    std::fs::write(
        inner.join("s.toml"),
        "[materials.m]\nalbedo_map = \"../outside.png\"\n\n[[objects]]\nprimitive = \"quad\"\nmaterial = \"m\"\n",
    )
    .unwrap();
    let o = relief(
        &inner,
        &["render", "s.toml", "--size", "32x32", "-o", "a.png"],
    );
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("outside.png") && e.contains("--allow-outside-paths"),
        "{e}"
    );
    assert!(!inner.join("a.png").exists());
    ok(&relief(
        &inner,
        &[
            "render",
            "s.toml",
            "--size",
            "32x32",
            "--allow-outside-paths",
            "-o",
            "a.png",
        ],
    ));
}

/// A model opened alone gets a light when it has none; a scene file gets none it did not ask
/// for, and says so, because its picture is then ambient light only.
#[test]
fn a_scene_without_lights_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let unlit = "[[objects]]\nprimitive = \"quad\"\n";
    let lit = "[[lights]]\nkind = \"directional\"\ndirection = [0, 0, -1]\n\n[[objects]]\nprimitive = \"quad\"\n";
    for (text, warned) in [(unlit, true), (lit, false)] {
        std::fs::write(dir.path().join("s.toml"), text).unwrap();
        let o = relief(
            dir.path(),
            &["render", "s.toml", "--size", "16x16", "-o", "s.png"],
        );
        ok(&o);
        let e = stderr(&o);
        assert_eq!(
            e.contains("s.toml: no lights: only ambient and emitted light show"),
            warned,
            "{e}"
        );
    }
}
