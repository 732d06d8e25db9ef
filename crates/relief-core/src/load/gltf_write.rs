//! A glTF model written back as GLB with generated tangents: what `relief tangents -o` does.
//!
//! The file's JSON is kept as it is — nodes, materials, animations, skins, extras and
//! extensions relief does not understand — and only what the tangents need changes:
//! * every buffer (GLB chunk, data URI or file) goes into the one binary chunk, buffer views
//!   rebased onto it; images stored as files are embedded in it too;
//! * each triangle primitive gets a `TANGENT` accessor (MikkTSpace by default) and, where it
//!   had none, a `NORMAL` accessor (smooth, averaged per vertex, so that no vertex splits for
//!   it). Where generation split vertices (mirrored UV seams), every attribute and morph target
//!   of the primitive is copied, byte for byte, onto the new vertices and the primitive gets
//!   new indices; strips and fans become lists. The old accessors stay, unused.
//!
//! What cannot be kept is said, one warning each: a primitive with sparse attributes, one
//! without the UVs its normal map reads, or with a compressed-mesh extension (the extension is
//! dropped from that primitive, its uncompressed fallback data used).
//!
//! Tangents are generated as the loader uses them: from `(u, 1 − v)` UVs, `w` written as is
//! (see [`super::gltf`] for why that is glTF's convention).

use std::path::Path;

use glam::{Vec2, Vec3};
use gltf::mesh::Mode;
use serde_json::{Value, json};

use super::gltf_data::{read_elements, read_floats, read_indices, read_uri, split_glb};
use super::gltf_document::{load_buffers, parse_document};
use super::paths::AssetRoot;
use super::{LoadError, LoadOptions, read_file};
use crate::mesh::Mesh;
use crate::tangents::{TangentMethod, generate_tangents_tracked};

/// Extensions whose data would no longer match a primitive whose vertices changed.
const COMPRESSED_MESH: &[&str] = &["KHR_draco_mesh_compression", "EXT_meshopt_compression"];

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;

/// The GLB and what went into it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GlbWritten {
    /// The GLB file's bytes.
    pub bytes: Vec<u8>,
    /// Primitives that got new tangents.
    pub primitives_written: usize,
    /// Of those, primitives that also got normals.
    pub normals_generated: usize,
    /// What was left out or changed beyond the tangents, one line each (also logged).
    pub warnings: Vec<String>,
}

/// Reads a `.gltf` or `.glb` under the loader's checks and returns it as GLB bytes with
/// tangents made by `method`.
pub fn glb_with_tangents(
    path: &Path,
    opts: &LoadOptions,
    method: TangentMethod,
) -> Result<GlbWritten, LoadError> {
    let root = AssetRoot::for_file(path, opts.allow_outside_paths)?;
    let file = path.display().to_string();
    let format = |message: String| LoadError::Format {
        file: file.clone(),
        message,
    };
    let bytes = read_file(path)?;
    let (json_bytes, bin) = if bytes.starts_with(b"glTF") {
        split_glb(&bytes).map_err(format)?
    } else {
        (&bytes[..], None)
    };
    let doc = parse_document(json_bytes, &file)?;
    if let Some(ext) = doc
        .extensions_used()
        .find(|e| *e == "EXT_meshopt_compression")
    {
        return Err(LoadError::Unsupported {
            file,
            what: format!("writing back a file that uses {ext}"),
        });
    }
    let buffers = load_buffers(&doc, bin, path, &root, &file)?;
    let mut json: Value =
        serde_json::from_slice(json_bytes).map_err(|e| format(format!("invalid JSON: {e}")))?;
    let mut w = Writer {
        file: file.clone(),
        view_base: json["bufferViews"].as_array().map_or(0, Vec::len),
        accessor_base: json["accessors"].as_array().map_or(0, Vec::len),
        file_accessors: json["accessors"].as_array().cloned().unwrap_or_default(),
        bin: Vec::new(),
        views: Vec::new(),
        accessors: Vec::new(),
        out: GlbWritten::default(),
    };

    // Every buffer into the one binary chunk, views rebased.
    let bases: Vec<usize> = doc
        .buffers()
        .map(|b| w.append(&buffers[b.index()][..b.length()]))
        .collect();
    for view in array(&mut json, "bufferViews") {
        let b = view["buffer"].as_u64().unwrap_or(0) as usize;
        let offset = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        view["buffer"] = json!(0);
        view["byteOffset"] = json!(bases[b] + offset);
    }
    embed_images(&mut w, &doc, &mut json, path, &root)?;

    for mesh in doc.meshes() {
        for prim in mesh.primitives() {
            let element = format!("mesh {} primitive {}", mesh.index(), prim.index());
            let Some(change) = w.primitive(&prim, &buffers, method, &element)? else {
                continue;
            };
            let p = &mut json["meshes"][mesh.index()]["primitives"][prim.index()];
            change.apply(p);
            if let Some(exts) = p.get_mut("extensions").and_then(Value::as_object_mut) {
                for name in COMPRESSED_MESH {
                    if exts.remove(*name).is_some() {
                        w.warn(format!(
                            "{element}: {name} dropped (its compressed data no longer matches)"
                        ));
                    }
                }
            }
        }
    }
    let views = std::mem::take(&mut w.views);
    let accessors = std::mem::take(&mut w.accessors);
    array(&mut json, "bufferViews").extend(views);
    array(&mut json, "accessors").extend(accessors);
    if w.bin.is_empty() {
        if let Some(o) = json.as_object_mut() {
            o.remove("buffers");
        }
    } else {
        json["buffers"] = json!([{ "byteLength": w.bin.len() }]);
    }
    let text = serde_json::to_vec(&json).map_err(|e| format(format!("cannot encode JSON: {e}")))?;
    w.out.bytes = glb(&text, &w.bin);
    Ok(w.out)
}

