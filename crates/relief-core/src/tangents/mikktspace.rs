//! MikkTSpace through `bevy_mikktspace`, fed one face corner at a time, large meshes in chunks
//! run in parallel.
//!
//! The library is single-threaded. A mesh of more than [`MIN_CHUNK_FACES`] faces per thread is
//! cut into ranges of faces, each passed to its own call with the halo of neighbouring faces
//! that makes its results exact ([`super::chunks`]): the tangents are bit for bit those of one
//! call on the whole mesh, connected or not. That relies on the crate's
//! `corrected-edge-sorting` feature (the legacy quicksort's bug makes results depend on the
//! whole edge list), which the workspace enables.

use bevy_mikktspace::{Geometry, TangentSpace};
use glam::{Vec3, Vec4};
use rayon::prelude::*;

use super::{TangentError, chunks, try_orthonormalize};
use crate::mesh::Mesh;

/// Below this many faces per chunk a library call's fixed cost and the halo outweigh the gain.
const MIN_CHUNK_FACES: usize = 16_384;

/// The faces one library call sees: the whole mesh, or one chunk (ascending face indices).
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
    let threads = rayon::current_num_threads();
    let count = (2 * threads).min(mesh.triangle_count() / MIN_CHUNK_FACES);
    let raw = library_tangents(mesh, normals, if threads > 1 { count } else { 1 })?;
    Ok(finish(raw, &mesh.indices, normals))
}

