//! Writes the fuzz targets' seed corpora: small valid inputs of every kind each target reads,
//! made here rather than downloaded, so a fresh checkout can start fuzzing at once.
//!
//! `cargo run -p relief-fuzz-seeds -- CORPUS_DIR` fills `CORPUS_DIR/TARGET/`.

#[path = "../../../crates/relief-core/tests/load/builders.rs"]
mod builders;

use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::{
    DynamicImage, ImageBuffer, ImageFormat, Luma, LumaA, Rgb, Rgb32FImage, Rgba, Rgba32FImage,
};

/// A bump in the middle of a `size × size` map: its height and its OpenGL normal.
fn bump(size: u32) -> (Vec<f32>, Vec<[f32; 3]>) {
    let h = |x: f32, y: f32| {
        let (dx, dy) = (x / size as f32 - 0.5, y / size as f32 - 0.5);
        (-(dx * dx + dy * dy) * 12.0).exp()
    };
    let mut heights = Vec::new();
    let mut normals = Vec::new();
    for y in 0..size {
        for x in 0..size {
            let (xf, yf) = (x as f32, y as f32);
            heights.push(h(xf, yf));
            let gx = (h(xf + 1.0, yf) - h(xf - 1.0, yf)) * 0.5 * size as f32 * 0.2;
            let gy = (h(xf, yf - 1.0) - h(xf, yf + 1.0)) * 0.5 * size as f32 * 0.2;
            let len = (gx * gx + gy * gy + 1.0).sqrt();
            normals.push([-gx / len, -gy / len, 1.0 / len]);
        }
    }
    (heights, normals)
}

fn images() -> Vec<(String, DynamicImage)> {
    let mut out = Vec::new();
    for size in [1u32, 3, 8, 17] {
        let (heights, normals) = bump(size);
        let q8 = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        let q16 = |v: f32| (v.clamp(0.0, 1.0) * 65535.0).round() as u16;
        let enc = |n: [f32; 3]| n.map(|c| c * 0.5 + 0.5);
        let grey8 = ImageBuffer::from_fn(size, size, |x, y| {
            Luma([q8(heights[(y * size + x) as usize])])
        });
        let grey16 = ImageBuffer::from_fn(size, size, |x, y| {
            Luma([q16(heights[(y * size + x) as usize])])
        });
        let grey_alpha = ImageBuffer::from_fn(size, size, |x, y| {
            LumaA([q8(heights[(y * size + x) as usize]), 200])
        });
        let normal8 = ImageBuffer::from_fn(size, size, |x, y| {
            Rgb(enc(normals[(y * size + x) as usize]).map(q8))
        });
        let normal_rgba16 = ImageBuffer::from_fn(size, size, |x, y| {
            let [r, g, b] = enc(normals[(y * size + x) as usize]).map(q16);
            Rgba([r, g, b, 65535])
        });
        let colour = ImageBuffer::from_fn(size, size, |x, y| {
            Rgba([(x * 40) as u8, (y * 40) as u8, 128, 255])
        });
        let float_rgb: Rgb32FImage = ImageBuffer::from_fn(size, size, |x, y| {
            Rgb(enc(normals[(y * size + x) as usize]).map(|c| c * 3.0))
        });
        let float_rgba: Rgba32FImage = ImageBuffer::from_fn(size, size, |x, y| {
            let [r, g, b] = enc(normals[(y * size + x) as usize]);
            Rgba([r, g, b, 1.0])
        });
        out.push((format!("grey8-{size}"), DynamicImage::ImageLuma8(grey8)));
        out.push((format!("grey16-{size}"), DynamicImage::ImageLuma16(grey16)));
        out.push((
            format!("greyalpha-{size}"),
            DynamicImage::ImageLumaA8(grey_alpha),
        ));
        out.push((format!("normal8-{size}"), DynamicImage::ImageRgb8(normal8)));
        out.push((
            format!("normal16-{size}"),
            DynamicImage::ImageRgba16(normal_rgba16),
        ));
        out.push((format!("colour-{size}"), DynamicImage::ImageRgba8(colour)));
        out.push((
            format!("float-rgb-{size}"),
            DynamicImage::ImageRgb32F(float_rgb),
        ));
        out.push((
            format!("float-rgba-{size}"),
            DynamicImage::ImageRgba32F(float_rgba),
        ));
    }
    out
}

