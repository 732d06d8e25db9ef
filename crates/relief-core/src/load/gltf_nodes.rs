//! The node hierarchy of a glTF scene, and the lights and cameras its nodes carry.

use glam::{Mat4, Quat, Vec3};

use super::LoadError;
use super::gltf_ctx::{Ctx, Poses};
use crate::camera::{Camera, Projection};
use crate::light::{Attenuation, Light};

/// glTF lights assume a Lambert BRDF of `albedo / π`; relief's diffuse has no `1/π`.
const LIGHT_SCALE: f32 = std::f32::consts::FRAC_1_PI;

/// Every node of the shown scene with its world matrix, parents before children. Checks the
/// hierarchy first: a node may have one parent and no cycle, so the walk always ends.
pub(crate) fn scene_nodes<'d>(ctx: &mut Ctx<'d>) -> Result<Vec<(gltf::Node<'d>, Mat4)>, LoadError> {
    let doc = ctx.doc;
    let n = doc.nodes().len();
    let mut parent: Vec<Option<usize>> = vec![None; n];
    for node in doc.nodes() {
        for child in node.children() {
            let c = child.index();
            if let Some(p) = parent[c] {
                let message = if p == node.index() {
                    "is listed twice as a child of the same node".to_owned()
                } else {
                    format!("has two parents (nodes {p} and {})", node.index())
                };
                return Err(ctx.invalid(format!("node {c}"), message));
            }
            parent[c] = Some(node.index());
        }
    }
    // Walk up from every node; meeting a node of the current walk again is a cycle.
    let mut state = vec![0u8; n];
    for start in 0..n {
        let mut walk = Vec::new();
        let mut cur = Some(start);
        while let Some(c) = cur {
            match state[c] {
                2 => break,
                1 => {
                    return Err(ctx.invalid(
                        format!("node {c}"),
                        "is part of a cycle in the node hierarchy",
                    ));
                }
                _ => {}
            }
            state[c] = 1;
            walk.push(c);
            cur = parent[c];
        }
        walk.into_iter().for_each(|w| state[w] = 2);
    }

    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => {
            let mut roots: Vec<gltf::Node> = Vec::new();
            for node in scene.nodes() {
                if let Some(p) = parent[node.index()] {
                    ctx.warnings.push(format!(
                        "{}: scene {}: root node {} is also a child of node {p}; shown once, under its parent",
                        ctx.file,
                        scene.index(),
                        node.index()
                    ));
                } else if !roots.iter().any(|r| r.index() == node.index()) {
                    roots.push(node);
                }
            }
            roots
        }
        None => {
            if n > 0 {
                ctx.warnings.push(format!(
                    "{}: no scene defined; showing every root node",
                    ctx.file
                ));
            }
            doc.nodes()
                .filter(|node| parent[node.index()].is_none())
                .collect()
        }
    };

    let mut out = Vec::new();
    let mut stack: Vec<(gltf::Node, Mat4)> = roots
        .into_iter()
        .rev()
        .map(|r| (r, Mat4::IDENTITY))
        .collect();
    while let Some((node, parent_world)) = stack.pop() {
        let local = local_matrix(&node, &ctx.poses);
        if !local.is_finite() {
            return Err(ctx.invalid(format!("node {}", node.index()), "transform is not finite"));
        }
        let world = parent_world * local;
        let children: Vec<gltf::Node> = node.children().collect();
        stack.extend(children.into_iter().rev().map(|c| (c, world)));
        out.push((node, world));
    }
    Ok(out)
}

/// Every node's world matrix, in or out of the shown scene (a skin's joints need not be in
/// it), by node index. The hierarchy must have passed [`scene_nodes`]'s checks.
pub(crate) fn global_matrices(doc: &gltf::Document, poses: &Poses) -> Vec<Mat4> {
    let n = doc.nodes().len();
    let mut parent = vec![None; n];
    for node in doc.nodes() {
        for child in node.children() {
            parent[child.index()] = Some(node.index());
        }
    }
    let locals: Vec<Mat4> = doc.nodes().map(|node| local_matrix(&node, poses)).collect();
    let mut global: Vec<Option<Mat4>> = vec![None; n];
    for start in 0..n {
        // Up to the first node already known (or the root), then back down.
        let mut chain = Vec::new();
        let mut cur = Some(start);
        while let Some(c) = cur.filter(|&c| global[c].is_none()) {
            chain.push(c);
            cur = parent[c];
        }
        let mut above = cur.and_then(|c| global[c]).unwrap_or(Mat4::IDENTITY);
        for &c in chain.iter().rev() {
            above *= locals[c];
            global[c] = Some(above);
        }
    }
    global
        .into_iter()
        .map(|g| g.unwrap_or(Mat4::IDENTITY))
        .collect()
}

