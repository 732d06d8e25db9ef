//! Per-face first-order tangents and the library's face flags, and vertex welding.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::math::{V3, fabsf, length, normalized_or_zero, not_zero, scale, sub};

/// What the library knows of one face before grouping.
#[derive(Clone, Copy)]
pub(super) struct Face {
    /// Normalised first-order tangent (`s`) and bitangent (`t`), signed by orientation.
    pub s: V3,
    pub t: V3,
    /// Two corners at one position (float equality): left out of groups.
    pub degenerate: bool,
    /// No usable UV mapping: joins any group, contributes nothing to its sum.
    pub group_with_any: bool,
    /// Positive UV area.
    pub orientation_preserving: bool,
}

/// The library's per-face pass for triangles, formula for formula.
pub(super) fn faces(positions: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Face> {
    indices
        .par_chunks_exact(3)
        .with_min_len(4096)
        .map(|t| {
            let p = [t[0], t[1], t[2]].map(|v| positions[v as usize].to_array());
            let tx = [t[0], t[1], t[2]].map(|v| uvs[v as usize].to_array());
            face(p, tx)
        })
        .collect()
}

fn face(p: [V3; 3], tx: [[f32; 2]; 3]) -> Face {
    let mut face = Face {
        s: [0.0; 3],
        t: [0.0; 3],
        degenerate: p[0] == p[1] || p[1] == p[2] || p[2] == p[0],
        group_with_any: false,
        orientation_preserving: false,
    };
    if face.degenerate {
        return face;
    }
    let d_tx = [1, 2].map(|k| [0, 1].map(|i| tx[k][i] - tx[0][i]));
    let d_v = [sub(p[1], p[0]), sub(p[2], p[0])];
    let signed_area_double = d_tx[0][0] * d_tx[1][1] - d_tx[0][1] * d_tx[1][0];
    let area_double = fabsf(signed_area_double);
    let s = sub(scale(d_tx[1][1], d_v[0]), scale(d_tx[0][1], d_v[1]));
    let t = {
        let a = scale(-d_tx[1][0], d_v[0]);
        let b = scale(d_tx[0][0], d_v[1]);
        [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
    };
    face.group_with_any = true;
    face.orientation_preserving = signed_area_double > 0.0;
    if not_zero(area_double) {
        let sign = if face.orientation_preserving {
            1.0f32
        } else {
            -1.0f32
        };
        face.s = scale(sign, normalized_or_zero(s));
        face.t = scale(sign, normalized_or_zero(t));
        let s_magnitude = length(s) / area_double;
        let t_magnitude = length(t) / area_double;
        if not_zero(s_magnitude) && not_zero(t_magnitude) {
            face.group_with_any = false;
        }
    }
    face
}

/// For every vertex the first vertex with bit-identical position, normal and UV: the library
/// welds face corners by exactly that equality (`f32::total_cmp`), and which corner of a class
/// stands for it is never seen in its results, only whether two corners are one. Sorting the
/// keys with their indices puts each class together, lowest index first, and a sort runs on
/// every thread where a hash table fills on one.
pub(super) fn welded(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2]) -> Vec<u32> {
    let mut keys: Vec<([u32; 8], u32)> = positions
        .par_iter()
        .zip(normals)
        .zip(uvs)
        .enumerate()
        .map(|(v, ((p, n), uv))| {
            let key = [p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y].map(f32::to_bits);
            (key, v as u32)
        })
        .collect();
    keys.par_sort_unstable();
    let mut first = vec![0u32; positions.len()];
    for class in keys.chunk_by(|a, b| a.0 == b.0) {
        for &(_, v) in class {
            first[v as usize] = class[0].1;
        }
    }
    first
}
