use std::f32::consts::{FRAC_1_PI, FRAC_PI_2};

use glam::{Mat3, Mat4, Quat, Vec2, Vec3, Vec4};
use relief_core::camera::Projection;
use relief_core::light::{Attenuation, LightKind};
use relief_core::material::NormalConvention;
use relief_core::texture::{ColorSpace, VOrigin};
use serde_json::json;

use crate::builders::{BufferMode, Gltf, Prim, png};
use crate::gltf_tangents::dome;
use crate::{load, tempdir};

/// One quad on one root node; returns the document.
fn one_quad(prim: Prim) -> Gltf {
    let mut g = Gltf::new();
    let p = prim.write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m }), true);
    g
}

fn check_quad(scene: &relief_core::load::LoadedScene) {
    assert_eq!(scene.objects.len(), 1);
    let mesh = &scene.objects[0].mesh;
    assert_eq!(mesh.positions[2], Vec3::new(0.5, 0.5, 0.0));
    assert_eq!(mesh.normals[0], Vec3::Z);
    assert_eq!(mesh.indices, [0, 1, 2, 0, 2, 3]);
    // glTF's v = 0 is the top edge; relief's v = 1 is.
    assert_eq!(mesh.uvs[0], Vec2::new(0.0, 0.0), "bottom-left corner");
    assert_eq!(mesh.uvs[2], Vec2::new(1.0, 1.0), "top-right corner");
    assert_eq!(mesh.tangents, None);
}

#[test]
fn external_buffer_data_uri_and_glb_load_the_same_quad() {
    let dir = tempdir();
    let g = one_quad(Prim::quad());
    check_quad(&load(&g.write_gltf(
        dir.path(),
        "ext",
        BufferMode::External,
    )));
    check_quad(&load(&g.write_gltf(dir.path(), "uri", BufferMode::DataUri)));
    check_quad(&load(&g.write_glb(dir.path(), "bin")));
}

#[test]
fn child_transforms_compose_with_their_parents() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let p = Prim::quad().write(&mut g);
    let m = g.mesh(vec![p]);
    let child = g.node(
        json!({ "mesh": m, "translation": [0.0, 2.0, 0.0], "scale": [2.0, 2.0, 2.0] }),
        false,
    );
    // Parent: a quarter turn about +Z, then moved 10 along +X.
    let q = Quat::from_rotation_z(FRAC_PI_2);
    g.node(
        json!({ "children": [child], "translation": [10.0, 0.0, 0.0], "rotation": q.to_array() }),
        true,
    );
    let scene = load(&g.write_glb(dir.path(), "h"));
    let o = &scene.objects[0];
    // Corner (0.5, 0.5, 0): child scale 2 → (1, 1), +2 y → (1, 3); rotate 90° → (−3, 1); +10 x → (7, 1).
    let world = o.transform.transform_point3(o.mesh.positions[2]);
    assert!(world.abs_diff_eq(Vec3::new(7.0, 1.0, 0.0), 1e-5), "{world}");
}

#[test]
fn two_primitives_get_two_materials_and_pbr_maps_to_blinn_phong() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let red = g.material(
        json!({ "pbrMetallicRoughness": { "baseColorFactor": [1.0, 0.0, 0.0, 1.0],
        "metallicFactor": 0.0, "roughnessFactor": 0.5 } }),
    );
    let gold = g.material(
        json!({ "pbrMetallicRoughness": { "baseColorFactor": [1.0, 0.8, 0.4, 1.0],
        "metallicFactor": 1.0, "roughnessFactor": 0.3 }, "doubleSided": true }),
    );
    let a = Prim {
        material: Some(red),
        ..Prim::quad()
    }
    .write(&mut g);
    let b = Prim {
        material: Some(gold),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![a, b]);
    g.node(json!({ "mesh": m, "name": "pair" }), true);
    let scene = load(&g.write_gltf(dir.path(), "two", BufferMode::External));
    assert_eq!(scene.objects.len(), 2);
    let (rm, aum) = (&scene.objects[0].material, &scene.objects[1].material);
    // The source's parameters are kept; what they are shaded with is mapped per draw.
    let (r, au) = (rm.blinn_phong(), aum.blinn_phong());
    assert_eq!(scene.objects[0].name, "pair #0");
    assert_eq!(r.albedo, Vec3::new(1.0, 0.0, 0.0));
    assert!(
        (r.shininess - 30.0).abs() < 1e-3,
        "2/0.5⁴ − 2 = 30, got {}",
        r.shininess
    );
    assert!((r.specular_strength - 0.04 * 38.0 / 8.0).abs() < 1e-5);
    assert_eq!(
        r.specular_from_albedo, 0.0,
        "a dielectric's highlight is grey"
    );
    assert!(!rm.double_sided);
    // Metallic: half the base colour stays diffuse; F0 = the base colour tints the highlight.
    assert!(au.albedo.abs_diff_eq(Vec3::new(0.5, 0.4, 0.2), 1e-6));
    let highlight = au.specular_at(au.albedo);
    assert!(
        highlight.abs_diff_eq(Vec3::new(1.0, 0.8, 0.4), 1e-6),
        "{highlight}"
    );
    assert!((au.shininess - (2.0 / 0.3f32.powi(4) - 2.0)).abs() < 1e-2);
    assert!(aum.double_sided);
}