/// `node`'s own transform, with what `poses` animates of it in place of the file's.
fn local_matrix(node: &gltf::Node, poses: &Poses) -> Mat4 {
    if let Some(pose) = poses.get(&node.index()) {
        let (t, r, s) = node.transform().decomposed();
        let t = pose.translation.unwrap_or(t.into());
        let r = pose.rotation.unwrap_or(Quat::from_array(r));
        let s = pose.scale.unwrap_or(s.into());
        return Mat4::from_scale_rotation_translation(s, r.normalize(), t);
    }
    match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => Mat4::from_cols_array_2d(&matrix),
        gltf::scene::Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => {
            let q = Quat::from_array(rotation);
            // A zero quaternion cannot be normalised: leave it NaN so it is reported.
            let q = if q.length_squared() > 0.0 {
                q.normalize()
            } else {
                Quat::from_array([f32::NAN; 4])
            };
            Mat4::from_scale_rotation_translation(scale.into(), q, translation.into())
        }
    }
}

pub(crate) fn node_light(
    ctx: &mut Ctx,
    node: &gltf::Node,
    light: &gltf::khr_lights_punctual::Light,
    world: Mat4,
    lights: &mut Vec<Light>,
) {
    use gltf::khr_lights_punctual::Kind;
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
    let color = Vec3::from(light.color()) * light.intensity() * LIGHT_SCALE;
    if light.range().is_some() {
        ctx.warnings.push(format!(
            "{}: light {}: range is ignored (inverse-square falloff everywhere)",
            ctx.file,
            light.index()
        ));
    }
    // A non-finite colour or cone is the file's error, refused by the final check of the load
    // (`finite`); a degenerate transform only hides the light.
    if !position.is_finite() || direction == Vec3::ZERO {
        ctx.warnings.push(format!(
            "{}: node {}: light with a degenerate transform ignored",
            ctx.file,
            node.index()
        ));
        return;
    }
    let inverse_square = Attenuation {
        constant: 0.0,
        linear: 0.0,
        quadratic: 1.0,
    };
    lights.push(match light.kind() {
        Kind::Directional => Light::directional(direction, color),
        Kind::Point => Light::point(position, color).with_attenuation(inverse_square),
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => Light::spot(
            position,
            direction,
            inner_cone_angle,
            outer_cone_angle,
            color,
        )
        .with_attenuation(inverse_square),
    });
}

pub(crate) fn node_camera(camera: &gltf::Camera, world: Mat4) -> Option<Camera> {
    let position = world.transform_point3(Vec3::ZERO);
    let forward = world.transform_vector3(Vec3::NEG_Z).try_normalize()?;
    let up = world.transform_vector3(Vec3::Y).try_normalize()?;
    let projection = match camera.projection() {
        gltf::camera::Projection::Perspective(p) => Projection::Perspective {
            fov_y: p.yfov(),
            near: p.znear(),
            far: p.zfar().unwrap_or(1000.0_f32.max(p.znear() * 1000.0)),
        },
        gltf::camera::Projection::Orthographic(o) => Projection::Orthographic {
            height: 2.0 * o.ymag().abs(),
            near: o.znear(),
            far: o.zfar(),
        },
    };
    let ok = match projection {
        Projection::Perspective { fov_y, near, far } => {
            fov_y > 0.0 && fov_y < std::f32::consts::PI && near > 0.0 && far > near
        }
        Projection::Orthographic { height, near, far } => height > 0.0 && far > near,
    };
    (ok && position.is_finite()).then(|| Camera {
        position,
        target: position + forward,
        up,
        projection,
    })
}
