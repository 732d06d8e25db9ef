//! glTF skins, posed as the file's nodes stand (or as an animation sampled at one moment sets
//! them, [`super::gltf_animation`]): each vertex moves by its joints' matrices (the joint
//! node's world matrix times its inverse bind matrix), blended by its weights, once at load. A
//! skinned mesh then lies in world space, and glTF has its own node's transform ignored.

use glam::{Mat3, Mat4, Vec4};
use gltf::Semantic;
use gltf::accessor::{DataType, Dimensions};

use super::LoadError;
use super::gltf_ctx::Ctx;
use super::gltf_data::read_floats;
use crate::mesh::Mesh;

/// The matrix of each of `skin`'s joints in the pose of `globals` (every node's world matrix).
pub(crate) fn joint_matrices(
    ctx: &Ctx,
    skin: &gltf::Skin,
    globals: &[Mat4],
) -> Result<Vec<Mat4>, LoadError> {
    let element = format!("skin {}", skin.index());
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    let inverse_binds = match skin.inverse_bind_matrices() {
        None => vec![Mat4::IDENTITY; joints.len()],
        Some(acc) => {
            if acc.data_type() != DataType::F32 || acc.dimensions() != Dimensions::Mat4 {
                return Err(ctx.invalid(
                    &element,
                    format!(
                        "inverseBindMatrices (accessor {}) must be float MAT4",
                        acc.index()
                    ),
                ));
            }
            let m = read_floats::<16>(&acc, &ctx.buffers)
                .map_err(|e| ctx.invalid(&element, format!("inverseBindMatrices: {e}")))?;
            if m.len() < joints.len() {
                return Err(ctx.invalid(
                    &element,
                    format!(
                        "{} for {}",
                        counted(m.len(), "inverse bind matrix", "inverse bind matrices"),
                        counted(joints.len(), "joint", "joints")
                    ),
                ));
            }
            m.iter().map(Mat4::from_cols_array).collect()
        }
    };
    let mut out = Vec::with_capacity(joints.len());
    for (k, (&node, inverse_bind)) in joints.iter().zip(inverse_binds).enumerate() {
        let m = globals[node] * inverse_bind;
        if !m.is_finite() {
            return Err(ctx.invalid(
                &element,
                format!("joint {k} (node {node}): its matrix is not finite"),
            ));
        }
        out.push(m);
    }
    Ok(out)
}

/// Moves `mesh` (in its node's mesh space) by `prim`'s `JOINTS_n`/`WEIGHTS_n` and `joints`
/// into world space: positions by the blended matrix, normals by its inverse transpose,
/// tangents by the matrix itself. A vertex whose weights are all zero takes `fallback` (its
/// node's world matrix, as if unskinned).
pub(crate) fn pose(
    ctx: &Ctx,
    prim: &gltf::Primitive,
    mesh: &mut Mesh,
    joints: &[Mat4],
    fallback: Mat4,
    element: &str,
) -> Result<(), LoadError> {
    let n = mesh.positions.len();
    // Every JOINTS_n/WEIGHTS_n pair, read whole: a vertex blends all of its sets at once.
    let mut sets = Vec::new();
    while let (Some(j), Some(w)) = (
        prim.get(&Semantic::Joints(sets.len() as u32)),
        prim.get(&Semantic::Weights(sets.len() as u32)),
    ) {
        let set = sets.len();
        // Joint indices are whole numbers: a float or normalised index would be truncated into
        // some joint silently.
        if !matches!(j.data_type(), DataType::U8 | DataType::U16) || j.normalized() {
            return Err(ctx.invalid(
                element,
                format!(
                    "JOINTS_{set} (accessor {}) must be unsigned bytes or shorts",
                    j.index()
                ),
            ));
        }
        let read = |acc: &gltf::Accessor, what: &str| {
            let v = read_floats::<4>(acc, &ctx.buffers)
                .map_err(|e| ctx.invalid(element, format!("{what}_{set}: {e}")))?;
            if v.len() != n {
                return Err(ctx.invalid(
                    element,
                    format!("{what}_{set} has {} elements for {n} vertices", v.len()),
                ));
            }
            Ok(v)
        };
        sets.push((read(&j, "JOINTS")?, read(&w, "WEIGHTS")?));
    }
    let mut mirrored = vec![false; n];
    for v in 0..n {
        let (mut blend, mut total) = (Mat4::ZERO, 0.0f32);
        for (set, (js, ws)) in sets.iter().enumerate() {
            for k in 0..4 {
                let weight = ws[v][k];
                if weight == 0.0 {
                    continue;
                }
                if !(weight.is_finite() && weight > 0.0) {
                    return Err(ctx.invalid(
                        element,
                        format!("WEIGHTS_{set}: vertex {v} has weight {weight}"),
                    ));
                }
                let joint = js[v][k] as usize;
                let Some(m) = joints.get(joint) else {
                    return Err(ctx.invalid(
                        element,
                        format!(
                            "JOINTS_{set}: vertex {v} names joint {joint} of a skin with {}",
                            counted(joints.len(), "joint", "joints")
                        ),
                    ));
                };
                blend += *m * weight;
                total += weight;
            }
        }
        // Weights should sum to one; exporters round, so they are normalised.
        let m = if total > 0.0 {
            blend * (1.0 / total)
        } else {
            fallback
        };
        let linear = Mat3::from_mat4(m);
        let det = linear.determinant();
        let normal_matrix = if det.abs() > 1e-20 {
            linear.inverse().transpose()
        } else {
            linear
        };
        mirrored[v] = det < 0.0;
        mesh.positions[v] = m.transform_point3(mesh.positions[v]);
        mesh.normals[v] = (normal_matrix * mesh.normals[v]).normalize_or_zero();
        if let Some(t) = mesh.tangents.as_mut() {
            let t = &mut t[v];
            let xyz = (linear * t.truncate()).normalize_or_zero();
            let w = if det < 0.0 { -t.w } else { t.w };
            *t = Vec4::new(xyz.x, xyz.y, xyz.z, w);
        }
    }
    // A mirroring pose turns a triangle's winding over; culling would take its front for its
    // back. Where most of its corners are mirrored, it is wound the other way.
    for t in mesh.indices.chunks_exact_mut(3) {
        if t.iter().filter(|&&i| mirrored[i as usize]).count() >= 2 {
            t.swap(1, 2);
        }
    }
    Ok(())
}

/// "1 joint", "2 joints".
fn counted(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}