/// A 2×2 image: top-left red, top-right green, bottom-left blue, bottom-right white.
fn four_colours() -> Vec<u8> {
    png(
        2,
        2,
        &[
            255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
        ],
    )
}

#[test]
fn base_colour_texture_and_factor_and_the_v_flip() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&four_colours());
    let tex = g.texture(img);
    let mat = g.material(json!({ "pbrMetallicRoughness": {
        "baseColorFactor": [0.5, 0.5, 0.5, 1.0], "metallicFactor": 0.0,
        "baseColorTexture": { "index": tex } } }));
    // One vertex at glTF uv (0.25, 0.25): the centre of the top-left (red) texel.
    let mut p = Prim {
        material: Some(mat),
        ..Prim::quad()
    };
    p.uv0.as_mut().unwrap()[3] = [0.25, 0.25];
    let prim = p.write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_glb(dir.path(), "tex"));
    let o = &scene.objects[0];
    assert_eq!(o.material.albedo, Vec3::splat(0.5));
    let map = o.material.albedo_map.as_ref().expect("albedo map");
    assert_eq!(map.color_space, ColorSpace::Srgb);
    assert_eq!(map.v_origin, VOrigin::Bottom);
    let uv = o.mesh.uvs[3];
    assert_eq!(uv, Vec2::new(0.25, 0.75));
    let c = map.sample_bilinear(uv);
    assert!(
        c.truncate().abs_diff_eq(Vec3::X, 1e-6),
        "the texel glTF puts at (0.25, 0.25) is red, got {c}"
    );
}

#[test]
fn normal_texture_scale_tex_coord_one_and_texture_transform() {
    let dir = tempdir();
    let mut g = Gltf::new();
    g.extension_used("KHR_texture_transform");
    let img = g.image_in_buffer(&png(1, 1, &[128, 128, 255, 255]));
    let tex = g.texture(img);
    let transform = json!({ "offset": [0.5, 0.0], "scale": [2.0, 2.0] });
    let mat = g.material(json!({
        "pbrMetallicRoughness": { "baseColorTexture": { "index": tex, "texCoord": 1,
            "extensions": { "KHR_texture_transform": transform } } },
        "normalTexture": { "index": tex, "scale": 0.4, "texCoord": 1,
            "extensions": { "KHR_texture_transform": transform } } }));
    let p = Prim {
        material: Some(mat),
        uv1: Some(vec![[0.0, 0.5], [0.5, 0.5], [0.5, 0.0], [0.0, 0.0]]),
        ..Prim::quad()
    };
    let prim = p.write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_gltf(dir.path(), "nt", BufferMode::DataUri));
    let o = &scene.objects[0];
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let nm = o.material.normal_map.as_ref().expect("normal map");
    assert_eq!(nm.strength, 0.4);
    assert_eq!(nm.convention, NormalConvention::OpenGl);
    assert_eq!(nm.texture.color_space, ColorSpace::Linear);
    // TEXCOORD_1, flipped: glTF (0.5, 0.5) → (0.5, 0.5), (0.5, 0) → (0.5, 1).
    assert_eq!(o.mesh.uvs[1], Vec2::new(0.5, 0.5));
    assert_eq!(o.mesh.uvs[2], Vec2::new(0.5, 1.0));
    // glTF uv (0.25, 0.25) → (1.0, 0.5); in relief's space (0.25, 0.75) → (1.0, 0.5).
    let t = o.material.uv_transform;
    let out = t.transform_point2(Vec2::new(0.25, 0.75));
    assert!(out.abs_diff_eq(Vec2::new(1.0, 0.5), 1e-6), "{out}");
    assert_ne!(t, Mat3::IDENTITY);
}

