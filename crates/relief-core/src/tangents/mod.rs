//! Tangent frames for normal mapping: generation, policy, comparison.
//!
//! Two generators fill [`Mesh::tangents`]:
//! - [`TangentMethod::MikkTSpace`], the de-facto standard (Blender, xNormal, Substance and glTF
//!   all bake normal maps against it): `bevy_mikktspace`'s results bit for bit, computed by
//!   relief's own parallel implementation of the same steps (see `mikk`);
//! - [`TangentMethod::PerTriangle`], the course's method: solve `E = ΔU·T + ΔV·B` per triangle,
//!   accumulate per vertex, Gram-Schmidt against `N`.
//!
//! # Face corners, welding and splitting
//! Both generators first compute one tangent per *face corner* (one per index), because a frame
//! belongs to a face: a welded vertex on a mirrored UV seam is touched by faces whose UV mapping
//! has opposite handedness, and no single `vec4` can serve both sides. The corners are then
//! gathered back per vertex: when all corners of a vertex agree (same `w`, tangents within
//! [`SPLIT_ANGLE_DEG`]) the vertex keeps one tangent; otherwise it is split, one copy of its
//! position, normal and UV per distinct frame, and the indices of the disagreeing corners are
//! redirected to the copies. The first frame met keeps the original index, so meshes without
//! seams keep their exact vertex layout.
//!
//! # Degenerate faces
//! A face with (nearly) zero area or a (nearly) singular UV mapping has no tangent of its own; its
//! corners take the frame of the vertex they share with healthy faces (the per-triangle method
//! also leaves such faces out of the sums). A vertex touched only by such faces gets
//! [`fallback_tangent`], a unit vector perpendicular to `N` with `w = +1`. Output is never NaN:
//! every tangent is unit, perpendicular to the (normalised) vertex normal and has `w` exactly ±1.
//!
//! Apart from those corners, MikkTSpace's frames are used exactly as the library computes them,
//! because a normal map only looks right with the frames it was baked against. That includes
//! places where they look odd: the library welds only bit-identical corners, so the pole
//! triangles of a UV sphere (collapsed in space, not in UV) still join their neighbours' sums
//! and the pole vertices get tangents far from the analytic ones, where the per-triangle method
//! is off by half a segment.

mod mikk;
mod per_triangle;
mod report;
mod weld;

use std::fmt;
use std::str::FromStr;

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;
use thiserror::Error;

use crate::mesh::{Mesh, MeshError};

pub use report::{
    AngleStats, FaceAngle, TangentReport, TangentSummary, WORST_FACES, angle_deg, compare_tangents,
    report_for, worst_faces,
};

/// Corners of one vertex whose tangents differ by more than this (or differ in `w`) split it.
pub const SPLIT_ANGLE_DEG: f32 = 0.1;

/// A triangle (in space or in UV) whose doubled area is below this fraction of its longest edge
/// squared counts as zero-area: scale-free, and it also catches slivers with one vanishing
/// edge, such as a sphere's pole triangles whose apexes differ only by rounding.
const DEGENERATE_RATIO: f32 = 1e-6;

/// How tangents are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TangentMethod {
    /// Mikkelsen's tangent space, the convention normal-map bakers use.
    #[default]
    MikkTSpace,
    /// Per-triangle edge/ΔUV solve, angle-weighted per vertex, Gram-Schmidt against `N`.
    PerTriangle,
}

impl TangentMethod {
    /// Every method, in the order lists show them.
    pub const ALL: [TangentMethod; 2] = [TangentMethod::MikkTSpace, TangentMethod::PerTriangle];

    /// The name used on the command line and in scene files.
    pub fn name(self) -> &'static str {
        match self {
            TangentMethod::MikkTSpace => "mikktspace",
            TangentMethod::PerTriangle => "per-triangle",
        }
    }
}

impl fmt::Display for TangentMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TangentMethod {
    type Err = TangentError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| TangentError::UnknownMethod(s.to_owned()))
    }
}

