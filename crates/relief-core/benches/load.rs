//! Loading a one-million-triangle model: OBJ (with and without normals) and binary glTF.
//!
//! `cargo bench -p relief-core --bench load` writes the files into a temporary folder, then
//! prints the median of five loads of each (target: the OBJ under 1.5 s).

#[path = "../tests/load/builders.rs"]
mod builders;

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use relief_core::load::{LoadOptions, load_model};
use serde_json::json;

/// 1001 × 501 vertices: 1000 × 500 quads, 1 000 000 triangles.
const COLS: usize = 1000;
const ROWS: usize = 500;
const RUNS: usize = 5;

fn vertex(i: usize, j: usize) -> ([f32; 3], [f32; 2], [f32; 3]) {
    let (u, v) = (i as f32 / COLS as f32, j as f32 / ROWS as f32);
    // A gentle wave, so that normals are not all equal.
    let (x, y) = (u * 4.0 - 2.0, v * 2.0 - 1.0);
    let z = 0.1 * (x * 3.0).sin() * (y * 5.0).cos();
    let n = [
        -0.3 * (x * 3.0).cos() * (y * 5.0).cos(),
        0.5 * (x * 3.0).sin() * (y * 5.0).sin(),
        1.0,
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + 1.0).sqrt();
    ([x, y, z], [u, v], n.map(|c| c / len))
}

fn triangles() -> impl Iterator<Item = [usize; 3]> {
    (0..ROWS).flat_map(|j| {
        (0..COLS).flat_map(move |i| {
            let a = j * (COLS + 1) + i;
            let (b, c, d) = (a + 1, a + COLS + 2, a + COLS + 1);
            [[a, b, c], [a, c, d]]
        })
    })
}

fn write_obj(path: &Path, normals: bool) {
    let mut s = String::with_capacity(80 << 20);
    for j in 0..=ROWS {
        for i in 0..=COLS {
            let (p, uv, n) = vertex(i, j);
            writeln!(s, "v {:.6} {:.6} {:.6}", p[0], p[1], p[2]).unwrap();
            writeln!(s, "vt {:.6} {:.6}", uv[0], uv[1]).unwrap();
            if normals {
                writeln!(s, "vn {:.6} {:.6} {:.6}", n[0], n[1], n[2]).unwrap();
            }
        }
    }
    for [a, b, c] in triangles() {
        let (a, b, c) = (a + 1, b + 1, c + 1);
        if normals {
            writeln!(s, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}").unwrap();
        } else {
            writeln!(s, "f {a}/{a} {b}/{b} {c}/{c}").unwrap();
        }
    }
    std::fs::write(path, s).unwrap();
}

fn write_glb(dir: &Path) -> std::path::PathBuf {
    let mut g = builders::Gltf::new();
    let (mut pos, mut uvs, mut nrm) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..=ROWS {
        for i in 0..=COLS {
            let (p, uv, n) = vertex(i, j);
            pos.extend(p);
            uvs.extend([uv[0], 1.0 - uv[1]]);
            nrm.extend(n);
        }
    }
    let idx: Vec<u32> = triangles().flatten().map(|i| i as u32).collect();
    let (p, n, t, i) = (
        g.floats(&pos, "VEC3"),
        g.floats(&nrm, "VEC3"),
        g.floats(&uvs, "VEC2"),
        g.indices(&idx),
    );
    let prim =
        json!({ "attributes": { "POSITION": p, "NORMAL": n, "TEXCOORD_0": t }, "indices": i });
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    g.write_glb(dir, "million")
}

fn median_load(path: &Path) -> (Duration, usize) {
    let mut times = Vec::new();
    let mut tris = 0;
    for _ in 0..RUNS {
        let t = Instant::now();
        let scene = load_model(path, &LoadOptions::default()).expect("load");
        times.push(t.elapsed());
        tris = scene.objects.iter().map(|o| o.mesh.triangle_count()).sum();
    }
    times.sort();
    (times[RUNS / 2], tris)
}

fn main() {
    let dir = tempfile::tempdir().expect("temp dir");
    let obj = dir.path().join("million.obj");
    let bare = dir.path().join("million-no-normals.obj");
    write_obj(&obj, true);
    write_obj(&bare, false);
    let glb = write_glb(dir.path());
    println!("load, median of {RUNS} runs");
    for (label, path) in [("OBJ", &obj), ("OBJ without normals", &bare), ("GLB", &glb)] {
        let (t, tris) = median_load(path);
        let mb = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0) as f64 / 1e6;
        println!(
            "  {label:<20} {tris:>8} triangles  {mb:>6.1} MB  {:>8.1} ms  {:>6.2} Mtri/s",
            t.as_secs_f64() * 1e3,
            tris as f64 / t.as_secs_f64() / 1e6
        );
    }
}
