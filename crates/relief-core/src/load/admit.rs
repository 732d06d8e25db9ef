//! What a load will hold, counted from headers and counts before anything is materialised,
//! and charged to the run's [`budget`](crate::budget): a 600-byte glTF may declare accessors of
//! 67 million zero-filled elements shared by several primitives, an OBJ of short face lines
//! expands tenfold, a scene line asks for a 16384² material. Each is refused up front with
//! what it would need.

use std::collections::{BTreeSet, HashMap};

use super::LoadError;
use crate::budget::{self, with_mips};
use crate::procedural::{ProceduralKind, generated_bytes};

/// Bytes of one vertex of a [`crate::mesh::Mesh`]: position, normal, uv, tangent.
pub(crate) const MESH_VERTEX_BYTES: u64 = 12 + 12 + 8 + 16;
/// Bytes of one vertex colour, in the mesh and in the renderer's colour buffer.
pub(crate) const COLOR_BYTES: u64 = 16;
/// The renderer's copy of a vertex (the same attributes in its vertex buffer); on a software
/// rasteriser it lives in the process too.
const GPU_VERTEX_BYTES: u64 = MESH_VERTEX_BYTES;

fn refused(file: &str, e: budget::BudgetError) -> LoadError {
    LoadError::Format {
        file: file.to_owned(),
        message: e.to_string(),
    }
}

/// Charges the meshes `mesh_indices` name (each once, however many nodes use it), primitive by
/// primitive as relief reads them: every accessor it reads, at four bytes per component once
/// read (zero-filled ones without a buffer view included), the attributes it generates where
/// the file has none, triangle lists made from strips and fans, and the renderer's copies.
pub(crate) fn gltf_meshes(
    doc: &gltf::Document,
    mesh_indices: impl IntoIterator<Item = usize>,
    file: &str,
) -> Result<(), LoadError> {
    use gltf::Semantic;
    let unique: BTreeSet<usize> = mesh_indices.into_iter().collect();
    let (mut bytes, mut primitives, mut vertices) = (0u64, 0u64, 0u64);
    for mesh in doc.meshes().filter(|m| unique.contains(&m.index())) {
        for prim in mesh.primitives() {
            let count = |s: Semantic| prim.get(&s).map(|a| a.count() as u64);
            let n = count(Semantic::Positions).unwrap_or(0);
            let read =
                |s: Semantic, components: u64| count(s).unwrap_or(n).saturating_mul(components * 4);
            let uvs = prim
                .attributes()
                .filter_map(|(s, a)| matches!(s, Semantic::TexCoords(_)).then_some(a.count()))
                .max()
                .map_or(n, |c| c as u64);
            let raw_indices = prim.indices().map_or(n, |a| a.count() as u64);
            let indices = match prim.mode() {
                gltf::mesh::Mode::TriangleStrip | gltf::mesh::Mode::TriangleFan => {
                    raw_indices + raw_indices.saturating_sub(2).saturating_mul(3)
                }
                _ => raw_indices,
            };
            let prim_bytes = read(Semantic::Positions, 3)
                .saturating_add(read(Semantic::Normals, 3))
                .saturating_add(uvs.saturating_mul(8))
                .saturating_add(read(Semantic::Tangents, 4))
                .saturating_add(count(Semantic::Colors(0)).map_or(0, |c| {
                    // Read as up to four components; kept as RGB, and the renderer's copy.
                    c.saturating_mul(16)
                        .saturating_add(n.saturating_mul(COLOR_BYTES * 2))
                }))
                .saturating_add(indices.saturating_mul(4 + 4))
                .saturating_add(n.saturating_mul(GPU_VERTEX_BYTES));
            bytes = bytes.saturating_add(prim_bytes);
            primitives += 1;
            vertices = vertices.saturating_add(n);
        }
    }
    budget::run()
        .charge(bytes, || {
            format!("loading the meshes ({primitives} primitives, {vertices} vertices)")
        })
        .map_err(|e| refused(file, e))
}

