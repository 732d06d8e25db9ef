//! Built-in meshes with exact normals, UVs and analytic tangents.
//!
//! UVs follow relief's convention (the OpenGL one): `v` grows towards the top of the image, so
//! the bitangent `B = w · cross(N, T)` points along +v and matches an OpenGL (green-up) normal
//! map. Every primitive here has `w = +1` everywhere; the analytic tangents double as the
//! ground truth for the tangent generators.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use crate::mesh::Mesh;

/// A `width × height` rectangle in the z = 0 plane facing +Z, UV (0,0) at the bottom left.
pub fn quad(width: f32, height: f32) -> Mesh {
    face(Vec3::ZERO, Vec3::X * width, Vec3::Y * height, Vec2::ONE)
}

/// A `size × size` floor in the y = 0 plane facing +Y, with the UVs repeating `repeat` times.
/// `u` runs along +X and `v` along −Z, so that seen from above with −Z up the texture is upright.
pub fn plane(size: f32, repeat: f32) -> Mesh {
    face(
        Vec3::ZERO,
        Vec3::X * size,
        Vec3::NEG_Z * size,
        Vec2::splat(repeat),
    )
}

/// A cube of edge `size` centred on the origin, each face carrying the whole `[0, 1]²` UV
/// square.
pub fn cube(size: f32) -> Mesh {
    let h = size * 0.5;
    // (normal, u axis): v = cross(normal, u) keeps w = +1 on every face.
    let faces = [
        (Vec3::Z, Vec3::X),
        (Vec3::NEG_Z, Vec3::NEG_X),
        (Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_X, Vec3::Z),
        (Vec3::Y, Vec3::X),
        (Vec3::NEG_Y, Vec3::X),
    ];
    let mut mesh = Mesh::default();
    for (n, u) in faces {
        let v = n.cross(u);
        mesh.append(&face(n * h, u * size, v * size, Vec2::ONE), Vec3::ZERO);
    }
    mesh
}

/// A UV sphere: `u` is longitude (0 at +Z, growing towards +X), `v` latitude from the south
/// pole (0) to the north pole (1). The seam has duplicated vertices so UVs do not wrap backwards.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let (segments, rings) = (segments.max(3), rings.max(2));
    grid(segments, rings, |u, v| {
        let (lambda, phi) = (u * TAU, (v - 0.5) * PI);
        let n = Vec3::new(
            phi.cos() * lambda.sin(),
            phi.sin(),
            phi.cos() * lambda.cos(),
        );
        let t = Vec3::new(lambda.cos(), 0.0, -lambda.sin());
        (n * radius, n, t)
    })
}

/// A torus around the Y axis: `u` runs around the main ring, `v` around the tube.
pub fn torus(major_radius: f32, minor_radius: f32, segments: u32, sides: u32) -> Mesh {
    let (segments, sides) = (segments.max(3), sides.max(3));
    grid(segments, sides, |u, v| {
        let (alpha, beta) = (u * TAU, v * TAU);
        let ring = Vec3::new(alpha.sin(), 0.0, alpha.cos());
        let n = ring * beta.cos() + Vec3::Y * beta.sin();
        let p = ring * major_radius + n * minor_radius;
        let t = Vec3::new(alpha.cos(), 0.0, -alpha.sin());
        (p, n, t)
    })
}

/// The primitives the command line can name, at the sizes and resolutions it uses.
pub const NAMES: [&str; 5] = ["quad", "plane", "cube", "sphere", "torus"];

/// A primitive from [`NAMES`], or `None` for any other name.
pub fn by_name(name: &str) -> Option<Mesh> {
    Some(match name {
        "quad" => quad(2.0, 2.0),
        "plane" => plane(10.0, 5.0),
        "cube" => cube(2.0),
        "sphere" => uv_sphere(1.0, 64, 32),
        "torus" => torus(1.0, 0.35, 64, 32),
        _ => return None,
    })
}

