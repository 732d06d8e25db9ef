//! Scene files that name other files: relative paths, models, procedural and decoded maps.

use glam::Vec3;
use relief_core::load::{LoadError, LoadOptions, load_scene_file, open};
use relief_core::material::{HeightKind, ParallaxMethod};
use relief_core::texture::ColorSpace;
use serde_json::json;

use crate::builders::{Gltf, Prim, png};
use crate::scene::write;
use crate::tempdir;

#[test]
fn relative_paths_resolve_from_the_scene_folder_and_models_come_along() {
    let dir = tempdir();
    let scenes = dir.path().join("scenes");
    std::fs::create_dir_all(scenes.join("models/tex")).unwrap();
    std::fs::write(
        scenes.join("models/tex/n.png"),
        png(1, 1, &[128, 128, 255, 255]),
    )
    .unwrap();
    // A model with a light, a camera and a normal-mapped quad whose texture sits beside it.
    let mut g = Gltf::new();
    g.extension_used("KHR_lights_punctual");
    g.json["extensions"] = json!({ "KHR_lights_punctual": { "lights": [{ "type": "point" }] } });
    g.json["cameras"] =
        json!([{ "type": "perspective", "perspective": { "yfov": 0.5, "znear": 0.1 } }]);
    let img = g.image_uri("tex/n.png");
    let tex = g.texture(img);
    let mat = g.material(json!({ "normalTexture": { "index": tex } }));
    let p = Prim {
        material: Some(mat),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m, "name": "q" }), true);
    g.node(json!({ "translation": [0.0, 1.0, 0.0], "extensions": { "KHR_lights_punctual": { "light": 0 } } }), true);
    g.node(json!({ "camera": 0, "translation": [0.0, 0.0, 4.0] }), true);
    g.write_glb(&scenes.join("models"), "thing");
    // Also a texture the scene reaches from its own folder.
    std::fs::write(scenes.join("models/tex/a.png"), png(1, 1, &[9, 9, 9, 255])).unwrap();
    let text = "[materials.m]\nalbedo_map = \"models/tex/a.png\"\n\n\
        [[objects]]\nmodel = \"models/thing.glb\"\ntranslate = [10, 0, 0]\n\n\
        [[objects]]\nname = \"mirror\"\nprimitive = \"quad\"\nmaterial = \"m\"\nscale = [-1, 1, 1]\n";
    let path = write(&scenes, "s.toml", text);
    let scene = load_scene_file(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.objects[0].name, "models/thing.glb/q");
    assert_eq!(
        scene.objects[0].transform.w_axis.truncate(),
        Vec3::new(10.0, 0.0, 0.0)
    );
    assert!(
        scene.objects[0]
            .material
            .normal_map
            .as_ref()
            .unwrap()
            .texture
            .name
            .contains("n.png")
    );
    assert!(
        scene.objects[1]
            .material
            .albedo_map
            .as_ref()
            .unwrap()
            .name
            .ends_with("a.png")
    );
    assert!(
        scene.objects[1].transform.determinant() > 0.0,
        "mirrored primitives are unmirrored too"
    );
    assert_eq!(scene.lights[0].position(), Some(Vec3::new(10.0, 1.0, 0.0)));
    assert_eq!(
        scene.camera.position,
        Vec3::new(10.0, 0.0, 4.0),
        "the model's camera, moved with it"
    );

    // `open` takes scene files and models alike.
    assert_eq!(
        open(&path, &LoadOptions::default()).unwrap().objects.len(),
        2
    );
    let model = open(&scenes.join("models/thing.glb"), &LoadOptions::default()).unwrap();
    assert_eq!(model.camera.position, Vec3::new(0.0, 0.0, 4.0));

    // The scene's folder bounds the model's references too: a scene in models/ may not
    // reach back up to scenes/.
    let inner = write(
        &scenes.join("models"),
        "inner.toml",
        "[materials.m]\nalbedo_map = \"../s.toml\"\n",
    );
    assert!(matches!(
        load_scene_file(&inner, &LoadOptions::default()),
        Err(LoadError::OutsideAssetFolder { .. })
    ));
}

#[test]
fn a_model_without_lights_or_camera_is_framed_and_lit() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let p = Prim::quad().write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m, "translation": [5.0, 0.0, 0.0] }), true);
    let scene = open(&g.write_glb(dir.path(), "plain"), &LoadOptions::default()).unwrap();
    assert_eq!(scene.lights.len(), 1);
    assert!(
        scene
            .camera
            .target
            .abs_diff_eq(Vec3::new(5.0, 0.0, 0.0), 1e-5)
    );
    let vp = scene.camera.view_projection(1.0);
    for corner in [Vec3::new(4.5, -0.5, 0.0), Vec3::new(5.5, 0.5, 0.0)] {
        let c = vp * corner.extend(1.0);
        let ndc = c.truncate() / c.w;
        assert!(
            ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0 && (0.0..1.0).contains(&ndc.z),
            "{ndc} off screen"
        );
    }
}

#[test]
fn procedural_maps_are_generated_once_per_material() {
    let dir = tempdir();
    let text = r#"
[materials.wall]
albedo_map = { procedural = { kind = "bricks", size = 32, seed = 7 } }
normal_map = { procedural = { kind = "bricks", size = 32, seed = 7 }, strength = 0.5 }
height_map = { procedural = { kind = "bricks", size = 32, seed = 7 }, scale = 0.03 }
parallax = { method = "occlusion" }

[[objects]]
primitive = "quad"
material = "wall"
"#;
    let scene = load_scene_file(&write(dir.path(), "p.toml", text), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let m = &scene.objects[0].material;
    let want =
        relief_core::procedural::generate(relief_core::procedural::ProceduralKind::Bricks, 32, 7);
    assert_eq!(**m.albedo_map.as_ref().unwrap(), want.albedo);
    let n = m.normal_map.as_ref().unwrap();
    assert_eq!((&*n.texture, n.strength), (&want.normal, 0.5));
    let h = m.height_map.as_ref().unwrap();
    assert_eq!(
        (&*h.texture, h.scale, h.kind),
        (&want.height, 0.03, HeightKind::Height)
    );
    assert_eq!(h.texture.color_space, ColorSpace::Linear);
    assert_eq!(m.parallax.method, ParallaxMethod::Occlusion);
}

#[test]
fn textures_keep_their_precision_and_tga_is_read_by_its_extension() {
    let dir = tempdir();
    let grey16 = image::ImageBuffer::<image::Luma<u16>, _>::from_fn(4, 4, |x, _| {
        image::Luma([x as u16 * 1000 + 7])
    });
    grey16.save(dir.path().join("h16.png")).unwrap();
    let tga = image::RgbaImage::from_pixel(2, 2, image::Rgba([10, 20, 30, 255]));
    tga.save(dir.path().join("a.tga")).unwrap();
    let text = "[materials.m]\nalbedo_map = \"a.tga\"\nheight_map = \"h16.png\"\n\n[[objects]]\nprimitive = \"cube\"\nmaterial = \"m\"\n";
    let scene = load_scene_file(&write(dir.path(), "t.toml", text), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let m = &scene.objects[0].material;
    let h = &m.height_map.as_ref().unwrap().texture;
    assert!(
        matches!(h.texels, relief_core::texture::Texels::Rgba16(_)),
        "16-bit heights stay 16-bit"
    );
    assert_eq!(h.texel_raw(3, 0).x, 3007.0 / 65535.0);
    assert_eq!(
        m.albedo_map.as_ref().unwrap().texel(0, 0),
        [10, 20, 30, 255]
    );
}
