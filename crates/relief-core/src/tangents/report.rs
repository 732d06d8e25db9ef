//! What generation did, and how far two sets of tangents are apart.

use std::fmt;

use glam::Vec4;

use super::{TangentError, TangentMethod, generate_tangents};
use crate::mesh::Mesh;

/// The outcome of [`generate_tangents`](super::generate_tangents).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TangentReport {
    /// The method the tangents were generated with.
    pub method: TangentMethod,
    /// After splitting.
    pub vertices: usize,
    /// Triangles in the mesh.
    pub triangles: usize,
    /// Faces with (nearly) zero area or a singular UV mapping.
    pub degenerate_faces: usize,
    /// Vertices added because faces sharing a vertex disagreed on its frame (mirrored seams).
    pub split_vertices: usize,
    /// Vertices with `w = +1`.
    pub positive_w: usize,
    /// Vertices with `w = −1` (mirrored UVs).
    pub negative_w: usize,
}

impl fmt::Display for TangentReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "method            {}", self.method)?;
        writeln!(f, "vertices          {}", self.vertices)?;
        writeln!(f, "triangles         {}", self.triangles)?;
        writeln!(f, "degenerate faces  {}", self.degenerate_faces)?;
        writeln!(
            f,
            "handedness        +1: {}  -1: {}",
            self.positive_w, self.negative_w
        )?;
        write!(f, "split vertices    {}", self.split_vertices)
    }
}

/// Angles between corresponding tangents (their `xyz`), in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AngleStats {
    /// How many tangent pairs were compared.
    pub compared: usize,
    /// Median angle.
    pub median_deg: f32,
    /// Nearest-rank 99th percentile.
    pub p99_deg: f32,
    /// Largest angle.
    pub max_deg: f32,
    /// Pairs whose `w` signs differ.
    pub handedness_mismatches: usize,
}

impl AngleStats {
    /// Pairs whose `w` signs agree, in percent (100 when nothing was compared).
    pub fn handedness_agreement_percent(&self) -> f64 {
        if self.compared == 0 {
            return 100.0;
        }
        100.0 * (self.compared - self.handedness_mismatches) as f64 / self.compared as f64
    }
}

impl AngleStats {
    /// Statistics over `(a, b)` tangent pairs.
    pub fn from_pairs(pairs: impl IntoIterator<Item = (Vec4, Vec4)>) -> Self {
        let mut mismatches = 0;
        let mut angles: Vec<f32> = pairs
            .into_iter()
            .map(|(a, b)| {
                mismatches += usize::from((a.w < 0.0) != (b.w < 0.0));
                angle_deg(a, b)
            })
            .collect();
        if angles.is_empty() {
            return Self::default();
        }
        angles.sort_unstable_by(f32::total_cmp);
        let rank =
            |q: f64| angles[((q * angles.len() as f64).ceil() as usize).clamp(1, angles.len()) - 1];
        Self {
            compared: angles.len(),
            median_deg: rank(0.5),
            p99_deg: rank(0.99),
            max_deg: angles[angles.len() - 1],
            handedness_mismatches: mismatches,
        }
    }
}

impl fmt::Display for AngleStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "median {:.3}°, p99 {:.3}°, max {:.3}°, handedness mismatches {} of {} ({:.2}% agree)",
            self.median_deg,
            self.p99_deg,
            self.max_deg,
            self.handedness_mismatches,
            self.compared,
            self.handedness_agreement_percent()
        )
    }
}

/// The angle between the `xyz` parts, in degrees; `atan2` keeps it precise near 0°, where
/// `acos` of a rounded dot product cannot resolve less than ~0.02°.
pub fn angle_deg(a: Vec4, b: Vec4) -> f32 {
    let (a, b) = (a.truncate(), b.truncate());
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}

/// Compares the tangents of two meshes of the same surface, typically supplied vs regenerated.
///
/// With identical index buffers the comparison is per vertex. Otherwise (regeneration split
/// vertices, so indices changed) it is per face corner, which needs the same triangle count and
/// the same corner positions.
pub fn compare_tangents(a: &Mesh, b: &Mesh) -> Result<AngleStats, TangentError> {
    let (ta, tb) = comparable(a, b)?;
    if a.indices == b.indices && ta.len() == tb.len() {
        return Ok(AngleStats::from_pairs(
            ta.iter().copied().zip(tb.iter().copied()),
        ));
    }
    Ok(AngleStats::from_pairs(corner_pairs(a, b, ta, tb)))
}

/// The `count` faces whose corners' tangents differ most between `a` and `b` (the largest angle
/// of a face's three corners; a handedness flip counts as 180°), worst first.
pub fn worst_faces(a: &Mesh, b: &Mesh, count: usize) -> Result<Vec<FaceAngle>, TangentError> {
    let (ta, tb) = comparable(a, b)?;
    let corners: Vec<f32> = corner_pairs(a, b, ta, tb)
        .map(|(x, y)| {
            if (x.w < 0.0) != (y.w < 0.0) {
                180.0
            } else {
                angle_deg(x, y)
            }
        })
        .collect();
    let mut faces: Vec<FaceAngle> = corners
        .chunks_exact(3)
        .enumerate()
        .map(|(face, c)| FaceAngle {
            face,
            max_deg: c[0].max(c[1]).max(c[2]),
        })
        .collect();
    faces.sort_by(|x, y| y.max_deg.total_cmp(&x.max_deg).then(x.face.cmp(&y.face)));
    faces.truncate(count);
    Ok(faces)
}

