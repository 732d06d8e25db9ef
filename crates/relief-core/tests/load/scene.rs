use std::path::{Path, PathBuf};

use glam::{Mat3, UVec2, Vec2, Vec3, Vec4};
use relief_core::camera::Projection;
use relief_core::light::{Attenuation, LightKind};
use relief_core::load::{LoadError, LoadOptions, load_scene_file, open};
use relief_core::material::{
    Channel, EdgeMode, HeightKind, LightingModel, NormalConvention, NormalEncoding, ParallaxMethod,
};
use relief_core::scene::{DebugView, OutputEncoding, TbnStrategy};
use relief_core::texture::{ColorSpace, VOrigin};
use serde_json::json;

use crate::builders::{Gltf, Prim, png};
use crate::tempdir;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(&path, text).unwrap();
    path
}

fn scene_err(path: &Path) -> String {
    let e = load_scene_file(path, &LoadOptions::default()).expect_err("must not load");
    let s = crate::chain(&e);
    assert!(!s.contains('\n'), "one line: {s}");
    assert!(
        s.starts_with(&path.display().to_string()),
        "names the file: {s}"
    );
    s
}

#[test]
fn the_showcase_example_loads() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes/showcase.toml");
    let scene = load_scene_file(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["floor", "ball", "box", "ring", "wall", "card"]);
    assert_eq!(scene.lights.len(), 3);
    assert_eq!(scene.settings.size, UVec2::new(1280, 720));
    assert_eq!(scene.camera.position, Vec3::new(0.0, 2.6, 6.5));
    assert_eq!(scene.objects[2].material.lighting, LightingModel::Phong);
    let wall = &scene.objects[4].material;
    assert!(wall.normal_map.is_some() && wall.height_map.is_some());
    assert_eq!(wall.parallax.method, ParallaxMethod::Occlusion);
    assert!(scene.objects[5].material.double_sided);
    scene.validate().unwrap();
}

