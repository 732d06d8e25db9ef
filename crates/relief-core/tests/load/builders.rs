//! Small writers of glTF (JSON + binary buffer), GLB and PNG files for the loader tests and the
//! load benchmark, so that no binary fixture needs committing.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

/// How a glTF document's binary buffer is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BufferMode {
    /// A `.bin` file beside the `.gltf`.
    External,
    /// A base64 `data:` URI inside the JSON.
    DataUri,
}

/// A glTF document being built: JSON with one binary buffer.
#[derive(Debug, Clone)]
pub struct Gltf {
    pub json: Value,
    pub bin: Vec<u8>,
}

impl Default for Gltf {
    fn default() -> Self {
        Self::new()
    }
}

impl Gltf {
    pub fn new() -> Self {
        Self {
            json: json!({
                "asset": { "version": "2.0" },
                "buffers": [], "bufferViews": [], "accessors": [], "meshes": [], "nodes": [],
                "materials": [], "textures": [], "images": [], "samplers": [],
                "scenes": [{ "nodes": [] }], "scene": 0
            }),
            bin: Vec::new(),
        }
    }

    /// Appends `v` to the root's `key` array (creating nothing: the array must exist).
    pub fn push(&mut self, key: &str, v: Value) -> usize {
        let arr = self.json[key].as_array_mut().expect("array");
        arr.push(v);
        arr.len() - 1
    }

    /// Appends raw bytes as a buffer view (4-byte aligned).
    pub fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.push(
            "bufferViews",
            json!({ "buffer": 0, "byteOffset": offset, "byteLength": bytes.len() }),
        )
    }

    /// A float accessor of `ty` ("SCALAR", "VEC2", "VEC3", "VEC4") with min/max.
    pub fn floats(&mut self, data: &[f32], ty: &str) -> usize {
        let n = match ty {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            _ => 4,
        };
        let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.view(&bytes);
        let mut min = vec![f32::INFINITY; n];
        let mut max = vec![f32::NEG_INFINITY; n];
        for c in data.chunks(n) {
            for k in 0..n {
                min[k] = min[k].min(c[k]);
                max[k] = max[k].max(c[k]);
            }
        }
        // JSON has no NaN: a NaN input gets 0 bounds (the loader must catch the data itself).
        let clean = |v: Vec<f32>| {
            v.into_iter()
                .map(|x| if x.is_finite() { x } else { 0.0 })
                .collect::<Vec<_>>()
        };
        self.push(
            "accessors",
            json!({ "bufferView": view, "componentType": 5126, "count": data.len() / n, "type": ty,
                    "min": clean(min), "max": clean(max) }),
        )
    }

    pub fn indices(&mut self, data: &[u32]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes);
        self.push("accessors", json!({ "bufferView": view, "componentType": 5125, "count": data.len(), "type": "SCALAR" }))
    }

    pub fn indices_u16(&mut self, data: &[u16]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes);
        self.push("accessors", json!({ "bufferView": view, "componentType": 5123, "count": data.len(), "type": "SCALAR" }))
    }

    pub fn mesh(&mut self, primitives: Vec<Value>) -> usize {
        self.push("meshes", json!({ "primitives": primitives }))
    }

    /// A node; when `root`, it is added to the scene's root list.
    pub fn node(&mut self, v: Value, root: bool) -> usize {
        let i = self.push("nodes", v);
        if root {
            self.json["scenes"][0]["nodes"]
                .as_array_mut()
                .expect("array")
                .push(json!(i));
        }
        i
    }

    pub fn material(&mut self, v: Value) -> usize {
        self.push("materials", v)
    }

    /// A PNG image stored in the binary buffer.
    pub fn image_in_buffer(&mut self, png: &[u8]) -> usize {
        let view = self.view(png);
        self.push(
            "images",
            json!({ "bufferView": view, "mimeType": "image/png" }),
        )
    }

    /// An image referenced by URI (a file name or a data URI).
    pub fn image_uri(&mut self, uri: &str) -> usize {
        self.push("images", json!({ "uri": uri }))
    }

    pub fn texture(&mut self, image: usize) -> usize {
        self.push("textures", json!({ "source": image }))
    }

    pub fn sampler(&mut self, v: Value) -> usize {
        self.push("samplers", v)
    }

    pub fn extension_used(&mut self, name: &str) {
        let used = self
            .json
            .as_object_mut()
            .expect("object")
            .entry("extensionsUsed")
            .or_insert(json!([]));
        used.as_array_mut().expect("array").push(json!(name));
    }

    /// Writes `name.gltf` (and `name.bin` when external) into `dir`.
    pub fn write_gltf(&self, dir: &Path, name: &str, mode: BufferMode) -> PathBuf {
        let mut json = self.json.clone();
        let uri = match mode {
            BufferMode::External => {
                std::fs::write(dir.join(format!("{name}.bin")), &self.bin).expect("write bin");
                format!("{name}.bin")
            }
            BufferMode::DataUri => {
                format!("data:application/octet-stream;base64,{}", base64(&self.bin))
            }
        };
        json["buffers"] = json!([{ "uri": uri, "byteLength": self.bin.len() }]);
        let path = dir.join(format!("{name}.gltf"));
        std::fs::write(&path, serde_json::to_vec_pretty(&json).expect("json")).expect("write gltf");
        path
    }

    /// The `.glb` bytes: header, JSON chunk, BIN chunk.
    pub fn glb_bytes(&self) -> Vec<u8> {
        self.glb_bytes_declaring(json!({ "byteLength": self.bin.len() }))
    }

    /// [`Gltf::glb_bytes`] with `buffer` as the buffer's entry (for broken declarations).
    pub fn glb_bytes_declaring(&self, buffer: Value) -> Vec<u8> {
        let mut json = self.json.clone();
        json["buffers"] = json!([buffer]);
        let mut j = serde_json::to_vec(&json).expect("json");
        while !j.len().is_multiple_of(4) {
            j.push(b' ');
        }
        let mut b = self.bin.clone();
        while !b.len().is_multiple_of(4) {
            b.push(0);
        }
        let total = 12 + 8 + j.len() + 8 + b.len();
        let mut out = Vec::with_capacity(total);
        out.extend(b"glTF");
        out.extend(2u32.to_le_bytes());
        out.extend((total as u32).to_le_bytes());
        out.extend((j.len() as u32).to_le_bytes());
        out.extend(0x4E4F_534Au32.to_le_bytes());
        out.extend(&j);
        out.extend((b.len() as u32).to_le_bytes());
        out.extend(0x004E_4942u32.to_le_bytes());
        out.extend(&b);
        out
    }

    pub fn write_glb(&self, dir: &Path, name: &str) -> PathBuf {
        let path = dir.join(format!("{name}.glb"));
        std::fs::write(&path, self.glb_bytes()).expect("write glb");
        path
    }
}

