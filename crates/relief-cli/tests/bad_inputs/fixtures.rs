//! The broken inputs of the bad-input catalogue, written into a fresh temporary folder.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A scene that loads and renders: the input of the output-is-input case.
pub const OK_SCENE: &str = "[[objects]]\nprimitive = \"quad\"\n";

pub struct Fixtures {
    dir: tempfile::TempDir,
}

/// A file relief cannot read, and what it says about it.
pub struct Unreadable {
    pub name: &'static str,
    pub want_texture: String,
}

impl Fixtures {
    pub fn new() -> Self {
        let dir = tempfile::tempdir().expect("temporary folder");
        let fx = Self { dir };
        fx.images();
        fx.models();
        fx.scenes();
        fx.odd_files();
        fx.tangent_models();
        fx
    }

    pub fn dir(&self) -> &Path {
        self.dir.path()
    }

    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.dir().join(name);
        std::fs::write(&p, bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        p
    }

    fn images(&self) {
        let h = image::GrayImage::from_fn(16, 16, |x, y| image::Luma([(x * 16 + y) as u8]));
        let mut png = Vec::new();
        h.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .expect("encode");
        self.write("h.png", &png);
        let small = image::GrayImage::from_pixel(8, 8, image::Luma([128]));
        let mut small_png = Vec::new();
        small
            .write_to(
                &mut std::io::Cursor::new(&mut small_png),
                image::ImageFormat::Png,
            )
            .expect("encode");
        self.write("small.png", &small_png);
        std::fs::create_dir(self.dir().join("sub")).expect("sub folder");
        self.write("sub/h.png", &png);
        self.write("cut.png", &png[..100]);
        self.write("empty.png", b"");
        self.write("text.png", b"this is not an image\n");
        self.write("notes.bin", b"plain notes, no image magic\n");
        self.write("zero.png", png_claiming(0, 16));
        self.write("giant.png", png_claiming(100_000, 100_000));
        let mut weird = PathBuf::from(self.dir());
        weird.push(non_utf8_name());
        std::fs::write(weird, b"garbage, not a PNG").expect("non-UTF-8 name");
    }

    fn models(&self) {
        self.write("oob.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
        self.write(
            "nan.obj",
            "v 0 nan 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n",
        );
        self.write("empty.obj", "");
        // Vertex colours: a negative green at vertex 1, a NaN red at vertex 2.
        let coloured = "v 0 0 0 1 1 1\nv 1 0 0 0.5 -0.2 0.5\nv 0 1 0 nan 1 1\nf 1 2 3\n";
        self.write("dark-colour.obj", coloured.replace("nan", "1"));
        self.write(
            "no-mask.obj",
            "mtllib no-mask.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl leaf\nf 1/1 2/2 3/3\n",
        );
        self.write("no-mask.mtl", "newmtl leaf\nmap_d gone-mask.png\n");
        self.write("nan-colour.obj", coloured.replace("-0.2", "0.2"));
        self.write("model.fbx", "Kaydara FBX Binary");
        self.write(
            "cyclic.gltf",
            r#"{"asset":{"version":"2.0"},"nodes":[{"children":[1]},{"children":[0]}],"scenes":[{"nodes":[0]}]}"#,
        );
        let tri = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        self.write("oob.gltf", gltf(&tri, &[0, 1, 7], 3));
        let mut nan = tri;
        nan[3] = f32::NAN;
        self.write("nan.gltf", gltf(&nan, &[0, 1, 2], 3));
        self.write("huge.gltf", gltf(&tri, &[0, 1, 2], 1_000_000_000));
        self.write("skin.gltf", skinned_gltf(&tri, 5));
        let mut cut = b"glTF".to_vec();
        cut.extend(2u32.to_le_bytes());
        cut.extend(255u32.to_le_bytes());
        self.write("cut.glb", cut);
        let mut magic = b"GLTF".to_vec();
        magic.extend(2u32.to_le_bytes());
        magic.extend(20u32.to_le_bytes());
        magic.extend([0u8; 8]);
        self.write("magic.glb", magic);
    }

    fn scenes(&self) {
        self.write("ok.toml", OK_SCENE);
        self.write("syntax.toml", "[render\nsize = 1\n");
        self.write("unknown.toml", "[render]\nsizee = [1, 1]\n");
        self.write("latin1.toml", b"# caf\xe9\n[render]\n");
        self.write(
            "giant.toml",
            "[[objects]]\nprimitive = \"quad\"\nmaterial = { albedo_map = { procedural = { kind = \"bricks\", size = 100000 } } }\n",
        );
        self.write(
            "segments.toml",
            "[[objects]]\nprimitive = \"sphere\"\nsegments = 4000000000\n",
        );
        self.write(
            "shadow-bias.toml",
            "[[lights]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nshadows = true\nshadow = { bias = -1 }\n",
        );
        self.write("shadow-size.toml", "[render]\nshadow_map_size = 100000\n");
        self.write(
            "nan.toml",
            "[[objects]]\nprimitive = \"cube\"\ntranslate = [nan, 0.0, 0.0]\n",
        );
        self.write(
            "posed-cube.toml",
            "[[objects]]\nprimitive = \"cube\"\ntime = 1.5\n",
        );
        self.write(
            "missing-texture.toml",
            "[[objects]]\nprimitive = \"quad\"\nmaterial = { albedo_map = \"gone.png\" }\n",
        );
        self.write(
            "outside.toml",
            "[[objects]]\nprimitive = \"quad\"\nmaterial = { albedo_map = \"../h.png\" }\n",
        );
        self.write(
            "alpha.toml",
            "[[objects]]\nprimitive = \"quad\"\nmaterial = { alpha = 2, alpha_blend = true }\n",
        );
        self.write(
            "wrap.toml",
            "[[objects]]\nprimitive = \"quad\"\nmaterial = { wrap = \"mirrored\" }\n",
        );
        self.write(
            "cut-texture.toml",
            "[[objects]]\nprimitive = \"quad\"\nmaterial = { normal_map = \"cut.png\" }\n",
        );
    }

    /// OBJ files whose material libraries or textures `relief tangents` must refuse to open.
    fn tangent_models(&self) {
        let quad = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
        for (name, mtllib) in [
            ("mtl-device.obj", "/dev/zero"),
            ("mtl-fifo.obj", "fifo.mtl"),
            ("mtl-outside.obj", "../outside.mtl"),
            ("mtl-absolute.obj", "/etc/hostname"),
            ("mtl-short.obj", "short.mtl"),
            ("mtl-word.obj", "word.mtl"),
            ("map-fifo.obj", "map-fifo.mtl"),
            ("map-outside.obj", "map-outside.mtl"),
        ] {
            self.write(name, format!("mtllib {mtllib}\nusemtl m\n{quad}"));
        }
        mkfifo(&self.dir().join("fifo.mtl"));
        self.write("short.mtl", "newmtl m\nKd 0.5 0.5\n");
        self.write("word.mtl", "newmtl m\nKd red green blue\n");
        self.write("map-fifo.mtl", "newmtl m\nmap_Kd fifo.png\n");
        self.write("map-outside.mtl", "newmtl m\nnorm ../h.png\n");
    }

    fn odd_files(&self) {
        std::fs::create_dir(self.dir().join("dir.png")).expect("folder");
        mkfifo(&self.dir().join("fifo.png"));
        mkfifo(&self.dir().join("fifo.obj"));
    }

    /// A file that cannot be read: mode 000 where that stops reads, a FIFO where it does not
    /// (as root, permissions stop nothing).
    pub fn unreadable(&self) -> Unreadable {
        use std::os::unix::fs::PermissionsExt;
        let p = self.write("locked.png", b"locked");
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o000)).expect("chmod");
        if std::fs::read(&p).is_err() {
            return Unreadable {
                name: "locked.png",
                want_texture: "cannot read texture locked.png: Permission denied".into(),
            };
        }
        mkfifo(&self.dir().join("locked-fifo.png"));
        Unreadable {
            name: "locked-fifo.png",
            want_texture: "cannot read texture locked-fifo.png: it is not a regular file".into(),
        }
    }
}

