//! Tangent generation on a million triangles: `cargo bench -p relief-core --bench tangents`.
//!
//! Prints the median of several runs for each method, for the whole `generate_tangents` call
//! (validation, corner frames, welding/splitting), on all threads and on one, and for one call
//! of the `bevy_mikktspace` library that relief's MikkTSpace reproduces bit for bit: on one
//! connected torus and on 16 separate tori.

use std::hint::black_box;
use std::time::{Duration, Instant};

use bevy_mikktspace::{Geometry, TangentSpace};
use relief_core::mesh::Mesh;
use relief_core::primitives;
use relief_core::tangents::{TangentMethod, generate_tangents};

const RUNS: usize = 5;

fn median(mut f: impl FnMut() -> Duration) -> Duration {
    let mut times: Vec<Duration> = (0..RUNS).map(|_| f()).collect();
    times.sort();
    times[RUNS / 2]
}

/// The library alone, reading the mesh in place and discarding its output.
struct Bare<'a>(&'a Mesh);

impl Bare<'_> {
    fn v(&self, face: usize, vert: usize) -> usize {
        self.0.indices[face * 3 + vert] as usize
    }
}

impl Geometry for Bare<'_> {
    fn num_faces(&self) -> usize {
        self.0.triangle_count()
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.0.positions[self.v(face, vert)].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.0.normals[self.v(face, vert)].to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.0.uvs[self.v(face, vert)].to_array()
    }
    fn set_tangent(&mut self, t: Option<TangentSpace>, _face: usize, _vert: usize) {
        black_box(t);
    }
}

/// 16 tori side by side, one mesh, a million triangles in all.
fn torus_field() -> Mesh {
    let part = primitives::torus(1.0, 0.3, 250, 125);
    let mut mesh = Mesh::default();
    for k in 0..16 {
        let base = mesh.vertex_count() as u32;
        let offset = glam::Vec3::new((k % 4) as f32, 0.0, (k / 4) as f32) * 3.0;
        mesh.positions
            .extend(part.positions.iter().map(|p| *p + offset));
        mesh.normals.extend(&part.normals);
        mesh.uvs.extend(&part.uvs);
        mesh.indices.extend(part.indices.iter().map(|i| i + base));
    }
    mesh
}

fn bench(name: &str, mesh: &Mesh) {
    println!(
        "{name}: {} vertices, {} triangles; median of {RUNS} runs, {} threads",
        mesh.vertex_count(),
        mesh.triangle_count(),
        rayon::current_num_threads()
    );
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    for method in TangentMethod::ALL {
        let time = || {
            median(|| {
                let mut m = mesh.clone();
                let start = Instant::now();
                black_box(generate_tangents(&mut m, method).expect("valid mesh"));
                start.elapsed()
            })
        };
        let all = time();
        let one = one_thread.install(time);
        println!(
            "  generate_tangents {:<14} {:>8.1} ms ({:.1} ms on one thread)",
            method.name(),
            all.as_secs_f64() * 1e3,
            one.as_secs_f64() * 1e3
        );
    }
    let t = median(|| {
        let start = Instant::now();
        bevy_mikktspace::generate_tangents(&mut Bare(mesh)).expect("infallible");
        start.elapsed()
    });
    println!(
        "  bevy_mikktspace alone, one call  {:>8.1} ms",
        t.as_secs_f64() * 1e3
    );
}

fn main() {
    let mut torus = primitives::torus(1.0, 0.3, 1000, 500);
    torus.tangents = None;
    bench("one torus", &torus);
    bench("16 tori", &torus_field());
}
