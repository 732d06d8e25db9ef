//! A scene's own materials on a model (`material = "name"` or a table of the model's material
//! names), supplied height maps turning parallax on, and `EXT_mesh_gpu_instancing`.

use std::path::{Path, PathBuf};

use glam::{Mat4, Quat, Vec3};
use relief_core::load::{LoadOptions, load_scene_file};
use relief_core::material::ParallaxMethod;
use serde_json::json;

use crate::builders::{Gltf, Prim, png};
use crate::{load, tempdir};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(&path, text).unwrap();
    path
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";

/// An OBJ with two parts, materials `body` (red) and `trim` (green); no normal maps, so no
/// tangents either.
fn two_material_model(dir: &Path) {
    write(
        dir,
        "model.mtl",
        "newmtl body\nKd 1 0 0\nnewmtl trim\nKd 0 1 0\n",
    );
    write(
        dir,
        "model.obj",
        &format!(
            "mtllib model.mtl\n{QUAD}o a\nusemtl body\nf 1/1 2/2 3/3 4/4\no b\nusemtl trim\nf 1/1 2/2 3/3\n"
        ),
    );
    std::fs::write(dir.join("n.png"), png(1, 1, &[128, 128, 255, 255])).unwrap();
}

const MATERIALS: &str = "[materials.rock]\nalbedo = [0.2, 0.2, 0.9]\nnormal_map = \"n.png\"\n\
                         [materials.gold]\nalbedo = [0.9, 0.7, 0.1]\n";

fn scene_err(path: &Path) -> String {
    let e = load_scene_file(path, &LoadOptions::default()).expect_err("must not load");
    crate::chain(&e)
}

#[test]
fn one_scene_material_replaces_every_material_of_a_model() {
    let dir = tempdir();
    two_material_model(dir.path());
    let path = write(
        dir.path(),
        "s.toml",
        &format!("{MATERIALS}[[objects]]\nmodel = \"model.obj\"\nmaterial = \"rock\"\n"),
    );
    let scene = load_scene_file(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.objects.len(), 2);
    for o in &scene.objects {
        assert_eq!(o.material.albedo, Vec3::new(0.2, 0.2, 0.9), "{}", o.name);
        assert!(o.material.normal_map.is_some());
        // The model had no normal maps, so no tangents; the scene's material needs them.
        let t = o
            .mesh
            .tangents
            .as_ref()
            .expect("tangents generated for the new normal map");
        assert_eq!(t.len(), o.mesh.vertex_count());
    }
    scene.validate().unwrap();
}

