//! glTF animations sampled at one moment (`LoadOptions::animation`).

use std::f32::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use relief_core::load::{AnimationTime, LoadOptions, LoadedScene, load_model, load_scene_file};
use serde_json::json;

use crate::builders::{Gltf, Prim, edit_glb_json};
use crate::tempdir;

/// A quad on node 0, animated by one channel on `path` with `times`, `values` (flat) and
/// `interpolation`, in an animation named "move"; a second, empty-named one follows.
fn animated_quad(
    dir: &Path,
    path: &str,
    times: &[f32],
    values: &[f32],
    interpolation: &str,
) -> PathBuf {
    let mut g = Gltf::new();
    let p = Prim::quad().write(&mut g);
    let mesh = g.mesh(vec![p]);
    let node = g.node(json!({ "mesh": mesh }), true);
    let input = g.floats(times, "SCALAR");
    let ty = if path == "rotation" { "VEC4" } else { "VEC3" };
    let output = g.floats(values, ty);
    let still = g.floats(&[0.0], "SCALAR");
    let still_value = g.floats(&[0.0, 0.0, 0.0], "VEC3");
    g.json["animations"] = json!([
        { "name": "move",
          "channels": [{ "sampler": 0, "target": { "node": node, "path": path } }],
          "samplers": [{ "input": input, "output": output, "interpolation": interpolation }] },
        { "channels": [{ "sampler": 0, "target": { "node": node, "path": "translation" } }],
          "samplers": [{ "input": still, "output": still_value }] }
    ]);
    g.write_glb(dir, &format!("{path}-{interpolation}"))
}

fn at(path: &Path, animation: Option<&str>, seconds: f32) -> Result<LoadedScene, String> {
    let opts = LoadOptions {
        animation: Some(AnimationTime {
            animation: animation.map(str::to_owned),
            seconds,
        }),
        ..LoadOptions::default()
    };
    load_model(path, &opts).map_err(|e| e.to_string())
}

fn translation(scene: &LoadedScene) -> Vec3 {
    scene.objects[0].transform.w_axis.truncate()
}

#[test]
fn translations_interpolate_step_linear_and_cubic() {
    let dir = tempdir();
    let keys = [0.0, 2.0];
    let moved = [0.0, 0.0, 0.0, 4.0, 0.0, 0.0];
    let linear = animated_quad(dir.path(), "translation", &keys, &moved, "LINEAR");
    let step = animated_quad(dir.path(), "translation", &keys, &moved, "STEP");
    // Cubic keys are (in-tangent, value, out-tangent); flat tangents give a smooth step.
    let cubic_values = [
        [0.0; 3],
        [0.0; 3],
        [0.0; 3],
        [0.0; 3],
        [4.0, 0.0, 0.0],
        [0.0; 3],
    ]
    .concat();
    let cubic = animated_quad(
        dir.path(),
        "translation",
        &keys,
        &cubic_values,
        "CUBICSPLINE",
    );
    let x = |path: &Path, t: f32| translation(&at(path, None, t).unwrap()).x;
    assert_eq!(x(&linear, 0.5), 1.0);
    assert_eq!(
        x(&linear, -1.0),
        0.0,
        "before the first key: the first value"
    );
    assert_eq!(x(&linear, 3.0), 4.0, "after the last key: the last value");
    assert_eq!(x(&step, 1.9), 0.0);
    assert_eq!(x(&step, 2.0), 4.0);
    // At a quarter of the interval the Hermite blend is 3s² − 2s³ = 0.15625.
    assert!((x(&cubic, 0.5) - 0.625).abs() < 1e-6, "{}", x(&cubic, 0.5));
}

#[test]
fn rotations_interpolate_spherically() {
    let dir = tempdir();
    let quarter = Quat::from_rotation_y(FRAC_PI_2);
    let values = [Quat::IDENTITY.to_array(), quarter.to_array()].concat();
    let path = animated_quad(dir.path(), "rotation", &[0.0, 1.0], &values, "LINEAR");
    let scene = at(&path, None, 0.5).unwrap();
    let want = Quat::from_rotation_y(FRAC_PI_2 / 2.0);
    let (_, got, _) = scene.objects[0].transform.to_scale_rotation_translation();
    assert!(got.angle_between(want) < 1e-5, "{got} against {want}");
}

