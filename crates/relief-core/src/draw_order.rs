//! The order a frame draws in: objects, and the triangles of see-through ones. A see-through
//! surface lays its colour over what is already drawn behind it, so whatever is behind must
//! come first: opaque objects as listed, then see-through objects farthest first, and within
//! each of those its triangles farthest first.

use glam::{Mat4, Vec3};

use crate::camera::Camera;
use crate::mesh::Mesh;
use crate::scene::{Object, Scene};

/// The camera's view direction (unit; zero for a camera at its target).
fn forward(camera: &Camera) -> Vec3 {
    (camera.target - camera.position).normalize_or_zero()
}

impl Scene {
    /// The order objects are drawn in, as indices into `objects`: the opaque ones as listed,
    /// then the see-through ones ([`crate::Material::alpha_blend`]) farthest first along the
    /// camera's view direction, by the centre of their bounds. Ties keep the listed order.
    /// Each see-through object's own triangles are ordered by [`Object::far_first_indices`].
    pub fn draw_order(&self) -> Vec<usize> {
        let forward = forward(&self.camera);
        let depth = |o: &Object| {
            let centre = o
                .mesh
                .bounds()
                .map_or(Vec3::ZERO, |(lo, hi)| (lo + hi) * 0.5);
            (o.transform.transform_point3(centre) - self.camera.position).dot(forward)
        };
        let (blended, opaque): (Vec<usize>, Vec<usize>) =
            (0..self.objects.len()).partition(|&i| self.objects[i].material.alpha_blend);
        // A depth is a pass over the mesh's vertices: once each, not once a comparison. The
        // sort is stable, so ties keep their listed order.
        let mut blended: Vec<(f32, usize)> = (blended.into_iter())
            .map(|i| (depth(&self.objects[i]), i))
            .collect();
        blended.sort_by(|a, b| b.0.total_cmp(&a.0));
        opaque
            .into_iter()
            .chain(blended.into_iter().map(|(_, i)| i))
            .collect()
    }
}

impl Object {
    /// For a see-through object of more than one triangle, its index list reordered so its
    /// triangles go farthest first along `camera`'s view direction, by their centroids (ties
    /// as listed): a glass box's back faces then lie under its front ones, whatever order the
    /// file listed them in. `None` for an opaque object or a single triangle, drawn as listed.
    /// Triangles that cross each other have no such order; each is placed by its centroid.
    pub fn far_first_indices(&self, camera: &Camera) -> Option<Vec<u32>> {
        self.draws_far_first()
            .then(|| far_first(&self.mesh, self.transform, camera))
    }

    /// Whether [`Object::far_first_indices`] orders this object's triangles: see-through,
    /// with more than one.
    pub fn draws_far_first(&self) -> bool {
        self.material.alpha_blend && self.mesh.triangle_count() > 1
    }
}

fn far_first(mesh: &Mesh, transform: Mat4, camera: &Camera) -> Vec<u32> {
    // The depth of a world point is its offset from the eye along the view direction, a
    // linear function: the model transform folds into one direction and one constant.
    let forward = forward(camera);
    let along = transform.transpose().transform_vector3(forward);
    let base = transform.w_axis.truncate().dot(forward) - camera.position.dot(forward);
    let mut depths: Vec<(f32, u32)> = (mesh.indices.chunks_exact(3).enumerate())
        .map(|(t, tri)| {
            let sum: Vec3 = tri.iter().map(|&i| mesh.positions[i as usize]).sum();
            ((sum / 3.0).dot(along) + base, t as u32)
        })
        .collect();
    depths.sort_by(|a, b| b.0.total_cmp(&a.0));
    (depths.into_iter())
        .flat_map(|(_, t)| mesh.indices[t as usize * 3..][..3].iter().copied())
        .collect()
}

#[cfg(test)]
mod tests {
    use std::f32::consts::PI;

    use super::*;
    use crate::camera::Projection;
    use crate::material::Material;
    use crate::primitives;

    fn camera() -> Camera {
        Camera::look_at(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Projection::Orthographic {
                height: 4.0,
                near: 0.1,
                far: 20.0,
            },
        )
    }

    #[test]
    fn see_through_objects_draw_after_the_opaque_ones_farthest_first() {
        let mut scene = Scene::new(camera());
        let glass = Material {
            alpha_blend: true,
            ..Material::default()
        };
        let at = |z: f32| Mat4::from_translation(Vec3::new(0.0, 0.0, z));
        let quad = || primitives::quad(1.0, 1.0);
        for (name, z, m) in [
            ("near glass", 2.0, glass.clone()),
            ("wall", -3.0, Material::default()),
            ("far glass", -1.0, glass.clone()),
            ("floor", 0.0, Material::default()),
            ("middle glass", 0.0, glass),
        ] {
            scene.objects.push(Object::new(name, quad(), at(z), m));
        }
        let names: Vec<&str> = (scene.draw_order().into_iter())
            .map(|i| scene.objects[i].name.as_str())
            .collect();
        assert_eq!(
            names,
            ["wall", "floor", "far glass", "middle glass", "near glass"]
        );
    }

    /// Three quads in one see-through mesh, listed at model z = 1, −1 and 0, under a model
    /// transform that turns them round (z → −z) and moves them: drawn farthest from the eye
    /// first, each quad's two triangles together and in their listed order.
    #[test]
    fn a_see_through_mesh_draws_its_triangles_farthest_first() {
        let mut mesh = Mesh::default();
        for z in [1.0, -1.0, 0.0] {
            mesh.append(&primitives::quad(1.0, 1.0), Vec3::Z * z);
        }
        let transform =
            Mat4::from_translation(Vec3::new(0.3, 0.0, -0.5)) * Mat4::from_rotation_y(PI);
        let glass = Material {
            alpha_blend: true,
            ..Material::default()
        };
        let object = Object::new("glass", mesh.clone(), transform, glass);
        let order = object.far_first_indices(&camera()).unwrap();
        // World z of each triangle's centroid: the eye is at +z, so farthest is lowest.
        let world_z: Vec<f32> = (order.chunks_exact(3))
            .map(|t| {
                let c: Vec3 = t.iter().map(|&i| mesh.positions[i as usize]).sum::<Vec3>() / 3.0;
                transform.transform_point3(c).z
            })
            .collect();
        assert!(world_z.windows(2).all(|w| w[0] <= w[1]), "{world_z:?}");
        // Model z = 1 turns to world z = −1.5, the farthest: the first quad listed goes first.
        assert_eq!(order[..6], mesh.indices[..6]);
        assert_eq!(
            order[6..],
            [mesh.indices[12..].to_vec(), mesh.indices[6..12].to_vec()].concat()
        );
        // Opaque, or a single triangle: drawn as listed.
        let opaque = Object::new("wall", mesh, transform, Material::default());
        assert_eq!(opaque.far_first_indices(&camera()), None);
        let mut one = primitives::quad(1.0, 1.0);
        one.indices.truncate(3);
        let single = Object {
            mesh: std::sync::Arc::new(one),
            ..object
        };
        assert_eq!(single.far_first_indices(&camera()), None);
    }
}