/// The file bytes of `img` in every format that can hold it, with the texture target's
/// selector for that format's extension.
fn encodings(img: &DynamicImage) -> Vec<(u8, &'static str, Vec<u8>)> {
    let formats = [
        (0u8, "png", ImageFormat::Png),
        (1, "jpg", ImageFormat::Jpeg),
        (2, "tga", ImageFormat::Tga),
        (3, "hdr", ImageFormat::Hdr),
        (4, "exr", ImageFormat::OpenExr),
    ];
    let mut out = Vec::new();
    for (selector, ext, format) in formats {
        let converted = match format {
            ImageFormat::Jpeg => DynamicImage::ImageRgb8(img.to_rgb8()),
            ImageFormat::Hdr => DynamicImage::ImageRgb32F(img.to_rgb32f()),
            ImageFormat::OpenExr => DynamicImage::ImageRgba32F(img.to_rgba32f()),
            ImageFormat::Tga if img.color().bytes_per_pixel() > 4 => {
                DynamicImage::ImageRgba8(img.to_rgba8())
            }
            ImageFormat::Png if img.color().has_color() && img.color().bytes_per_pixel() > 8 => {
                DynamicImage::ImageRgba16(img.to_rgba16())
            }
            _ => img.clone(),
        };
        let mut bytes = Vec::new();
        if converted
            .write_to(&mut Cursor::new(&mut bytes), format)
            .is_ok()
        {
            out.push((selector, ext, bytes));
        }
    }
    out
}

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::write(dir.join(name), bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
}

const COMPANION: &str = "\n#--companion--\n";

const QUAD_OBJ: &str =
    "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n";