/// The array `json[key]`, created empty when missing.
fn array<'a>(json: &'a mut Value, key: &str) -> &'a mut Vec<Value> {
    if !json[key].is_array() {
        json[key] = json!([]);
    }
    json[key].as_array_mut().expect("just made an array")
}

/// What a primitive's JSON gets.
struct Change {
    /// Attribute name → accessor index, replacing or adding.
    attributes: Vec<(String, usize)>,
    /// Morph target `k`'s attributes, replaced.
    targets: Vec<Vec<(String, usize)>>,
    indices: Option<usize>,
}

impl Change {
    fn apply(self, p: &mut Value) {
        for (name, acc) in self.attributes {
            p["attributes"][name] = json!(acc);
        }
        for (k, attrs) in self.targets.into_iter().enumerate() {
            for (name, acc) in attrs {
                p["targets"][k][name] = json!(acc);
            }
        }
        if let Some(i) = self.indices {
            p["indices"] = json!(i);
            if let Some(o) = p.as_object_mut() {
                o.remove("mode");
            }
        }
    }
}

struct Writer {
    file: String,
    /// Views and accessors already in the file: new ones are numbered after them.
    view_base: usize,
    accessor_base: usize,
    /// The file's accessors as written, copied for remapped versions.
    file_accessors: Vec<Value>,
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    out: GlbWritten,
}

impl Writer {
    fn warn(&mut self, message: String) {
        let message = format!("{}: {message}", self.file);
        log::warn!("{message}");
        self.out.warnings.push(message);
    }

    /// Appends bytes at a 4-byte boundary; returns their offset.
    fn append(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        offset
    }

    /// A new buffer view; returns its index.
    fn view(&mut self, bytes: &[u8], stride: Option<usize>, target: u32) -> usize {
        let offset = self.append(bytes);
        let mut v = json!({ "buffer": 0, "byteOffset": offset, "byteLength": bytes.len() });
        if let Some(s) = stride {
            v["byteStride"] = json!(s);
        }
        if target != 0 {
            v["target"] = json!(target);
        }
        self.views.push(v);
        self.view_base + self.views.len() - 1
    }

    fn accessor(&mut self, v: Value) -> usize {
        self.accessors.push(v);
        self.accessor_base + self.accessors.len() - 1
    }

