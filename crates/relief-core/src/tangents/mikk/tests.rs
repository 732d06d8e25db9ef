//! Bit-for-bit agreement with one `bevy_mikktspace` call, on meshes chosen to exercise every
//! rule: seams, mirrored UVs, faces collapsed in space or in UV, welded duplicates, a
//! non-manifold edge, separate parts, scrambled face orders and random triangle soups.

use bevy_mikktspace::{Geometry, TangentSpace};
use glam::{Vec2, Vec3, Vec4};

use super::library_tangents;
use crate::mesh::Mesh;
use crate::primitives;

/// The library fed one face corner at a time: the reference.
struct Library<'a> {
    mesh: &'a Mesh,
    normals: &'a [Vec3],
    out: Vec<Option<Vec4>>,
}

impl Library<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face * 3 + vert] as usize
    }
}

impl Geometry for Library<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.triangle_count()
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

fn library(mesh: &Mesh, normals: &[Vec3]) -> Vec<Option<Vec4>> {
    let mut library = Library {
        mesh,
        normals,
        out: vec![None; mesh.indices.len()],
    };
    bevy_mikktspace::generate_tangents(&mut library).expect("the library has no errors");
    library.out
}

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

/// 16 tori side by side in one mesh, the benchmark's mesh at a reduced size.
fn torus_field(segments: u32) -> Mesh {
    let part = primitives::torus(1.0, 0.3, segments, segments / 2);
    let mut mesh = Mesh::default();
    for k in 0..16 {
        let offset = Vec3::new((k % 4) as f32, 0.0, (k / 4) as f32) * 3.0;
        append(&mut mesh, &part, offset);
    }
    mesh
}

/// A small deterministic generator (xorshift), so the soups are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 32) as u32
    }

    fn below(&mut self, n: u32) -> u32 {
        self.next() % n
    }
}

/// Random triangles over a small pool of vertices, whose attributes are drawn from small sets
/// so that distinct vertices weld, edges are shared by one, two or more faces in either
/// direction, UV mappings flip and collapse, and some faces repeat a corner.
fn soup(seed: u64, vertices: u32, faces: u32) -> Mesh {
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let mut mesh = Mesh::default();
    let coarse = |r: &mut Rng, n: u32| r.below(n) as f32 / (n - 1) as f32;
    for _ in 0..vertices {
        let p = Vec3::new(
            coarse(&mut rng, 5),
            coarse(&mut rng, 5),
            coarse(&mut rng, 3),
        );
        let n = Vec3::new(coarse(&mut rng, 3) - 0.5, coarse(&mut rng, 3) - 0.5, 1.0).normalize();
        mesh.positions.push(p);
        mesh.normals.push(n);
        mesh.uvs
            .push(Vec2::new(coarse(&mut rng, 4), coarse(&mut rng, 4)));
    }
    for _ in 0..faces {
        let a = rng.below(vertices);
        // Mostly near neighbours in index order, so that faces share edges.
        let near = |r: &mut Rng| (a + 1 + r.below(6)).min(vertices - 1);
        let (b, c) = (near(&mut rng), near(&mut rng));
        let c = if rng.below(20) == 0 { b } else { c };
        mesh.indices.extend([a, b, c]);
    }
    mesh
}

/// Faces collapsed in space (exactly and nearly), welded duplicates of every vertex, and a
/// vertex touched only by collapsed faces.
fn degenerate_and_duplicated() -> Mesh {
    let mut mesh = primitives::uv_sphere(1.0, 24, 12);
    mesh.tangents = None;
    let n = mesh.vertex_count() as u32;
    for v in 0..n as usize {
        mesh.positions.push(mesh.positions[v]);
        mesh.normals.push(mesh.normals[v]);
        mesh.uvs.push(mesh.uvs[v]);
    }
    // Every third face uses the duplicates.
    for (f, t) in mesh.indices.chunks_exact_mut(3).enumerate() {
        if f % 3 == 0 {
            t.iter_mut().for_each(|i| *i += n);
        }
    }
    for f in (7..mesh.triangle_count()).step_by(31) {
        let (a, b) = (
            mesh.indices[f * 3] as usize,
            mesh.indices[f * 3 + 1] as usize,
        );
        mesh.positions[b] = mesh.positions[a];
    }
    for f in (11..mesh.triangle_count()).step_by(37) {
        let (a, c) = (
            mesh.indices[f * 3] as usize,
            mesh.indices[f * 3 + 2] as usize,
        );
        mesh.positions[c] = mesh.positions[a] + Vec3::splat(1e-7);
    }
    let lone = mesh.vertex_count() as u32;
    mesh.positions.extend([Vec3::splat(3.0); 2]);
    mesh.normals.extend([Vec3::Z; 2]);
    mesh.uvs.extend([Vec2::ZERO, Vec2::ONE]);
    mesh.indices.extend([lone, lone + 1, lone]);
    mesh
}

