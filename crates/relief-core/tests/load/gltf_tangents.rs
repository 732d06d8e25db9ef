//! Tangent frames from glTF: supplied tangents under the v flip, mirrored nodes.

use glam::{Vec3, Vec4};
use serde_json::json;

use crate::builders::{Gltf, Prim, png};
use crate::{load, tempdir};

/// A 5 × 5 vertex grid over [−1, 1]² at z = 0 facing +Z, with glTF UVs (image top at y = +1)
/// and tangents (+X, w) as glTF writes them.
fn grid(w: f32) -> Prim {
    let mut p = Prim::default();
    let mut idx = Vec::new();
    for j in 0..5 {
        for i in 0..5 {
            let (x, y) = (i as f32 / 2.0 - 1.0, j as f32 / 2.0 - 1.0);
            p.positions.push([x, y, 0.0]);
            p.uv0
                .get_or_insert_with(Vec::new)
                .push([(x + 1.0) / 2.0, (1.0 - y) / 2.0]);
            p.normals.get_or_insert_with(Vec::new).push([0.0, 0.0, 1.0]);
            p.tangents
                .get_or_insert_with(Vec::new)
                .push([1.0, 0.0, 0.0, w]);
        }
    }
    for j in 0..4 {
        for i in 0..4 {
            let a = j * 5 + i;
            idx.extend([a, a + 1, a + 6, a, a + 6, a + 5]);
        }
    }
    p.indices = Some(idx);
    p
}

/// An 8 × 8 tangent-space normal map of a dome: each texel's normal leans away from the
/// centre, with +Y (green) towards the top of the image, as glTF's (OpenGL) convention says.
pub fn dome() -> Vec<u8> {
    let mut px = Vec::new();
    for row in 0..8 {
        for col in 0..8 {
            let n = Vec3::new((col as f32 - 3.5) / 4.0, (3.5 - row as f32) / 4.0, 1.0).normalize();
            let e = (n * 0.5 + 0.5) * 255.0;
            px.extend([e.x.round() as u8, e.y.round() as u8, e.z.round() as u8, 255]);
        }
    }
    png(8, 8, &px)
}

/// The world normal a shader would compute at vertex `i`, with the mesh's TBN.
fn mapped_normal(o: &relief_core::Object, i: usize, flip_w: bool) -> Vec3 {
    let nm = o.material.normal_map.as_ref().unwrap();
    let s = nm.texture.sample_bilinear(o.mesh.uvs[i]);
    let mut ts = s.truncate() * 2.0 - Vec3::ONE;
    ts.x *= nm.strength;
    ts.y *= nm.strength;
    let t4 = o.mesh.tangents.as_ref().unwrap()[i];
    let w = if flip_w { -t4.w } else { t4.w };
    let n = (o.normal_matrix() * o.mesh.normals[i]).normalize();
    let t = o.transform.transform_vector3(t4.truncate()).normalize();
    let b = w * n.cross(t);
    (t * ts.x + b * ts.y + n * ts.z.max(0.0)).normalize()
}

#[test]
fn supplied_tangents_light_a_bump_from_the_right_side() {
    use relief_core::light::Light;
    use relief_core::shading::{Surface, shade_light};
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&dome());
    let tex = g.texture(img);
    let mat = g.material(json!({ "normalTexture": { "index": tex } }));
    let p = Prim {
        material: Some(mat),
        ..grid(1.0)
    };
    let prim = p.write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_glb(dir.path(), "dome"));
    let o = &scene.objects[0];
    assert!(
        o.mesh
            .tangents
            .as_ref()
            .unwrap()
            .iter()
            .all(|t| *t == glam::Vec4::new(1.0, 0.0, 0.0, 1.0)),
        "the file's tangents are kept as supplied"
    );
    let at = |x: f32, y: f32| {
        o.mesh
            .positions
            .iter()
            .position(|p| p.abs_diff_eq(Vec3::new(x, y, 0.0), 1e-6))
            .unwrap()
    };
    let (top, right) = (at(0.0, 0.5), at(0.5, 0.0));

    // On the upper half of the dome the surface leans up, on the right half to the right.
    let n_top = mapped_normal(o, top, false);
    let n_right = mapped_normal(o, right, false);
    assert!(
        n_top.y > 0.2 && n_top.x.abs() < 0.1,
        "top of the bump must lean up: {n_top}"
    );
    assert!(
        n_right.x > 0.2 && n_right.y.abs() < 0.1,
        "right of the bump must lean right: {n_right}"
    );
    // Negating w (the mistake the flip invites) would turn the top of the bump downwards.
    assert!(mapped_normal(o, top, true).y < -0.2);

    let surface = |n: Vec3| Surface {
        position: o.mesh.positions[top],
        normal: n,
        albedo: Vec3::ONE,
        ambient: 0.0,
        specular: Vec3::ZERO,
        shininess: 1.0,
        model: relief_core::LightingModel::BlinnPhong,
    };
    let eye = Vec4::new(0.0, 0.0, 5.0, 1.0);
    let from_above = Light::point(Vec3::new(0.0, 3.0, 1.0), Vec3::ONE);
    let from_below = Light::point(Vec3::new(0.0, -3.0, 1.0), Vec3::ONE);
    let lit_above = shade_light(&surface(n_top), &from_above, eye).x;
    let lit_below = shade_light(&surface(n_top), &from_below, eye).x;
    assert!(
        lit_above > lit_below * 1.5,
        "the upper slope faces the light above: {lit_above} vs {lit_below}"
    );
}