    /// A float accessor of `ty` ("VEC3", "VEC4") over tightly packed `data`.
    fn floats(&mut self, data: &[f32], ty: &str) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_le_bytes()).collect();
        let count = data.len() / if ty == "VEC3" { 3 } else { 4 };
        let view = self.view(&bytes, None, ARRAY_BUFFER);
        self.accessor(json!({ "bufferView": view, "componentType": FLOAT,
                              "count": count, "type": ty }))
    }

    /// A copy of accessor `acc` with element `i` taken from element `origin[i]`; every field
    /// but its data (type, normalisation, min/max, name) kept.
    fn remapped(
        &mut self,
        acc: &gltf::Accessor,
        buffers: &[Vec<u8>],
        origin: &[u32],
        invalid: impl Fn(String) -> LoadError,
    ) -> Result<usize, LoadError> {
        let (data, elem) = read_elements(acc, buffers).map_err(&invalid)?;
        // Vertex attributes must start on 4-byte boundaries, element after element.
        let stride = elem.next_multiple_of(4);
        let mut bytes = vec![0u8; origin.len() * stride];
        for (dst, &o) in bytes.chunks_exact_mut(stride).zip(origin) {
            let o = o as usize;
            let src = data.get(o * elem..(o + 1) * elem).ok_or_else(|| {
                invalid(format!(
                    "accessor {} has fewer elements than POSITION",
                    acc.index()
                ))
            })?;
            dst[..elem].copy_from_slice(src);
        }
        let view = self.view(&bytes, (stride != elem).then_some(stride), ARRAY_BUFFER);
        let mut v = self
            .file_accessors
            .get(acc.index())
            .cloned()
            .unwrap_or_default();
        v["bufferView"] = json!(view);
        v["byteOffset"] = json!(0);
        v["count"] = json!(origin.len());
        Ok(self.accessor(v))
    }

    /// Tangents (and normals) for one primitive; `None` when it is left as it is.
    fn primitive(
        &mut self,
        prim: &gltf::Primitive,
        buffers: &[Vec<u8>],
        method: TangentMethod,
        element: &str,
    ) -> Result<Option<Change>, LoadError> {
        if !matches!(
            prim.mode(),
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            return Ok(None);
        }
        let file = self.file.clone();
        let invalid = |message: String| LoadError::Invalid {
            file: file.clone(),
            element: element.to_owned(),
            message,
        };
        let uv_set = prim
            .material()
            .normal_texture()
            .map_or(0, |t| t.tex_coord());
        let (Some(pos), Some(uv)) = (
            prim.get(&gltf::Semantic::Positions),
            prim.get(&gltf::Semantic::TexCoords(uv_set)),
        ) else {
            self.warn(format!(
                "{element}: no POSITION or TEXCOORD_{uv_set}; written without tangents"
            ));
            return Ok(None);
        };
        let sparse = prim.attributes().any(|(_, a)| a.sparse().is_some())
            || prim.morph_targets().any(|t| {
                t.positions()
                    .or(t.normals())
                    .is_some_and(|a| a.sparse().is_some())
            });
        if sparse {
            self.warn(format!(
                "{element}: sparse attributes are not rewritten; written without tangents"
            ));
            return Ok(None);
        }
        let positions = read_floats::<3>(&pos, buffers).map_err(&invalid)?;
        let n = positions.len();
        let normals = match prim.get(&gltf::Semantic::Normals) {
            Some(acc) => Some(read_floats::<3>(&acc, buffers).map_err(&invalid)?),
            None => None,
        };
        let uvs = read_floats::<2>(&uv, buffers).map_err(&invalid)?;
        let raw = match prim.indices() {
            Some(acc) => read_indices(&acc, buffers).map_err(&invalid)?,
            None => (0..n as u32).collect(),
        };
        let indices = list_indices(prim.mode(), raw);
        let mut mesh = Mesh {
            positions: positions.into_iter().map(Vec3::from).collect(),
            normals: normals.as_ref().map_or_else(
                || vec![Vec3::Z; n],
                |v| v.iter().map(|&a| a.into()).collect(),
            ),
            uvs: uvs
                .into_iter()
                .map(|[u, v]| Vec2::new(u, 1.0 - v))
                .collect(),
            tangents: None,
            colors: None,
            indices,
        };
        let mesh_err = |source| LoadError::Mesh {
            file: file.clone(),
            element: element.to_owned(),
            source,
        };
        mesh.validate().map_err(mesh_err)?;
        let generate_normals = normals.is_none();
        if generate_normals {
            mesh.compute_smooth_normals();
        }
        let (_, origin) = generate_tangents_tracked(&mut mesh, method)
            .map_err(|e| invalid(format!("tangents: {e}")))?;
        let mut change = Change {
            attributes: Vec::new(),
            targets: Vec::new(),
            indices: None,
        };
        let split = origin.len() != n;
        if split || prim.mode() != Mode::Triangles || prim.indices().is_none() {
            let bytes: Vec<u8> = mesh.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
            let view = self.view(&bytes, None, ELEMENT_ARRAY_BUFFER);
            let acc = self.accessor(json!({ "bufferView": view, "componentType": UNSIGNED_INT,
                        "count": mesh.indices.len(), "type": "SCALAR" }));
            change.indices = Some(acc);
        }
        if split {
            for (semantic, acc) in prim.attributes() {
                let name = semantic.to_string();
                if name == "TANGENT" || (name == "NORMAL" && generate_normals) {
                    continue;
                }
                let a = self.remapped(&acc, buffers, &origin, invalid)?;
                change.attributes.push((name, a));
            }
            for target in prim.morph_targets() {
                let mut attrs = Vec::new();
                for (name, acc) in [
                    ("POSITION", target.positions()),
                    ("NORMAL", target.normals()),
                    ("TANGENT", target.tangents()),
                ] {
                    if let Some(acc) = acc {
                        let a = self.remapped(&acc, buffers, &origin, invalid)?;
                        attrs.push((name.to_owned(), a));
                    }
                }
                change.targets.push(attrs);
            }
        }
        if generate_normals {
            let data: Vec<f32> = mesh.normals.iter().flat_map(|v| v.to_array()).collect();
            let a = self.floats(&data, "VEC3");
            change.attributes.push(("NORMAL".to_owned(), a));
            self.out.normals_generated += 1;
        }
        let tangents = mesh.tangents.as_deref().unwrap_or_default();
        let data: Vec<f32> = tangents.iter().flat_map(|t| t.to_array()).collect();
        let a = self.floats(&data, "VEC4");
        change.attributes.push(("TANGENT".to_owned(), a));
        self.out.primitives_written += 1;
        Ok(Some(change))
    }
}

