//! Per-vertex curvature along the tangent frame, for curved relief mapping (Oliveira &
//! Policarpo 2005, "An Efficient Representation for Surface Details").
//!
//! Around each vertex the surface is fitted, by least squares over its one-ring, with the
//! quadric `z = a·x² + b·y² + c·x·y` in the vertex's own frame (`x` along T, `y` along
//! B = w·cross(N, T), `z` along N). The normal curvature along T is then `−2a` and along B
//! `−2b`, positive where the surface falls away from its tangent plane (a convex surface seen
//! from outside): a sphere of radius r gives 1/r along both, a cylinder 1/r around and 0 along
//! its axis, a plane 0. The mixed term is fitted so that a frame that is not a principal one
//! still reads its own directions' curvatures, and then dropped: the march bends the ray by
//! the curvature along u and along v only, as the paper does.
//!
//! The one-ring is gathered over vertices welded by position, so a UV seam or a pole, whose
//! copies each see part of the ring, get the whole of it.

use std::collections::HashMap;

use glam::{DVec3, Vec2, Vec3, Vec4};

use crate::mesh::Mesh;
use crate::tangents::{bitangent, orthonormalize};

/// Curvature along T (`x`) and along B (`y`) at every vertex of `mesh`, in inverse model
/// units. Vertices without a usable one-ring (fewer than two neighbours off the tangent
/// frame's axes) get 0, the flat surface the march had before.
pub fn vertex_curvature(mesh: &Mesh) -> Vec<Vec2> {
    let n = mesh.vertex_count();
    let welded = weld(&mesh.positions);
    let mut ring: Vec<Vec<u32>> = vec![Vec::new(); n];
    for [a, b, c] in mesh.triangles() {
        let (a, b, c) = (welded[a], welded[b], welded[c]);
        for (i, j) in [(a, b), (b, c), (c, a)] {
            if i != j {
                ring[i as usize].push(j);
                ring[j as usize].push(i);
            }
        }
    }
    for r in &mut ring {
        r.sort_unstable();
        r.dedup();
    }
    (0..n)
        .map(|i| {
            let t = mesh.tangents.as_ref().map_or_else(
                || crate::tangents::fallback_tangent(mesh.normals[i]),
                |t| t[i],
            );
            let p = mesh.positions[i];
            let neighbours = ring[welded[i] as usize]
                .iter()
                .map(|&j| mesh.positions[j as usize] - p);
            fit(mesh.normals[i], t, neighbours)
        })
        .collect()
}

/// For each vertex, the first vertex at (nearly) the same position.
fn weld(positions: &[Vec3]) -> Vec<u32> {
    let extent = positions
        .iter()
        .fold(0.0f32, |m, p| m.max(p.abs().max_element()));
    // Far below any edge length that matters, far above rounding of copies of one point.
    let cell = (extent * 1e-6).max(f32::MIN_POSITIVE);
    let mut first: HashMap<[i64; 3], u32> = HashMap::new();
    positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let k = (*p / cell).round().as_i64vec3().to_array();
            *first.entry(k).or_insert(i as u32)
        })
        .collect()
}

/// The quadric fit around one vertex from the offsets to its neighbours.
fn fit(normal: Vec3, tangent: Vec4, offsets: impl Iterator<Item = Vec3>) -> Vec2 {
    let n = normal.normalize_or_zero();
    if n == Vec3::ZERO {
        return Vec2::ZERO;
    }
    let t = orthonormalize(tangent.truncate(), n);
    let b = bitangent(n, t.extend(if tangent.w < 0.0 { -1.0 } else { 1.0 }));
    let (t, b, n) = (t.as_dvec3(), b.as_dvec3(), n.as_dvec3());
    // Normal equations of z = a·x² + b·y² + c·x·y, and of the fit without c.
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for d in offsets {
        let d: DVec3 = d.as_dvec3();
        let (x, y, z) = (d.dot(t), d.dot(b), d.dot(n));
        let row = [x * x, y * y, x * y];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += row[i] * row[j];
            }
            r[i] += row[i] * z;
        }
    }
    let scale = m[0][0] + m[1][1];
    if scale <= 0.0 {
        return Vec2::ZERO;
    }
    let solved = solve3(m, r, scale).or_else(|| {
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        (det.abs() > 1e-9 * scale * scale).then(|| {
            [
                (r[0] * m[1][1] - r[1] * m[0][1]) / det,
                (m[0][0] * r[1] - m[1][0] * r[0]) / det,
                0.0,
            ]
        })
    });
    solved.map_or(Vec2::ZERO, |[a, b, _]| {
        Vec2::new((-2.0 * a) as f32, (-2.0 * b) as f32)
    })
}

