//! Vertex colours (glTF's `COLOR_0`, OBJ's `v x y z r g b`) are read, and stay with their
//! vertices through everything the loader does to a mesh: normals generated and split at
//! creases, tangents split at mirrored UV seams, mirrored nodes baked.

use glam::Vec3;
use relief_core::load::LoadError;
use serde_json::json;

use crate::builders::{BufferMode, Gltf, Prim, png};
use crate::{chain, load, load_err, tempdir};

/// A colour that is a function of the position, so that any copy of a vertex can be checked.
fn color_of(p: [f32; 3]) -> [f32; 3] {
    [
        0.5 + 0.25 * p[0],
        0.5 + 0.25 * p[1],
        (0.5 + 0.25 * p[2]).clamp(0.0, 1.0),
    ]
}

fn assert_colours_follow_positions(mesh: &relief_core::Mesh, alpha: f32, tolerance: f32) {
    let colors = mesh.colors.as_ref().expect("the colours load");
    assert_eq!(colors.len(), mesh.vertex_count());
    for (p, c) in mesh.positions.iter().zip(colors) {
        let want = Vec3::from(color_of(p.to_array())).extend(alpha);
        assert!(c.abs_diff_eq(want, tolerance), "{p}: {c} against {want}");
    }
}

#[test]
fn color_0_as_float_rgb_and_as_normalised_rgba_bytes() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let quad = Prim::quad();
    let floats: Vec<f32> = quad.positions.iter().flat_map(|&p| color_of(p)).collect();
    let rgb = g.floats(&floats, "VEC3");
    let mut a = quad.write(&mut g);
    a["attributes"]["COLOR_0"] = json!(rgb);
    // The same colours as unsigned bytes, normalised, with an alpha of one half.
    let bytes: Vec<u8> = quad
        .positions
        .iter()
        .flat_map(|&p| {
            let c = color_of(p);
            [c[0], c[1], c[2], 0.5].map(|x| (x * 255.0).round() as u8)
        })
        .collect();
    let view = g.view(&bytes);
    let accessors = g.json["accessors"].as_array_mut().unwrap();
    accessors.push(
        json!({ "bufferView": view, "componentType": 5121, "normalized": true,
        "count": 4, "type": "VEC4" }),
    );
    let rgba = accessors.len() - 1;
    let mut b = Prim::quad().write(&mut g);
    b["attributes"]["COLOR_0"] = json!(rgba);
    let m = g.mesh(vec![a, b]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_gltf(dir.path(), "colours", BufferMode::External));
    // RGB is opaque; RGBA's alpha is read (0.5 stored as 128).
    assert_colours_follow_positions(&scene.objects[0].mesh, 1.0, 1e-6);
    assert_colours_follow_positions(&scene.objects[1].mesh, 128.0 / 255.0, 0.5 / 255.0 + 1e-6);
}

/// The eight corners of a cube, shared by its twelve triangles, without normals: generated
/// normals split each corner in three at the 90° creases.
fn shared_cube() -> Prim {
    let cube = relief_core::primitives::cube(2.0);
    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut indices = Vec::new();
    for &i in &cube.indices {
        let p = cube.positions[i as usize].to_array();
        let at = positions.iter().position(|q| *q == p).unwrap_or_else(|| {
            positions.push(p);
            positions.len() - 1
        });
        indices.push(at as u32);
    }
    Prim {
        uv0: Some(vec![[0.0, 0.0]; positions.len()]),
        positions,
        normals: None,
        indices: Some(indices),
        ..Prim::quad()
    }
}

