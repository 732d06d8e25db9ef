//! The second hardening round's cases: outputs that would replace an input read through a
//! model or scene, non-regular outputs, non-finite values and truncated JPEGs, names that try
//! to break the one-line error, all-or-nothing outputs, and the small inconsistencies. Some
//! must succeed (exit 0, no `error:` line): those show what used to fail for no good reason.

use std::path::Path;

use super::{Case, case, fixtures};

/// A case that must succeed, with `want` somewhere in its stdout or stderr.
fn works(id: &'static str, args: &[&str], want: &str) -> Case {
    Case {
        code: 0,
        outputs: Vec::new(),
        ..case(id, args, want)
    }
}

/// 250 bytes: a valid file name whose old temporary name (`.NAME.PID-N.tmp`) was not.
pub fn long_name() -> String {
    format!("{}.png", "n".repeat(246))
}

pub fn cases() -> Vec<Case> {
    let r = |file: &'static str, out: &'static str| -> Vec<&'static str> {
        vec!["render", file, "--size", "16x16", "-o", out]
    };
    let long = Box::leak(long_name().into_boxed_str());
    let too_long = Box::leak(format!("out{}.png", "n".repeat(252)).into_boxed_str());
    vec![
        // Class 1: statistics over NaN are total.
        works(
            "doctor-float-mostly-nan",
            &["doctor", "mostly-nan.exr"],
            "values are NaN or infinite (read as 0)",
        ),
        works(
            "doctor-float-all-nan",
            &["doctor", "all-nan.exr", "--role", "normal"],
            "(as a normal map)",
        ),
        // Class 4: every file read is protected, by device and inode.
        case(
            "output-is-gltf-buffer",
            &r("model.gltf", "model.bin"),
            "output model.bin is also an input; refusing to overwrite it",
        ),
        case(
            "output-is-gltf-image",
            &r("model.gltf", "tex.png"),
            "output tex.png is also an input; refusing to overwrite it",
        ),
        case(
            "output-is-mtl",
            &r("box.obj", "box.mtl"),
            "output box.mtl is also an input; refusing to overwrite it",
        ),
        case(
            "output-is-scene-model",
            &r("with-model.toml", "model.gltf"),
            "output model.gltf is also an input; refusing to overwrite it",
        ),
        case(
            "output-is-hard-link-to-input",
            &r("model.gltf", "hard-link.bin"),
            "output hard-link.bin is also an input; refusing to overwrite it",
        ),
        case(
            "output-is-link-to-texture",
            &r("model.gltf", "link-to-tex.png"),
            "output link-to-tex.png is also an input; refusing to overwrite it",
        ),
        // Class 5: non-regular outputs.
        case(
            "output-fifo-without-reader",
            &[
                "render",
                "--preset",
                "phong-cutoff",
                "--size",
                "16x16",
                "-o",
                "sink.fifo",
            ],
            "cannot write sink.fifo: it is a FIFO that no process is reading",
        ),
        works(
            "output-stdout-dash",
            &["bake", "h.png", "-o", "-"],
            "wrote - (16×16",
        ),
        // Class 6: what was opened is what is checked.
        case(
            "texture-link-to-fifo",
            &r("fifo-texture.toml", "out-6a.png"),
            "texture fifo-link.png: is not a file",
        ),
        case(
            "mtl-is-a-directory",
            &r("dir-mtl.obj", "out-6b.png"),
            "dir.mtl",
        ),
        // Class 7: non-finite values and truncated JPEGs.
        case(
            "gltf-texture-transform-infinite",
            &r("xform.gltf", "out-7a.png"),
            "xform.gltf: object 0 (tri): material texture transform is not finite",
        ),
        case(
            "gltf-light-intensity-infinite",
            &r("bright.gltf", "out-7b.png"),
            "bright.gltf: light 0: colour times intensity is not finite",
        ),
        case(
            "gltf-base-colour-infinite",
            &r("bright-colour.gltf", "out-7c.png"),
            "bright-colour.gltf: object 0 (tri): material colour is not finite",
        ),
        case(
            "gltf-base-colour-negative",
            &r("dark-colour.gltf", "out-7f.png"),
            "dark-colour.gltf: object 0 (tri): material colour [1, -0.5, 1] is negative",
        ),
        case(
            "scene-albedo-negative",
            &r("dark-albedo.toml", "out-7g.png"),
            "dark-albedo.toml: object 0 material: albedo must not be negative, not [0.5, -0.1, 0.5]",
        ),
        case(
            "jpeg-truncated",
            &["bake", "cut.jpg", "-o", "out-7d.png"],
            "cannot decode texture cut.jpg: the JPEG data ends before its end-of-image marker",
        ),
        case(
            "jpeg-truncated-in-scene",
            &r("cut-jpeg.toml", "out-7e.png"),
            "cut.jpg: the JPEG data ends before its end-of-image marker",
        ),
        // Class 8: names from files cannot forge lines, reach the terminal or run on.
        case(
            "gltf-name-forges-a-line",
            &r("forged.gltf", "out-8a.png"),
            "mesh 0 (x\\nerror: forged\\u{1b}]0;owned\\u{7}) primitive 0: index 7",
        ),
        case(
            "gltf-name-megabyte",
            &r("long-name.gltf", "out-8b.png"),
            &format!("mesh 0 ({}…) primitive 0: index 7", "m".repeat(64)),
        ),
        case(
            "obj-name-escape",
            &r("ansi.obj", "out-8c.png"),
            "object 0 (\\u{1b}[31mred): position of vertex 0 is not finite",
        ),
        // Class 9: several outputs are all or nothing, and a write error says so.
        case(
            "procedural-second-output-fails",
            &["procedural", "bricks", "--size", "8", "-o", "blocked"],
            "bricks_height.png: it is a directory",
        ),
        case(
            "material-third-output-fails",
            &["material", "h.png", "-o", "blocked"],
            "relief material h.png: cannot write blocked/h_normal.png: it is a directory",
        ),
        case(
            "procedural-output-is-a-device-that-fails",
            &["procedural", "bricks", "--size", "8", "-o", "full"],
            "cannot write full/bricks_normal.png: No space left on device",
        ),
        // Class 10: the small ones.
        works("output-name-250-bytes", &r("ok.toml", long), "wrote"),
        case(
            "output-name-too-long",
            &r("ok.toml", too_long),
            "File name too long",
        ),
        works(
            "gltf-nine-lights",
            &r("nine-lights.gltf", "lit.png"),
            "9 lights; shading with the first 8 and ignoring the rest",
        ),
        case(
            "scene-model-is-a-scene",
            &r("toml-model.toml", "out-10a.png"),
            "ok.toml: unknown file type (expected .gltf, .glb or .obj: a scene file cannot be a model)",
        ),
        works(
            "scene-uniform-scale-1e-5",
            &r("tiny.toml", "tiny.png"),
            "wrote",
        ),
        case(
            "image-float-16384",
            &["doctor", "huge-float.exr"],
            "16384×16384 decodes to 4294967296 bytes, over the limit of 1073741824 decoded bytes",
        ),
        case(
            "gltf-lines-only",
            &r("lines.gltf", "out-11.png"),
            "lines.gltf: no triangles to draw",
        ),
        case(
            "obj-no-area",
            &r("collinear.obj", "out-12.png"),
            "collinear.obj: no triangles to draw",
        ),
        case(
            "scene-no-objects",
            &r("lights-only.toml", "out-13.png"),
            "lights-only.toml: no triangles to draw",
        ),
        case(
            "obj-colour-negative",
            &r("dark-colour.obj", "out-14.png"),
            "dark-colour.obj: object 0 (unnamed_object): colour of vertex 1 has a negative channel",
        ),
        case(
            "obj-colour-nan",
            &r("nan-colour.obj", "out-15.png"),
            "nan-colour.obj: object 0 (unnamed_object): colour of vertex 2 is not finite",
        ),
    ]
}