#[test]
fn a_table_maps_the_models_material_names_and_keeps_the_rest() {
    let dir = tempdir();
    two_material_model(dir.path());
    let path = write(
        dir.path(),
        "s.toml",
        &format!(
            "{MATERIALS}[[objects]]\nmodel = \"model.obj\"\nmaterial = {{ trim = \"gold\" }}\n"
        ),
    );
    let scene = load_scene_file(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let albedo: Vec<Vec3> = scene.objects.iter().map(|o| o.material.albedo).collect();
    assert_eq!(albedo, [Vec3::X, Vec3::new(0.9, 0.7, 0.1)]);
}

#[test]
fn unknown_names_are_errors_listing_what_there_is() {
    let dir = tempdir();
    two_material_model(dir.path());
    let cases = [
        (
            "material = { hull = \"gold\" }",
            "model.obj has no material 'hull' (its materials: body, trim)",
        ),
        (
            "material = { trim = \"silver\" }",
            "unknown material 'silver' (defined: gold, rock)",
        ),
        (
            "material = \"silver\"",
            "unknown material 'silver' (defined: gold, rock)",
        ),
        (
            "material = { trim = { albedo = [1, 1, 1] } }",
            "material.trim: give the name of a material of [materials]",
        ),
        ("material = 3", "model.obj's material names (body, trim)"),
    ];
    for (i, (line, want)) in cases.iter().enumerate() {
        let path = write(
            dir.path(),
            &format!("e{i}.toml"),
            &format!("{MATERIALS}[[objects]]\nname = \"m\"\nmodel = \"model.obj\"\n{line}\n"),
        );
        let m = scene_err(&path);
        assert!(
            m.contains("object 0 (m): ") && m.contains(want),
            "case {i}: {m}"
        );
        assert!(!m.contains('\n'), "one line: {m}");
    }
}

#[test]
fn an_inline_material_on_a_primitive_still_reports_its_unknown_key_and_line() {
    let dir = tempdir();
    let path = write(
        dir.path(),
        "s.toml",
        "[[objects]]\nprimitive = \"cube\"\n\nmaterial = { albedo = [1, 1, 1], shinyness = 3 }\n",
    );
    let m = scene_err(&path);
    assert!(
        m.contains("line 4, column 12: unknown field `shinyness`"),
        "{m}"
    );
}

#[test]
fn a_supplied_height_map_turns_occlusion_on_unless_the_scene_chooses() {
    let dir = tempdir();
    std::fs::write(dir.path().join("h.png"), png(1, 1, &[128, 128, 128, 255])).unwrap();
    write(dir.path(), "h.mtl", "newmtl stone\nKd 1 1 1\ndisp h.png\n");
    let obj = write(
        dir.path(),
        "h.obj",
        &format!("mtllib h.mtl\n{QUAD}usemtl stone\nf 1/1 2/2 3/3 4/4\n"),
    );
    let model = load(&obj);
    assert_eq!(
        model.objects[0].material.parallax.method,
        ParallaxMethod::Occlusion
    );
    assert_eq!(
        ParallaxMethod::FOR_SUPPLIED_HEIGHT,
        ParallaxMethod::Occlusion
    );
    let scene = |parallax: &str| {
        let path = write(
            dir.path(),
            "s.toml",
            &format!(
                "[materials.m]\nheight_map = \"h.png\"\n{parallax}\n\
                 [[objects]]\nprimitive = \"cube\"\nmaterial = \"m\"\n"
            ),
        );
        let s = load_scene_file(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        s.objects[0].material.parallax.method
    };
    assert_eq!(scene(""), ParallaxMethod::Occlusion);
    assert_eq!(
        scene("parallax = { min_layers = 4 }"),
        ParallaxMethod::Occlusion
    );
    assert_eq!(
        scene("parallax = { method = \"none\" }"),
        ParallaxMethod::None
    );
    assert_eq!(
        scene("parallax = { method = \"steep\" }"),
        ParallaxMethod::Steep
    );
}

/// A cube mesh (here a quad) drawn three times by `EXT_mesh_gpu_instancing` under a node that
/// is itself moved: each instance is an object at node · instance.
#[test]
fn gpu_instancing_gives_one_object_per_instance() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let prim = Prim::quad().write(&mut g);
    let mesh = g.mesh(vec![prim]);
    let t = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 3.0, -1.0]];
    let r = Quat::from_rotation_y(0.5);
    let rotations = [[0.0, 0.0, 0.0, 1.0], r.to_array(), [0.0, 0.0, 0.0, 1.0]];
    let scales = [[1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]];
    let flat = |v: &[[f32; 3]]| v.iter().flatten().copied().collect::<Vec<f32>>();
    let ta = g.floats(&flat(&t), "VEC3");
    let ra = g.floats(
        &rotations.iter().flatten().copied().collect::<Vec<_>>(),
        "VEC4",
    );
    let sa = g.floats(&flat(&scales), "VEC3");
    g.node(
        json!({
            "name": "crates", "mesh": mesh, "translation": [0.0, 1.0, 0.0],
            "extensions": { "EXT_mesh_gpu_instancing": {
                "attributes": { "TRANSLATION": ta, "ROTATION": ra, "SCALE": sa }
            } }
        }),
        true,
    );
    g.extension_used("EXT_mesh_gpu_instancing");
    let scene = load(&g.write_glb(dir.path(), "inst"));
    assert!(
        scene
            .warnings
            .iter()
            .all(|w| !w.contains("EXT_mesh_gpu_instancing")),
        "{:?}",
        scene.warnings
    );
    assert_eq!(scene.objects.len(), 3);
    let node = Mat4::from_translation(Vec3::Y);
    for (i, o) in scene.objects.iter().enumerate() {
        let want = node
            * Mat4::from_scale_rotation_translation(
                Vec3::from(scales[i]),
                Quat::from_array(rotations[i]),
                Vec3::from(t[i]),
            );
        assert!(
            o.transform.abs_diff_eq(want, 1e-5),
            "instance {i}: {}",
            o.transform
        );
        assert_eq!(o.name, format!("crates [instance {i}]"));
        assert!(
            std::sync::Arc::ptr_eq(&o.mesh, &scene.objects[0].mesh),
            "one mesh shared"
        );
    }
    assert_eq!(scene.material_names, ["default"; 3]);

    // Attributes of different lengths are an error naming the node and the extension.
    let mut bad = g.clone();
    let short = bad.floats(&[0.0, 0.0, 0.0], "VEC3");
    bad.json["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["SCALE"] =
        json!(short);
    let e = crate::load_err(&bad.write_glb(dir.path(), "bad"));
    let m = crate::chain(&e);
    assert!(
        m.contains("node 0 EXT_mesh_gpu_instancing: attributes have different counts"),
        "{m}"
    );
}
