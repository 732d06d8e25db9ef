//! Index buffers of see-through objects with their triangles farthest first
//! ([`relief_core::Object::far_first_indices`]), sorted again only when the object's view of
//! the camera changes: a still frame, as the viewer draws between inputs, sorts nothing.

use std::sync::Arc;

use relief_core::{Mesh, Scene};

/// What an order depends on: the mesh (held, so a new mesh can never take its place at the
/// same address), the model transform and the camera's eye and target.
#[derive(Debug, Clone)]
struct SortKey {
    mesh: Arc<Mesh>,
    transform: [u32; 16],
    eye: [[u32; 3]; 2],
}

impl PartialEq for SortKey {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.mesh, &other.mesh)
            && self.transform == other.transform
            && self.eye == other.eye
    }
}

impl SortKey {
    fn of(scene: &Scene, i: usize) -> Self {
        let o = &scene.objects[i];
        let c = &scene.camera;
        Self {
            mesh: o.mesh.clone(),
            transform: o.transform.to_cols_array().map(f32::to_bits),
            eye: [c.position, c.target].map(|p| p.to_array().map(f32::to_bits)),
        }
    }
}

/// One sorted index buffer per see-through object of the last frame, by object index.
#[derive(Debug, Default)]
pub(crate) struct SortedIndices {
    by_object: Vec<Option<(SortKey, wgpu::Buffer)>>,
}

impl SortedIndices {
    /// Sorts and uploads the triangles of `scene`'s see-through objects whose view changed;
    /// drops the buffers of objects that no longer need one.
    pub(crate) fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        self.by_object.resize_with(scene.objects.len(), || None);
        self.by_object.truncate(scene.objects.len());
        for (i, object) in scene.objects.iter().enumerate() {
            if !object.draws_far_first() {
                self.by_object[i] = None;
                continue;
            }
            let key = SortKey::of(scene, i);
            if self.by_object[i].as_ref().is_some_and(|(k, _)| *k == key) {
                continue;
            }
            let Some(order) = object.far_first_indices(&scene.camera) else {
                continue;
            };
            let bytes: &[u8] = bytemuck::cast_slice(&order);
            // The same mesh keeps its buffer: only the order is new.
            let buffer = match self.by_object[i].take() {
                Some((_, b)) if b.size() == bytes.len() as u64 => b,
                _ => device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("far-first indices"),
                    size: bytes.len() as u64,
                    usage: wgpu::BufferUsages::INDEX | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }),
            };
            queue.write_buffer(&buffer, 0, bytes);
            self.by_object[i] = Some((key, buffer));
        }
    }

    /// Object `i`'s sorted indices, if it is see-through and has more than one triangle.
    pub(crate) fn get(&self, i: usize) -> Option<&wgpu::Buffer> {
        self.by_object.get(i)?.as_ref().map(|(_, b)| b)
    }
}
