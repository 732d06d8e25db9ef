//! glTF 2.0 (`.gltf` with external or embedded data, `.glb`): meshes, node hierarchy,
//! materials, `KHR_lights_punctual` lights and cameras.
//!
//! # Conventions converted on load
//! * **UVs.** glTF's `v` runs down the image (origin top-left), relief's up (origin bottom-left,
//!   textures with `VOrigin::Bottom`), so every UV becomes `(u, 1 − v)` and
//!   `KHR_texture_transform` matrices are conjugated by that flip (see
//!   [`super::gltf_material`]).
//! * **Tangents keep their `w`.** glTF defines `bitangent = cross(normal, tangent.xyz) · w` and
//!   reads the normal texture's green channel as pointing *up the image*, i.e. towards −v in
//!   glTF's coordinates. Up the image is +v in relief's flipped coordinates, and relief's
//!   bitangent `B = w · cross(N, T)` must point towards +v, up the image, for a green-up map.
//!   Both conventions therefore name the same geometric vector, and `T` (towards +u) is
//!   untouched by the flip: `w` is copied as is. (Flipping `w` would be right only for
//!   tangents generated from the *unflipped* UVs, whose bitangent runs down the image.) The
//!   test `supplied_tangents_light_a_bump_from_the_right_side` checks this with the CPU shading.
//! * **Mirrored nodes.** A node whose world matrix has a negative determinant gets a mesh with
//!   the mirror baked in (x negated, winding reversed, tangent `w` negated) and a transform
//!   with a positive determinant, so renderers and tangent generators never see a mirror.
//! * **Skins.** A skinned mesh is posed at load as the nodes stand ([`super::gltf_skin`]) and
//!   kept in world space with an identity transform; a triangle that a mirroring joint turns
//!   over is wound the other way.
//! * **Animations.** With [`LoadOptions::animation`], one animation is sampled at a moment
//!   ([`super::gltf_animation`]); its channels stand in for the animated nodes' translation,
//!   rotation, scale and morph weights before any matrix or mesh is built.
//! * **Lights.** glTF lights are photometric and meant for a BRDF with a Lambert term of
//!   `albedo / π`; relief's diffuse term has no `1/π`, so colours are `color · intensity / π`.
//!   Point and spot lights fall off with the inverse square of distance, as glTF specifies;
//!   `range` is ignored.
//! * **Missing data.** Missing normals are generated (smooth, split at the crease angle);
//!   missing indices become `0..n`; strips and fans become lists; points and lines are skipped.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3, Vec4};
use gltf::mesh::Mode;

use super::gltf_animation;
use super::gltf_ctx::{Ctx, MeshKey, image_name};
use super::gltf_data::{read_floats, read_indices, read_uri, split_glb};
use super::gltf_document::{SUPPORTED_REQUIRED, load_buffers, parse_document};
use super::gltf_instancing::instances;
use super::gltf_material::{
    GltfMaterial, convert_material, gltf_material_name, primitive_material, used_images,
};
use super::gltf_morph;
use super::gltf_nodes::{global_matrices, node_camera, node_light, scene_nodes};
use super::gltf_skin::{self, joint_matrices};
use super::images::Decoded;
use super::normals::generate_normals;
use super::paths::AssetRoot;
use super::{LoadError, LoadOptions, LoadedScene, Warnings, bake_mirror};
use crate::mesh::Mesh;
use crate::scene::Object;

