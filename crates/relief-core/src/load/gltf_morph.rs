//! glTF morph targets at their default weights: a mesh's shape is its attributes plus each
//! target's displacements times the target's weight (the node's `weights`, else the mesh's),
//! so a model whose resting pose is a blend of targets is shown in that pose; an animation
//! sampled at a moment ([`super::gltf_animation`]) sets them in their place.

use glam::{Vec3, Vec4};

use super::gltf_ctx::Poses;
use super::gltf_data::read_floats;
use crate::mesh::Mesh;

/// The weights a primitive of `mesh` drawn by `node` is morphed by: the animated ones where
/// `poses` has them, else the node's, else the
/// mesh's; empty (the attributes as they are) when no weight differs from 0 or the mesh has
/// no targets.
pub(super) fn default_weights(node: &gltf::Node, mesh: &gltf::Mesh, poses: &Poses) -> Vec<f32> {
    let targets = mesh
        .primitives()
        .map(|p| p.morph_targets().len())
        .max()
        .unwrap_or(0);
    let animated = poses.get(&node.index()).and_then(|p| p.weights.as_deref());
    let weights = animated
        .or(node.weights())
        .or(mesh.weights())
        .unwrap_or(&[]);
    if targets == 0 || weights.iter().all(|&w| w == 0.0) {
        return Vec::new();
    }
    weights.to_vec()
}

/// Adds each of `prim`'s targets times its weight to `mesh`'s positions, and to its normals
/// and tangents (renormalised after) where both the mesh and the target have them. `normals`
/// says whether the file gave normals; generated ones come from the morphed positions.
pub(super) fn apply(
    prim: &gltf::Primitive,
    buffers: &[Vec<u8>],
    weights: &[f32],
    normals: bool,
    mesh: &mut Mesh,
) -> Result<(), String> {
    let n = mesh.vertex_count();
    let mut moved_normals = false;
    let mut moved_tangents = false;
    for (k, target) in prim.morph_targets().enumerate() {
        let w = weights.get(k).copied().unwrap_or(0.0);
        if w == 0.0 {
            continue;
        }
        let read = |acc: Option<gltf::Accessor>, what: &str| -> Result<Option<Vec<Vec3>>, String> {
            let Some(acc) = acc else { return Ok(None) };
            let d = read_floats::<3>(&acc, buffers)
                .map_err(|e| format!("morph target {k}: {what}: {e}"))?;
            if d.len() != n {
                return Err(format!(
                    "morph target {k}: {what} has {} values for {n} vertices",
                    d.len()
                ));
            }
            Ok(Some(d.into_iter().map(Vec3::from).collect()))
        };
        if let Some(d) = read(target.positions(), "POSITION")? {
            for (p, d) in mesh.positions.iter_mut().zip(d) {
                *p += w * d;
            }
        }
        if let Some(d) = read(target.normals(), "NORMAL")?.filter(|_| normals) {
            for (v, d) in mesh.normals.iter_mut().zip(d) {
                *v += w * d;
            }
            moved_normals = true;
        }
        if let (Some(d), Some(t)) = (read(target.tangents(), "TANGENT")?, &mut mesh.tangents) {
            for (v, d) in t.iter_mut().zip(d) {
                *v += (w * d).extend(0.0);
            }
            moved_tangents = true;
        }
    }
    if moved_normals {
        for v in &mut mesh.normals {
            *v = v.normalize_or(Vec3::Z);
        }
    }
    if let Some(t) = mesh.tangents.as_mut().filter(|_| moved_tangents) {
        for v in t {
            let xyz = v.truncate().normalize_or(Vec3::X);
            *v = Vec4::from((xyz, v.w));
        }
    }
    Ok(())
}