/// What [`ensure_tangents`] does with tangents a model file supplied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TangentPolicy {
    /// Keep supplied tangents untouched; generate MikkTSpace ones only where there are none.
    #[default]
    UseSupplied,
    /// Always replace them.
    Regenerate(TangentMethod),
    /// Keep supplied tangents and generate none: for tools that report on what a file holds,
    /// such as `relief tangents`, which must tell supplied tangents from generated ones.
    AsSupplied,
}

/// Why tangents could not be generated or compared.
#[derive(Debug, Error, PartialEq)]
pub enum TangentError {
    /// The mesh fails the mesh checks.
    #[error("invalid mesh")]
    Mesh(#[from] MeshError),
    /// A method name that is neither `mikktspace` nor `per-triangle`.
    #[error("unknown tangent method {0:?} (use mikktspace or per-triangle)")]
    UnknownMethod(String),
    /// The MikkTSpace generator gave up, with its reason.
    #[error("MikkTSpace failed: {0}")]
    MikkTSpace(String),
    /// One of the meshes compared has no tangents: "first" or "second".
    #[error("cannot compare tangents: {0} mesh has no tangents")]
    MissingTangents(&'static str),
    /// The meshes compared differ in vertex count or layout, so their tangents do not correspond.
    #[error("cannot compare tangents: {0}")]
    LayoutMismatch(String),
}

/// Replaces `mesh.tangents` with generated ones, splitting vertices on handedness seams.
///
/// The mesh must be valid apart from its tangents (which are discarded); on error the mesh is
/// left unchanged.
pub fn generate_tangents(
    mesh: &mut Mesh,
    method: TangentMethod,
) -> Result<TangentReport, TangentError> {
    generate_tangents_tracked(mesh, method).map(|(report, _)| report)
}

/// [`generate_tangents`], also returning for every vertex of the result the vertex of the input
/// it is (a copy of), so that attributes relief does not hold can follow the split.
pub fn generate_tangents_tracked(
    mesh: &mut Mesh,
    method: TangentMethod,
) -> Result<(TangentReport, Vec<u32>), TangentError> {
    let supplied = mesh.tangents.take();
    if let Err(e) = mesh.validate() {
        mesh.tangents = supplied;
        return Err(e.into());
    }
    let vertices_before = mesh.vertex_count();
    let normals: Vec<Vec3> = mesh.normals.par_iter().map(|n| unit_normal(*n)).collect();
    let degenerate = degenerate_faces(mesh);
    let mut corners = match method {
        TangentMethod::MikkTSpace => mikk::corner_tangents(mesh, &normals),
        TangentMethod::PerTriangle => per_triangle::corner_tangents(mesh, &normals, &degenerate),
    };
    // MikkTSpace does give degenerate faces a frame, but one that can disagree with their healthy
    // neighbours' and so split vertices for nothing; both generators let such corners inherit.
    for (face, _) in corners
        .chunks_exact_mut(3)
        .zip(&degenerate)
        .filter(|(_, d)| **d)
    {
        face.fill(None);
    }
    let copied_from = weld::weld_or_split(mesh, &normals, corners);
    let origin = (0..vertices_before as u32).chain(copied_from).collect();
    let tangents = mesh.tangents.as_deref().unwrap_or_default();
    let positive_w = tangents.iter().filter(|t| t.w > 0.0).count();
    let report = TangentReport {
        method,
        vertices: mesh.vertex_count(),
        triangles: mesh.triangle_count(),
        degenerate_faces: degenerate.iter().filter(|d| **d).count(),
        split_vertices: mesh.vertex_count() - vertices_before,
        positive_w,
        negative_w: tangents.len() - positive_w,
    };
    Ok((report, origin))
}

/// Makes sure `mesh` has tangents, following `policy` (which, as [`TangentPolicy::AsSupplied`],
/// may leave a mesh without them).
///
/// Returns the generation report, or `None` when supplied tangents were kept as they are.
pub fn ensure_tangents(
    mesh: &mut Mesh,
    policy: TangentPolicy,
) -> Result<Option<TangentReport>, TangentError> {
    let method = match (policy, &mesh.tangents) {
        (TangentPolicy::UseSupplied | TangentPolicy::AsSupplied, Some(_))
        | (TangentPolicy::AsSupplied, None) => {
            mesh.validate()?;
            return Ok(None);
        }
        (TangentPolicy::UseSupplied, None) => {
            // One line per mesh, not per vertex: a model without tangents is normal, not a fault.
            log::info!(
                "mesh with {} vertices has no tangents; generating MikkTSpace tangents",
                mesh.vertex_count()
            );
            TangentMethod::MikkTSpace
        }
        (TangentPolicy::Regenerate(method), _) => method,
    };
    generate_tangents(mesh, method).map(Some)
}

/// Gram-Schmidt: the part of `t` perpendicular to the unit normal `n`, normalised,
/// `T = normalize(T − dot(T, N)·N)`. The CPU twin of the shader's `orthonormalize`, including
/// its answer when `t` is (nearly) parallel to `n`: the projection of +X (of +Y when `n` is
/// within ~25° of ±X), so that a degenerate frame stays usable instead of turning into NaN.
pub fn orthonormalize(t: Vec3, n: Vec3) -> Vec3 {
    let o = t - t.dot(n) * n;
    let len2 = o.dot(o);
    if len2 < 1e-12 {
        let a = if n.x.abs() > 0.9 { Vec3::Y } else { Vec3::X };
        return n.cross(a.cross(n)).normalize();
    }
    o * len2.sqrt().recip()
}

/// [`orthonormalize`], or `None` when `t` has (almost) no component perpendicular to `n`.
pub fn try_orthonormalize(t: Vec3, n: Vec3) -> Option<Vec3> {
    let p = t - t.dot(n) * n;
    // Below ~1e-5 rad from N what is left is rounding noise, not a direction.
    if p.length_squared() > 1e-10 * t.length_squared() {
        // Close to N, one pass leaves up to ~1e-4 of N's direction in the result (t·n rounds
        // to 1): a second pass on the unit vector removes it.
        let p = p.try_normalize()?;
        (p - p.dot(n) * n).try_normalize()
    } else {
        None
    }
}

/// `B = w · cross(N, T)`: points along +v for relief's (OpenGL, green-up) convention. The CPU
/// twin of the shader's `bitangent`.
pub fn bitangent(n: Vec3, t: Vec4) -> Vec3 {
    t.w * n.cross(t.truncate())
}

/// A unit tangent perpendicular to `n` (with `w = +1`) for vertices whose UVs give none: the
/// frame the shader's [`orthonormalize`] would itself pick for a degenerate tangent, so CPU and
/// GPU agree on it.
pub fn fallback_tangent(n: Vec3) -> Vec4 {
    orthonormalize(Vec3::ZERO, unit_normal(n)).extend(1.0)
}

/// The normal tangents are made perpendicular to; a zero normal (which validation lets through)
/// gets +Z so the frame stays finite.
fn unit_normal(n: Vec3) -> Vec3 {
    n.try_normalize().unwrap_or(Vec3::Z)
}

/// Faces with no usable tangent of their own: (nearly) zero area or a (nearly) singular UV map.
fn degenerate_faces(mesh: &Mesh) -> Vec<bool> {
    mesh.indices
        .par_chunks_exact(3)
        .with_min_len(4096)
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|v| v as usize);
            let p = &mesh.positions;
            let uv = &mesh.uvs;
            is_degenerate_3d(p[b] - p[a], p[c] - p[a])
                || is_degenerate_uv(uv[b] - uv[a], uv[c] - uv[a])
        })
        .collect()
}

