//! From one tangent per face corner back to one per vertex, splitting where corners disagree.

use glam::{Vec3, Vec4};

use super::{SPLIT_ANGLE_DEG, fallback_tangent};
use crate::mesh::Mesh;

/// Writes `mesh.tangents` from per-corner frames (`None`: no frame of its own, take the
/// vertex's), appending a copy of a vertex for each further distinct frame among its corners.
/// Returns, for each appended copy in order, the vertex it copies.
pub(super) fn weld_or_split(
    mesh: &mut Mesh,
    normals: &[Vec3],
    corners: Vec<Option<Vec4>>,
) -> Vec<u32> {
    let n = mesh.vertex_count();
    let cos_limit = SPLIT_ANGLE_DEG.to_radians().cos();

    // Corners grouped by vertex (counting sort), so each vertex is visited once.
    let mut start = vec![0u32; n + 1];
    for &v in &mesh.indices {
        start[v as usize + 1] += 1;
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut by_vertex = vec![0u32; mesh.indices.len()];
    for (c, &v) in mesh.indices.iter().enumerate() {
        by_vertex[fill[v as usize] as usize] = c as u32;
        fill[v as usize] += 1;
    }

    // Copies are appended after the originals, so their tangents are pushed as they are made.
    let mut tangents = vec![Vec4::ZERO; n];
    let mut clusters: Vec<(Vec4, u32)> = Vec::new();
    let mut copied_from = Vec::new();
    for v in 0..n {
        clusters.clear();
        for &c in &by_vertex[start[v] as usize..start[v + 1] as usize] {
            let Some(t) = corners[c as usize] else {
                continue;
            };
            let same = clusters
                .iter()
                .find(|(k, _)| k.w == t.w && k.truncate().dot(t.truncate()) >= cos_limit);
            let index = match same {
                Some(&(_, index)) => index,
                None => {
                    let index = if clusters.is_empty() {
                        v as u32
                    } else {
                        mesh.positions.push(mesh.positions[v]);
                        mesh.normals.push(mesh.normals[v]);
                        mesh.uvs.push(mesh.uvs[v]);
                        if let Some(c) = mesh.colors.as_mut() {
                            c.push(c[v]);
                        }
                        tangents.push(t);
                        copied_from.push(v as u32);
                        (mesh.positions.len() - 1) as u32
                    };
                    clusters.push((t, index));
                    index
                }
            };
            mesh.indices[c as usize] = index;
        }
        // Corners without a frame keep index v, so they share its first frame.
        tangents[v] = clusters
            .first()
            .map_or_else(|| fallback_tangent(normals[v]), |k| k.0);
    }
    mesh.tangents = Some(tangents);
    copied_from
}