pub(crate) fn load(
    path: &Path,
    root: &AssetRoot,
    opts: &LoadOptions,
) -> Result<LoadedScene, LoadError> {
    let file = path.display().to_string();
    let bytes = root.read(path, &file)?;
    let format_err = |message: String| LoadError::Format {
        file: file.clone(),
        message,
    };
    let (json, bin) = if bytes.starts_with(b"glTF") {
        split_glb(&bytes).map_err(format_err)?
    } else {
        (&bytes[..], None)
    };
    let doc = parse_document(json, &file)?;
    let buffers = load_buffers(&doc, bin, path, root, &file)?;
    let mut ctx = Ctx {
        path,
        file,
        root,
        opts,
        doc: &doc,
        buffers,
        warnings: Warnings::default(),
        images: HashMap::new(),
        textures: HashMap::new(),
        materials: HashMap::new(),
        meshes: HashMap::new(),
        poses: Default::default(),
    };
    warn_ignored_features(&mut ctx);
    if let Some(at) = &opts.animation {
        ctx.poses = gltf_animation::sample(&mut ctx, at)?;
    }
    let nodes = scene_nodes(&mut ctx)?;
    let used_meshes = nodes
        .iter()
        .filter_map(|(n, _)| n.mesh().map(|m| m.index()));
    super::admit::gltf_meshes(&doc, used_meshes, &ctx.file)?;
    decode_images(&mut ctx, &nodes)?;

    let mut out = LoadedScene::default();
    let globals = match doc.skins().len() {
        0 => Vec::new(),
        _ => global_matrices(&doc, &ctx.poses),
    };
    for (node, world) in &nodes {
        if let Some(mesh) = node.mesh() {
            let skin = (node.skin())
                .map(|s| Ok::<_, LoadError>((s.index(), joint_matrices(&ctx, &s, &globals)?)))
                .transpose()?;
            let mesh = (&mesh, skin.as_ref());
            match instances(&ctx, node)? {
                None => node_objects(&mut ctx, node, mesh, *world, &mut out)?,
                Some(list) => {
                    for (i, local) in list.into_iter().enumerate() {
                        let first = out.objects.len();
                        node_objects(&mut ctx, node, mesh, *world * local, &mut out)?;
                        for o in &mut out.objects[first..] {
                            o.name = format!("{} [instance {i}]", o.name);
                        }
                    }
                }
            }
        }
        if let Some(light) = node.light() {
            node_light(&mut ctx, node, &light, *world, &mut out.lights);
        }
        if let Some(camera) = node.camera() {
            match (out.camera.is_some(), node_camera(&camera, *world)) {
                (false, Some(c)) => out.camera = Some(c),
                (true, _) => ctx.warnings.push(format!(
                    "{}: node {}: more cameras than one; the first is used",
                    ctx.file,
                    node.index()
                )),
                (false, None) => ctx.warnings.push(format!(
                    "{}: node {}: camera with a degenerate transform or projection ignored",
                    ctx.file,
                    node.index()
                )),
            }
        }
    }
    // A model is shown as well as it can be: the first lights shade it, the rest are dropped
    // here rather than refused by the renderer later.
    if out.lights.len() > crate::light::MAX_LIGHTS {
        ctx.warnings.push(format!(
            "{}: {} lights; shading with the first {} and ignoring the rest",
            ctx.file,
            out.lights.len(),
            crate::light::MAX_LIGHTS
        ));
        out.lights.truncate(crate::light::MAX_LIGHTS);
    }
    out.warnings = ctx.warnings.into_vec();
    Ok(out)
}

fn warn_ignored_features(ctx: &mut Ctx) {
    let file = ctx.file.clone();
    for ext in ctx.doc.extensions_used() {
        if !SUPPORTED_REQUIRED.contains(&ext) {
            ctx.warnings
                .push(format!("{file}: extension {ext} is ignored"));
        }
    }
    if ctx.doc.animations().next().is_some() && ctx.opts.animation.is_none() {
        ctx.warnings.push(format!(
            "{file}: animations are not played without a time to pose them at; the nodes' \
             own pose is shown"
        ));
    }
}

fn decode_images(ctx: &mut Ctx, nodes: &[(gltf::Node, Mat4)]) -> Result<(), LoadError> {
    use rayon::prelude::*;
    let wanted = used_images(nodes.iter().filter_map(|(n, _)| n.mesh()));
    let mut encoded = Vec::with_capacity(wanted.len());
    for index in wanted {
        let Some(image) = ctx.doc.images().nth(index) else {
            continue;
        };
        let element = image_name(&image);
        // A name with an extension tells the decoder the format where the bytes cannot (TGA).
        let hint = match image.source() {
            gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
                Some(uri.to_owned())
            }
            gltf::image::Source::Uri {
                mime_type: Some(m), ..
            }
            | gltf::image::Source::View { mime_type: m, .. } => {
                m.strip_prefix("image/").map(|ext| format!("image.{ext}"))
            }
            _ => None,
        };
        let bytes = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let start = view.offset();
                let data = ctx.buffers.get(view.buffer().index());
                let slice = data.and_then(|d| d.get(start..start.checked_add(view.length())?));
                slice.map(<[u8]>::to_vec).ok_or_else(|| {
                    ctx.invalid(
                        format!("image {element}"),
                        "its buffer view overruns its buffer",
                    )
                })?
            }
            gltf::image::Source::Uri { uri, .. } => read_uri(
                uri,
                ctx.path,
                ctx.root,
                "texture",
                &format!("image {element}"),
            )?,
        };
        encoded.push((index, element, hint, bytes));
    }
    let opts = ctx.opts;
    let decoded: Vec<Result<(usize, Decoded), (String, String)>> = encoded
        .par_iter()
        .map(|(index, element, hint, bytes)| {
            super::images::decode(bytes, hint.as_deref().map(Path::new), opts)
                .map(|d| (*index, d))
                .map_err(|e| (element.clone(), e))
        })
        .collect();
    for d in decoded {
        let (index, image) = d.map_err(|(image, message)| LoadError::Image {
            file: ctx.file.clone(),
            image,
            message,
        })?;
        ctx.images.insert(index, image);
    }
    Ok(())
}

