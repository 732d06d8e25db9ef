//! Indexed triangle meshes with optional vec4 tangents (w = handedness) and vertex colours.

use glam::{Vec2, Vec3, Vec4};
use thiserror::Error;

/// Why a mesh cannot be rendered.
#[derive(Debug, Error, PartialEq)]
pub enum MeshError {
    /// No indices: there is nothing to draw.
    #[error("mesh has no triangles")]
    Empty,
    /// The index list does not split into triangles.
    #[error("index count {0} is not a multiple of 3")]
    RaggedIndices(usize),
    /// An index names a vertex the mesh does not have.
    #[error("index {index} at position {at} is out of range (mesh has {vertices} vertices)")]
    IndexOutOfRange {
        /// Position of the index in [`Mesh::indices`].
        at: usize,
        /// The index found.
        index: u32,
        /// The number of vertices.
        vertices: usize,
    },
    /// A vertex attribute has a different length from [`Mesh::positions`].
    #[error("{attribute} has {found} entries but the mesh has {expected} vertices")]
    AttributeLength {
        /// The attribute: "normals", "uvs", "tangents" or "colours".
        attribute: &'static str,
        /// Entries the attribute has.
        found: usize,
        /// Entries it needs: one per vertex.
        expected: usize,
    },
    /// A vertex attribute holds a NaN or an infinity.
    #[error("{attribute} of vertex {vertex} is not finite")]
    NotFinite {
        /// The attribute: "position", "normal", "uv", "tangent" or "colour".
        attribute: &'static str,
        /// The vertex.
        vertex: usize,
    },
    /// A vertex colour has a negative channel (a colour multiplies the albedo, which cannot
    /// reflect less than nothing).
    #[error("colour of vertex {vertex} has a negative channel")]
    NegativeColour {
        /// The vertex.
        vertex: usize,
    },
    /// A vertex colour's alpha is an opacity: over 1 is more than opaque.
    #[error("alpha of vertex {vertex}'s colour is {alpha}, over 1")]
    ColourAlpha {
        /// The vertex.
        vertex: usize,
        /// Its alpha.
        alpha: f32,
    },
    /// A tangent's `w` is not a bitangent sign.
    #[error("tangent of vertex {vertex} has handedness w = {w}, expected +1 or -1")]
    BadHandedness {
        /// The vertex.
        vertex: usize,
        /// The `w` found.
        w: f32,
    },
}