fn assert_identical(name: &str, mesh: &Mesh) {
    mesh.validate().unwrap();
    let normals: Vec<Vec3> = mesh
        .normals
        .iter()
        .map(|n| super::super::unit_normal(*n))
        .collect();
    let expected = bits(&library(mesh, &normals));
    let ours = bits(&library_tangents(
        &mesh.positions,
        &normals,
        &mesh.uvs,
        &mesh.indices,
    ));
    if let Some(c) = (0..expected.len()).find(|&c| ours[c] != expected[c]) {
        panic!(
            "{name}, corner {c} (face {}): {:?}, the library {:?}",
            c / 3,
            ours[c],
            expected[c]
        );
    }
}

#[test]
fn bit_identical_to_the_library_on_awkward_meshes() {
    let torus = primitives::torus(1.0, 0.3, 48, 24);
    assert_eq!(7919 % torus.triangle_count() as u32 % 2, 1, "coprime step");
    let meshes = [
        ("awkward grid", awkward_grid(40)),
        ("parts", parts()),
        ("sphere (pole faces)", primitives::uv_sphere(1.0, 32, 16)),
        ("shuffled torus", shuffled(torus)),
        ("shuffled awkward grid", shuffled(awkward_grid(41))),
        ("degenerate and duplicated", degenerate_and_duplicated()),
        ("16 tori", torus_field(40)),
    ];
    for (name, mesh) in &meshes {
        assert_identical(name, mesh);
    }
}

#[test]
fn bit_identical_to_the_library_on_the_built_in_primitives() {
    for name in ["quad", "plane", "cube", "sphere", "torus"] {
        let mesh = primitives::by_name(name).unwrap_or_else(|| panic!("no primitive {name}"));
        assert_identical(name, &mesh);
    }
}

#[test]
fn bit_identical_to_the_library_on_random_soups() {
    for seed in 0..200 {
        let (vertices, faces) = (8 + seed as u32 % 40, 4 + (seed as u32 * 7) % 90);
        assert_identical(&format!("soup {seed}"), &soup(seed, vertices, faces));
    }
}

/// Groups are summed in parallel: the bits do not depend on the number of threads.
#[test]
fn the_thread_count_does_not_change_a_bit() {
    let mesh = shuffled(torus_field(60));
    let normals: Vec<Vec3> = mesh.normals.iter().map(|n| n.normalize()).collect();
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        bits(
            &pool.install(|| library_tangents(&mesh.positions, &normals, &mesh.uvs, &mesh.indices)),
        )
    };
    let one = on(1);
    assert!(one.iter().filter(|t| t.is_some()).count() > one.len() * 9 / 10);
    assert_eq!(on(3), one);
    assert_eq!(bits(&library(&mesh, &normals)), one);
}

/// The comparison can fail: one vertex moved by 1e-4 of the torus's size, on our side only,
/// changes the bits of the corners around it and nothing else.
#[test]
fn a_small_change_is_caught() {
    let mesh = primitives::torus(1.0, 0.3, 24, 12);
    let normals: Vec<Vec3> = mesh.normals.iter().map(|n| n.normalize()).collect();
    let mut moved = mesh.positions.clone();
    let v = mesh.indices[40] as usize;
    moved[v].x += 1e-4;
    let ours = bits(&library_tangents(
        &moved,
        &normals,
        &mesh.uvs,
        &mesh.indices,
    ));
    let expected = bits(&library(&mesh, &normals));
    let differ: Vec<usize> = (0..ours.len())
        .filter(|&c| ours[c] != expected[c])
        .collect();
    assert!(!differ.is_empty());
    assert!(differ.len() < 40, "{} corners differ", differ.len());
}
