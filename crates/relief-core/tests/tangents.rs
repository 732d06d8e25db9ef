//! Tangent generation against analytic frames, mirrored seams, degenerate input and random
//! meshes. Angles are between tangent directions (`xyz`), in degrees.

use std::f32::consts::TAU;

use glam::{Vec2, Vec3, Vec4};
use relief_core::mesh::Mesh;
use relief_core::primitives;
use relief_core::tangents::{
    self, AngleStats, TangentMethod, TangentPolicy, angle_deg, bitangent, compare_tangents,
    ensure_tangents, generate_tangents, report_for,
};

const METHODS: [TangentMethod; 2] = TangentMethod::ALL;

/// Every tangent is finite, unit (±1e-5), perpendicular to its unit normal (|dot| < 1e-5) and
/// has w exactly ±1.
fn assert_valid_frames(what: &str, m: &Mesh) {
    assert_eq!(m.validate(), Ok(()), "{what}");
    let t = m.tangents.as_ref().expect("tangents were generated");
    for (i, (t, n)) in t.iter().zip(&m.normals).enumerate() {
        let n = n.try_normalize().unwrap_or(Vec3::Z);
        assert!(t.is_finite(), "{what}: tangent {i} = {t}");
        assert!(
            (t.truncate().length() - 1.0).abs() < 1e-5,
            "{what}: tangent {i} = {t} is not unit"
        );
        assert!(
            t.truncate().dot(n).abs() < 1e-5,
            "{what}: tangent {i} = {t} is not ⟂ N = {n}"
        );
        assert!(
            t.w == 1.0 || t.w == -1.0,
            "{what}: tangent {i} has w = {}",
            t.w
        );
    }
}

/// Per-vertex angles between generated and analytic tangents for the vertices `keep` accepts.
fn against_analytic(m: &Mesh, method: TangentMethod, keep: impl Fn(usize) -> bool) -> AngleStats {
    let analytic = m
        .tangents
        .clone()
        .expect("primitives carry analytic tangents");
    let mut g = m.clone();
    let report = generate_tangents(&mut g, method).unwrap();
    assert_eq!(
        report.split_vertices, 0,
        "{method}: a mesh without seams must keep its layout"
    );
    assert_eq!(g.indices, m.indices, "{method}");
    assert_valid_frames(method.name(), &g);
    let t = g.tangents.unwrap();
    AngleStats::from_pairs(
        (0..m.vertex_count())
            .filter(|&i| keep(i))
            .map(|i| (analytic[i], t[i])),
    )
}

/// A `(cols + 1) × (rows + 1)` grid of vertices, counter-clockwise, with frames from `at(u, v)`.
fn grid(cols: u32, rows: u32, at: impl Fn(f32, f32) -> (Vec3, Vec3, Vec2, Vec3)) -> Mesh {
    let mut m = Mesh {
        tangents: Some(Vec::new()),
        ..Mesh::default()
    };
    for r in 0..=rows {
        for c in 0..=cols {
            let (p, n, uv, t) = at(c as f32 / cols as f32, r as f32 / rows as f32);
            m.positions.push(p);
            m.normals.push(n);
            m.uvs.push(uv);
            m.tangents.as_mut().unwrap().push(t.extend(1.0));
        }
    }
    let s = cols + 1;
    for r in 0..rows {
        for c in 0..cols {
            let i = r * s + c;
            m.indices.extend([i, i + 1, i + s + 1, i, i + s + 1, i + s]);
        }
    }
    m
}

/// An open cylinder of radius 1 around +Y: u around (0 at +Z towards +X), v up.
fn cylinder(segments: u32, rows: u32) -> Mesh {
    grid(segments, rows, |u, v| {
        let a = u * TAU;
        let n = Vec3::new(a.sin(), 0.0, a.cos());
        (
            n + Vec3::Y * v * 2.0,
            n,
            Vec2::new(u, v),
            Vec3::new(a.cos(), 0.0, -a.sin()),
        )
    })
}

