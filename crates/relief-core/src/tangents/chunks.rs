//! Splitting one MikkTSpace call into chunks that give bit-identical results.
//!
//! # Why a chunk with its halo is exact
//! MikkTSpace gives a face corner the sum over a *group*: faces around the corner's (welded)
//! vertex, joined through edges that also run through that vertex, with the same orientation.
//! Welding joins corners with bit-identical position, normal and UV; groups are seeded and
//! summed in face order. So a corner's tangent depends only on the faces around its vertex — if
//! a chunk holds every such face, in the mesh's relative order, the library computes the same
//! bits for it as for the whole mesh. A chunk is therefore a contiguous range of *core* faces
//! plus a halo: every face that shares a welded vertex with a core face (the one-ring).
//!
//! One thing reaches further: a face with no usable UV mapping (MikkTSpace's "group with any")
//! takes the orientation of the first group that reaches it, from any of its three vertices,
//! and can then bridge faces into a group. The halo is closed over such faces: every face around
//! each vertex of a suspect face in the chunk joins it too, until no new suspect face is added.
//! "Suspect" is a superset of the library's test (see [`suspect_faces`]); a larger halo only
//! costs time.
//!
//! Edges are matched by sorted (vertex, vertex, face) keys with the library's
//! `corrected-edge-sorting`: the faces meeting at an edge keep their relative order in a chunk,
//! so they are paired as in the whole mesh, non-manifold edges included.

use std::collections::HashMap;

use glam::Vec3;
use rayon::prelude::*;

use super::{is_degenerate_3d, is_degenerate_uv};
use crate::mesh::Mesh;

/// The faces one library call sees, in mesh order, and which of them it is responsible for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Chunk {
    /// Core and halo faces, ascending.
    pub faces: Vec<u32>,
    /// The core: faces `core.0..core.1`, whose corners this chunk's results are taken for.
    pub core: (u32, u32),
}

/// `count` chunks of about equal core size, each with the halo that makes it exact.
pub(super) fn chunks(mesh: &Mesh, normals: &[Vec3], count: usize) -> Vec<Chunk> {
    let faces = mesh.triangle_count();
    let count = count.clamp(1, faces.max(1));
    let welded = welded_ids(mesh, normals);
    let fans = Fans::new(&mesh.indices, &welded);
    let suspect = suspect_faces(mesh);
    (0..count)
        .into_par_iter()
        .map(|k| {
            let lo = (faces * k / count) as u32;
            let hi = (faces * (k + 1) / count) as u32;
            with_halo(&mesh.indices, &welded, &fans, &suspect, lo, hi)
        })
        .collect()
}

/// One id per vertex: equal for vertices whose position, normal and UV are bit-identical, as
/// MikkTSpace welds them.
fn welded_ids(mesh: &Mesh, normals: &[Vec3]) -> Vec<u32> {
    let mut first: HashMap<[u32; 8], u32> = HashMap::with_capacity(mesh.vertex_count());
    let attributes = mesh.positions.iter().zip(normals).zip(&mesh.uvs);
    attributes
        .enumerate()
        .map(|(v, ((p, n), uv))| {
            let key = [p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y].map(f32::to_bits);
            *first.entry(key).or_insert(v as u32)
        })
        .collect()
}

/// Faces around each welded vertex (compressed rows), each list ascending.
struct Fans {
    start: Vec<u32>,
    faces: Vec<u32>,
}

impl Fans {
    fn new(indices: &[u32], welded: &[u32]) -> Self {
        let mut start = vec![0u32; welded.len() + 1];
        for &v in indices {
            start[welded[v as usize] as usize + 1] += 1;
        }
        for i in 0..welded.len() {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut faces = vec![0u32; indices.len()];
        for (c, &v) in indices.iter().enumerate() {
            let w = welded[v as usize] as usize;
            faces[fill[w] as usize] = (c / 3) as u32;
            fill[w] += 1;
        }
        Self { start, faces }
    }

    fn around(&self, welded_vertex: u32) -> &[u32] {
        let w = welded_vertex as usize;
        &self.faces[self.start[w] as usize..self.start[w + 1] as usize]
    }
}

/// Faces that may be a "group with any" face in MikkTSpace: its test is a UV area or a tangent
/// magnitude not above `f32::MIN_POSITIVE`; relief's own degeneracy ratios (1e-6 of the
/// longest edge squared) lie far above that, and the magnitudes are checked as well.
fn suspect_faces(mesh: &Mesh) -> Vec<bool> {
    mesh.indices
        .par_chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
            let (p, uv) = (&mesh.positions, &mesh.uvs);
            let (e1, e2) = (p[b] - p[a], p[c] - p[a]);
            let (d1, d2) = (uv[b] - uv[a], uv[c] - uv[a]);
            let area = d1.perp_dot(d2).abs();
            let s = (d2.y * e1 - d1.y * e2).length() / area;
            let tm = (-d2.x * e1 + d1.x * e2).length() / area;
            let tiny = |x: f32| !(x > 1e-20 && x.is_finite());
            is_degenerate_3d(e1, e2)
                || is_degenerate_uv(d1, d2)
                || tiny(area)
                || tiny(s)
                || tiny(tm)
        })
        .collect()
}

fn with_halo(
    indices: &[u32],
    welded: &[u32],
    fans: &Fans,
    suspect: &[bool],
    lo: u32,
    hi: u32,
) -> Chunk {
    let mut member = vec![false; suspect.len()];
    let mut grow: Vec<u32> = Vec::new();
    let corners = |f: u32| {
        let f = f as usize * 3;
        [indices[f], indices[f + 1], indices[f + 2]].map(|v| welded[v as usize])
    };
    for f in lo..hi {
        member[f as usize] = true;
    }
    for f in lo..hi {
        for w in corners(f) {
            for &g in fans.around(w) {
                if !member[g as usize] {
                    member[g as usize] = true;
                    if suspect[g as usize] {
                        grow.push(g);
                    }
                }
            }
        }
    }
    while let Some(f) = grow.pop() {
        for w in corners(f) {
            for &g in fans.around(w) {
                if !member[g as usize] {
                    member[g as usize] = true;
                    if suspect[g as usize] {
                        grow.push(g);
                    }
                }
            }
        }
    }
    let faces = member
        .iter()
        .enumerate()
        .filter(|(_, m)| **m)
        .map(|(f, _)| f as u32)
        .collect();
    Chunk {
        faces,
        core: (lo, hi),
    }
}
