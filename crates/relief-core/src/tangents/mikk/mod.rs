//! MikkTSpace for triangle meshes, step for step as `bevy_mikktspace` 1.0 computes it (with its
//! `corrected-edge-sorting` and `corrected-vertex-welding` features), bit for bit, but
//! without its bookkeeping and in parallel where the library's result allows.
//!
//! The library spends most of its time on bookkeeping rather than on tangents: welding every
//! face corner through a B-tree, a quadratic pass and a fresh allocation per corner to form
//! subgroups. Here the welding is one parallel sort of the vertices' keys, neighbours come from
//! one parallel sort of the edges, paired one run of equal edges at a time on all threads, and
//! the expensive step, summing angle-weighted face tangents per group, runs on all threads.
//! The arithmetic is the library's own, operation for operation ([`math`]): the same products
//! and sums in the same order, the same `f64` arc cosine, the same face order in every sum.
//! What depends on order stays in order: within a run of edges, faces pair in face order, and
//! groups form in one pass (a face with no usable UV mapping takes the orientation of the first
//! group that reaches it).
//!
//! Only triangles: relief's meshes have no quads, and the quad rules are all the library
//! would add. The tests compare every corner's bits against one library call.

mod faces;
mod groups;
mod math;
mod spaces;
#[cfg(test)]
mod tests;

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::try_orthonormalize;
use crate::mesh::Mesh;

/// One tangent per index, `None` where MikkTSpace gives none (a degenerate face with no healthy
/// neighbour). MikkTSpace already projects onto the plane of `N`; the Gram-Schmidt pass here
/// only removes rounding so that `dot(T, N)` is as small as the other generator's.
pub(super) fn corner_tangents(mesh: &Mesh, normals: &[Vec3]) -> Vec<Option<Vec4>> {
    let raw = library_tangents(&mesh.positions, normals, &mesh.uvs, &mesh.indices);
    raw.into_par_iter()
        .zip(mesh.indices.par_iter())
        .with_min_len(4096)
        .map(|(t, &v)| {
            let t = t?;
            let w = if t.w < 0.0 { -1.0 } else { 1.0 };
            try_orthonormalize(t.truncate(), normals[v as usize]).map(|t| t.extend(w))
        })
        .collect()
}

/// The library's `tangent_encoded()` for every face corner (one per index): `None` where it
/// gives none. `normals` are the normals as the library would be fed them.
fn library_tangents(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: &[Vec2],
    indices: &[u32],
) -> Vec<Option<Vec4>> {
    let welded = faces::welded(positions, normals, uvs);
    let corner_ids: Vec<u32> = indices.par_iter().map(|&v| welded[v as usize]).collect();
    let mut faces = faces::faces(positions, uvs, indices);
    let across = groups::neighbours(&faces, &corner_ids);
    let groups = groups::groups(&mut faces, &corner_ids, &across);
    let mut tangents = spaces::spaces(&spaces::Input {
        faces: &faces,
        groups: &groups,
        corner_ids: &corner_ids,
        positions,
        normals,
        indices,
    });
    if !groups.vertex.is_empty() {
        copy_to_degenerate_faces(&mut tangents, &faces, &corner_ids, welded.len());
    }
    tangents
}

/// A corner of a face with two coincident corners takes the tangent of the first corner of a
/// healthy face at the same welded vertex, in face order, as the library's does.
fn copy_to_degenerate_faces(
    tangents: &mut [Option<Vec4>],
    faces: &[faces::Face],
    corner_ids: &[u32],
    vertices: usize,
) {
    if !faces.iter().any(|f| f.degenerate) {
        return;
    }
    let mut first = vec![u32::MAX; vertices];
    for (c, &w) in corner_ids.iter().enumerate() {
        if !faces[c / 3].degenerate && first[w as usize] == u32::MAX {
            first[w as usize] = c as u32;
        }
    }
    for (c, &w) in corner_ids.iter().enumerate() {
        let src = first[w as usize];
        if faces[c / 3].degenerate && src != u32::MAX {
            tangents[c] = tangents[src as usize];
        }
    }
}