/// Flat primitives: every vertex within 1e-3° of the analytic tangent (the exact answer).
#[test]
fn flat_primitives_reproduce_analytic_tangents() {
    let flats = [
        ("quad", primitives::quad(2.0, 1.0)),
        ("plane", primitives::plane(4.0, 3.0)),
        ("cube", primitives::cube(1.5)),
    ];
    for method in METHODS {
        for (name, m) in &flats {
            let s = against_analytic(m, method, |_| true);
            assert_eq!(s.compared, m.vertex_count());
            assert!(s.max_deg < 1e-3, "{method} {name}: {s}");
            assert_eq!(s.handedness_mismatches, 0, "{method} {name}: {s}");
        }
    }
}

/// Curved grids (sphere 24×12, torus 24×12): away from the poles, where the analytic frame is
/// singular, and the u seam, every vertex within 0.05° of analytic. At the seam, whose
/// duplicated vertices see faces on one side only, the face chord leans by half a segment
/// (180°/24 = 7.5°) and projecting it onto the tangent plane removes only part of the lean: at
/// most 7.5° (±0.3°) is left, asserted too, as that is why the seam is excluded. On a cylinder
/// (24×4) the normal is perpendicular to the axis and the projection removes all of it, so there
/// the seam is included in the 0.05° bound.
#[test]
fn curved_primitives_match_analytic_tangents_away_from_poles_and_seams() {
    let (seg, rows) = (24, 12);
    let stride = seg + 1;
    let col = |i: usize| i % stride;
    let row = |i: usize| i / stride;
    let on_seam = |i: usize| col(i) == 0 || col(i) == seg;
    let meshes = [
        (
            "sphere",
            primitives::uv_sphere(1.0, seg as u32, rows as u32),
            true,
        ),
        (
            "torus",
            primitives::torus(1.0, 0.3, seg as u32, rows as u32),
            false,
        ),
    ];
    for method in METHODS {
        for (name, m, poles) in &meshes {
            let off_pole = |i: usize| !poles || (row(i) > 0 && row(i) < rows);
            let s = against_analytic(m, method, |i| !on_seam(i) && off_pole(i));
            assert!(s.compared >= 23 * 11, "{method} {name}: {s}");
            assert!(s.max_deg < 0.05, "{method} {name}: {s}");
            assert_eq!(s.handedness_mismatches, 0, "{method} {name}: {s}");
            let seam = against_analytic(m, method, |i| on_seam(i) && off_pole(i));
            assert!(
                (seam.max_deg - 7.5).abs() < 0.3,
                "{method} {name} seam: {seam}"
            );
        }
        let c = cylinder(seg as u32, 4);
        let s = against_analytic(&c, method, |_| true);
        assert!(s.max_deg < 0.05, "{method} cylinder: {s}");
        assert_eq!(s.handedness_mismatches, 0, "{method} cylinder: {s}");
    }
}

/// A 8×4-cell quad over x ∈ [−1, 1] whose right half mirrors the left half's u (u = 1 − |x|).
fn mirrored_quad() -> Mesh {
    let mut m = grid(8, 4, |a, b| {
        let x = a * 2.0 - 1.0;
        (
            Vec3::new(x, b, 0.0),
            Vec3::Z,
            Vec2::new(1.0 - x.abs(), b),
            Vec3::X,
        )
    });
    m.tangents = None;
    m
}