/// Cramer's rule, `None` when the system is (relative to `scale`) singular.
fn solve3(m: [[f64; 3]; 3], r: [f64; 3], scale: f64) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    if d.abs() <= 1e-9 * scale.powi(3) {
        return None;
    }
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = r[i];
        }
        *o = det(mk) / d;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives;
    use std::f32::consts::TAU;

    /// A cylinder of radius `r` around +Y: T runs around it (u), B up its axis (v).
    fn cylinder(r: f32, height: f32, segments: u32, rows: u32) -> Mesh {
        let mut mesh = Mesh {
            tangents: Some(Vec::new()),
            ..Mesh::default()
        };
        for row in 0..=rows {
            for c in 0..=segments {
                let (u, v) = (c as f32 / segments as f32, row as f32 / rows as f32);
                let a = u * TAU;
                let n = Vec3::new(a.sin(), 0.0, a.cos());
                mesh.positions.push(n * r + Vec3::Y * (v - 0.5) * height);
                mesh.normals.push(n);
                mesh.uvs.push(Vec2::new(u, v));
                let t = Vec3::new(a.cos(), 0.0, -a.sin());
                mesh.tangents.as_mut().unwrap().push(t.extend(1.0));
            }
        }
        let stride = segments + 1;
        for row in 0..rows {
            for c in 0..segments {
                let i = row * stride + c;
                mesh.indices
                    .extend([i, i + 1, i + stride + 1, i, i + stride + 1, i + stride]);
            }
        }
        mesh
    }

    fn close(got: f32, want: f32, tol: f32) -> bool {
        (got - want).abs() <= tol * want.abs().max(1.0)
    }

    #[test]
    fn a_sphere_curves_by_one_over_its_radius_both_ways() {
        for radius in [0.5f32, 1.0, 3.0] {
            let mesh = primitives::uv_sphere(radius, 64, 32);
            let k = vertex_curvature(&mesh);
            // Every vertex, seams and poles included (their one-rings are welded).
            for (i, k) in k.iter().enumerate() {
                for c in [k.x, k.y] {
                    assert!(
                        (c * radius - 1.0).abs() < 0.01,
                        "vertex {i} of a sphere of radius {radius}: {k:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_cylinder_curves_around_and_not_along() {
        let r = 0.8;
        let mesh = cylinder(r, 2.0, 48, 6);
        let k = vertex_curvature(&mesh);
        let stride = 49;
        // Rows strictly inside: the end rows have a one-sided ring along the axis.
        for (i, k) in k.iter().enumerate().skip(stride).take(stride * 5) {
            assert!(close(k.x, 1.0 / r, 0.01), "vertex {i}: {k:?}");
            assert!(k.y.abs() < 1e-3, "vertex {i}: {k:?}");
        }
    }

    #[test]
    fn a_plane_and_a_cube_face_are_flat_exactly() {
        for mesh in [primitives::plane(10.0, 5.0), primitives::quad(2.0, 2.0)] {
            assert!(vertex_curvature(&mesh).iter().all(|k| *k == Vec2::ZERO));
        }
    }

    #[test]
    fn a_sphere_seen_from_inside_is_concave() {
        let mut mesh = primitives::uv_sphere(2.0, 32, 16);
        for n in &mut mesh.normals {
            *n = -*n;
        }
        for t in mesh.tangents.as_mut().unwrap() {
            t.w = -t.w;
        }
        for k in vertex_curvature(&mesh) {
            assert!(
                (k.x + 0.5).abs() < 0.01 && (k.y + 0.5).abs() < 0.01,
                "{k:?}"
            );
        }
    }

    #[test]
    fn a_torus_has_its_tube_curvature_around_the_tube() {
        let (major, minor) = (1.0f32, 0.35f32);
        let mesh = primitives::torus(major, minor, 96, 48);
        let k = vertex_curvature(&mesh);
        for (i, k) in k.iter().enumerate() {
            // Around the tube (B, along v) the curvature is 1/minor everywhere; around the ring
            // (T, along u) it is cos β / (major + minor·cos β).
            let beta = mesh.uvs[i].y * TAU;
            let ring = beta.cos() / (major + minor * beta.cos());
            assert!(close(k.y, 1.0 / minor, 0.01), "vertex {i}: {k:?}");
            // The ring's curvature is the smaller one and read across fewer radians per edge.
            assert!(
                (k.x - ring).abs() < 0.015 + 0.03 * ring.abs(),
                "vertex {i}: {k:?}, want {ring}"
            );
        }
    }
}
