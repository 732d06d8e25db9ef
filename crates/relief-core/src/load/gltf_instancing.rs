//! `EXT_mesh_gpu_instancing`: one mesh drawn at many transforms, read as one object per
//! instance (the objects share the mesh, so the cost is one draw each, not one copy each).

use glam::{Mat4, Vec3};

use super::LoadError;
use super::gltf_ctx::Ctx;
use super::gltf_data::read_floats;

/// `EXT_mesh_gpu_instancing`: the node's instance transforms (each `T · R · S` from its
/// TRANSLATION, ROTATION and SCALE, in the node's space), or `None` without the extension.
/// Each instance becomes an object of its own, sharing the node's meshes.
pub(crate) fn instances(ctx: &Ctx, node: &gltf::Node) -> Result<Option<Vec<Mat4>>, LoadError> {
    let Some(ext) = node.extension_value("EXT_mesh_gpu_instancing") else {
        return Ok(None);
    };
    let el = format!("node {} EXT_mesh_gpu_instancing", node.index());
    let attributes = ext.get("attributes").and_then(|a| a.as_object());
    let accessor = |name: &str| -> Result<Option<gltf::Accessor>, LoadError> {
        let Some(v) = attributes.and_then(|a| a.get(name)) else {
            return Ok(None);
        };
        let index = v
            .as_u64()
            .ok_or_else(|| ctx.invalid(&el, format!("{name} is not an accessor index")))?;
        ctx.doc
            .accessors()
            .nth(index as usize)
            .map(Some)
            .ok_or_else(|| ctx.invalid(&el, format!("{name}: no accessor {index}")))
    };
    let read = |name: &str| -> Result<Option<Vec<[f32; 4]>>, LoadError> {
        let Some(acc) = accessor(name)? else {
            return Ok(None);
        };
        let values = if name == "ROTATION" {
            read_floats::<4>(&acc, &ctx.buffers)
        } else {
            read_floats::<3>(&acc, &ctx.buffers)
                .map(|v| v.into_iter().map(|[x, y, z]| [x, y, z, 0.0]).collect())
        };
        values
            .map(Some)
            .map_err(|e| ctx.invalid(&el, format!("{name}: {e}")))
    };
    let (t, r, s) = (read("TRANSLATION")?, read("ROTATION")?, read("SCALE")?);
    let counts: Vec<usize> = [&t, &r, &s]
        .iter()
        .filter_map(|v| v.as_ref().map(Vec::len))
        .collect();
    let Some(&count) = counts.first() else {
        return Err(ctx.invalid(&el, "no TRANSLATION, ROTATION or SCALE attribute"));
    };
    if counts.iter().any(|&c| c != count) {
        return Err(ctx.invalid(&el, format!("attributes have different counts {counts:?}")));
    }
    let at = |v: &Option<Vec<[f32; 4]>>, i: usize, default: [f32; 4]| {
        v.as_ref().map_or(default, |v| v[i])
    };
    (0..count)
        .map(|i| {
            let [tx, ty, tz, _] = at(&t, i, [0.0; 4]);
            let q = glam::Quat::from_array(at(&r, i, [0.0, 0.0, 0.0, 1.0]));
            let [sx, sy, sz, _] = at(&s, i, [1.0, 1.0, 1.0, 0.0]);
            let m = Mat4::from_scale_rotation_translation(
                Vec3::new(sx, sy, sz),
                q.normalize(),
                Vec3::new(tx, ty, tz),
            );
            if m.is_finite() && q.length_squared() > 1e-12 {
                Ok(m)
            } else {
                Err(ctx.invalid(
                    &el,
                    format!("instance {i} has a non-finite or zero rotation"),
                ))
            }
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}