/// Left half: T = +X, w = +1; right half: T = −X, w = −1 (within 1e-3°); on both sides the
/// bitangent is +Y, along +v. The seam column (5 vertices) is split, so every face corner gets
/// its own side's frame.
#[test]
fn mirrored_uvs_flip_handedness_and_split_the_seam() {
    let before = mirrored_quad();
    for method in METHODS {
        let mut m = before.clone();
        let r = generate_tangents(&mut m, method).unwrap();
        assert_valid_frames(method.name(), &m);
        assert_eq!(r.split_vertices, 5, "{method}: {r}");
        assert_eq!(r.vertices, 45 + 5);
        assert_eq!((r.positive_w, r.negative_w), (25, 25), "{method}: {r}");
        assert_eq!(r.degenerate_faces, 0);
        let t = m.tangents.as_ref().unwrap();
        for tri in m.triangles() {
            let centre_x: f32 = tri.iter().map(|&i| m.positions[i].x).sum::<f32>() / 3.0;
            let (dir, w) = if centre_x < 0.0 {
                (Vec3::X, 1.0)
            } else {
                (Vec3::NEG_X, -1.0)
            };
            for i in tri {
                assert_eq!(
                    t[i].w, w,
                    "{method}: vertex {i} of a face at x = {centre_x}"
                );
                assert!(
                    angle_deg(t[i], dir.extend(w)) < 1e-3,
                    "{method}: {} at x = {centre_x}",
                    t[i]
                );
                assert!(
                    bitangent(m.normals[i], t[i]).abs_diff_eq(Vec3::Y, 1e-5),
                    "{method}: B not +v"
                );
            }
        }
        // The split changed indices, not geometry: corner by corner the attributes are the same.
        for (&old, &new) in before.indices.iter().zip(&m.indices) {
            let (old, new) = (old as usize, new as usize);
            assert_eq!(
                (before.positions[old], before.uvs[old]),
                (m.positions[new], m.uvs[new])
            );
        }
    }
}
/// Rotates every tangent about its normal by `deg`.
fn rotate_tangents(m: &mut Mesh, deg: f32) {
    let normals = m.normals.clone();
    for (t, n) in m.tangents.as_mut().unwrap().iter_mut().zip(normals) {
        let r = glam::Quat::from_axis_angle(n.normalize(), deg.to_radians());
        *t = (r * t.truncate()).extend(t.w);
    }
}

/// Tangents that came from MikkTSpace regenerate to within 1e-3° (max), with no handedness
/// mismatch, per vertex on the torus and per face corner on the split mirrored quad. The same
/// comparison sees a 10° rotation and a flipped w.
#[test]
fn supplied_mikktspace_tangents_match_regenerated_ones() {
    let mut torus = primitives::torus(1.0, 0.3, 48, 24);
    generate_tangents(&mut torus, TangentMethod::MikkTSpace).unwrap();
    let mut mirrored = mirrored_quad();
    generate_tangents(&mut mirrored, TangentMethod::MikkTSpace).unwrap();
    for (name, supplied) in [("torus", &torus), ("mirrored quad", &mirrored)] {
        let summary = report_for(supplied, TangentMethod::MikkTSpace).unwrap();
        let s = summary
            .supplied_vs_regenerated
            .expect("the mesh supplied tangents");
        assert!(s.max_deg < 1e-3, "{name}: {s}");
        assert_eq!(s.handedness_mismatches, 0, "{name}: {s}");
        assert_eq!(
            s.compared,
            supplied.vertex_count(),
            "{name}: same layout, so per vertex"
        );
    }
    // Regenerating a welded mirrored quad splits it: per face corner then.
    let mut welded = mirrored_quad();
    welded.tangents = mirrored.tangents.clone().map(|t| t[..45].to_vec());
    welded.indices = mirrored_quad().indices;
    let s = report_for(&welded, TangentMethod::MikkTSpace)
        .unwrap()
        .supplied_vs_regenerated
        .unwrap();
    assert_eq!(s.compared, welded.indices.len());
    // The welded seam carries the left side's frame, so the seam corners of the right side's
    // first cell column differ: 4 cells, each of whose two triangles has 3 seam corners between them.
    assert_eq!(s.handedness_mismatches, 4 * 3, "{s}");

    let mut rotated = torus.clone();
    rotate_tangents(&mut rotated, 10.0);
    let s = compare_tangents(&torus, &rotated).unwrap();
    assert!(
        (s.median_deg - 10.0).abs() < 1e-3 && (s.max_deg - 10.0).abs() < 1e-3,
        "{s}"
    );
    let mut flipped = torus.clone();
    flipped.tangents.as_mut().unwrap()[7].w = -1.0;
    assert_eq!(
        compare_tangents(&torus, &flipped)
            .unwrap()
            .handedness_mismatches,
        1
    );

    let bare = primitives::torus(1.0, 0.3, 48, 24);
    assert!(
        compare_tangents(
            &Mesh {
                tangents: None,
                ..bare.clone()
            },
            &torus
        )
        .is_err()
    );
    assert!(compare_tangents(&primitives::quad(1.0, 1.0), &torus).is_err());
}