#[test]
fn mirrored_nodes_are_unmirrored_into_the_mesh() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&dome());
    let tex = g.texture(img);
    let mat = g.material(json!({ "normalTexture": { "index": tex } }));
    let p = Prim {
        material: Some(mat),
        ..grid(1.0)
    };
    let prim = p.write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(
        json!({ "mesh": m, "scale": [-1.0, 1.0, 1.0], "translation": [3.0, 0.0, 0.0] }),
        true,
    );
    g.node(json!({ "mesh": m, "translation": [-3.0, 0.0, 0.0] }), true);
    let scene = load(&g.write_glb(dir.path(), "mirror"));
    let (mirrored, plain) = (&scene.objects[0], &scene.objects[1]);
    assert!(mirrored.transform.determinant() > 0.0);
    assert!(!std::sync::Arc::ptr_eq(&mirrored.mesh, &plain.mesh));
    let world =
        |o: &relief_core::Object, i: usize| o.transform.transform_point3(o.mesh.positions[i]);
    // Same world positions as the file describes: x mirrored about the node's origin.
    let i = mirrored
        .mesh
        .positions
        .iter()
        .position(|p| *p == Vec3::new(-1.0, 1.0, 0.0))
        .unwrap();
    // The file's (1, 1, 0) under scale (−1, 1, 1) and +3 x.
    assert!(
        world(mirrored, i).abs_diff_eq(Vec3::new(2.0, 1.0, 0.0), 1e-6),
        "{}",
        world(mirrored, i)
    );
    for o in [mirrored, plain] {
        for [a, b, c] in o.mesh.triangles() {
            let f = (world(o, b) - world(o, a)).cross(world(o, c) - world(o, a));
            let n = o.normal_matrix() * o.mesh.normals[a];
            assert!(
                f.dot(n) > 0.0,
                "{}: front faces stay counter-clockwise",
                o.name
            );
        }
        // The bump's right-hand slope (in the mirrored world: the left) still leans outwards.
        let top = o
            .mesh
            .positions
            .iter()
            .position(|p| p.abs_diff_eq(Vec3::new(0.0, 0.5, 0.0), 1e-6))
            .unwrap();
        assert!(mapped_normal(o, top, false).y > 0.2, "{}", o.name);
    }
}

/// The dome without TANGENT: MikkTSpace frames generated on the flipped UVs must light it
/// exactly as the supplied ones do.
#[test]
fn without_tangents_generated_ones_light_the_bump_the_same_way() {
    use relief_core::TangentMethod;
    use relief_core::load::{LoadOptions, load_model};
    for policy in [
        relief_core::TangentPolicy::UseSupplied,
        relief_core::TangentPolicy::Regenerate(TangentMethod::PerTriangle),
    ] {
        let dir = tempdir();
        let mut g = Gltf::new();
        let img = g.image_in_buffer(&dome());
        let tex = g.texture(img);
        let mat = g.material(json!({ "normalTexture": { "index": tex } }));
        // Without TANGENT, or (for Regenerate) with deliberately wrong ones.
        let mut p = Prim {
            material: Some(mat),
            ..grid(-1.0)
        };
        if policy == relief_core::TangentPolicy::UseSupplied {
            p.tangents = None;
        }
        let prim = p.write(&mut g);
        let m = g.mesh(vec![prim]);
        g.node(json!({ "mesh": m }), true);
        let opts = LoadOptions {
            tangents: policy,
            ..LoadOptions::default()
        };
        let scene = load_model(&g.write_glb(dir.path(), "gen"), &opts).unwrap();
        let o = &scene.objects[0];
        let t = o.mesh.tangents.as_ref().expect("generated");
        assert!(
            t.iter()
                .all(|t| t.w == 1.0 && t.truncate().abs_diff_eq(Vec3::X, 1e-5)),
            "{policy:?}: {t:?}"
        );
        let top = o
            .mesh
            .positions
            .iter()
            .position(|p| p.abs_diff_eq(Vec3::new(0.0, 0.5, 0.0), 1e-6))
            .unwrap();
        assert!(mapped_normal(o, top, false).y > 0.2, "{policy:?}");
    }
}