fn obj_seeds() -> Vec<(String, String)> {
    let mtl = "newmtl wall\nKd 0.8 0.7 0.6\nKs 0.2 0.2 0.2\nNs 32\nd 1\nmap_Kd tex.png\nmap_Bump -bm 0.5 grey.png\nnorm tex.png\ndisp grey.png\n\nnewmtl plain\nKd 1 0 0\nillum 2\n";
    let bodies = [
        ("triangles", format!("{QUAD_OBJ}f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")),
        ("quad-face", format!("{QUAD_OBJ}f 1/1/1 2/2/1 3/3/1 4/4/1\n")),
        ("negative", format!("{QUAD_OBJ}f -4/-4/-1 -3/-3/-1 -2/-2/-1\n")),
        ("no-normals", format!("{QUAD_OBJ}s 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")),
        ("positions-only", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nf 1 2 3\nf 2 4 3\n".to_owned()),
        ("materials", format!("mtllib model.mtl\n{QUAD_OBJ}o a\nusemtl wall\nf 1/1/1 2/2/1 3/3/1\ng b\nusemtl plain\nf 1//1 3//1 4//1\n")),
        ("mirrored-uv", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 0 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 0\nf 1/1 2/2 3/3\nf 2/2 4/4 3/3\nmtllib model.mtl\nusemtl wall\n".to_owned()),
    ];
    bodies
        .into_iter()
        .map(|(name, body)| {
            let text = if body.contains("mtllib") {
                format!("{body}{COMPANION}{mtl}")
            } else {
                body
            };
            (name.to_owned(), text)
        })
        .collect()
}

fn gltf_seeds() -> Vec<(String, Vec<u8>)> {
    use builders::{BufferMode, Gltf, Prim};
    use serde_json::json;
    let mut out = Vec::new();
    let dir = std::env::temp_dir().join(format!("relief-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary folder");

    let mut plain = Gltf::new();
    let p = Prim::quad().write(&mut plain);
    let m = plain.mesh(vec![p]);
    plain.node(json!({ "mesh": m, "translation": [0.0, 1.0, 0.0] }), true);

    let mut mapped = Gltf::new();
    let tex = mapped.image_in_buffer(&builders::png(2, 2, &[128, 128, 255, 255].repeat(4)));
    let t = mapped.texture(tex);
    let mat = mapped.material(json!({
        "pbrMetallicRoughness": { "baseColorTexture": { "index": t }, "baseColorFactor": [1, 0.5, 0.5, 1] },
        "normalTexture": { "index": t, "scale": 0.8 },
        "doubleSided": true
    }));
    let mut prim = Prim::quad();
    prim.material = Some(mat);
    prim.tangents = Some(vec![[1.0, 0.0, 0.0, 1.0]; 4]);
    let p = prim.write(&mut mapped);
    let m = mapped.mesh(vec![p]);
    let child = mapped.node(json!({ "mesh": m, "scale": [-1.0, 1.0, 1.0] }), false);
    mapped.node(
        json!({ "children": [child], "rotation": [0.0, 0.7071, 0.0, 0.7071] }),
        true,
    );

    let mut uri = Gltf::new();
    let img = uri.image_uri("tex.png");
    let t = uri.texture(img);
    let mat =
        uri.material(json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": t } } }));
    let mut prim = Prim::quad();
    prim.material = Some(mat);
    prim.indices = None;
    prim.normals = None;
    let p = prim.write(&mut uri);
    let m = uri.mesh(vec![p]);
    uri.node(
        json!({ "mesh": m, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1] }),
        true,
    );

    for (name, doc) in [("plain", &plain), ("mapped", &mapped), ("uri", &uri)] {
        let mut glb = vec![1u8];
        glb.extend(doc.glb_bytes());
        out.push((format!("{name}.glb"), glb));
        let path = doc.write_gltf(&dir, name, BufferMode::DataUri);
        let mut gltf = vec![0u8];
        gltf.extend(std::fs::read(&path).expect("written"));
        out.push((format!("{name}-data.gltf"), gltf));
        let path = doc.write_gltf(&dir, "model", BufferMode::External);
        let mut gltf = vec![0u8];
        gltf.extend(std::fs::read(&path).expect("written"));
        gltf.extend_from_slice(COMPANION.as_bytes());
        gltf.extend(std::fs::read(dir.join("model.bin")).expect("written"));
        out.push((format!("{name}-external.gltf"), gltf));
    }
    std::fs::remove_dir_all(&dir).ok();
    out
}

fn scene_seeds() -> Vec<(String, String)> {
    let showcase = include_str!("../../../examples/scenes/showcase.toml")
        .replace("size = 256", "size = 16")
        .replace("size = [1280, 720]", "size = [64, 48]");
    let small = r#"
[camera]
position = [0.0, 1.0, 3.0]
fov_deg = 50

[render]
size = [32, 32]
msaa = 1

[[lights]]
kind = "point"
position = [1.0, 2.0, 2.0]

[materials.m]
albedo_map = "tex.png"
normal_map = { file = "tex.png", convention = "directx", strength = 0.5 }
height_map = { file = "grey.png", kind = "depth", scale = 0.05 }
parallax = { method = "relief", min_layers = 4, max_layers = 16, refine_steps = 3 }

[[objects]]
primitive = "quad"
material = "m"

[[objects]]
model = "quad.obj"
translate = [1.0, 0.0, 0.0]

[[objects]]
model = "quad.glb"
scale = [1.0, 2.0, 1.0]
rotate_deg = [0, 45, 0]

[[objects]]
model = "quad.glb"
animation = 0
time = 0.5
"#;
    let procedural = r#"
[materials.p]
albedo_map = { procedural = { kind = "cobblestones", size = 8, seed = 3 } }
height_map = { procedural = { kind = "rivets", size = 8, seed = 3 }, kind = "height", scale = 0.02 }
parallax = { method = "occlusion" }

[[objects]]
primitive = "torus"
segments = 8
sides = 4
material = "p"
"#;
    vec![
        ("showcase".to_owned(), showcase),
        ("small".to_owned(), small.to_owned()),
        ("procedural".to_owned(), procedural.to_owned()),
    ]
}

/// The `tangents` target's seeds (selector: bits 0–1 the format, bit 2 the method) and the
/// `scene_models` target's (a scene naming `model.EXT`, then the model after the marker).
fn model_seeds(tangents: &Path, scene_models: &Path) -> usize {
    let mut count = 0;
    let mut models: Vec<(String, u8, Vec<u8>)> = obj_seeds()
        .into_iter()
        .map(|(name, text)| (format!("{name}.obj"), 0, text.into_bytes()))
        .collect();
    // The gltf target's selector is 0 for .gltf and 1 for .glb; here they are 1 and 2.
    models.extend(
        gltf_seeds()
            .into_iter()
            .map(|(name, bytes)| (name, bytes[0] + 1, bytes[1..].to_vec())),
    );
    let ext = ["obj", "gltf", "glb"];
    for (name, format, bytes) in &models {
        for method in [0u8, 4] {
            let mut seed = vec![format | method];
            seed.extend_from_slice(bytes);
            write(tangents, &format!("m{method}-{name}"), &seed);
            count += 1;
        }
        let scene = format!(
            "[materials.rock]\nnormal_map = \"tex.png\"\n\n[[objects]]\nmodel = \"model.{}\"\n\n\
             [[objects]]\nmodel = \"model.{}\"\ntranslate = [2.0, 0.0, 0.0]\nscale = [1.0, -1.0, 1.0]\n",
            ext[*format as usize], ext[*format as usize]
        );
        let mut seed = vec![*format];
        seed.extend_from_slice(scene.as_bytes());
        seed.extend_from_slice(COMPANION.as_bytes());
        seed.extend_from_slice(bytes);
        write(scene_models, name, &seed);
        count += 1;
    }
    count
}

fn main() {
    let root = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "corpus".into()));
    let texture = root.join("texture");
    let doctor = root.join("doctor");
    let (obj, gltf, scene) = (root.join("obj"), root.join("gltf"), root.join("scene"));
    let (tangents, scene_models) = (root.join("tangents"), root.join("scene_models"));
    for d in [&texture, &doctor, &obj, &gltf, &scene, &tangents, &scene_models] {
        std::fs::create_dir_all(d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
    }
    let mut count = 0;
    for (name, img) in images() {
        for (selector, ext, bytes) in encodings(&img) {
            // The texture target's roles cycle every 7 selectors: seed two of them.
            for role in [0u8, 1] {
                let mut seed = vec![selector + role * 7];
                seed.extend_from_slice(&bytes);
                write(&texture, &format!("{name}-r{role}.{ext}"), &seed);
                count += 1;
            }
            if ext == "png" || ext == "tga" {
                // Doctor mode byte: kind in bits 0–1, file (bit 2 clear), TGA in bit 6.
                let tga = if ext == "tga" { 0x40 } else { 0 };
                for kind in [0u8, 1, 2] {
                    let mut seed = vec![kind | tga];
                    seed.extend_from_slice(&bytes);
                    write(&doctor, &format!("{name}-k{kind}.{ext}"), &seed);
                    count += 1;
                }
            }
        }
        // Raw-texel doctor seeds: bit 2 set, precision in bits 3–4, then a width byte.
        let raw = img.to_rgba8();
        let mut seed = vec![0x04 | 0x01, raw.width() as u8 - 1];
        seed.extend_from_slice(raw.as_raw());
        write(&doctor, &format!("{name}-raw8"), &seed);
        let f = img.to_rgba32f();
        let mut seed = vec![0x04 | (2 << 3), f.width() as u8 - 1];
        seed.extend(f.as_raw().iter().flat_map(|v| v.to_le_bytes()));
        write(&doctor, &format!("{name}-rawf32"), &seed);
        count += 2;
    }
    for (name, text) in obj_seeds() {
        write(&obj, &format!("{name}.obj"), text.as_bytes());
        count += 1;
    }
    for (name, bytes) in gltf_seeds() {
        write(&gltf, &name, &bytes);
        count += 1;
    }
    for (name, text) in scene_seeds() {
        write(&scene, &format!("{name}.toml"), text.as_bytes());
        count += 1;
    }
    count += model_seeds(&tangents, &scene_models);
    println!("wrote {count} seeds under {}", root.display());
}
