//! MikkTSpace through `bevy_mikktspace`, fed one face corner at a time.

use bevy_mikktspace::{Geometry, TangentSpace};
use glam::{Vec3, Vec4};

use super::{TangentError, try_orthonormalize};
use crate::mesh::Mesh;

struct Corners<'a> {
    mesh: &'a Mesh,
    normals: &'a [Vec3],
    out: Vec<Option<Vec4>>,
}

impl Corners<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face * 3 + vert] as usize
    }
}

impl Geometry for Corners<'_> {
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

/// One tangent per index, `None` where MikkTSpace found none (a degenerate face with no healthy
/// neighbour). MikkTSpace already projects onto the plane of `N`; the Gram-Schmidt pass here
/// only removes rounding so that `dot(T, N)` is as small as the other generator's.
pub(super) fn corner_tangents(
    mesh: &Mesh,
    normals: &[Vec3],
) -> Result<Vec<Option<Vec4>>, TangentError> {
    let mut corners = Corners {
        mesh,
        normals,
        out: vec![None; mesh.indices.len()],
    };
    // The error type has no variants yet; Debug because its Display is not meant to be reached.
    bevy_mikktspace::generate_tangents(&mut corners)
        .map_err(|e| TangentError::MikkTSpace(format!("{e:?}")))?;
    let indices = &mesh.indices;
    Ok(corners
        .out
        .into_iter()
        .zip(indices)
        .map(|(t, &v)| {
            let t = t?;
            let w = if t.w < 0.0 { -1.0 } else { 1.0 };
            try_orthonormalize(t.truncate(), normals[v as usize]).map(|t| t.extend(w))
        })
        .collect())
}