#[test]
fn a_full_scene_parses_to_the_expected_values() {
    let dir = tempdir();
    std::fs::create_dir_all(dir.path().join("tex")).unwrap();
    std::fs::write(
        dir.path().join("tex/albedo.png"),
        png(1, 1, &[255, 128, 0, 255]),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("tex/normal.png"),
        png(1, 1, &[128, 128, 255, 255]),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("tex/depth.png"),
        png(1, 1, &[40, 40, 40, 255]),
    )
    .unwrap();
    let text = r#"
[camera]
position = [1, 2, 3]
target = [0, 1, 0]
ortho_height = 5
near = 0.5
far = 20

[render]
size = [640, 480]
msaa = 1
output = "linear"
clear_color = [0.1, 0.2, 0.3, 0.5]
lighting = "phong"
tbn = "tangent"
gram_schmidt = false
debug = "parallax-layers"

[[lights]]
kind = "point"
position = [0, 4, 0]
color = [1, 0.5, 0.25]
intensity = 2
attenuation = { linear = 0.09, quadratic = 0.032 }

[[lights]]
kind = "spot"
position = [0, 5, 0]
target = [0, 0, 0]
inner_deg = 10
outer_deg = 15

[[lights]]
kind = "directional"
direction = [0, -2, 0]
intensity = 0.5

[materials.brick]
albedo_map = "tex/albedo.png"
normal_map = { file = "tex/normal.png", convention = "directx", encoding = "xy", strength = 0.8 }
height_map = { file = "tex/depth.png", kind = "depth", channel = "a", scale = 0.1, bias = -0.5, v_origin = "top" }
parallax = { method = "relief", min_layers = 4, max_layers = 16, refine_steps = 3, shadows = true, edge = "clamp", depth_offset = true }
lighting = "phong"
shininess = 64
specular = 0.3
ambient = 0.1
double_sided = true
uv = { scale = [2, 2], offset = [0.5, 0], rotate_deg = 90 }

[[objects]]
name = "wall"
primitive = "quad"
width = 2
height = 1
material = "brick"
translate = [1, 0, 0]
rotate_deg = [90, 0, 0]
scale = [2, 1, 1]

[[objects]]
primitive = "torus"
major_radius = 2
minor_radius = 0.5
segments = 8
sides = 6
material = { albedo = [0.5, 0.5, 0.5] }
"#;
    let scene = load_scene_file(
        &write(dir.path(), "full.toml", text),
        &LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let c = &scene.camera;
    assert_eq!(
        (c.position, c.target, c.up),
        (Vec3::new(1.0, 2.0, 3.0), Vec3::Y, Vec3::Y)
    );
    assert_eq!(
        c.projection,
        Projection::Orthographic {
            height: 5.0,
            near: 0.5,
            far: 20.0
        }
    );
    let s = &scene.settings;
    assert_eq!(
        (s.size, s.msaa, s.output),
        (UVec2::new(640, 480), 1, OutputEncoding::Linear)
    );
    assert_eq!(s.clear_color, Vec4::new(0.1, 0.2, 0.3, 0.5));
    assert_eq!(s.lighting_override, Some(LightingModel::Phong));
    assert_eq!(
        (s.tbn, s.gram_schmidt, s.debug),
        (TbnStrategy::Tangent, false, DebugView::ParallaxLayers)
    );

    let LightKind::Point {
        position,
        attenuation,
    } = scene.lights[0].kind
    else {
        panic!()
    };
    assert_eq!(position, Vec3::new(0.0, 4.0, 0.0));
    assert_eq!(
        attenuation,
        Attenuation {
            constant: 1.0,
            linear: 0.09,
            quadratic: 0.032
        }
    );
    assert_eq!(scene.lights[0].color, Vec3::new(2.0, 1.0, 0.5));
    let LightKind::Spot {
        direction,
        inner,
        outer,
        ..
    } = scene.lights[1].kind
    else {
        panic!()
    };
    assert_eq!(direction, Vec3::NEG_Y);
    assert!((inner - 10f32.to_radians()).abs() < 1e-6 && (outer - 15f32.to_radians()).abs() < 1e-6);
    let LightKind::Directional { direction } = scene.lights[2].kind else {
        panic!()
    };
    assert_eq!(
        (direction, scene.lights[2].color),
        (Vec3::NEG_Y, Vec3::splat(0.5))
    );

    let wall = &scene.objects[0];
    assert_eq!(wall.name, "wall");
    // quad corner (1, 0.5, 0) → scale (2, 0.5, 0) → +90° about X (y → z) (2, 0, 0.5) → +1 x.
    let corner = wall.transform.transform_point3(Vec3::new(1.0, 0.5, 0.0));
    assert!(
        corner.abs_diff_eq(Vec3::new(3.0, 0.0, 0.5), 1e-6),
        "{corner}"
    );
    let m = &wall.material;
    let albedo = m.albedo_map.as_ref().unwrap();
    assert_eq!(
        (albedo.color_space, albedo.v_origin),
        (ColorSpace::Srgb, VOrigin::Bottom)
    );
    let n = m.normal_map.as_ref().unwrap();
    assert_eq!(
        (n.convention, n.encoding, n.strength),
        (NormalConvention::DirectX, NormalEncoding::Xy, 0.8)
    );
    assert_eq!(n.texture.color_space, ColorSpace::Linear);
    let h = m.height_map.as_ref().unwrap();
    assert_eq!(
        (h.kind, h.channel, h.scale, h.bias),
        (HeightKind::Depth, Channel::A, 0.1, -0.5)
    );
    assert_eq!(h.texture.v_origin, VOrigin::Top);
    let p = &m.parallax;
    assert_eq!(
        (p.method, p.min_layers, p.max_layers, p.refine_steps),
        (ParallaxMethod::Relief, 4.0, 16.0, 3)
    );
    assert!(p.shadows && p.depth_offset && p.edge == EdgeMode::Clamp);
    assert_eq!(
        (m.lighting, m.shininess, m.specular_strength, m.ambient),
        (LightingModel::Phong, 64.0, 0.3, 0.1)
    );
    assert!(m.double_sided);
    // uv = T(0.5, 0) · R(90°) · S(2): (1, 0) → (2, 0) → (0, 2) → (0.5, 2).
    let uv = m.uv_transform.transform_point2(Vec2::X);
    assert!(uv.abs_diff_eq(Vec2::new(0.5, 2.0), 1e-6), "{uv}");
    assert_ne!(m.uv_transform, Mat3::IDENTITY);

    let torus = &scene.objects[1];
    assert_eq!(torus.name, "torus 1");
    assert_eq!(torus.material.albedo, Vec3::splat(0.5));
    assert_eq!(torus.mesh.vertex_count(), 9 * 7);
}

#[test]
fn unknown_keys_are_errors_naming_the_key_and_line() {
    let dir = tempdir();
    let cases = [
        (
            "[camera]\nposition = [0, 0, 1]\nfov = 45\n",
            "line 3, column 1: unknown field `fov`",
        ),
        (
            "[[objects]]\nprimitive = \"cube\"\nmaterial = { albedo = [1, 1, 1], shinyness = 3 }\n",
            "unknown field `shinyness`",
        ),
        (
            "[[lights]]\nkind = \"point\"\nposition = [0, 0, 0]\ncolour = [1, 1, 1]\n",
            "unknown field `colour`",
        ),
        (
            "[render]\nsize = [1, 1]\nvsync = true\n",
            "unknown field `vsync`",
        ),
        (
            "[materials.a]\nnormal_map = { file = \"n.png\", flip_green = true }\n",
            "unknown field `flip_green`",
        ),
        (
            "[[objects]]\nprimitive = \"cone\"\n",
            "unknown variant `cone`",
        ),
        ("title = \"x\"\n", "line 1, column 1: unknown field `title`"),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let m = scene_err(&write(dir.path(), &format!("u{i}.toml"), text));
        assert!(m.contains(want), "case {i}: {m}");
    }
}

#[test]
fn bad_values_are_errors_naming_the_element() {
    let dir = tempdir();
    let cases = [
        (
            "[[objects]]\nprimitive = \"cube\"\nradius = 2\n",
            "object 0: radius does not apply to a cube (it takes size)",
        ),
        (
            "[[objects]]\nname = \"x\"\nprimitive = \"sphere\"\nmaterial = \"nope\"\n",
            "object 0 (x): unknown material 'nope'",
        ),
        (
            "[[objects]]\nscale = 2\n",
            "object 0: needs a primitive or a model",
        ),
        (
            "[[objects]]\nprimitive = \"sphere\"\nsegments = 100000\n",
            "segments must be within 3..=2048",
        ),
        (
            "[[lights]]\nkind = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\ninner_deg = 30\nouter_deg = 20\n",
            "light 0: cone angles",
        ),
        (
            "[camera]\nposition = [0, 0, 0]\n",
            "camera: position and target coincide",
        ),
        (
            "[render]\nmsaa = 3\n",
            "MSAA sample count 3 is not supported",
        ),
        (
            "[materials.m]\nparallax = { method = \"steep\" }\n",
            "material m: a parallax method needs a height_map",
        ),
        (
            "[materials.m]\nalbedo_map = { procedural = { kind = \"marble\" } }\n",
            "material m: albedo_map: unknown procedural material \"marble\": expected one of bricks",
        ),
        (
            "[materials.m]\nnormal_map = { procedural = { kind = \"tiles\", size = 0 } }\n",
            "material m: normal_map: procedural size 0 must be within 1..=16384",
        ),
        (
            "[materials.m]\nnormal_map = { file = \"n.png\", procedural = { kind = \"tiles\" } }\n",
            "material m: normal_map: give file or procedural, not both",
        ),
        (
            "[materials.m]\nalbedo_map = \"../outside.png\"\n",
            "../outside.png is outside the asset folder",
        ),
        (
            "[materials.m]\nalbedo_map = \"missing.png\"\n",
            "missing texture missing.png",
        ),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let m = scene_err(&write(dir.path(), &format!("b{i}.toml"), text));
        assert!(m.contains(want), "case {i}: {m}");
    }
}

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
