//! The memory budget's part of the catalogue: inputs that would need more memory than the
//! run's budget, refused from their headers and counts before anything is allocated.
//! Small budgets (`--max-memory`) stand in for the default with small files; the default
//! budget refuses the 600-byte glTF and the three 16384² materials themselves.

use std::path::Path;

use super::{Case, case, usage};

/// Writes this module's inputs into `dir`.
pub fn write_fixtures(dir: &Path) {
    let write = |name: &str, bytes: &[u8]| {
        std::fs::write(dir.join(name), bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
    };
    let big = image::GrayImage::from_fn(2048, 2048, |x, y| image::Luma([((x ^ y) & 0xff) as u8]));
    let mut png = Vec::new();
    big.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .expect("encode");
    write("big.png", &png);
    let flat = image::RgbImage::from_pixel(4, 4, image::Rgb([128, 128, 255]));
    let mut png = Vec::new();
    flat.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .expect("encode");
    write("flat-normal.png", &png);
    write(
        "big-tex.toml",
        b"[materials.m]\nalbedo_map = \"big.png\"\n\n[[objects]]\nprimitive = \"quad\"\nmaterial = \"m\"\n",
    );
    write("big-tex.gltf", textured_gltf("big.png").as_bytes());
    write("zeros.gltf", zero_filled_gltf(1 << 26, 3).as_bytes());
    write("shared.gltf", zero_filled_gltf(1 << 20, 2).as_bytes());
    let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    obj.push_str(&"f 1 2 3\n".repeat(100_000));
    write("tris.obj", obj.as_bytes());
    let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    let ngon = format!("f{}\n", " 1 2 3".repeat(20));
    obj.push_str(&ngon.repeat(5_000));
    write("ngons.obj", obj.as_bytes());
    let material = |name: &str, kind: &str, size: u32| {
        format!(
            "[materials.{name}]\nalbedo_map = {{ procedural = {{ kind = \"{kind}\", size = {size} }} }}\n\
             normal_map = {{ procedural = {{ kind = \"{kind}\", size = {size} }} }}\n\
             height_map = {{ procedural = {{ kind = \"{kind}\", size = {size} }} }}\n\n"
        )
    };
    let mut three = String::new();
    for (name, kind) in [("a", "bricks"), ("b", "tiles"), ("c", "cobblestones")] {
        three.push_str(&material(name, kind, 16384));
    }
    three.push_str("[[objects]]\nprimitive = \"quad\"\nmaterial = \"a\"\n");
    write("procedural3.toml", three.as_bytes());
    let mut one = material("a", "rivets", 2048);
    one.push_str("[[objects]]\nprimitive = \"quad\"\nmaterial = \"a\"\n");
    write("procedural1.toml", one.as_bytes());
}

/// One buffer of 16 zero bytes: a sparse accessor's one index (at 0) and one VEC3 value (at 4).
const SPARSE_BUFFER: &str = r#""buffers":[{"byteLength":16,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAA=="}],
"bufferViews":[{"buffer":0,"byteLength":1},{"buffer":0,"byteOffset":4,"byteLength":12}],"#;

/// A zero-filled VEC3 accessor of `count` elements: no buffer view, one sparse substitution
/// (glTF asks for one or the other).
fn zero_filled_accessor(count: u64) -> String {
    format!(
        r#"{{"componentType":5126,"count":{count},"type":"VEC3","min":[0,0,0],"max":[0,0,0],
"sparse":{{"count":1,"indices":{{"bufferView":0,"componentType":5121}},"values":{{"bufferView":1}}}}}}"#
    )
}