fn mesh_element(mesh: &gltf::Mesh, primitive: usize) -> String {
    match mesh.name() {
        Some(name) => format!(
            "mesh {} ({}) primitive {primitive}",
            mesh.index(),
            crate::text::quoted(name)
        ),
        None => format!("mesh {} primitive {primitive}", mesh.index()),
    }
}

/// The objects of `node`'s mesh, and of its skin (its index and joint matrices) if it has one.
fn node_objects(
    ctx: &mut Ctx,
    node: &gltf::Node,
    (mesh, node_skin): (&gltf::Mesh, Option<&(usize, Vec<Mat4>)>),
    world: Mat4,
    out: &mut LoadedScene,
) -> Result<(), LoadError> {
    let det = world.determinant();
    // Exporters hide nodes with a zero scale; a singular matrix has no normal matrix.
    let placeable = crate::scene::placeable(&world);
    let mut hidden_said = false;
    let base_name = node
        .name()
        .or(mesh.name())
        .map_or_else(|| format!("node {}", node.index()), crate::text::quoted);
    let count = mesh.primitives().len();
    let weights = gltf_morph::default_weights(node, mesh, &ctx.poses);
    for prim in mesh.primitives() {
        let element = mesh_element(mesh, prim.index());
        if !matches!(
            prim.mode(),
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            ctx.warnings.push(format!(
                "{}: {element}: {:?} are not drawn",
                ctx.file,
                prim.mode()
            ));
            continue;
        }
        // A primitive without joints is drawn rigidly where its node stands, even on a
        // skinned node: posing it would bake that node's matrix into a mesh other nodes share.
        let has_joints = prim.get(&gltf::Semantic::Joints(0)).is_some()
            && prim.get(&gltf::Semantic::Weights(0)).is_some();
        let skin = node_skin.filter(|_| has_joints);
        if let (Some((index, _)), None) = (node_skin, skin) {
            ctx.warnings.push(format!(
                "{}: {element}: its node has skin {index}, but it has no JOINTS_0/WEIGHTS_0; \
                 drawn where its node stands",
                ctx.file
            ));
        }
        if skin.is_none() && !placeable {
            if !hidden_said {
                ctx.warnings.push(format!(
                    "{}: node {}: zero scale, not drawn",
                    ctx.file,
                    node.index()
                ));
                hidden_said = true;
            }
            continue;
        }
        // A posed skin lies in world space, and glTF ignores its node's own transform.
        let mirrored = skin.is_none() && det < 0.0;
        let transform = if skin.is_some() {
            Mat4::IDENTITY
        } else if mirrored {
            world * Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0))
        } else {
            world
        };
        let gm = material_for(ctx, &prim)?;
        let material = primitive_material(ctx, &prim, &gm, &element);
        let shape = weights.iter().map(|w| w.to_bits()).collect();
        let key = MeshKey {
            mesh: mesh.index(),
            primitive: prim.index(),
            mirrored,
            shape,
            skin: skin.map(|s| s.0),
        };
        let mesh_arc = match ctx.meshes.get(&key) {
            Some(m) => m.clone(),
            None => {
                let how = (gm.uv_set, mirrored, weights.as_slice());
                let pose = skin.map(|(_, joints)| (joints.as_slice(), world));
                let m = Arc::new(build_mesh(ctx, &prim, how, pose, &element)?);
                ctx.meshes.insert(key, m.clone());
                m
            }
        };
        let name = if count > 1 {
            format!("{base_name} #{}", prim.index())
        } else {
            base_name.clone()
        };
        out.objects.push(Object {
            name,
            mesh: mesh_arc,
            transform,
            material,
        });
        out.material_names
            .push(gltf_material_name(&prim.material()));
    }
    Ok(())
}

fn material_for(ctx: &mut Ctx, prim: &gltf::Primitive) -> Result<GltfMaterial, LoadError> {
    let m = prim.material();
    if let Some(gm) = ctx.materials.get(&m.index()) {
        return Ok(gm.clone());
    }
    let gm = convert_material(ctx, &m)?;
    ctx.materials.insert(m.index(), gm.clone());
    Ok(gm)
}