/// The library's tangents for every corner, from `count` chunks run in parallel: bit for bit
/// those of one call on the whole mesh (see [`super::chunks`]).
fn library_tangents(
    mesh: &Mesh,
    normals: &[Vec3],
    count: usize,
) -> Result<Vec<Option<Vec4>>, TangentError> {
    Ok(if count < 2 {
        run(mesh, normals, None)?
    } else {
        let chunks = chunks::chunks(mesh, normals, count);
        let results = chunks
            .par_iter()
            .map(|c| run(mesh, normals, Some(&c.faces)))
            .collect::<Result<Vec<_>, _>>()?;
        let mut raw = vec![None; mesh.indices.len()];
        for (chunk, out) in chunks.iter().zip(results) {
            let (lo, hi) = (chunk.core.0 as usize, chunk.core.1 as usize);
            let first = chunk.faces.partition_point(|&f| (f as usize) < lo);
            raw[lo * 3..hi * 3].copy_from_slice(&out[first * 3..(first + hi - lo) * 3]);
        }
        raw
    })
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

    /// A grid of `n × n` quads over [-1, 1]², gently curved, UVs mirrored at x = 0 (u = |x|),
    /// a seam of split vertices along y = 0, with faces collapsed in space (two corners at one
    /// position), stripes of faces with zero UV area chained across the grid, and a fin: a
    /// third face on one edge (non-manifold).
    fn awkward_grid(n: usize) -> Mesh {
        let mut mesh = Mesh::default();
        let at = |i: usize| i as f32 / n as f32 * 2.0 - 1.0;
        let mut id = vec![[0u32; 2]; (n + 1) * (n + 1)];
        for j in 0..=n {
            for i in 0..=n {
                let (x, y) = (at(i), at(j));
                let p = Vec3::new(x, y, 0.2 * (x * 3.0).sin() * (y * 2.0).cos());
                // A zero-width band in v every 7th row, chained through the grid by index.
                let v = if j % 7 == 3 { at(j - 1) } else { y };
                for (side, uv) in [
                    (0, glam::Vec2::new(x.abs(), v)),
                    (1, glam::Vec2::new(x.abs(), v + 5.0)),
                ] {
                    id[j * (n + 1) + i][side] = mesh.vertex_count() as u32;
                    mesh.positions.push(p);
                    mesh.normals
                        .push(Vec3::new(-0.3 * x, 0.1 * y, 1.0).normalize());
                    mesh.uvs.push(uv);
                }
            }
        }
        for j in 0..n {
            for i in 0..n {
                // Upper half uses the second UV island: a seam at the middle row.
                let side = usize::from(j >= n / 2);
                let v = |i: usize, j: usize| id[j * (n + 1) + i][side];
                let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
                mesh.indices.extend([a, b, c, a, c, d]);
            }
        }
        // Collapse some faces: their corners meet one position.
        for f in (5..mesh.triangle_count()).step_by(97) {
            let (a, b) = (
                mesh.indices[f * 3] as usize,
                mesh.indices[f * 3 + 1] as usize,
            );
            mesh.positions[b] = mesh.positions[a];
        }
        let (a, b) = (mesh.indices[30], mesh.indices[31]);
        let tip = mesh.vertex_count() as u32;
        mesh.positions.push(Vec3::new(0.0, 0.0, 1.0));
        mesh.normals.push(Vec3::Y);
        mesh.uvs.push(glam::Vec2::new(0.3, 0.7));
        mesh.indices.extend([a, b, tip]);
        mesh
    }

    /// Several tori, a small torus whose every triangle has its own three vertices (joined only
    /// by identical attributes), and a cube exactly on top of another (joined the same way),
    /// with parts interleaved in face order.
    fn parts() -> Mesh {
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
        let tail = mesh.indices.split_off(mesh.indices.len() - 3 * 300);
        mesh.indices.splice(0..0, tail);
        mesh
    }

    /// The faces of `mesh` in a scrambled but fixed order, so that chunks of consecutive faces
    /// are scattered over the surface and their halos are large.
    fn shuffled(mut mesh: Mesh) -> Mesh {
        let faces: Vec<[u32; 3]> = mesh
            .indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        let n = faces.len();
        mesh.indices = (0..n).flat_map(|k| faces[(k * 7919) % n]).collect();
        mesh
    }

    fn bits(t: &[Option<Vec4>]) -> Vec<Option<[u32; 4]>> {
        t.iter()
            .map(|t| t.map(|t| t.to_array().map(f32::to_bits)))
            .collect()
    }

    /// Chunked calls give the library's own output for one call, bit for bit, on meshes with
    /// seams, mirrored UVs, degenerate and zero-UV-area faces, a non-manifold edge, separate
    /// parts joined only by identical attributes, and a face order that scatters every chunk.
    #[test]
    fn chunks_give_bit_identical_tangents() {
        let torus = primitives::torus(1.0, 0.3, 48, 24);
        assert_eq!(7919 % torus.triangle_count() as u32 % 2, 1, "coprime step");
        let sphere = primitives::uv_sphere(1.0, 32, 16);
        let meshes = [
            ("awkward grid", awkward_grid(40)),
            ("parts", parts()),
            ("sphere (pole faces)", sphere),
            ("shuffled torus", shuffled(torus)),
            ("shuffled awkward grid", shuffled(awkward_grid(41))),
        ];
        for (name, mesh) in meshes {
            mesh.validate().unwrap();
            let normals: Vec<Vec3> = mesh.normals.iter().map(|n| n.normalize()).collect();
            let single = bits(&run(&mesh, &normals, None).unwrap());
            assert!(single.iter().filter(|t| t.is_some()).count() > single.len() / 2);
            for count in [2, 3, 8, 33] {
                let chunked = bits(&library_tangents(&mesh, &normals, count).unwrap());
                if let Some(c) = (0..single.len()).find(|&c| chunked[c] != single[c]) {
                    panic!(
                        "{name}, {count} chunks, corner {c}: {:?}, one call {:?}",
                        chunked[c], single[c]
                    );
                }
            }
        }
    }

    /// Without the halo a chunk's border corners do differ, so the test above can fail.
    #[test]
    fn a_chunk_without_its_halo_differs() {
        let mesh = primitives::torus(1.0, 0.3, 48, 24);
        let half: Vec<u32> = (0..mesh.triangle_count() as u32 / 2).collect();
        let alone = bits(&run(&mesh, &mesh.normals, Some(&half)).unwrap());
        let whole = bits(&run(&mesh, &mesh.normals, None).unwrap());
        assert_ne!(alone[..], whole[..alone.len()]);
    }

    #[test]
    fn a_chunk_holds_its_core_and_one_ring() {
        let grid = awkward_grid(20);
        let normals: Vec<Vec3> = grid.normals.iter().map(|n| n.normalize()).collect();
        let chunks = chunks::chunks(&grid, &normals, 4);
        assert_eq!(chunks.len(), 4);
        assert_eq!(chunks[0].core.0, 0);
        assert_eq!(chunks[3].core.1 as usize, grid.triangle_count());
        for c in &chunks {
            assert!(c.faces.windows(2).all(|w| w[0] < w[1]));
            assert!((c.core.0..c.core.1).all(|f| c.faces.binary_search(&f).is_ok()));
            assert!(c.faces.len() > (c.core.1 - c.core.0) as usize);
            assert!(c.faces.len() < grid.triangle_count());
        }
    }
}