/// Charges an OBJ's mesh data from its line counts: tobj's tables, one vertex per face corner
/// at worst once triangulated and split to single indices, relief's mesh and the renderer's
/// copy.
pub(crate) fn obj_text(text: &str, file: &str) -> Result<(), LoadError> {
    let (mut table, mut corners, mut colors) = (0u64, 0u64, false);
    for line in text.split('\n') {
        let mut words = line.split_ascii_whitespace();
        match words.next() {
            Some("v") if words.clone().count() >= 6 => {
                // A vertex colour: in tobj's table, relief's mesh and the renderer's copy.
                table += 24;
                colors = true;
            }
            Some("v") | Some("vn") => table += 12,
            Some("vt") => table += 8,
            Some("f") => corners += (words.count() as u64).saturating_sub(2) * 3,
            _ => {}
        }
    }
    // tobj: 32 bytes of attributes and a 4-byte index per corner; relief's mesh and the
    // renderer's copy: one vertex and one index each.
    let per_corner = 32
        + 4
        + MESH_VERTEX_BYTES
        + 4
        + GPU_VERTEX_BYTES
        + 4
        + if colors { 12 + 2 * COLOR_BYTES } else { 0 };
    let bytes = table.saturating_add(corners.saturating_mul(per_corner));
    budget::run()
        .charge(bytes, || {
            format!("loading the mesh ({} triangles)", corners / 3)
        })
        .map_err(|e| refused(file, e))
}

/// A procedural map a scene names: the material and which of its maps the slot takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct ProceduralUse {
    pub kind: ProceduralKind,
    pub size: u32,
    pub seed: u64,
    /// Bytes per texel of the slot's map (RGBA8 albedo or normal, RGBA16 height).
    pub texel_bytes: u64,
}

/// Charges a scene's procedural materials, each generated once: [`generated_bytes`], the copy
/// each slot takes of its map, and the renderer's copies with mip chains (albedo and normal
/// RGBA8, height one 16-bit channel).
pub(crate) fn procedural(
    uses: impl IntoIterator<Item = ProceduralUse>,
    file: &str,
) -> Result<(), LoadError> {
    let mut materials: HashMap<(ProceduralKind, u32, u64), u64> = HashMap::new();
    for u in uses {
        let texels = u.size as u64 * u.size as u64;
        *materials.entry((u.kind, u.size, u.seed)).or_default() += texels * u.texel_bytes;
    }
    if materials.is_empty() {
        return Ok(());
    }
    let mut bytes = 0u64;
    for (&(_, size, _), slots) in &materials {
        let texels = size as u64 * size as u64;
        bytes += generated_bytes(size) + slots + with_mips(texels * (4 + 4 + 2));
    }
    let sizes: BTreeSet<u32> = materials.keys().map(|k| k.1).collect();
    budget::run()
        .charge(bytes, || {
            let n = materials.len();
            let sizes: Vec<String> = sizes.iter().map(|s| format!("{s}²")).collect();
            format!(
                "{n} procedural material{} at {}",
                if n == 1 { "" } else { "s" },
                sizes.join(", ")
            )
        })
        .map_err(|e| refused(file, e))
}

/// Bytes an image decoded for a material holds: the decoded image at its own channels and
/// precision, and the first texture made from it ([`texture_bytes`]).
pub(crate) fn image_bytes(width: u32, height: u32, color: image::ColorType) -> u64 {
    let texels = width as u64 * height as u64;
    texels * color.bytes_per_pixel() as u64 + texture_bytes(width, height, color)
}

/// Bytes each texture made from a decoded image holds: its RGBA texels and the renderer's copy
/// with its mip chain. An image used in two colour spaces (albedo and normal map, say) makes
/// two textures, and the second is charged when it is made.
pub(crate) fn texture_bytes(width: u32, height: u32, color: image::ColorType) -> u64 {
    let per_channel = color.bytes_per_pixel() as u64 / color.channel_count() as u64;
    let rgba = width as u64 * height as u64 * 4 * per_channel;
    rgba + with_mips(rgba)
}