/// `\xff\xfe.png`: not UTF-8, shown as two replacement characters.
pub fn non_utf8_name() -> OsString {
    use std::os::unix::ffi::OsStringExt;
    OsString::from_vec(b"\xff\xfe.png".to_vec())
}

pub fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(status.success(), "mkfifo {}", path.display());
}

/// Temporary files (relief's `.NAME.PID-N.tmp`) left in `dir`.
pub fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

/// Every regular file directly in `dir` (links followed), by name, with its bytes.
pub fn snapshot(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").path())
        .filter(|p| std::fs::metadata(p).is_ok_and(|m| m.is_file()))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).expect("read"))
        })
        .collect()
}

pub fn is_char_device(p: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::metadata(p).is_ok_and(|m| m.file_type().is_char_device())
}

/// A PNG signature and IHDR chunk claiming `width × height`, then an empty IDAT and IEND.
fn png_claiming(width: u32, height: u32) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 0, 0, 0, 0]);
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(
        &mut out,
        b"IDAT",
        &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01],
    );
    chunk(&mut out, b"IEND", &[]);
    out
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend((data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend(kind);
    out.extend(data);
    let crc = crc32(&out[start..]);
    out.extend(crc.to_be_bytes());
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A glTF with one triangle in a data URI: `positions` (xyz triples), `indices`, and the
/// POSITION accessor claiming `count` elements.
fn gltf(positions: &[f32], indices: &[u32], count: u64) -> String {
    let mut buf: Vec<u8> = positions.iter().flat_map(|f| f.to_le_bytes()).collect();
    let pos_len = buf.len();
    buf.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    format!(
        r#"{{"asset":{{"version":"2.0"}},
"buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{}"}}],
"bufferViews":[{{"buffer":0,"byteLength":{pos_len}}},{{"buffer":0,"byteOffset":{pos_len},"byteLength":{}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{count},"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
{{"bufferView":1,"componentType":5125,"count":{},"type":"SCALAR"}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
"nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}]}}"#,
        buf.len(),
        base64(&buf),
        buf.len() - pos_len,
        indices.len()
    )
}

/// A triangle skinned to one joint, every vertex hanging from joint index `joint` alone.
fn skinned_gltf(positions: &[f32], joint: u8) -> String {
    let mut buf: Vec<u8> = positions.iter().flat_map(|f| f.to_le_bytes()).collect();
    buf.extend([joint, 0, 0, 0].repeat(3));
    let weights = [1.0f32, 0.0, 0.0, 0.0].repeat(3);
    buf.extend(weights.iter().flat_map(|f| f.to_le_bytes()));
    format!(
        r#"{{"asset":{{"version":"2.0"}},
"buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{}"}}],
"bufferViews":[{{"buffer":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":12}},{{"buffer":0,"byteOffset":48,"byteLength":48}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
{{"bufferView":1,"componentType":5121,"count":3,"type":"VEC4"}},
{{"bufferView":2,"componentType":5126,"count":3,"type":"VEC4"}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"JOINTS_0":1,"WEIGHTS_0":2}}}}]}}],
"skins":[{{"joints":[1]}}],
"nodes":[{{"mesh":0,"skin":0}},{{}}],"scenes":[{{"nodes":[0,1]}}]}}"#,
        buf.len(),
        base64(&buf),
    )
}

pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}
