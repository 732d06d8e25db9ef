//! MikkTSpace through `bevy_mikktspace`, fed one face corner at a time, with independent parts
//! of a mesh run in parallel.
//!
//! # Why parts may run separately
//! MikkTSpace welds corners with bit-identical position, normal and UV across the whole mesh and
//! then only ever relates faces through welded vertices and the edges between them. A part that
//! shares no vertex with the rest — neither by index nor by identical attributes — therefore
//! gets the same tangents whether it is processed alone or with everything else, provided its
//! faces keep their relative order (groups are built and summed in face order). The edge sort
//! must not depend on the rest of the array: that is why the workspace enables the crate's
//! `corrected-edge-sorting` feature (the legacy quicksort's bug makes results depend on the
//! whole edge list). A single connected mesh, such as a torus, runs as one call.

use std::collections::HashMap;

use bevy_mikktspace::{Geometry, TangentSpace};
use glam::{Vec3, Vec4};
use rayon::prelude::*;

use super::{TangentError, try_orthonormalize};
use crate::mesh::Mesh;

/// Parts smaller than this are batched together: a library call has a fixed cost.
const MIN_BATCH_FACES: usize = 16_384;

/// The faces one library call sees: the whole mesh, or a batch of whole parts in mesh order.
struct Corners<'a> {
    mesh: &'a Mesh,
    normals: &'a [Vec3],
    faces: Option<&'a [u32]>,
    out: Vec<Option<Vec4>>,
}

impl Corners<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        let face = self.faces.map_or(face, |f| f[face] as usize);
        self.mesh.indices[face * 3 + vert] as usize
    }
}

impl Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.faces.map_or(self.mesh.triangle_count(), <[u32]>::len)
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)].to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.vertex(face, vert)].to_array()
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.mesh.uvs[self.vertex(face, vert)].to_array()
    }

    fn set_tangent(&mut self, tangent_space: Option<TangentSpace>, face: usize, vert: usize) {
        self.out[face * 3 + vert] = tangent_space.map(|ts| Vec4::from_array(ts.tangent_encoded()));
    }
}

fn run(
    mesh: &Mesh,
    normals: &[Vec3],
    faces: Option<&[u32]>,
) -> Result<Vec<Option<Vec4>>, TangentError> {
    let len = faces.map_or(mesh.indices.len(), |f| f.len() * 3);
    let mut corners = Corners {
        mesh,
        normals,
        faces,
        out: vec![None; len],
    };
    // The error type has no variants yet; Debug because its Display is not meant to be reached.
    bevy_mikktspace::generate_tangents(&mut corners)
        .map_err(|e| TangentError::MikkTSpace(format!("{e:?}")))?;
    Ok(corners.out)
}

/// One tangent per index, `None` where MikkTSpace found none (a degenerate face with no healthy
/// neighbour). MikkTSpace already projects onto the plane of `N`; the Gram-Schmidt pass here
/// only removes rounding so that `dot(T, N)` is as small as the other generator's.
pub(super) fn corner_tangents(
    mesh: &Mesh,
    normals: &[Vec3],
) -> Result<Vec<Option<Vec4>>, TangentError> {
    let min_batch = MIN_BATCH_FACES.max(mesh.triangle_count() / (4 * rayon::current_num_threads()));
    corner_tangents_in_batches(mesh, normals, min_batch)
}

fn corner_tangents_in_batches(
    mesh: &Mesh,
    normals: &[Vec3],
    min_batch: usize,
) -> Result<Vec<Option<Vec4>>, TangentError> {
    let batches = if rayon::current_num_threads() > 1 && mesh.triangle_count() >= 2 * min_batch {
        independent_batches(mesh, normals, min_batch)
    } else {
        Vec::new()
    };
    let raw = if batches.len() < 2 {
        run(mesh, normals, None)?
    } else {
        let results = batches
            .par_iter()
            .map(|faces| run(mesh, normals, Some(faces)))
            .collect::<Result<Vec<_>, _>>()?;
        let mut raw = vec![None; mesh.indices.len()];
        for (faces, out) in batches.iter().zip(results) {
            for (&f, t) in faces.iter().zip(out.chunks_exact(3)) {
                raw[f as usize * 3..][..3].copy_from_slice(t);
            }
        }
        raw
    };
    Ok(finish(raw, &mesh.indices, normals))
}

/// `w` exactly ±1 and `T` exactly perpendicular to the unit normal; `None` where none is left.
fn finish(raw: Vec<Option<Vec4>>, indices: &[u32], normals: &[Vec3]) -> Vec<Option<Vec4>> {
    raw.into_iter()
        .zip(indices)
        .map(|(t, &v)| {
            let t = t?;
            let w = if t.w < 0.0 { -1.0 } else { 1.0 };
            try_orthonormalize(t.truncate(), normals[v as usize]).map(|t| t.extend(w))
        })
        .collect()
}