/// A parallelogram centred on `centre`, spanned by `u_edge` and `v_edge`.
fn face(centre: Vec3, u_edge: Vec3, v_edge: Vec3, uv_scale: Vec2) -> Mesh {
    let n = u_edge.cross(v_edge).normalize();
    let t = u_edge.normalize().extend(1.0);
    let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    Mesh {
        positions: corners
            .iter()
            .map(|&(a, b)| centre + u_edge * (a - 0.5) + v_edge * (b - 0.5))
            .collect(),
        normals: vec![n; 4],
        uvs: corners
            .iter()
            .map(|&(a, b)| Vec2::new(a, b) * uv_scale)
            .collect(),
        tangents: Some(vec![t; 4]),
        colors: None,
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

/// A `(cols + 1) × (rows + 1)` vertex grid over the unit UV square, counter-clockwise from outside.
fn grid(cols: u32, rows: u32, at: impl Fn(f32, f32) -> (Vec3, Vec3, Vec3)) -> Mesh {
    let mut mesh = Mesh {
        tangents: Some(Vec::new()),
        ..Mesh::default()
    };
    let tangents = mesh.tangents.as_mut().expect("just set");
    for r in 0..=rows {
        for c in 0..=cols {
            let uv = Vec2::new(c as f32 / cols as f32, r as f32 / rows as f32);
            let (p, n, t) = at(uv.x, uv.y);
            mesh.positions.push(p);
            mesh.normals.push(n);
            mesh.uvs.push(uv);
            tangents.push(t.extend(1.0));
        }
    }
    let stride = cols + 1;
    for r in 0..rows {
        for c in 0..cols {
            let i = r * stride + c;
            mesh.indices
                .extend([i, i + 1, i + stride + 1, i, i + stride + 1, i + stride]);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all() -> Vec<(&'static str, Mesh)> {
        vec![
            ("quad", quad(2.0, 1.0)),
            ("plane", plane(4.0, 3.0)),
            ("cube", cube(1.5)),
            ("sphere", uv_sphere(1.0, 24, 12)),
            ("torus", torus(1.0, 0.3, 24, 12)),
        ]
    }

    #[test]
    fn every_primitive_validates_and_has_unit_orthogonal_frames() {
        for (name, m) in all() {
            m.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
            let t = m.tangents.as_ref().unwrap();
            for (i, (n, t)) in m.normals.iter().zip(t).enumerate() {
                assert!(
                    (n.length() - 1.0).abs() < 1e-5,
                    "{name}: normal {i} not unit"
                );
                assert!(
                    t.truncate().dot(*n).abs() < 1e-5,
                    "{name}: T not ⟂ N at {i}"
                );
                assert_eq!(t.w, 1.0);
            }
        }
    }

    /// Counter-clockwise winding seen from outside: each face normal agrees with the vertex normals.
    #[test]
    fn winding_matches_normals_and_tangents_follow_uv() {
        for (name, m) in all() {
            let t = m.tangents.as_ref().unwrap();
            for [a, b, c] in m.triangles() {
                let (pa, pb, pc) = (m.positions[a], m.positions[b], m.positions[c]);
                let face = (pb - pa).cross(pc - pa);
                if face.length() < 1e-5 {
                    continue; // collapsed triangles at the sphere's poles
                }
                let avg = m.normals[a] + m.normals[b] + m.normals[c];
                assert!(
                    face.dot(avg) > 0.0,
                    "{name}: triangle {a},{b},{c} wound clockwise"
                );
                // dP/du from the triangle must point along the tangent, dP/dv along the bitangent.
                let (e1, e2) = (pb - pa, pc - pa);
                let (d1, d2) = (m.uvs[b] - m.uvs[a], m.uvs[c] - m.uvs[a]);
                let det = d1.x * d2.y - d2.x * d1.y;
                if det.abs() < 1e-9 {
                    continue;
                }
                let dpdu = (e1 * d2.y - e2 * d1.y) / det;
                let dpdv = (e2 * d1.x - e1 * d2.x) / det;
                let tan = t[a].truncate();
                let bit = m.normals[a].cross(tan) * t[a].w;
                assert!(dpdu.dot(tan) > 0.0, "{name}: tangent against +u");
                assert!(dpdv.dot(bit) > 0.0, "{name}: bitangent against +v");
            }
        }
    }

    #[test]
    fn sphere_positions_lie_on_the_sphere() {
        let m = uv_sphere(2.0, 16, 8);
        assert!(m.positions.iter().all(|p| (p.length() - 2.0).abs() < 1e-5));
        assert!(
            m.positions
                .iter()
                .zip(&m.normals)
                .all(|(p, n)| p.normalize().abs_diff_eq(*n, 1e-5))
        );
    }

    #[test]
    fn every_name_resolves() {
        for name in NAMES {
            let m = by_name(name).unwrap_or_else(|| panic!("{name} does not resolve"));
            assert_eq!(m.validate(), Ok(()), "{name}");
        }
        assert_eq!(by_name("teapot"), None);
    }

    #[test]
    fn plane_uvs_repeat() {
        let m = plane(20.0, 10.0);
        let max_u = m.uvs.iter().map(|uv| uv.x).fold(0.0, f32::max);
        assert_eq!(max_u, 10.0);
        assert!(m.normals.iter().all(|n| *n == Vec3::Y));
    }
}