fn build_mesh(
    ctx: &mut Ctx,
    prim: &gltf::Primitive,
    (uv_set, mirrored, weights): (u32, bool, &[f32]),
    pose: Option<(&[Mat4], Mat4)>,
    element: &str,
) -> Result<Mesh, LoadError> {
    let buffers = &ctx.buffers;
    let read_err = |message: String| ctx.invalid(element, message);
    let positions = match prim.get(&gltf::Semantic::Positions) {
        Some(acc) => {
            read_floats::<3>(&acc, buffers).map_err(|e| read_err(format!("POSITION: {e}")))?
        }
        None => return Err(read_err("has no POSITION attribute".to_owned())),
    };
    let n = positions.len();
    let normals = match prim.get(&gltf::Semantic::Normals) {
        Some(acc) => {
            Some(read_floats::<3>(&acc, buffers).map_err(|e| read_err(format!("NORMAL: {e}")))?)
        }
        None => None,
    };
    let uvs = match prim.get(&gltf::Semantic::TexCoords(uv_set)) {
        Some(acc) => read_floats::<2>(&acc, buffers)
            .map_err(|e| read_err(format!("TEXCOORD_{uv_set}: {e}")))?
            .into_iter()
            .map(|[u, v]| Vec2::new(u, 1.0 - v))
            .collect(),
        None => vec![Vec2::ZERO; n],
    };
    let mut odd_w = false;
    let tangents = match prim.get(&gltf::Semantic::Tangents) {
        Some(acc) => Some(
            read_floats::<4>(&acc, buffers)
                .map_err(|e| read_err(format!("TANGENT: {e}")))?
                .into_iter()
                .map(|t| {
                    odd_w |= (t[3].abs() - 1.0).abs() > 1e-3;
                    Vec4::new(t[0], t[1], t[2], if t[3] < 0.0 { -1.0 } else { 1.0 })
                })
                .collect(),
        ),
        None => None,
    };
    // glTF's vertex colour multiplies the base colour, alpha included. glTF bounds float
    // colours to [0, 1]; an alpha a rounding over is taken as opaque rather than refused.
    let colors = match prim.get(&gltf::Semantic::Colors(0)) {
        Some(acc) => {
            let e = |e| read_err(format!("COLOR_0: {e}"));
            Some(match acc.dimensions() {
                gltf::accessor::Dimensions::Vec4 => read_floats::<4>(&acc, buffers)
                    .map_err(e)?
                    .into_iter()
                    .map(|c| Vec4::new(c[0], c[1], c[2], c[3].min(1.0)))
                    .collect(),
                _ => read_floats::<3>(&acc, buffers)
                    .map_err(e)?
                    .into_iter()
                    .map(|c| Vec3::from(c).extend(1.0))
                    .collect(),
            })
        }
        None => None,
    };
    let raw_indices = match prim.indices() {
        Some(acc) => read_indices(&acc, buffers).map_err(|e| read_err(format!("indices: {e}")))?,
        None => (0..n as u32).collect(),
    };
    let indices = match prim.mode() {
        Mode::TriangleStrip => (0..raw_indices.len().saturating_sub(2))
            .flat_map(|i| {
                let odd = i % 2;
                [
                    raw_indices[i],
                    raw_indices[i + 1 + odd],
                    raw_indices[i + 2 - odd],
                ]
            })
            .collect(),
        Mode::TriangleFan => (1..raw_indices.len().saturating_sub(1))
            .flat_map(|i| [raw_indices[i], raw_indices[i + 1], raw_indices[0]])
            .collect(),
        _ => raw_indices,
    };
    let generate = normals.is_none();
    let mut mesh = Mesh {
        positions: positions.into_iter().map(Vec3::from).collect(),
        normals: normals.map_or_else(
            || vec![Vec3::Z; n],
            |v| v.into_iter().map(Vec3::from).collect(),
        ),
        uvs,
        tangents,
        colors,
        indices,
    };
    if !weights.is_empty() {
        gltf_morph::apply(prim, buffers, weights, !generate, &mut mesh).map_err(read_err)?;
    }
    let mesh_err = |source| LoadError::Mesh {
        file: ctx.file.clone(),
        element: element.to_owned(),
        source,
    };
    // Validate before generating normals: that indexes positions with the mesh's indices.
    mesh.validate().map_err(mesh_err)?;
    // Posed before normals are generated: generation splits vertices, and the joints and
    // weights name the file's vertices.
    if let Some((joints, world)) = pose {
        gltf_skin::pose(ctx, prim, &mut mesh, joints, world, element)?;
    }
    if generate {
        generate_normals(&mut mesh, ctx.opts.crease_angle_deg);
    }
    if mirrored {
        bake_mirror(&mut mesh);
    }
    mesh.validate().map_err(mesh_err)?;
    if odd_w {
        ctx.warnings.push(format!(
            "{}: {element}: tangent w not ±1; its sign is used",
            ctx.file
        ));
    }
    Ok(mesh)
}