/// Strips and fans as triangle lists.
fn list_indices(mode: Mode, raw: Vec<u32>) -> Vec<u32> {
    match mode {
        Mode::TriangleStrip => (0..raw.len().saturating_sub(2))
            .flat_map(|i| {
                let odd = i % 2;
                [raw[i], raw[i + 1 + odd], raw[i + 2 - odd]]
            })
            .collect(),
        Mode::TriangleFan => (1..raw.len().saturating_sub(1))
            .flat_map(|i| [raw[i], raw[i + 1], raw[0]])
            .collect(),
        _ => raw,
    }
}

/// Images stored as files go into the binary chunk: the GLB must stand on its own wherever it
/// is written. An image whose type glTF cannot name stays a file reference, with a warning.
fn embed_images(
    w: &mut Writer,
    doc: &gltf::Document,
    json: &mut Value,
    path: &Path,
    root: &AssetRoot,
) -> Result<(), LoadError> {
    for image in doc.images() {
        let gltf::image::Source::Uri { uri, mime_type } = image.source() else {
            continue;
        };
        if uri.starts_with("data:") {
            continue;
        }
        let ext = Path::new(uri)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let mime = mime_type.map(str::to_owned).or(match ext.as_deref() {
            Some("png") => Some("image/png".to_owned()),
            Some("jpg" | "jpeg") => Some("image/jpeg".to_owned()),
            Some("ktx2") => Some("image/ktx2".to_owned()),
            Some("webp") => Some("image/webp".to_owned()),
            _ => None,
        });
        let Some(mime) = mime else {
            w.warn(format!(
                "image {} ({uri}): type unknown to glTF; left as a file reference, copy it \
                 beside the output",
                image.index()
            ));
            continue;
        };
        let element = format!("image {}", image.index());
        let bytes = read_uri(uri, path, root, "texture", &element)?;
        let view = w.view(&bytes, None, 0);
        let j = &mut json["images"][image.index()];
        if let Some(o) = j.as_object_mut() {
            o.remove("uri");
        }
        j["bufferView"] = json!(view);
        j["mimeType"] = json!(mime);
    }
    Ok(())
}

/// A GLB container: header, JSON chunk (space-padded), BIN chunk (zero-padded) if any.
fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |n: usize| n.next_multiple_of(4);
    let (json_len, bin_len) = (pad(json.len()), pad(bin.len()));
    let total = 12 + 8 + json_len + if bin.is_empty() { 0 } else { 8 + bin_len };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_len as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.resize(20 + json_len, b' ');
    if !bin.is_empty() {
        out.extend_from_slice(&(bin_len as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(bin);
        out.resize(total, 0);
    }
    out
}
