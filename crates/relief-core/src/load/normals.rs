//! Vertex normals for meshes that come without them.
//!
//! [`Mesh::compute_smooth_normals`] averages over the faces that share a *vertex*, so a cube
//! whose corners are shared comes out as a blob and a UV seam (split vertices) shows as a
//! crease. Here faces are gathered by *position* instead, and a face only contributes to a
//! corner when it bends away from that corner's face by less than the crease angle: curved
//! surfaces come out smooth across seams, hard edges stay hard. Vertices whose corners end up
//! with different normals are split.

use std::collections::HashMap;

use glam::{Vec3, Vec4};

use crate::mesh::Mesh;

/// Above this many faces around one position, comparing every pair would be quadratic: such a
/// fan is smoothed as a whole.
const MAX_FAN: usize = 256;

/// Replaces the mesh's normals, splitting vertices along edges sharper than `crease_deg`.
/// `crease_deg >= 180` smooths everything that shares a position; `0` gives flat faces.
pub(crate) fn generate_normals(mesh: &mut Mesh, crease_deg: f32) {
    let tris: Vec<[usize; 3]> = mesh.triangles().collect();
    let face: Vec<Vec3> = tris
        .iter()
        .map(|&[a, b, c]| {
            let p = &mesh.positions;
            (p[b] - p[a]).cross(p[c] - p[a])
        })
        .collect();
    // A sliver (area under 1e-6 of its longest edge squared, like a UV sphere's collapsed
    // pole triangles) has a direction made of rounding noise: it takes no part in creases.
    let unit: Vec<Vec3> = tris
        .iter()
        .zip(&face)
        .map(|(&[a, b, c], f)| {
            let p = &mesh.positions;
            let longest = (p[b] - p[a])
                .length_squared()
                .max((p[c] - p[b]).length_squared())
                .max((p[a] - p[c]).length_squared());
            if f.length() > 1e-6 * longest {
                f.normalize_or_zero()
            } else {
                Vec3::ZERO
            }
        })
        .collect();

    // Vertices grouped by position, and the faces around each group (CSR layout).
    let mut group_of_pos: HashMap<[u32; 3], u32> = HashMap::with_capacity(mesh.positions.len());
    let group: Vec<u32> = mesh
        .positions
        .iter()
        .map(|p| {
            let key = p.to_array().map(|c| if c == 0.0 { 0 } else { c.to_bits() });
            let next = group_of_pos.len() as u32;
            *group_of_pos.entry(key).or_insert(next)
        })
        .collect();
    let groups = group_of_pos.len();
    drop(group_of_pos);
    let mut start = vec![0u32; groups + 1];
    for t in &tris {
        for &v in t {
            start[group[v] as usize + 1] += 1;
        }
    }
    for g in 0..groups {
        start[g + 1] += start[g];
    }
    let mut fill = start.clone();
    let mut fan = vec![0u32; tris.len() * 3];
    for (ti, t) in tris.iter().enumerate() {
        for &v in t {
            let g = group[v] as usize;
            fan[fill[g] as usize] = ti as u32;
            fill[g] += 1;
        }
    }
    let fan_of = |g: usize| &fan[start[g] as usize..start[g + 1] as usize];
    // Slivers are left out of the sums too, so that a sliver's corner (which takes the whole
    // fan) gets bit for bit the normal of its neighbours and does not split the vertex.
    let group_sum: Vec<Vec3> = (0..groups)
        .map(|g| {
            let solid = fan_of(g)
                .iter()
                .filter(|&&t| unit[t as usize] != Vec3::ZERO);
            let sum: Vec3 = solid.map(|&t| face[t as usize]).sum();
            if sum == Vec3::ZERO {
                fan_of(g).iter().map(|&t| face[t as usize]).sum()
            } else {
                sum
            }
        })
        .collect();

    let cos_crease = if crease_deg >= 180.0 {
        -2.0
    } else {
        crease_deg.to_radians().cos()
    };
    let corner_normal = |ti: usize, v: usize| -> Vec3 {
        let g = group[v] as usize;
        let around = fan_of(g);
        let own = unit[ti];
        let n = if cos_crease < -1.0 || around.len() > MAX_FAN || own == Vec3::ZERO {
            group_sum[g]
        } else {
            around
                .iter()
                .filter(|&&t| unit[t as usize].dot(own) >= cos_crease)
                .map(|&t| face[t as usize])
                .sum()
        };
        n.try_normalize().or(own.try_normalize()).unwrap_or(Vec3::Z)
    };

    // One output vertex per (input vertex, distinct normal).
    let mut remap: HashMap<(u32, [u32; 3]), u32> = HashMap::with_capacity(mesh.positions.len());
    let mut out = Mesh {
        tangents: mesh.tangents.as_ref().map(|_| Vec::new()),
        colors: mesh.colors.as_ref().map(|_| Vec::new()),
        indices: Vec::with_capacity(mesh.indices.len()),
        ..Mesh::default()
    };
    for (ti, t) in tris.iter().enumerate() {
        for &v in t {
            let n = corner_normal(ti, v);
            let next = out.positions.len() as u32;
            let i = *remap
                .entry((v as u32, n.to_array().map(f32::to_bits)))
                .or_insert_with(|| {
                    out.positions.push(mesh.positions[v]);
                    out.uvs.push(mesh.uvs.get(v).copied().unwrap_or_default());
                    out.normals.push(n);
                    if let (Some(dst), Some(src)) = (out.tangents.as_mut(), mesh.tangents.as_ref())
                    {
                        dst.push(
                            src.get(v)
                                .copied()
                                .unwrap_or(glam::Vec4::new(1.0, 0.0, 0.0, 1.0)),
                        );
                    }
                    if let (Some(dst), Some(src)) = (out.colors.as_mut(), mesh.colors.as_ref()) {
                        dst.push(src.get(v).copied().unwrap_or(Vec4::ONE));
                    }
                    next
                });
            out.indices.push(i);
        }
    }
    *mesh = out;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives;

    #[test]
    fn a_cube_keeps_its_hard_edges_and_a_sphere_is_smooth_across_its_seam() {
        let mut cube = primitives::cube(1.0);
        let want = cube.normals.clone();
        cube.normals.iter_mut().for_each(|n| *n = Vec3::ZERO);
        generate_normals(&mut cube, 60.0);
        assert_eq!(cube.vertex_count(), 24);
        for (i, n) in cube.normals.iter().enumerate() {
            assert!(want.contains(n), "vertex {i}: {n}");
        }
        for [a, b, c] in cube.triangles() {
            let f = (cube.positions[b] - cube.positions[a])
                .cross(cube.positions[c] - cube.positions[a])
                .normalize();
            assert!(cube.normals[a].abs_diff_eq(f, 1e-6));
        }

        let mut sphere = primitives::uv_sphere(1.0, 32, 16);
        let before = sphere.vertex_count();
        generate_normals(&mut sphere, 60.0);
        assert_eq!(
            sphere.vertex_count(),
            before,
            "no splits on a smooth surface"
        );
        // Vertices only touched by collapsed pole triangles have no meaningful normal.
        let mut solid = vec![false; sphere.vertex_count()];
        for [a, b, c] in sphere.triangles() {
            let p = &sphere.positions;
            if (p[b] - p[a]).cross(p[c] - p[a]).length() > 1e-6 {
                [a, b, c].into_iter().for_each(|v| solid[v] = true);
            }
        }
        for (i, (p, n)) in sphere.positions.iter().zip(&sphere.normals).enumerate() {
            assert!(
                !solid[i] || n.dot(p.normalize()) > 0.99,
                "normal {n} at {p}"
            );
        }
        // The seam's duplicated vertices get the same normal.
        let seam: Vec<usize> = (0..sphere.vertex_count())
            .filter(|&i| sphere.positions[i].x.abs() < 1e-6)
            .collect();
        for &i in &seam {
            for &j in &seam {
                if sphere.positions[i].abs_diff_eq(sphere.positions[j], 0.0) {
                    assert_eq!(sphere.normals[i], sphere.normals[j]);
                }
            }
        }
    }

    #[test]
    fn shared_cube_corners_are_split_only_below_the_crease_angle() {
        // 8 shared corners, 12 triangles: the classic OBJ cube without normals.
        let m = primitives::cube(2.0);
        let mut shared = Mesh::default();
        let mut index = HashMap::new();
        for &i in &m.indices {
            let p = m.positions[i as usize];
            let key = p.to_array().map(f32::to_bits);
            let next = shared.positions.len() as u32;
            let j = *index.entry(key).or_insert_with(|| {
                shared.positions.push(p);
                shared.uvs.push(glam::Vec2::ZERO);
                next
            });
            shared.indices.push(j);
        }
        assert_eq!(shared.vertex_count(), 8);
        let mut flat = shared.clone();
        generate_normals(&mut flat, 60.0);
        assert_eq!(
            flat.vertex_count(),
            24,
            "each corner splits into its three faces"
        );
        generate_normals(&mut shared, 180.0);
        assert_eq!(shared.vertex_count(), 8);
        for (p, n) in shared.positions.iter().zip(&shared.normals) {
            // Area weights differ with each face's diagonal, so only roughly along the corner.
            assert!(
                n.dot(p.normalize()) > 0.9,
                "smooth corner normal {n} at {p}"
            );
        }
    }
}