#[test]
fn colours_stay_with_their_vertices_through_normals_tangents_and_mirrors() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let image = g.image_in_buffer(&png(1, 1, &[128, 128, 255, 255]));
    let texture = g.texture(image);
    let bumpy = g.material(json!({ "normalTexture": { "index": texture } }));
    // Welded seams between mirrored UV islands: tangent generation splits them.
    let mut islands = Prim::mirror_islands(8, 4, true);
    islands.material = Some(bumpy);
    islands.tangents = None;
    let mut primitives = Vec::new();
    for prim in [islands, shared_cube()] {
        let floats: Vec<f32> = prim.positions.iter().flat_map(|&p| color_of(p)).collect();
        let colors = g.floats(&floats, "VEC3");
        let mut p = prim.write(&mut g);
        p["attributes"]["COLOR_0"] = json!(colors);
        primitives.push(p);
    }
    let m = g.mesh(primitives);
    // A mirrored node: its meshes are mirrored when loaded.
    g.node(json!({ "mesh": m, "scale": [-1.0, 1.0, 1.0] }), true);
    let scene = load(&g.write_gltf(dir.path(), "mirror", BufferMode::DataUri));
    let (islands, cube) = (&scene.objects[0].mesh, &scene.objects[1].mesh);
    assert!(islands.tangents.is_some());
    assert_eq!(cube.vertex_count(), 24, "each corner split in three");
    for mesh in [islands, cube] {
        // Split vertices are copies at the same position.
        let distinct: std::collections::HashSet<[u32; 3]> = (mesh.positions.iter())
            .map(|p| p.to_array().map(f32::to_bits))
            .collect();
        assert!(distinct.len() < mesh.vertex_count(), "no vertex was split");
        // Mirrored: the mesh's x is the file's −x.
        let colors = mesh.colors.as_ref().unwrap();
        assert_eq!(colors.len(), mesh.vertex_count());
        for (p, c) in mesh.positions.iter().zip(colors) {
            let want = Vec3::from(color_of([-p.x, p.y, p.z])).extend(1.0);
            assert!(c.abs_diff_eq(want, 1e-6), "{p}: {c} against {want}");
        }
    }
}

#[test]
fn obj_vertex_colours_are_read() {
    let dir = tempdir();
    let path = dir.path().join("coloured.obj");
    let mut text = String::new();
    let corners = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    for p in corners {
        let c = color_of(p);
        text += &format!("v {} {} {} {} {} {}\n", p[0], p[1], p[2], c[0], c[1], c[2]);
    }
    text += "f 1 2 3\nf 1 3 4\n";
    std::fs::write(&path, text).unwrap();
    assert_colours_follow_positions(&load(&path).objects[0].mesh, 1.0, 1e-6);
}

#[test]
fn non_finite_and_negative_colours_are_refused() {
    let dir = tempdir();
    for (name, bad, says) in [
        ("nan", f32::NAN, "colour of vertex 2 is not finite"),
        (
            "negative",
            -0.5,
            "colour of vertex 2 has a negative channel",
        ),
    ] {
        let mut g = Gltf::new();
        let quad = Prim::quad();
        let mut floats: Vec<f32> = quad.positions.iter().flat_map(|&p| color_of(p)).collect();
        floats[7] = bad;
        let colors = g.floats(&floats, "VEC3");
        let mut p = quad.write(&mut g);
        p["attributes"]["COLOR_0"] = json!(colors);
        let m = g.mesh(vec![p]);
        g.node(json!({ "mesh": m }), true);
        let e = load_err(&g.write_gltf(dir.path(), name, BufferMode::External));
        assert!(matches!(e, LoadError::Mesh { .. }), "{e:?}");
        let text = chain(&e);
        assert!(text.contains(says), "{text}");
    }
}

#[test]
fn a_float_alpha_over_one_by_rounding_is_opaque() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let quad = Prim::quad();
    let alphas = [0.25, 1.0, 1.000_001, 0.0];
    let floats: Vec<f32> = (quad.positions.iter().zip(alphas))
        .flat_map(|(&p, a)| {
            let c = color_of(p);
            [c[0], c[1], c[2], a]
        })
        .collect();
    let colors = g.floats(&floats, "VEC4");
    let mut p = quad.write(&mut g);
    p["attributes"]["COLOR_0"] = json!(colors);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_gltf(dir.path(), "alpha", BufferMode::External));
    let read: Vec<f32> = (scene.objects[0].mesh.colors.as_ref().unwrap().iter())
        .map(|c| c.w)
        .collect();
    assert_eq!(read, [0.25, 1.0, 1.0, 0.0]);
}