/// The fixtures of [`cases`], written into `dir` beside the common ones.
pub fn make(dir: &Path) {
    let w = |name: &str, bytes: &[u8]| {
        std::fs::write(dir.join(name), bytes).unwrap_or_else(|e| panic!("{name}: {e}"))
    };
    w("mostly-nan.exr", &float_exr(32, |i| i % 10 < 7));
    w("all-nan.exr", &float_exr(32, |_| true));
    w("huge-float.exr", &exr_header_only(16384));

    let (bin, json) = triangle_gltf("\"uri\":\"model.bin\"", "tri", "", "");
    w("model.bin", &bin);
    w("model.gltf", json.as_bytes());
    let lines = json.replace("\"material\":0}", "\"material\":0,\"mode\":1}");
    assert_ne!(lines, json);
    w("lines.gltf", lines.as_bytes());
    w("collinear.obj", b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    w(
        "lights-only.toml",
        b"[[lights]]\nkind = \"point\"\nposition = [1, 2, 3]\n",
    );
    let png = {
        let img = image::RgbImage::from_pixel(4, 4, image::Rgb([200, 100, 50]));
        let mut v = Vec::new();
        img.write_to(&mut std::io::Cursor::new(&mut v), image::ImageFormat::Png)
            .unwrap();
        v
    };
    w("tex.png", &png);
    std::fs::hard_link(dir.join("model.bin"), dir.join("hard-link.bin")).unwrap();
    std::os::unix::fs::symlink("tex.png", dir.join("link-to-tex.png")).unwrap();
    w("with-model.toml", b"[[objects]]\nmodel = \"model.gltf\"\n");
    let obj =
        b"mtllib box.mtl\no tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n";
    w("box.obj", obj);
    w("box.mtl", b"newmtl m\nKd 0.5 0.5 0.5\n");
    w(
        "ansi.obj",
        b"o \x1b[31mred\nv nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    std::fs::create_dir(dir.join("dir.mtl")).unwrap();
    w(
        "dir-mtl.obj",
        b"mtllib dir.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    fixtures::mkfifo(&dir.join("texture.fifo"));
    std::os::unix::fs::symlink("texture.fifo", dir.join("fifo-link.png")).unwrap();
    w(
        "fifo-texture.toml",
        b"[[objects]]\nprimitive = \"quad\"\nmaterial = { albedo_map = \"fifo-link.png\" }\n",
    );
    fixtures::mkfifo(&dir.join("sink.fifo"));

    let xform = r#""extensions":{"KHR_texture_transform":{"scale":[1e39,1]}}"#;
    let (_, json) = triangle_gltf(&data_uri_of_triangle(), "tri", xform, "");
    w("xform.gltf", json.as_bytes());
    let light = r#""KHR_lights_punctual":{"lights":[{"type":"point","intensity":1e39}]}"#;
    let (_, json) = triangle_gltf(&data_uri_of_triangle(), "tri", "", light);
    w("bright.gltf", json.as_bytes());
    let (_, json) = triangle_gltf(&data_uri_of_triangle(), "tri", "", "");
    let json = json.replace(
        r#""pbrMetallicRoughness":{"#,
        r#""pbrMetallicRoughness":{"baseColorFactor":[1e39,1,1,1],"#,
    );
    w("bright-colour.gltf", json.as_bytes());
    let json = json.replace("[1e39,1,1,1]", "[1,-0.5,1,1]");
    w("dark-colour.gltf", json.as_bytes());
    w(
        "dark-albedo.toml",
        b"[[objects]]\nprimitive = \"quad\"\nmaterial = { albedo = [0.5, -0.1, 0.5] }\n",
    );
    let nine: Vec<String> = (0..9)
        .map(|_| r#"{"type":"point","intensity":10}"#.to_owned())
        .collect();
    let lights = format!(r#""KHR_lights_punctual":{{"lights":[{}]}}"#, nine.join(","));
    let (_, json) = triangle_gltf(&data_uri_of_triangle(), "tri", "", &lights);
    w("nine-lights.gltf", json.as_bytes());
    let (_, json) = triangle_gltf_bad_index("x\\nerror: forged\\u001b]0;owned\\u0007");
    w("forged.gltf", json.as_bytes());
    let (_, json) = triangle_gltf_bad_index(&"m".repeat(1 << 20));
    w("long-name.gltf", json.as_bytes());

    let jpeg = {
        // Large and noisy enough that half of it ends inside the scan data, after the tables.
        let img = image::RgbImage::from_fn(256, 256, |x, y| {
            image::Rgb([((x * 7) ^ (y * 13)) as u8, (x * y) as u8, (x + y) as u8])
        });
        let mut v = Vec::new();
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut v, 90)
            .encode_image(&img)
            .unwrap();
        v
    };
    w("cut.jpg", &jpeg[..jpeg.len() / 2]);
    w(
        "cut-jpeg.toml",
        b"[[objects]]\nprimitive = \"quad\"\nmaterial = { albedo_map = \"cut.jpg\" }\n",
    );

    std::fs::create_dir_all(dir.join("blocked/bricks_height.png")).unwrap();
    std::fs::create_dir_all(dir.join("blocked/h_normal.png")).unwrap();
    std::fs::create_dir(dir.join("full")).unwrap();
    std::os::unix::fs::symlink("/dev/full", dir.join("full/bricks_normal.png")).unwrap();
    w("toml-model.toml", b"[[objects]]\nmodel = \"ok.toml\"\n");
    w(
        "tiny.toml",
        b"[[objects]]\nprimitive = \"cube\"\nscale = 1e-5\n",
    );
}

/// A `size`² RGBA float EXR whose red is NaN where `nan(texel index)`.
fn float_exr(size: u32, nan: impl Fn(u32) -> bool) -> Vec<u8> {
    let img = image::Rgba32FImage::from_fn(size, size, |x, y| {
        let i = y * size + x;
        let r = if nan(i) {
            f32::NAN
        } else {
            x as f32 / size as f32
        };
        image::Rgba([r, 0.5, 1.0, 1.0])
    });
    let mut v = Vec::new();
    image::DynamicImage::ImageRgba32F(img)
        .write_to(
            &mut std::io::Cursor::new(&mut v),
            image::ImageFormat::OpenExr,
        )
        .unwrap();
    v
}

/// An uncompressed RGBA float EXR's header and offset table claiming `size`², without its
/// pixels: a header that asks for 16 bytes a texel over the whole image.
fn exr_header_only(size: i32) -> Vec<u8> {
    let mut out = vec![0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0];
    let mut attr = |name: &str, kind: &str, value: &[u8]| {
        out.extend(name.as_bytes());
        out.push(0);
        out.extend(kind.as_bytes());
        out.push(0);
        out.extend((value.len() as i32).to_le_bytes());
        out.extend(value);
    };
    let mut channels = Vec::new();
    for c in ["A", "B", "G", "R"] {
        channels.extend(c.as_bytes());
        channels.push(0);
        channels.extend(2i32.to_le_bytes()); // FLOAT
        channels.extend([0, 0, 0, 0]); // pLinear, reserved
        channels.extend(1i32.to_le_bytes());
        channels.extend(1i32.to_le_bytes());
    }
    channels.push(0);
    attr("channels", "chlist", &channels);
    attr("compression", "compression", &[0]);
    let window: Vec<u8> = [0, 0, size - 1, size - 1]
        .iter()
        .flat_map(|v: &i32| v.to_le_bytes())
        .collect();
    attr("dataWindow", "box2i", &window);
    attr("displayWindow", "box2i", &window);
    attr("lineOrder", "lineOrder", &[0]);
    attr("pixelAspectRatio", "float", &1f32.to_le_bytes());
    attr("screenWindowCenter", "v2f", &[0; 8]);
    attr("screenWindowWidth", "float", &1f32.to_le_bytes());
    out.push(0);
    let table_end = out.len() as u64 + 8 * size as u64;
    for _ in 0..size {
        out.extend(table_end.to_le_bytes());
    }
    out
}

/// The triangle's bytes: three positions, three UVs, three indices.
fn triangle_bytes(indices: [u32; 3]) -> Vec<u8> {
    let pos = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let uv = [0.0f32, 0.0, 1.0, 0.0, 0.0, 1.0];
    pos.iter()
        .chain(&uv)
        .flat_map(|f| f.to_le_bytes())
        .chain(indices.iter().flat_map(|i| i.to_le_bytes()))
        .collect()
}

fn data_uri_of_triangle() -> String {
    format!(
        "\"uri\":\"data:application/octet-stream;base64,{}\"",
        fixtures::base64(&triangle_bytes([0, 1, 2]))
    )
}

/// A textured triangle: its buffer's bytes and the glTF naming them with `buffer_uri` (a
/// `"uri": …` member), its mesh named `mesh_name`, `texture_ext` inside the base colour
/// texture reference and `root_ext` in the root's extensions (a light on the node if so).
fn triangle_gltf(
    buffer_uri: &str,
    mesh_name: &str,
    texture_ext: &str,
    root_ext: &str,
) -> (Vec<u8>, String) {
    gltf_with(buffer_uri, mesh_name, texture_ext, root_ext, [0, 1, 2])
}

/// An untextured triangle whose third index is out of range, with its mesh named `name`
/// (JSON-escaped already).
fn triangle_gltf_bad_index(name: &str) -> (Vec<u8>, String) {
    let bytes = triangle_bytes([0, 1, 7]);
    let uri = format!(
        "\"uri\":\"data:application/octet-stream;base64,{}\"",
        fixtures::base64(&bytes)
    );
    gltf_with(&uri, name, "", "", [0, 1, 7])
}

fn gltf_with(
    buffer_uri: &str,
    mesh_name: &str,
    texture_ext: &str,
    root_ext: &str,
    indices: [u32; 3],
) -> (Vec<u8>, String) {
    let bytes = triangle_bytes(indices);
    let texture = if texture_ext.is_empty() {
        String::new()
    } else {
        format!(",{texture_ext}")
    };
    let (used, root, node_ext) = match (texture_ext.is_empty(), root_ext.is_empty()) {
        (true, true) => (String::new(), String::new(), String::new()),
        (false, _) => (
            r#""extensionsUsed":["KHR_texture_transform"],"#.to_owned(),
            String::new(),
            String::new(),
        ),
        (true, false) => {
            let count = root_ext.matches("\"type\"").count();
            let nodes: Vec<String> = (0..count)
                .map(|i| {
                    format!(
                        r#"{{"translation":[0,0,{}],"extensions":{{"KHR_lights_punctual":{{"light":{i}}}}}}}"#,
                        2 + i
                    )
                })
                .collect();
            (
                r#""extensionsUsed":["KHR_lights_punctual"],"#.to_owned(),
                format!(r#""extensions":{{{root_ext}}},"#),
                format!(",{}", nodes.join(",")),
            )
        }
    };
    let light_nodes: Vec<String> = (1..=root_ext.matches("\"type\"").count())
        .map(|i| i.to_string())
        .collect();
    let scene_nodes = std::iter::once("0".to_owned())
        .chain(light_nodes)
        .collect::<Vec<_>>()
        .join(",");
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},{used}{root}
"buffers":[{{"byteLength":{len},{buffer_uri}}}],
"bufferViews":[{{"buffer":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":24}},{{"buffer":0,"byteOffset":60,"byteLength":12}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
{{"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}},
{{"bufferView":2,"componentType":5125,"count":3,"type":"SCALAR"}}],
"images":[{{"uri":"tex.png"}}],"textures":[{{"source":0}}],
"materials":[{{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":0{texture}}}}}}}],
"meshes":[{{"name":"{mesh_name}","primitives":[{{"attributes":{{"POSITION":0,"TEXCOORD_0":1}},"indices":2,"material":0}}]}}],
"nodes":[{{"mesh":0}}{node_ext}],"scenes":[{{"nodes":[{scene_nodes}]}}]}}"#,
        len = bytes.len(),
    );
    (bytes, json)
}