#[test]
fn animations_are_picked_by_name_or_index() {
    let dir = tempdir();
    let path = animated_quad(
        dir.path(),
        "translation",
        &[0.0, 2.0],
        &[0.0, 0.0, 0.0, 4.0, 0.0, 0.0],
        "LINEAR",
    );
    assert_eq!(translation(&at(&path, Some("move"), 1.0).unwrap()).x, 2.0);
    assert_eq!(translation(&at(&path, Some("1"), 1.0).unwrap()).x, 0.0);
    let e = at(&path, Some("walk"), 1.0).unwrap_err();
    assert!(
        e.contains(
            "animations: none is named or numbered walk; the file has animations 0 (move), 1"
        ),
        "{e}"
    );
    // One animation: its number is not read as a count.
    edit_glb_json(&path, |doc| {
        doc["animations"].as_array_mut().unwrap().truncate(1);
    });
    let e = at(&path, Some("2"), 1.0).unwrap_err();
    assert!(
        e.contains("none is named or numbered 2; the file has animation 0 (move)"),
        "{e}"
    );
    // Without a moment the nodes' own pose, with a warning.
    let scene = load_model(&path, &LoadOptions::default()).unwrap();
    assert_eq!(translation(&scene), Vec3::ZERO);
    let all = scene.warnings.join("\n");
    assert!(
        all.contains("animations are not played without a time"),
        "{all}"
    );
}

#[test]
fn morph_weights_follow_their_channel() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let mut p = Prim::quad().write(&mut g);
    let lift = g.floats(&[0.0, 0.0, 1.0].repeat(4), "VEC3");
    p["targets"] = json!([{ "POSITION": lift }]);
    let mesh = g.mesh(vec![p]);
    let node = g.node(json!({ "mesh": mesh }), true);
    let input = g.floats(&[0.0, 1.0], "SCALAR");
    let output = g.floats(&[0.0, 1.0], "SCALAR");
    g.json["animations"] = json!([{
        "channels": [{ "sampler": 0, "target": { "node": node, "path": "weights" } }],
        "samplers": [{ "input": input, "output": output }]
    }]);
    let path = g.write_glb(dir.path(), "morph");
    let scene = at(&path, None, 0.25).unwrap();
    for p in &scene.objects[0].mesh.positions {
        assert_eq!(p.z, 0.25, "{p}");
    }
}

#[test]
fn a_skin_follows_its_animated_joint() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let mut p = Prim::quad().write(&mut g);
    let joints_bytes: Vec<u8> = [0u16, 0, 0, 0]
        .repeat(4)
        .iter()
        .flat_map(|j| j.to_le_bytes())
        .collect();
    let view = g.view(&joints_bytes);
    let joints = g.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5123, "count": 4, "type": "VEC4" }),
    );
    let weights = g.floats(&[1.0, 0.0, 0.0, 0.0].repeat(4), "VEC4");
    p["attributes"]["JOINTS_0"] = json!(joints);
    p["attributes"]["WEIGHTS_0"] = json!(weights);
    let mesh = g.mesh(vec![p]);
    let joint = g.node(json!({}), true);
    g.json["skins"] = json!([{ "joints": [joint] }]);
    g.node(json!({ "mesh": mesh, "skin": 0 }), true);
    let input = g.floats(&[0.0, 1.0], "SCALAR");
    let output = g.floats(&[0.0, 0.0, 0.0, 0.0, 2.0, 0.0], "VEC3");
    g.json["animations"] = json!([{
        "channels": [{ "sampler": 0, "target": { "node": joint, "path": "translation" } }],
        "samplers": [{ "input": input, "output": output }]
    }]);
    let path = g.write_glb(dir.path(), "skin");
    let scene = at(&path, None, 0.5).unwrap();
    let rest: Vec<Vec3> = Prim::quad().positions.into_iter().map(Vec3::from).collect();
    for (got, rest) in scene.objects[0].mesh.positions.iter().zip(rest) {
        assert_eq!(*got, rest + Vec3::Y, "{got}");
    }
}