/// UseSupplied keeps supplied tangents bit for bit even when they are not MikkTSpace's;
/// missing ones are generated (MikkTSpace); Regenerate replaces them.
#[test]
fn ensure_tangents_follows_the_policy() {
    let analytic = primitives::torus(1.0, 0.3, 24, 12);
    let mut odd = analytic.clone();
    rotate_tangents(&mut odd, 30.0);
    let mut m = odd.clone();
    assert_eq!(
        ensure_tangents(&mut m, TangentPolicy::UseSupplied),
        Ok(None)
    );
    assert_eq!(m, odd);

    let mut bare = Mesh {
        tangents: None,
        ..analytic.clone()
    };
    let report = ensure_tangents(&mut bare, TangentPolicy::default())
        .unwrap()
        .expect("generated");
    assert_eq!(report.method, TangentMethod::MikkTSpace);
    assert_valid_frames("generated", &bare);

    let mut m = odd.clone();
    let report = ensure_tangents(
        &mut m,
        TangentPolicy::Regenerate(TangentMethod::PerTriangle),
    )
    .unwrap();
    assert_eq!(report.map(|r| r.method), Some(TangentMethod::PerTriangle));
    let s = compare_tangents(&odd, &m).unwrap();
    assert!(
        (s.median_deg - 30.0).abs() < 0.1,
        "regenerated tangents must have replaced the rotated ones: {s}"
    );
}

/// All UVs equal: every face is degenerate and counted; every vertex gets the fallback frame,
/// finite, unit and ⟂ N (checked by `assert_valid_frames` to 1e-5), on flat and curved meshes.
#[test]
fn collapsed_uvs_give_a_usable_frame_and_are_counted() {
    for method in METHODS {
        for mut m in [
            primitives::quad(1.0, 1.0),
            primitives::uv_sphere(1.0, 12, 6),
        ] {
            m.uvs.iter_mut().for_each(|uv| *uv = Vec2::splat(0.5));
            let r = generate_tangents(&mut m, method).unwrap();
            assert_eq!(r.degenerate_faces, r.triangles, "{method}: {r}");
            assert_eq!(r.split_vertices, 0);
            assert_valid_frames(method.name(), &m);
            for (t, n) in m.tangents.as_ref().unwrap().iter().zip(&m.normals) {
                assert_eq!(*t, tangents::fallback_tangent(*n));
            }
        }
    }
}

/// A zero-area triangle (repeated index) and a collinear one (own vertices) are counted; the
/// first leaves the frames of the vertices it shares exact (1e-3°), the second's lone vertices
/// get valid fallback frames.
#[test]
fn zero_area_triangles_are_counted_and_harmless() {
    for method in METHODS {
        let mut m = primitives::quad(1.0, 1.0);
        m.indices.extend([0, 1, 1]);
        let base = m.vertex_count() as u32;
        for x in [0.0, 1.0, 2.0] {
            m.positions.push(Vec3::new(x, 5.0, 0.0));
            m.normals.push(Vec3::Z);
            m.uvs.push(Vec2::new(x, x * 0.5));
        }
        m.indices.extend([base, base + 1, base + 2]);
        let r = generate_tangents(&mut m, method).unwrap();
        assert_eq!(r.degenerate_faces, 2, "{method}: {r}");
        assert_eq!(r.split_vertices, 0, "{method}: {r}");
        assert_valid_frames(method.name(), &m);
        for (i, t) in m.tangents.as_ref().unwrap()[..4].iter().enumerate() {
            assert!(
                angle_deg(*t, Vec4::X) < 1e-3 && t.w == 1.0,
                "{method}: vertex {i} = {t}"
            );
        }
    }
}