/// An indexed triangle list. Normals and UVs are per vertex and required; tangents are
/// optional and carry the bitangent sign in `w`, so that `B = w · cross(N, T)`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions in model space.
    pub positions: Vec<Vec3>,
    /// Vertex normals in model space, one per position.
    pub normals: Vec<Vec3>,
    /// Texture coordinates, one per position.
    pub uvs: Vec<Vec2>,
    /// Tangents with the bitangent sign in `w`, one per position; `None` until supplied or
    /// generated.
    pub tangents: Option<Vec<Vec4>>,
    /// Linear RGB vertex colours multiplying the albedo, and an opacity multiplying the
    /// material's (glTF's `COLOR_0`, OBJ's `v x y z r g b` with alpha 1), one per position;
    /// `None` for opaque white.
    pub colors: Option<Vec<Vec4>>,
    /// Triangle list: three indices per triangle, into the vertex attributes.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// The number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Iterates over triangles as index triples.
    pub fn triangles(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        self.indices
            .chunks_exact(3)
            .map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
    }

    /// Checks everything the GPU would otherwise turn into garbage or a device loss.
    pub fn validate(&self) -> Result<(), MeshError> {
        let n = self.positions.len();
        if self.indices.is_empty() {
            return Err(MeshError::Empty);
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(MeshError::RaggedIndices(self.indices.len()));
        }
        let check_len = |attribute, found| {
            if found == n {
                Ok(())
            } else {
                Err(MeshError::AttributeLength {
                    attribute,
                    found,
                    expected: n,
                })
            }
        };
        check_len("normals", self.normals.len())?;
        check_len("uvs", self.uvs.len())?;
        if let Some(t) = &self.tangents {
            check_len("tangents", t.len())?;
        }
        if let Some(c) = &self.colors {
            check_len("colours", c.len())?;
        }
        if let Some((at, &index)) = self
            .indices
            .iter()
            .enumerate()
            .find(|(_, i)| **i as usize >= n)
        {
            return Err(MeshError::IndexOutOfRange {
                at,
                index,
                vertices: n,
            });
        }
        let first_bad = |attribute: &'static str, bad: Option<usize>| match bad {
            Some(vertex) => Err(MeshError::NotFinite { attribute, vertex }),
            None => Ok(()),
        };
        first_bad(
            "position",
            self.positions.iter().position(|p| !p.is_finite()),
        )?;
        first_bad("normal", self.normals.iter().position(|p| !p.is_finite()))?;
        first_bad("uv", self.uvs.iter().position(|p| !p.is_finite()))?;
        if let Some(c) = &self.colors {
            first_bad("colour", c.iter().position(|c| !c.is_finite()))?;
            if let Some(vertex) = c.iter().position(|c| c.min_element() < 0.0) {
                return Err(MeshError::NegativeColour { vertex });
            }
            if let Some(vertex) = c.iter().position(|c| c.w > 1.0) {
                let alpha = c[vertex].w;
                return Err(MeshError::ColourAlpha { vertex, alpha });
            }
        }
        if let Some(t) = &self.tangents {
            first_bad("tangent", t.iter().position(|p| !p.is_finite()))?;
            if let Some(vertex) = t.iter().position(|t| (t.w.abs() - 1.0).abs() > 1e-3) {
                return Err(MeshError::BadHandedness {
                    vertex,
                    w: t[vertex].w,
                });
            }
        }
        Ok(())
    }

    /// Whether any triangle has an area: a mesh of degenerate triangles (repeated or collinear
    /// corners) rasterises to nothing.
    pub fn has_area(&self) -> bool {
        self.triangles().any(|[a, b, c]| {
            let p = &self.positions;
            (p[b] - p[a]).cross(p[c] - p[a]).length_squared() > 0.0
        })
    }

    /// Adds `part`'s vertices, moved by `offset`, and its triangles. Tangents stay only if
    /// both meshes have them (or this one is empty), to be generated again otherwise; colours
    /// are kept if either has them, the other's vertices opaque white.
    pub fn append(&mut self, part: &Mesh, offset: Vec3) {
        let (base, empty) = (self.vertex_count(), self.positions.is_empty());
        (self.positions).extend(part.positions.iter().map(|p| *p + offset));
        self.normals.extend(&part.normals);
        self.uvs.extend(&part.uvs);
        self.tangents = match (self.tangents.take(), &part.tangents) {
            (Some(mut t), Some(more)) => {
                t.extend(more);
                Some(t)
            }
            (None, Some(more)) if empty => Some(more.clone()),
            _ => None,
        };
        if self.colors.is_some() || part.colors.is_some() {
            let colors = self.colors.get_or_insert_with(|| vec![Vec4::ONE; base]);
            match &part.colors {
                Some(c) => colors.extend(c),
                None => colors.resize(base + part.vertex_count(), Vec4::ONE),
            }
        }
        (self.indices).extend(part.indices.iter().map(|i| i + base as u32));
    }

    /// Axis-aligned bounds `(min, max)`; `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))),
        )
    }

    /// Smooth per-vertex normals, area-weighted over the faces that share each vertex.
    pub fn compute_smooth_normals(&mut self) {
        let mut acc = vec![Vec3::ZERO; self.positions.len()];
        for [a, b, c] in self.triangles() {
            let face = (self.positions[b] - self.positions[a])
                .cross(self.positions[c] - self.positions[a]);
            for i in [a, b, c] {
                acc[i] += face;
            }
        }
        self.normals = acc
            .into_iter()
            .map(|n| n.try_normalize().unwrap_or(Vec3::Z))
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives;

    #[test]
    fn append_moves_renumbers_and_keeps_what_both_parts_have() {
        let quad = primitives::quad(1.0, 1.0);
        let mut mesh = Mesh::default();
        mesh.append(&quad, Vec3::ZERO);
        assert_eq!(mesh, quad);
        let mut coloured = quad.clone();
        coloured.colors = Some(vec![Vec4::new(1.0, 0.0, 0.0, 0.5); 4]);
        coloured.tangents = None;
        mesh.append(&coloured, Vec3::Z);
        assert_eq!(mesh.vertex_count(), 8);
        assert_eq!(mesh.positions[4], quad.positions[0] + Vec3::Z);
        assert_eq!(
            mesh.indices[6..],
            quad.indices.iter().map(|i| i + 4).collect::<Vec<_>>()[..]
        );
        // The first part's vertices are opaque white; one part without tangents drops them.
        let colors = mesh.colors.as_ref().unwrap();
        assert_eq!(colors[..4], [Vec4::ONE; 4]);
        assert_eq!(colors[4], Vec4::new(1.0, 0.0, 0.0, 0.5));
        assert!(mesh.tangents.is_none());
        mesh.validate().unwrap();
    }

    #[test]
    fn validation_catches_each_fault() {
        let good = primitives::quad(1.0, 1.0);
        assert_eq!(good.validate(), Ok(()));

        let mut m = good.clone();
        m.indices[4] = 99;
        assert_eq!(
            m.validate(),
            Err(MeshError::IndexOutOfRange {
                at: 4,
                index: 99,
                vertices: 4
            })
        );

        let mut m = good.clone();
        m.positions[2].y = f32::NAN;
        assert_eq!(
            m.validate(),
            Err(MeshError::NotFinite {
                attribute: "position",
                vertex: 2
            })
        );

        let mut m = good.clone();
        m.uvs.pop();
        assert!(matches!(
            m.validate(),
            Err(MeshError::AttributeLength {
                attribute: "uvs",
                ..
            })
        ));

        let mut m = good.clone();
        m.indices.pop();
        assert_eq!(m.validate(), Err(MeshError::RaggedIndices(5)));

        let mut m = good.clone();
        m.colors = Some(vec![Vec4::ONE; 3]);
        assert!(matches!(
            m.validate(),
            Err(MeshError::AttributeLength {
                attribute: "colours",
                found: 3,
                expected: 4
            })
        ));
        m.colors = Some(vec![
            Vec4::ONE,
            Vec4::ONE,
            Vec4::new(0.5, f32::NAN, 0.5, 1.0),
            Vec4::ONE,
        ]);
        assert_eq!(
            m.validate(),
            Err(MeshError::NotFinite {
                attribute: "colour",
                vertex: 2
            })
        );
        m.colors = Some(vec![
            Vec4::ONE,
            Vec4::new(0.5, -0.1, 0.5, 1.0),
            Vec4::ONE,
            Vec4::ONE,
        ]);
        assert_eq!(m.validate(), Err(MeshError::NegativeColour { vertex: 1 }));
        m.colors = Some(vec![
            Vec4::ONE,
            Vec4::ONE,
            Vec4::ONE,
            Vec4::new(1.0, 1.0, 1.0, 1.5),
        ]);
        assert_eq!(
            m.validate(),
            Err(MeshError::ColourAlpha {
                vertex: 3,
                alpha: 1.5
            })
        );

        let mut m = good;
        m.tangents = Some(vec![Vec4::new(1.0, 0.0, 0.0, 0.5); 4]);
        assert!(matches!(
            m.validate(),
            Err(MeshError::BadHandedness { vertex: 0, .. })
        ));
    }

    #[test]
    fn smooth_normals_of_a_flat_quad_point_up_its_face() {
        let mut m = primitives::quad(2.0, 2.0);
        m.normals.iter_mut().for_each(|n| *n = Vec3::X);
        m.compute_smooth_normals();
        assert!(m.normals.iter().all(|n| n.abs_diff_eq(Vec3::Z, 1e-6)));
    }
}