#[test]
fn bad_channels_are_errors_naming_the_channel() {
    let dir = tempdir();
    let three_values_two_keys = [0.0, 0.0, 0.0];
    let path = animated_quad(
        dir.path(),
        "translation",
        &[0.0, 1.0],
        &three_values_two_keys,
        "LINEAR",
    );
    let e = at(&path, None, 0.5).unwrap_err();
    assert!(
        e.contains("animation 0 channel 0: 3 output values for 2 keys of 3 each"),
        "{e}"
    );
    let backwards = animated_quad(
        dir.path(),
        "scale",
        &[1.0, 0.0],
        &[1.0, 1.0, 1.0, 2.0, 2.0, 2.0],
        "LINEAR",
    );
    let e = at(&backwards, None, 0.5).unwrap_err();
    assert!(
        e.contains("its key times are not finite and increasing"),
        "{e}"
    );
    // A target outside the file, or a property glTF has no name for: the gltf crate would
    // panic on either.
    for (target, want) in [
        (
            json!({ "node": 7, "path": "translation" }),
            "targets node 7, of 1 nodes",
        ),
        (
            json!({ "node": 0, "path": "colour" }),
            "targets a property glTF does not define",
        ),
    ] {
        let path = animated_quad(dir.path(), "translation", &[0.0], &[0.0; 3], "LINEAR");
        edit_glb_json(&path, |doc| {
            doc["animations"][0]["channels"][0]["target"] = target
        });
        let e = at(&path, None, 0.0).unwrap_err();
        assert!(e.contains(&format!("animation 0 channel 0: {want}")), "{e}");
    }
}

#[test]
fn a_model_without_animations_is_shown_as_it_is_with_a_warning() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let p = Prim::quad().write(&mut g);
    let mesh = g.mesh(vec![p]);
    g.node(json!({ "mesh": mesh }), true);
    let gltf = g.write_glb(dir.path(), "still");
    let obj = dir.path().join("still.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    for (path, want) in [
        (gltf, "no animations; shown in the nodes' own pose"),
        (obj, "OBJ has no animations; shown as it is"),
    ] {
        let scene = at(&path, None, 1.0).unwrap();
        let all = scene.warnings.join("\n");
        assert!(all.contains(want), "{all}");
        assert_eq!(translation(&scene), Vec3::ZERO);
    }
}

#[test]
fn scene_objects_pose_their_models_each_at_their_own_moment() {
    let dir = tempdir();
    let keys = [0.0, 2.0];
    let model = animated_quad(
        dir.path(),
        "translation",
        &keys,
        &[0.0, 0.0, 0.0, 4.0, 0.0, 0.0],
        "LINEAR",
    );
    let model = model.file_name().unwrap().to_str().unwrap();
    let objects = [
        "time = 1.0",
        "animation = \"move\"\ntime = 2.0",
        "",
        // The second animation, "", holds the node at the origin.
        "animation = 1\ntime = 2.0",
        // An animation alone is at 0 s.
        "animation = 0",
    ];
    let text: String = objects
        .iter()
        .map(|keys| format!("[[objects]]\nmodel = \"{model}\"\n{keys}\n"))
        .collect();
    let scene_path = dir.path().join("poses.toml");
    std::fs::write(&scene_path, text).unwrap();
    let xs = |opts: &LoadOptions| -> Vec<f32> {
        let scene = load_scene_file(&scene_path, opts).unwrap_or_else(|e| panic!("{e}"));
        scene.objects.iter().map(|o| o.transform.w_axis.x).collect()
    };
    assert_eq!(xs(&LoadOptions::default()), [2.0, 4.0, 0.0, 0.0, 0.0]);
    // The command line's moment wins over every object's own.
    let cli = LoadOptions {
        animation: Some(AnimationTime {
            animation: None,
            seconds: 0.5,
        }),
        ..LoadOptions::default()
    };
    assert_eq!(xs(&cli), [1.0; 5]);

    for (keys, want) in [
        (
            "primitive = \"cube\"\ntime = 1.0",
            "object 0: time applies to models, not to a primitive",
        ),
        (
            "primitive = \"cube\"\nanimation = \"move\"",
            "object 0: animation applies to models, not to a primitive",
        ),
        (
            &format!("model = \"{model}\"\nanimation = 1.5"),
            "animation must be an animation's name or its index (0 or more), not 1.5",
        ),
        (
            &format!("model = \"{model}\"\nanimation = -1"),
            "animation must be an animation's name or its index (0 or more), not -1",
        ),
        (
            &format!("model = \"{model}\"\ntime = nan"),
            "object 0: time must be finite",
        ),
        (
            &format!("model = \"{model}\"\nanimation = \"walk\""),
            "none is named or numbered walk",
        ),
    ] {
        std::fs::write(&scene_path, format!("[[objects]]\n{keys}\n")).unwrap();
        // A command-line moment does not pass over a bad key either.
        for opts in [LoadOptions::default(), cli.clone()] {
            if want.starts_with("none is named") && opts.animation.is_some() {
                continue;
            }
            let e = load_scene_file(&scene_path, &opts)
                .expect_err("must not load")
                .to_string();
            assert!(e.contains(want), "{keys}: {e}");
            assert_eq!(e.lines().count(), 1, "{e}");
        }
    }
}