/// The attributes of a primitive to write.
#[derive(Debug, Clone, Default)]
pub struct Prim {
    pub positions: Vec<[f32; 3]>,
    pub normals: Option<Vec<[f32; 3]>>,
    pub uv0: Option<Vec<[f32; 2]>>,
    pub uv1: Option<Vec<[f32; 2]>>,
    pub tangents: Option<Vec<[f32; 4]>>,
    pub indices: Option<Vec<u32>>,
    pub material: Option<usize>,
}

impl Prim {
    /// A unit quad in the z = 0 plane facing +Z, with glTF UVs (v down the image: v = 0 at the
    /// top edge, y = +0.5).
    pub fn quad() -> Self {
        Self {
            positions: vec![
                [-0.5, -0.5, 0.0],
                [0.5, -0.5, 0.0],
                [0.5, 0.5, 0.0],
                [-0.5, 0.5, 0.0],
            ],
            normals: Some(vec![[0.0, 0.0, 1.0]; 4]),
            uv0: Some(vec![[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]),
            uv1: None,
            tangents: None,
            indices: Some(vec![0, 1, 2, 0, 2, 3]),
            material: None,
        }
    }

    /// Content like Khronos' `NormalTangentMirrorTest`: the front half of a unit cylinder
    /// around +Y (θ from −90° to 90°, `segments` columns each side, `rows` rows over y ∈ [−1, 1])
    /// whose left half mirrors the right half's UVs (u = 0.5 + |θ|/π), with the tangents an
    /// artist's baker would author: T = ∂P/∂u and w = −1 on the mirrored half, written as glTF
    /// does (v down the image). `welded` shares the seam column at θ = 0 between both halves
    /// (one vertex, two frames: generation must split it); otherwise each half is its own island.
    pub fn mirror_islands(segments: usize, rows: usize, welded: bool) -> Self {
        let mut p = Prim {
            normals: Some(Vec::new()),
            uv0: Some(Vec::new()),
            tangents: Some(Vec::new()),
            ..Default::default()
        };
        let mut indices = Vec::new();
        let columns = segments + 1;
        for side in [-1.0f32, 1.0] {
            let base = p.positions.len() as u32;
            for j in 0..=rows {
                for i in 0..columns {
                    let theta = side * i as f32 / segments as f32 * std::f32::consts::FRAC_PI_2;
                    let y = j as f32 / rows as f32 * 2.0 - 1.0;
                    let (s, c) = theta.sin_cos();
                    p.positions.push([s, y, c]);
                    p.normals.as_mut().unwrap().push([s, 0.0, c]);
                    let u = 0.5 + theta.abs() / std::f32::consts::PI;
                    p.uv0.as_mut().unwrap().push([u, (1.0 - y) / 2.0]);
                    // ∂P/∂θ = (c, 0, −s); u grows with |θ|.
                    p.tangents
                        .as_mut()
                        .unwrap()
                        .push([side * c, 0.0, -side * s, side]);
                }
            }
            let at = |i: usize, j: usize| -> u32 {
                if welded && side > 0.0 && i == 0 {
                    (j * columns) as u32 // the left half's seam vertex
                } else {
                    base + (j * columns + i) as u32
                }
            };
            for j in 0..rows {
                for i in 0..segments {
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                    // Counter-clockwise seen from outside: towards +θ on the right, −θ on the left.
                    if side > 0.0 {
                        indices.extend([a, b, c, a, c, d]);
                    } else {
                        indices.extend([b, a, d, b, d, c]);
                    }
                }
            }
        }
        p.indices = Some(indices);
        p
    }

    /// Writes the accessors and returns the primitive's JSON.
    pub fn write(&self, g: &mut Gltf) -> Value {
        let flat3 = |v: &Vec<[f32; 3]>| v.iter().flatten().copied().collect::<Vec<f32>>();
        let mut attributes = serde_json::Map::new();
        attributes.insert(
            "POSITION".into(),
            json!(g.floats(&flat3(&self.positions), "VEC3")),
        );
        if let Some(n) = &self.normals {
            attributes.insert("NORMAL".into(), json!(g.floats(&flat3(n), "VEC3")));
        }
        if let Some(uv) = &self.uv0 {
            let f: Vec<f32> = uv.iter().flatten().copied().collect();
            attributes.insert("TEXCOORD_0".into(), json!(g.floats(&f, "VEC2")));
        }
        if let Some(uv) = &self.uv1 {
            let f: Vec<f32> = uv.iter().flatten().copied().collect();
            attributes.insert("TEXCOORD_1".into(), json!(g.floats(&f, "VEC2")));
        }
        if let Some(t) = &self.tangents {
            let f: Vec<f32> = t.iter().flatten().copied().collect();
            attributes.insert("TANGENT".into(), json!(g.floats(&f, "VEC4")));
        }
        let mut p = json!({ "attributes": attributes });
        if let Some(i) = &self.indices {
            p["indices"] = json!(g.indices(i));
        }
        if let Some(m) = self.material {
            p["material"] = json!(m);
        }
        p
    }
}

/// Encodes RGBA8 pixels (rows top first) as PNG.
pub fn png(width: u32, height: u32, rgba: &[u8]) -> Vec<u8> {
    let img = image::RgbaImage::from_raw(width, height, rgba.to_vec()).expect("pixel count");
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("png");
    out.into_inner()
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

/// A GLB's JSON chunk.
pub fn glb_json(bytes: &[u8]) -> Value {
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    serde_json::from_slice(&bytes[20..20 + len]).unwrap()
}

/// Rewrites the GLB at `path` with `edit` applied to its JSON chunk, keeping its binary chunk.
pub fn edit_glb_json(path: &Path, edit: impl FnOnce(&mut Value)) {
    let bytes = std::fs::read(path).unwrap();
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let mut doc = glb_json(&bytes);
    edit(&mut doc);
    let mut json = serde_json::to_vec(&doc).unwrap();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let bin = &bytes[20 + len..];
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend(((20 + json.len() + bin.len()) as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(&json);
    out.extend(bin);
    std::fs::write(path, out).unwrap();
}
