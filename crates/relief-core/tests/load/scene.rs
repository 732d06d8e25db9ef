use std::path::{Path, PathBuf};

use glam::{Mat3, UVec2, Vec2, Vec3, Vec4};
use relief_core::camera::Projection;
use relief_core::light::{Attenuation, LightKind};
use relief_core::load::{LoadOptions, load_scene_file};
use relief_core::material::{
    Channel, EdgeMode, HeightKind, LightingModel, NormalConvention, NormalEncoding, ParallaxMethod,
};
use relief_core::scene::{DebugView, OutputEncoding, TbnStrategy};
use relief_core::texture::{ColorSpace, VOrigin};

use crate::builders::png;
use crate::tempdir;

pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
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
    assert_eq!(
        names,
        ["floor", "ball", "box", "ring", "wall", "card", "glass"]
    );
    assert_eq!(scene.lights.len(), 3);
    assert_eq!(scene.settings.size, UVec2::new(1280, 720));
    assert_eq!(scene.camera.position, Vec3::new(0.0, 2.6, 6.5));
    assert_eq!(scene.objects[2].material.lighting, LightingModel::Phong);
    let wall = &scene.objects[4].material;
    assert!(wall.normal_map.is_some() && wall.height_map.is_some());
    assert_eq!(wall.parallax.method, ParallaxMethod::Occlusion);
    assert!(scene.objects[5].material.double_sided);
    let glass = &scene.objects[6].material;
    assert_eq!((glass.alpha, glass.alpha_blend), (0.35, true));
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
unlit = true
alpha = 0.75
alpha_cutoff = 0.25
alpha_blend = true
wrap = "clamp"
magnification = "nearest"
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
    assert!(m.double_sided && m.unlit);
    assert_eq!(
        (m.alpha, m.alpha_cutoff, m.alpha_blend),
        (0.75, Some(0.25), true)
    );
    assert_eq!(m.wrap, [relief_core::texture::Wrap::Clamp; 2]);
    assert_eq!(
        m.magnification,
        relief_core::texture::Magnification::Nearest
    );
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
            "[camera]\nposition = [0, 0, 5]\nup = [0, 0, 0]\n",
            "camera: up must not be the zero vector",
        ),
        (
            "[camera]\nposition = [0, 0, 5]\nup = [0, 0, 2]\n",
            "camera: up is parallel to the view direction",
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
        (
            "[materials.m]\nalpha = 1.5\nalpha_blend = true\n",
            "material m: alpha must be within 0..=1, not 1.5",
        ),
        (
            "[materials.m]\nalpha = nan\n",
            "material m: alpha must be within 0..=1, not NaN",
        ),
        (
            "[materials.m]\nalpha_blend = \"yes\"\n",
            "line 2, column 15: invalid type: string \"yes\", expected a boolean",
        ),
        (
            "[materials.m]\nspecular = inf\n",
            "material m: specular must be a finite number, at least 0, not inf",
        ),
        (
            "[render]\noutput = 1\n",
            "expected an output encoding: one of srgb, linear",
        ),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let m = scene_err(&write(dir.path(), &format!("b{i}.toml"), text));
        assert!(m.contains(want), "case {i}: {m}");
    }
}