/// A triangle whose material's base colour is the image file `uri`.
fn textured_gltf(uri: &str) -> String {
    format!(
        r#"{{"asset":{{"version":"2.0"}},{SPARSE_BUFFER}
"accessors":[{}],
"images":[{{"uri":"{uri}"}}],"textures":[{{"source":0}}],
"materials":[{{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":0}}}}}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"material":0}}]}}],
"nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}]}}"#,
        zero_filled_accessor(3)
    )
}

/// `primitives` primitives sharing one POSITION accessor of `count` elements without a buffer
/// view: legal glTF, all zeros, and nothing in the file to read.
fn zero_filled_gltf(count: u64, primitives: usize) -> String {
    let prims = vec![r#"{"attributes":{"POSITION":0}}"#; primitives].join(",");
    format!(
        r#"{{"asset":{{"version":"2.0"}},{SPARSE_BUFFER}
"accessors":[{}],
"meshes":[{{"primitives":[{prims}]}}],
"nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}]}}"#,
        zero_filled_accessor(count)
    )
}

pub fn cases() -> Vec<Case> {
    let over = |budget: &str| format!("over the {budget} budget (--max-memory)");
    vec![
        case(
            "budget-bake",
            &[
                "bake",
                "big.png",
                "-o",
                "out-budget-a.png",
                "--max-memory",
                "4M",
            ],
            &format!(
                "relief bake big.png: baking \"big.png\" (2048×2048, L8) would need 8.4 MiB, {}",
                over("4.0 MiB")
            ),
        ),
        case(
            "budget-bake-to-height",
            &[
                "bake",
                "--to-height",
                "big.png",
                "-o",
                "out-budget-b.png",
                "--max-memory",
                "16M",
            ],
            &format!(
                "integrating \"big.png\" (2048×2048, L8) would need 32.0 MiB, {}",
                over("16.0 MiB")
            ),
        ),
        case(
            "budget-bake-cone",
            &[
                "bake",
                "--cone",
                "big.png",
                "-o",
                "out-budget-c.png",
                "--max-memory",
                "100M",
            ],
            &format!(
                "relief bake big.png: the cone map of big.png would need 256.0 MiB, {}",
                over("100.0 MiB")
            ),
        ),
        case(
            "budget-preview-normals",
            &[
                "render",
                "--height",
                "big.png",
                "--size",
                "16x16",
                "-o",
                "out-budget-n.png",
                "--max-memory",
                "48M",
            ],
            &format!(
                "normals baked from the 2048×2048 height map would need 64.0 MiB, {}",
                over("48.0 MiB")
            ),
        ),
        case(
            "budget-render-cone",
            &[
                "render",
                "--height",
                "big.png",
                "--normal",
                "flat-normal.png",
                "--parallax",
                "cone",
                "--size",
                "16x16",
                "-o",
                "out-budget-k.png",
                "--max-memory",
                "100M",
            ],
            &format!(
                "the cone map of big.png (2048×2048) for `plane` would need 256.0 MiB, {}",
                over("100.0 MiB")
            ),
        ),
        Case {
            env: vec![("RELIEF_MAX_MEMORY", "4M")],
            ..case(
                "budget-from-environment",
                &["bake", "big.png", "-o", "out-budget-c.png"],
                &format!("would need 8.4 MiB, {}", over("4.0 MiB")),
            )
        },
        case(
            "budget-scene-texture",
            &[
                "render",
                "big-tex.toml",
                "--size",
                "16x16",
                "-o",
                "out-budget-d.png",
                "--max-memory",
                "16M",
            ],
            &format!(
                "a 2048×2048 L8 image would need 41.3 MiB, {}",
                over("16.0 MiB")
            ),
        ),
        case(
            "budget-gltf-texture",
            &[
                "render",
                "big-tex.gltf",
                "--size",
                "16x16",
                "-o",
                "out-budget-e.png",
                "--max-memory",
                "40M",
            ],
            &format!(
                "a 2048×2048 L8 image would need 41.3 MiB beside 312 B already in use, {}",
                over("40.0 MiB")
            ),
        ),
        case(
            "budget-gltf-zero-filled",
            &[
                "render",
                "zeros.gltf",
                "--size",
                "16x16",
                "-o",
                "out-budget-f.png",
            ],
            &format!(
                "zeros.gltf: loading the meshes (3 primitives, 201326592 vertices) would need 19.5 GiB, {}",
                over("4.0 GiB")
            ),
        ),
        case(
            "budget-gltf-shared-accessor",
            &[
                "render",
                "shared.gltf",
                "--size",
                "16x16",
                "-o",
                "out-budget-g.png",
                "--max-memory",
                "150M",
            ],
            &format!(
                "shared.gltf: loading the meshes (2 primitives, 2097152 vertices) would need 208.0 MiB, {}",
                over("150.0 MiB")
            ),
        ),
        case(
            "budget-obj-triangles",
            &[
                "render",
                "tris.obj",
                "--size",
                "16x16",
                "-o",
                "out-budget-h.png",
                "--max-memory",
                "16M",
            ],
            &format!(
                "tris.obj: loading the mesh (100000 triangles) would need 40.1 MiB, {}",
                over("16.0 MiB")
            ),
        ),
        case(
            "budget-obj-polygons",
            &[
                "render",
                "ngons.obj",
                "--size",
                "16x16",
                "-o",
                "out-budget-i.png",
                "--max-memory",
                "64M",
            ],
            &format!(
                "ngons.obj: loading the mesh (290000 triangles) would need 116.2 MiB, {}",
                over("64.0 MiB")
            ),
        ),
        case(
            "budget-scene-procedural",
            &[
                "render",
                "procedural3.toml",
                "--size",
                "16x16",
                "-o",
                "out-budget-j.png",
            ],
            &format!(
                "procedural3.toml: 3 procedural materials at 16384² would need 46.0 GiB, {}",
                over("4.0 GiB")
            ),
        ),
        case(
            "budget-scene-procedural-small",
            &[
                "render",
                "procedural1.toml",
                "--size",
                "16x16",
                "-o",
                "out-budget-k.png",
                "--max-memory",
                "64M",
            ],
            &format!(
                "procedural1.toml: 1 procedural material at 2048² would need 245.3 MiB, {}",
                over("64.0 MiB")
            ),
        ),
        case(
            "budget-procedural",
            &[
                "procedural",
                "bricks",
                "--size",
                "16384",
                "-o",
                "out-budget-l",
                "--max-memory",
                "1M",
            ],
            &format!(
                "generating bricks at 16384² would need 37.1 MiB, {}",
                over("1.0 MiB")
            ),
        ),
        case(
            "budget-procedural-small",
            &[
                "procedural",
                "tiles",
                "--size",
                "512",
                "-o",
                "out-budget-m",
                "--max-memory",
                "300k",
            ],
            &format!(
                "generating tiles at 512² would need 7.0 MiB, {}",
                over("300.0 KiB")
            ),
        ),
        usage(
            "max-memory-malformed",
            &["render", "--max-memory", "4X"],
            "invalid value '4X' for '--max-memory <SIZE>': invalid memory size \"4X\"",
        ),
        usage(
            "max-memory-zero",
            &[
                "bake",
                "big.png",
                "-o",
                "out-budget-n.png",
                "--max-memory",
                "0",
            ],
            "invalid value '0' for '--max-memory <SIZE>': invalid memory size \"0\"",
        ),
        Case {
            env: vec![("RELIEF_MAX_MEMORY", "lots")],
            ..case(
                "max-memory-environment-malformed",
                &["bake", "big.png", "-o", "out-budget-o.png"],
                "RELIEF_MAX_MEMORY: invalid memory size \"lots\"",
            )
        },
    ]
}
