//! The course's generator: per-triangle tangent from edges and ΔUV, accumulated per vertex.
//!
//! For a triangle with edges `E1 = P1 − P0`, `E2 = P2 − P0` and UV deltas `(Δu1, Δv1)`,
//! `(Δu2, Δv2)`, solving `E1 = Δu1·T + Δv1·B`, `E2 = Δu2·T + Δv2·B` gives
//! `T = (Δv2·E1 − Δv1·E2) / det` and `B = (Δu1·E2 − Δu2·E1) / det`, `det = Δu1·Δv2 − Δu2·Δv1`:
//! `T = ∂P/∂u` and `B = ∂P/∂v`.
//!
//! Each corner adds its face's normalised `T` and `B`, weighted by the corner's angle, to one of
//! two accumulators of its vertex, chosen by the face's handedness `sign(dot(cross(N, T), B))`.
//! Summing mirrored faces into one accumulator would cancel their tangents on a mirror seam;
//! kept apart, each side becomes its own frame and the seam vertex is split. Angle weighting
//! (as MikkTSpace does) keeps a vertex frame independent of how its fan is triangulated and of
//! UV density, where raw `∂P/∂u` sums let one stretched face dominate.

use glam::{Vec3, Vec4};

use super::{fallback_tangent, try_orthonormalize};
use crate::mesh::Mesh;

#[derive(Clone, Copy, Default)]
struct Accumulator {
    t: Vec3,
    b: Vec3,
    weight: f32,
}

/// One tangent per index; `None` for the corners of degenerate faces.
pub(super) fn corner_tangents(
    mesh: &Mesh,
    normals: &[Vec3],
    degenerate: &[bool],
) -> Vec<Option<Vec4>> {
    // [vertex][0 = right-handed, 1 = mirrored]
    let mut acc = vec![[Accumulator::default(); 2]; mesh.vertex_count()];
    let mut side = vec![None; mesh.indices.len()];
    for (f, tri) in mesh.triangles().enumerate() {
        if degenerate[f] {
            continue;
        }
        let [p0, p1, p2] = tri.map(|i| mesh.positions[i]);
        let [uv0, uv1, uv2] = tri.map(|i| mesh.uvs[i]);
        let (e1, e2) = (p1 - p0, p2 - p0);
        let (d1, d2) = (uv1 - uv0, uv2 - uv0);
        let det = d1.perp_dot(d2);
        let (Some(t), Some(b)) = (
            ((e1 * d2.y - e2 * d1.y) / det).try_normalize(),
            ((e2 * d1.x - e1 * d2.x) / det).try_normalize(),
        ) else {
            continue;
        };
        let p = [p0, p1, p2];
        for (k, &v) in tri.iter().enumerate() {
            let n = normals[v];
            let mirrored = usize::from(n.cross(t).dot(b) < 0.0);
            let angle = corner_angle(p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            let a = &mut acc[v][mirrored];
            a.t += t * angle;
            a.b += b * angle;
            a.weight += angle;
            side[f * 3 + k] = Some(mirrored);
        }
    }
    let frames: Vec<[Vec4; 2]> = acc
        .iter()
        .zip(normals)
        .map(|(sides, &n)| sides.map(|a| frame(a, n)))
        .collect();
    mesh.indices
        .iter()
        .zip(side)
        .map(|(&v, s)| s.map(|s| frames[v as usize][s]))
        .collect()
}

/// Gram-Schmidt against `N`, handedness from the accumulated bitangent.
fn frame(a: Accumulator, n: Vec3) -> Vec4 {
    if a.weight <= 0.0 {
        return fallback_tangent(n);
    }
    // Tangents that cancel or lie along N leave only the bitangent: rebuild T from it.
    let t = try_orthonormalize(a.t, n)
        .or_else(|| try_orthonormalize(a.b.cross(n), n))
        .unwrap_or_else(|| fallback_tangent(n).truncate());
    let w = if n.cross(t).dot(a.b) < 0.0 { -1.0 } else { 1.0 };
    t.extend(w)
}

fn corner_angle(a: Vec3, b: Vec3) -> f32 {
    let cos = a.dot(b) / (a.length() * b.length());
    if cos.is_finite() {
        cos.clamp(-1.0, 1.0).acos()
    } else {
        0.0
    }
}