#[test]
fn texture_transform_tex_coord_override_picks_the_set() {
    let dir = tempdir();
    let mut g = Gltf::new();
    g.extension_used("KHR_texture_transform");
    let img = g.image_in_buffer(&four_colours());
    let tex = g.texture(img);
    let mat = g.material(
        json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": tex,
        "extensions": { "KHR_texture_transform": { "texCoord": 1, "rotation": FRAC_PI_2 } } } } }),
    );
    let p = Prim {
        material: Some(mat),
        uv1: Some(vec![[0.1, 0.2]; 4]),
        ..Prim::quad()
    };
    let prim = p.write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let o = &load(&g.write_glb(dir.path(), "tt")).objects[0];
    assert!(
        o.mesh.uvs[0].abs_diff_eq(Vec2::new(0.1, 0.8), 1e-6),
        "{}",
        o.mesh.uvs[0]
    );
    // Rotation by π/2 in glTF's space: (u, v) → (v, −u). Through the flip: relief (0.1, 0.8)
    // is glTF (0.1, 0.2) → (0.2, −0.1) → relief (0.2, 1.1).
    let out = o.material.uv_transform.transform_point2(o.mesh.uvs[0]);
    assert!(out.abs_diff_eq(Vec2::new(0.2, 1.1), 1e-5), "{out}");
}

#[test]
fn lights_point_spot_and_directional_follow_their_nodes() {
    let dir = tempdir();
    let mut g = Gltf::new();
    g.extension_used("KHR_lights_punctual");
    g.json["extensions"] = json!({ "KHR_lights_punctual": { "lights": [
        { "type": "point", "color": [1.0, 0.5, 0.25], "intensity": 2.0 },
        { "type": "spot", "intensity": 3.0, "spot": { "innerConeAngle": 0.2, "outerConeAngle": 0.5 } },
        { "type": "directional", "color": [0.0, 1.0, 0.0] }
    ] } });
    let down = Quat::from_rotation_x(-FRAC_PI_2); // −Z turned to −Y
    let light = |i: usize| json!({ "KHR_lights_punctual": { "light": i } });
    g.node(
        json!({ "translation": [1.0, 2.0, 3.0], "extensions": light(0) }),
        true,
    );
    let spot = g.node(
        json!({ "rotation": down.to_array(), "extensions": light(1) }),
        false,
    );
    g.node(
        json!({ "translation": [0.0, 5.0, 0.0], "children": [spot] }),
        true,
    );
    g.node(
        json!({ "rotation": Quat::from_rotation_y(FRAC_PI_2).to_array(), "extensions": light(2) }),
        true,
    );
    let scene = load(&g.write_glb(dir.path(), "lights"));
    assert_eq!(scene.lights.len(), 3, "{:?}", scene.lights);
    let point = scene
        .lights
        .iter()
        .find(|l| matches!(l.kind, LightKind::Point { .. }))
        .unwrap();
    let LightKind::Point {
        position,
        attenuation,
    } = point.kind
    else {
        unreachable!()
    };
    assert_eq!(position, Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(
        attenuation,
        Attenuation {
            constant: 0.0,
            linear: 0.0,
            quadratic: 1.0
        }
    );
    assert!(
        point
            .color
            .abs_diff_eq(Vec3::new(2.0, 1.0, 0.5) * FRAC_1_PI, 1e-6)
    );

    let spot = scene
        .lights
        .iter()
        .find(|l| matches!(l.kind, LightKind::Spot { .. }))
        .unwrap();
    let LightKind::Spot {
        position,
        direction,
        inner,
        outer,
        ..
    } = spot.kind
    else {
        unreachable!()
    };
    assert!(position.abs_diff_eq(Vec3::new(0.0, 5.0, 0.0), 1e-6));
    assert!(
        direction.abs_diff_eq(Vec3::NEG_Y, 1e-6),
        "spot points along its node's −Z: {direction}"
    );
    assert_eq!((inner, outer), (0.2, 0.5));
    assert!(spot.color.abs_diff_eq(Vec3::splat(3.0 * FRAC_1_PI), 1e-6));

    let sun = scene
        .lights
        .iter()
        .find(|l| matches!(l.kind, LightKind::Directional { .. }))
        .unwrap();
    let LightKind::Directional { direction } = sun.kind else {
        unreachable!()
    };
    // −Z turned a quarter about +Y is −X.
    assert!(direction.abs_diff_eq(Vec3::NEG_X, 1e-6), "{direction}");
}

#[test]
fn cameras_perspective_and_orthographic() {
    let dir = tempdir();
    let mut g = Gltf::new();
    g.json["cameras"] = json!([
        { "type": "perspective", "perspective": { "yfov": 0.8, "znear": 0.05, "zfar": 50.0, "aspectRatio": 1.5 } },
        { "type": "orthographic", "orthographic": { "xmag": 3.0, "ymag": 2.0, "znear": 0.0, "zfar": 10.0 } }
    ]);
    let turn = Quat::from_rotation_y(FRAC_PI_2); // looks along −X
    g.node(
        json!({ "camera": 0, "translation": [4.0, 1.0, 0.0], "rotation": turn.to_array() }),
        true,
    );
    let scene = load(&g.write_glb(dir.path(), "cam"));
    let cam = scene.camera.expect("camera");
    assert_eq!(cam.position, Vec3::new(4.0, 1.0, 0.0));
    assert!(
        cam.forward().abs_diff_eq(Vec3::NEG_X, 1e-6),
        "{}",
        cam.forward()
    );
    assert!(cam.up.abs_diff_eq(Vec3::Y, 1e-6));
    assert_eq!(
        cam.projection,
        Projection::Perspective {
            fov_y: 0.8,
            near: 0.05,
            far: 50.0
        }
    );

    let mut g2 = Gltf::new();
    g2.json["cameras"] = g.json["cameras"].clone();
    g2.node(json!({ "camera": 1 }), true);
    let cam = load(&g2.write_glb(dir.path(), "ortho"))
        .camera
        .expect("camera");
    assert_eq!(
        cam.projection,
        Projection::Orthographic {
            height: 4.0,
            near: 0.0,
            far: 10.0
        }
    );
    assert!(cam.forward().abs_diff_eq(Vec3::NEG_Z, 1e-6));
}

#[test]
fn missing_normals_and_indices_are_generated_and_no_uvs_drop_the_normal_map() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&dome());
    let tex = g.texture(img);
    let mat = g.material(json!({ "normalTexture": { "index": tex } }));
    let p = Prim {
        positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],
        material: Some(mat),
        ..Prim::default()
    };
    let prim = p.write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_glb(dir.path(), "bare"));
    let o = &scene.objects[0];
    assert_eq!(o.mesh.indices, [0, 1, 2]);
    assert!(
        o.mesh.normals.iter().all(|n| n.abs_diff_eq(Vec3::Y, 1e-6)),
        "{:?}",
        o.mesh.normals
    );
    assert!(o.material.normal_map.is_none());
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.contains("mesh 0 primitive 0: no TEXCOORD_0")),
        "{:?}",
        scene.warnings
    );
}