fn is_degenerate_3d(e1: Vec3, e2: Vec3) -> bool {
    let longest = e1
        .length_squared()
        .max(e2.length_squared())
        .max((e2 - e1).length_squared());
    e1.cross(e2).length() <= DEGENERATE_RATIO * longest
}

fn is_degenerate_uv(d1: Vec2, d2: Vec2) -> bool {
    let longest = d1
        .length_squared()
        .max(d2.length_squared())
        .max((d2 - d1).length_squared());
    d1.perp_dot(d2).abs() <= DEGENERATE_RATIO * longest
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orthonormalize_removes_the_normal_component() {
        let t = orthonormalize(Vec3::new(1.0, 1.0, 0.0), Vec3::Y);
        assert!(t.abs_diff_eq(Vec3::X, 1e-6));
        // The shader's degenerate case: +X projected, or +Y near ±X.
        assert!(orthonormalize(Vec3::Y, Vec3::Y).abs_diff_eq(Vec3::X, 1e-6));
        assert!(orthonormalize(Vec3::X * 2.0, Vec3::NEG_X).abs_diff_eq(Vec3::Y, 1e-6));
        let n = Vec3::new(0.6, 0.8, 0.0);
        assert!(orthonormalize(n, n).abs_diff_eq(Vec3::new(0.64, -0.48, 0.0) / 0.8, 1e-6));
        assert_eq!(try_orthonormalize(Vec3::Y * 3.0, Vec3::Y), None);
        assert!(try_orthonormalize(Vec3::ZERO, Vec3::Y).is_none());
        // Found by the property tests: 6e-5 rad from N, a single Gram-Schmidt pass left the
        // tangent 6e-5 off perpendicular.
        let n = Vec3::new(0.0, 5.7504127e-5, 1.0).normalize();
        let t = try_orthonormalize(Vec3::Z, n).unwrap();
        assert!(t.dot(n).abs() < 1e-6, "{t} · {n} = {}", t.dot(n));
    }

    #[test]
    fn bitangent_follows_handedness() {
        assert!(bitangent(Vec3::Z, Vec4::new(1.0, 0.0, 0.0, 1.0)).abs_diff_eq(Vec3::Y, 1e-7));
        assert!(bitangent(Vec3::Z, Vec4::new(1.0, 0.0, 0.0, -1.0)).abs_diff_eq(Vec3::NEG_Y, 1e-7));
    }

    #[test]
    fn fallback_is_unit_and_perpendicular_for_every_axis_and_diagonal() {
        let dirs = [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            -Vec3::X,
            Vec3::ONE,
            Vec3::new(0.3, -2.0, 0.1),
            Vec3::ZERO,
        ];
        for n in dirs {
            let t = fallback_tangent(n);
            assert!((t.truncate().length() - 1.0).abs() < 1e-6, "{n}");
            assert!(t.truncate().dot(unit_normal(n)).abs() < 1e-6, "{n}");
            assert_eq!(t.w, 1.0);
        }
    }

    #[test]
    fn method_names_round_trip() {
        for m in TangentMethod::ALL {
            assert_eq!(m.name().parse::<TangentMethod>(), Ok(m));
        }
        assert!(matches!(
            "mikk".parse::<TangentMethod>(),
            Err(TangentError::UnknownMethod(_))
        ));
    }

    #[test]
    fn degeneracy_is_scale_free() {
        let (e1, e2) = (Vec3::X * 1e-4, Vec3::Y * 1e-4);
        assert!(!is_degenerate_3d(e1, e2));
        assert!(is_degenerate_3d(e1, e1 * 2.0));
        assert!(is_degenerate_3d(Vec3::ZERO, e2));
        assert!(is_degenerate_3d(Vec3::X * 1e-8, Vec3::new(0.3, 1.0, 0.0)));
        assert!(!is_degenerate_uv(Vec2::X * 1e-3, Vec2::Y * 1e-3));
        assert!(is_degenerate_uv(Vec2::ZERO, Vec2::ZERO));
    }
}