/// One face of [`worst_faces`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceAngle {
    /// Index of the triangle in the mesh's index buffer.
    pub face: usize,
    /// The largest angle between its corners' tangents, in degrees.
    pub max_deg: f32,
}

fn corner_pairs<'a>(
    a: &'a Mesh,
    b: &'a Mesh,
    ta: &'a [Vec4],
    tb: &'a [Vec4],
) -> impl Iterator<Item = (Vec4, Vec4)> + 'a {
    a.indices
        .iter()
        .zip(&b.indices)
        .map(|(&i, &j)| (ta[i as usize], tb[j as usize]))
}

/// Both meshes' tangents, once they are known to describe the same corners.
fn comparable<'a>(a: &'a Mesh, b: &'a Mesh) -> Result<(&'a [Vec4], &'a [Vec4]), TangentError> {
    let ta = a
        .tangents
        .as_deref()
        .ok_or(TangentError::MissingTangents("first"))?;
    let tb = b
        .tangents
        .as_deref()
        .ok_or(TangentError::MissingTangents("second"))?;
    for (which, m, t) in [("first", a, ta), ("second", b, tb)] {
        if let Err(e) = m.validate() {
            return Err(TangentError::LayoutMismatch(format!("{which} mesh: {e}")));
        }
        debug_assert_eq!(t.len(), m.vertex_count());
    }
    if a.indices.len() != b.indices.len() {
        return Err(TangentError::LayoutMismatch(format!(
            "{} triangles vs {}",
            a.triangle_count(),
            b.triangle_count()
        )));
    }
    if let Some(corner) = a
        .indices
        .iter()
        .zip(&b.indices)
        .position(|(&i, &j)| a.positions[i as usize] != b.positions[j as usize])
    {
        return Err(TangentError::LayoutMismatch(format!(
            "face corner {corner} lies at different positions"
        )));
    }
    Ok((ta, tb))
}

/// Faces listed as the worst in a [`TangentSummary`].
pub const WORST_FACES: usize = 5;

/// Regenerating a mesh's tangents, and how the regenerated ones compare with any it supplied.
#[derive(Debug, Clone, PartialEq)]
pub struct TangentSummary {
    /// What the regeneration did.
    pub report: TangentReport,
    /// `None` when the mesh supplied no tangents.
    pub supplied_vs_regenerated: Option<AngleStats>,
    /// The faces where supplied and regenerated differ most ([`WORST_FACES`] of them, worst
    /// first); empty when the mesh supplied no tangents.
    pub worst_faces: Vec<FaceAngle>,
}

impl fmt::Display for TangentSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.report)?;
        match &self.supplied_vs_regenerated {
            Some(stats) => {
                write!(f, "supplied vs regenerated  {stats}")?;
                let worst: Vec<String> = self
                    .worst_faces
                    .iter()
                    .map(|w| format!("{} ({:.2}°)", w.face, w.max_deg))
                    .collect();
                write!(f, "\nworst faces       {}", worst.join(", "))
            }
            None => write!(
                f,
                "supplied vs regenerated  (the mesh supplied no tangents)"
            ),
        }
    }
}

/// Generates tangents for a copy of `mesh` with `method` and compares them with the supplied
/// ones; what `relief tangents` prints.
pub fn report_for(mesh: &Mesh, method: TangentMethod) -> Result<TangentSummary, TangentError> {
    let mut regenerated = mesh.clone();
    let report = generate_tangents(&mut regenerated, method)?;
    let (supplied_vs_regenerated, worst_faces) = match mesh.tangents {
        Some(_) => (
            Some(compare_tangents(mesh, &regenerated)?),
            worst_faces(mesh, &regenerated, WORST_FACES)?,
        ),
        None => (None, Vec::new()),
    };
    Ok(TangentSummary {
        report,
        supplied_vs_regenerated,
        worst_faces,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_of_known_angles() {
        let x = Vec4::new(1.0, 0.0, 0.0, 1.0);
        let at = |deg: f32| {
            let r = deg.to_radians();
            Vec4::new(r.cos(), r.sin(), 0.0, 1.0)
        };
        let mut pairs: Vec<_> = (0..100).map(|i| (x, at(i as f32))).collect();
        pairs.push((x, -x)); // 180° and a handedness flip
        let s = AngleStats::from_pairs(pairs);
        assert_eq!(s.compared, 101);
        assert!((s.median_deg - 50.0).abs() < 1e-3, "{s:?}");
        assert!((s.p99_deg - 99.0).abs() < 1e-3, "{s:?}");
        assert!((s.max_deg - 180.0).abs() < 1e-3, "{s:?}");
        assert_eq!(s.handedness_mismatches, 1);
        assert_eq!(AngleStats::from_pairs([]), AngleStats::default());
    }

    #[test]
    fn tiny_angles_are_resolved() {
        let a = Vec4::new(1.0, 0.0, 0.0, 1.0);
        let b = Vec4::new(1.0, 1e-5, 0.0, 1.0);
        assert!((angle_deg(a, b) - 1e-5f32.to_degrees()).abs() < 1e-6);
    }
}