/// A small seeded generator (xorshift64*), so the random meshes are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
    }
    fn below(&mut self, n: usize) -> usize {
        ((self.next() * n as f32) as usize).min(n - 1)
    }
    fn vec3(&mut self) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next()) * 2.0 - 1.0
    }
}

/// Random soups of triangles over shared vertices (random positions, unit normals unrelated to
/// the faces, random UVs with both handednesses, repeated indices and a few collapsed UVs):
/// both generators give finite, unit (1e-5), ⟂ N (1e-5) tangents with w exactly ±1, keep every
/// face corner's position, normal and UV, and report counts that add up.
#[test]
fn random_meshes_always_get_valid_frames() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    for round in 0..24 {
        let vertices = 3 + rng.below(60);
        let mut m = Mesh::default();
        for _ in 0..vertices {
            m.positions.push(rng.vec3() * 10.0);
            m.normals
                .push(rng.vec3().try_normalize().unwrap_or(Vec3::Y));
            let uv = if rng.next() < 0.1 {
                Vec2::ZERO
            } else {
                Vec2::new(rng.next(), rng.next())
            };
            m.uvs.push(uv);
        }
        for _ in 0..1 + rng.below(120) {
            m.indices.extend([0; 3].map(|_| rng.below(vertices) as u32));
        }
        for method in METHODS {
            let mut g = m.clone();
            let r = generate_tangents(&mut g, method).unwrap();
            let what = format!("round {round}, {method}");
            assert_valid_frames(&what, &g);
            assert_eq!(r.vertices, g.vertex_count(), "{what}");
            assert_eq!(
                r.split_vertices,
                g.vertex_count() - m.vertex_count(),
                "{what}"
            );
            assert_eq!(r.positive_w + r.negative_w, r.vertices, "{what}");
            assert_eq!(r.triangles, m.triangle_count(), "{what}");
            for (&a, &b) in m.indices.iter().zip(&g.indices) {
                let (a, b) = (a as usize, b as usize);
                assert_eq!(
                    (m.positions[a], m.normals[a], m.uvs[a]),
                    (g.positions[b], g.normals[b], g.uvs[b]),
                    "{what}"
                );
            }
        }
    }
}

/// An invalid mesh is refused and left as it was, supplied tangents included.
#[test]
fn invalid_meshes_are_refused_unchanged() {
    let mut m = primitives::quad(1.0, 1.0);
    m.indices[2] = 40;
    let before = m.clone();
    assert!(generate_tangents(&mut m, TangentMethod::MikkTSpace).is_err());
    assert_eq!(m, before);
}

/// What `relief tangents` prints: every figure of the report and of the comparison.
#[test]
fn summary_text_names_every_figure() {
    let text = report_for(&mirrored_quad(), TangentMethod::PerTriangle)
        .unwrap()
        .to_string();
    for line in [
        "method            per-triangle",
        "vertices          50",
        "triangles         64",
        "degenerate faces  0",
        "handedness        +1: 25  -1: 25",
        "split vertices    5",
        "(the mesh supplied no tangents)",
    ] {
        assert!(text.contains(line), "{line:?} missing from:\n{text}");
    }
    let text = report_for(&primitives::cube(1.0), TangentMethod::MikkTSpace)
        .unwrap()
        .to_string();
    assert!(
        text.contains("median 0.000°, p99 0.000°, max 0.000°, handedness mismatches 0 of 24"),
        "{text}"
    );
}