#[test]
fn unsupported_sampler_and_ignored_features_are_warned_about() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&four_colours());
    let s = g.sampler(json!({ "magFilter": 9728, "wrapS": 33071, "wrapT": 33648 }));
    g.json["textures"] = json!([{ "source": img, "sampler": s }]);
    let mat = g.material(
        json!({ "name": "painted", "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } },
        "emissiveFactor": [1.0, 1.0, 1.0], "alphaMode": "BLEND",
        "extensions": { "KHR_materials_unlit": {}, "KHR_materials_sheen": {} } }),
    );
    let prim = Prim {
        material: Some(mat),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_glb(dir.path(), "warn"));
    let all = scene.warnings.join("\n");
    // The sampler's wrapping (mirrored repeat too) and magnification are the material's, not
    // warned about.
    assert!(!all.contains("samples with"), "{all}");
    use relief_core::texture::{Magnification, Wrap};
    let m = &scene.objects[0].material;
    assert_eq!(m.wrap, [Wrap::Clamp, Wrap::Mirror]);
    assert_eq!(m.magnification, Magnification::Nearest);
    // Emission is shaded now (emissiveFactor, no strength extension: × 1), not warned about.
    assert!(!all.contains("emission"), "{all}");
    assert_eq!(scene.objects[0].material.emissive, Vec3::ONE);
    assert!(
        !all.contains("alpha"),
        "BLEND is drawn blended, not warned about: {all}"
    );
    assert!(scene.objects[0].material.alpha_blend);
    assert!(scene.objects[0].material.albedo_map.is_some());
    // Unlit is shown as such; an extension relief does not know is named.
    assert!(scene.objects[0].material.unlit);
    assert!(!all.contains("KHR_materials_unlit"), "{all}");
    assert!(
        all.contains("extension KHR_materials_sheen ignored"),
        "{all}"
    );
}

#[test]
fn mesh_instances_share_one_mesh() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let prim = Prim::quad().write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m, "translation": [1.0, 0.0, 0.0] }), true);
    g.node(
        json!({ "mesh": m, "matrix": Mat4::from_translation(Vec3::Y).to_cols_array() }),
        true,
    );
    g.node(json!({ "mesh": m, "scale": [0.0, 0.0, 0.0] }), true);
    let scene = load(&g.write_glb(dir.path(), "inst"));
    assert_eq!(scene.objects.len(), 2, "the zero-scaled instance is hidden");
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.ends_with("node 2: zero scale, not drawn"))
    );
    assert!(std::sync::Arc::ptr_eq(
        &scene.objects[0].mesh,
        &scene.objects[1].mesh
    ));
    assert_eq!(
        scene.objects[1].transform.w_axis,
        Vec4::new(0.0, 1.0, 0.0, 1.0)
    );
}