/// Faces grouped into batches of whole independent parts (at least `min_batch` faces each but
/// the last), each batch in mesh order; empty when the mesh is one part.
fn independent_batches(mesh: &Mesh, normals: &[Vec3], min_batch: usize) -> Vec<Vec<u32>> {
    let mut parts = DisjointSets::new(mesh.vertex_count());
    for [a, b, c] in mesh.triangles() {
        parts.union(a, b);
        parts.union(a, c);
    }
    if parts.count == 1 {
        return Vec::new(); // connected by indices already: no attribute pass needed
    }
    // MikkTSpace also joins vertices that merely have identical attributes.
    let mut first_with: HashMap<[u32; 8], usize> = HashMap::with_capacity(mesh.vertex_count());
    let attributes = mesh.positions.iter().zip(normals).zip(&mesh.uvs);
    for (v, ((p, n), uv)) in attributes.enumerate() {
        let key = [p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y].map(f32::to_bits);
        let first = *first_with.entry(key).or_insert(v);
        parts.union(first, v);
    }
    let mut batch_of_root: HashMap<usize, usize> = HashMap::new();
    let mut batch_sizes: Vec<usize> = Vec::new();
    let mut face_batch = Vec::with_capacity(mesh.triangle_count());
    // Parts are assigned to batches in order of their first face; a batch takes parts until full.
    for [a, _, _] in mesh.triangles() {
        let root = parts.find(a);
        let batch = *batch_of_root
            .entry(root)
            .or_insert_with(|| match batch_sizes.last() {
                Some(&size) if size < min_batch => batch_sizes.len() - 1,
                _ => {
                    batch_sizes.push(0);
                    batch_sizes.len() - 1
                }
            });
        batch_sizes[batch] += 1;
        face_batch.push(batch);
    }
    if batch_sizes.len() < 2 {
        return Vec::new();
    }
    let mut batches: Vec<Vec<u32>> = batch_sizes.iter().map(|&n| Vec::with_capacity(n)).collect();
    for (f, &b) in face_batch.iter().enumerate() {
        batches[b].push(f as u32);
    }
    batches
}

/// Union-find with path halving and union by size.
struct DisjointSets {
    parent: Vec<u32>,
    size: Vec<u32>,
    count: usize,
}

impl DisjointSets {
    fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
            count: n,
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            let grandparent = self.parent[self.parent[x] as usize];
            self.parent[x] = grandparent;
            x = grandparent as usize;
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a as u32;
        self.size[a] += self.size[b];
        self.count -= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives;

    /// Appends `part` to `mesh`, moved by `offset`.
    fn append(mesh: &mut Mesh, part: &Mesh, offset: Vec3) {
        let base = mesh.vertex_count() as u32;
        mesh.positions
            .extend(part.positions.iter().map(|p| *p + offset));
        mesh.normals.extend(&part.normals);
        mesh.uvs.extend(&part.uvs);
        mesh.indices.extend(part.indices.iter().map(|i| i + base));
    }

    /// Several tori, a small torus whose every triangle has its own three vertices (joined only
    /// by identical attributes), and a cube exactly on top of another (joined the same way),
    /// with parts interleaved in face order: the batched result must equal the single call's bit
    /// for bit, and batching must really have happened.
    #[test]
    fn batches_of_independent_parts_give_identical_tangents() {
        let mut mesh = Mesh::default();
        let torus = primitives::torus(1.0, 0.3, 24, 12);
        for k in 0..4 {
            append(&mut mesh, &torus, Vec3::X * 3.0 * k as f32);
        }
        let small = primitives::torus(1.0, 0.5, 12, 6);
        let mut unwelded = Mesh::default();
        for [a, b, c] in small.triangles() {
            let base = unwelded.vertex_count() as u32;
            for i in [a, b, c] {
                unwelded.positions.push(small.positions[i]);
                unwelded.normals.push(small.normals[i]);
                unwelded.uvs.push(small.uvs[i]);
            }
            unwelded.indices.extend([base, base + 1, base + 2]);
        }
        append(&mut mesh, &unwelded, Vec3::Y * 5.0);
        let cube = primitives::cube(1.0);
        append(&mut mesh, &cube, Vec3::Y * -5.0);
        append(&mut mesh, &cube, Vec3::Y * -5.0);
        // Interleave: move the last triangles to the front.
        let tail = mesh.indices.split_off(mesh.indices.len() - 3 * 300);
        mesh.indices.splice(0..0, tail);
        let normals: Vec<Vec3> = mesh.normals.iter().map(|n| n.normalize()).collect();

        let batches = independent_batches(&mesh, &normals, 1);
        // A cube primitive is six separate faces: 4 + 1 tori and 6 pairs of stacked faces.
        assert_eq!(batches.len(), 5 + 6);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        let batched = pool
            .install(|| corner_tangents_in_batches(&mesh, &normals, 1))
            .unwrap();
        let single = finish(run(&mesh, &normals, None).unwrap(), &mesh.indices, &normals);
        assert!(batched.iter().all(Option::is_some));
        assert_eq!(batched.len(), single.len());
        if let Some(c) = (0..single.len()).find(|&c| batched[c] != single[c]) {
            panic!(
                "corner {c}: batched {:?}, single call {:?}",
                batched[c], single[c]
            );
        }
    }

    #[test]
    fn one_connected_mesh_is_one_batch() {
        let torus = primitives::torus(1.0, 0.3, 24, 12);
        assert!(independent_batches(&torus, &torus.normals, 1).is_empty());
    }
}
