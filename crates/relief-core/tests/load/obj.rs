use std::path::{Path, PathBuf};

use glam::{Mat3, Vec2, Vec3};
use relief_core::material::{Channel, HeightKind};
use relief_core::texture::ColorSpace;

use crate::builders::png;
use crate::{load, load_err, tempdir};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    if let Some(p) = path.parent() {
        std::fs::create_dir_all(p).unwrap();
    }
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn quads_ngons_negative_indices_and_crlf() {
    let dir = tempdir();
    let obj = "# a quad, a pentagon and a triangle by relative indices\r\n\
        v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\n\
        vt 0 0\r\nvt 1 0\r\nvt 1 1\r\nvt 0 1\r\nvn 0 0 1\r\n\
        o quad\r\nf 1/1/1 2/2/1 3/3/1 4/4/1\r\n\
        o penta\r\nv 2 0 0\r\nv 3 0 0\r\nv 3.5 1 0\r\nv 2.5 2 0\r\nv 1.5 1 0\r\n\
        f 5/1/1 6/2/1 7/3/1 8/4/1 9/1/1\r\n\
        o tri\r\nf -3/-3/-1 -2/-2/-1 -1/-1/-1\r\n";
    let scene = load(&write(dir.path(), "shapes.obj", obj));
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["quad", "penta", "tri"]);
    let (quad, penta, tri) = (
        &scene.objects[0].mesh,
        &scene.objects[1].mesh,
        &scene.objects[2].mesh,
    );
    assert_eq!((quad.triangle_count(), quad.vertex_count()), (2, 4));
    assert_eq!((penta.triangle_count(), penta.vertex_count()), (3, 5));
    assert_eq!(quad.uvs[2], Vec2::new(1.0, 1.0), "OBJ UVs are already v-up");
    assert!(quad.normals.iter().all(|n| *n == Vec3::Z));
    // The relative triangle is the pentagon's last three vertices.
    let pts: Vec<Vec3> = tri
        .indices
        .iter()
        .map(|&i| tri.positions[i as usize])
        .collect();
    assert_eq!(
        pts,
        [
            Vec3::new(3.5, 1.0, 0.0),
            Vec3::new(2.5, 2.0, 0.0),
            Vec3::new(1.5, 1.0, 0.0)
        ]
    );
    for o in &scene.objects {
        o.mesh.validate().unwrap();
        for [a, b, c] in o.mesh.triangles() {
            let m = &o.mesh;
            let f = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
            assert!(f.z > 0.0, "{}: winding kept counter-clockwise", o.name);
        }
    }
}

#[test]
fn missing_normals_are_generated_with_hard_edges() {
    let dir = tempdir();
    let mut obj = String::new();
    for p in [
        [-1, -1, -1],
        [1, -1, -1],
        [1, 1, -1],
        [-1, 1, -1],
        [-1, -1, 1],
        [1, -1, 1],
        [1, 1, 1],
        [-1, 1, 1],
    ] {
        obj += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    obj += "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n";
    let scene = load(&write(dir.path(), "cube.obj", &obj));
    let m = &scene.objects[0].mesh;
    assert_eq!(m.vertex_count(), 24, "8 corners split into 3 faces each");
    for [a, b, c] in m.triangles() {
        let f = (m.positions[b] - m.positions[a])
            .cross(m.positions[c] - m.positions[a])
            .normalize();
        for v in [a, b, c] {
            assert!(
                m.normals[v].abs_diff_eq(f, 1e-6),
                "flat normal {} on face {f}",
                m.normals[v]
            );
        }
        assert!(f.dot(m.positions[a]) > 0.0, "outward");
    }
}

/// 4×4 grey (a height map) and 4×4 bluish (a normal map) images.
fn textures(dir: &Path) {
    std::fs::create_dir_all(dir.join("textures")).unwrap();
    std::fs::write(
        dir.join("textures/albedo.png"),
        png(1, 1, &[255, 0, 0, 255]),
    )
    .unwrap();
    std::fs::write(dir.join("textures/height.png"), png(4, 4, &[120; 64])).unwrap();
    std::fs::write(
        dir.join("textures/normal.png"),
        png(4, 4, &[128, 128, 255, 255].repeat(16)),
    )
    .unwrap();
    std::fs::write(dir.join("textures/alpha.png"), png(1, 1, &[0; 4])).unwrap();
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";

#[test]
fn mtl_colours_and_every_map() {
    let dir = tempdir();
    textures(dir.path());
    // The library sits in a subfolder; its texture paths are relative to it.
    write(
        dir.path(),
        "materials/lib.mtl",
        "newmtl brick\nKd 0.6 0.3 0.2\nKs 0.3 0.6 0.9\nNs 2000\nd 0.5\n\
         map_Kd -s 2 3 ..\\textures\\albedo.png\nnorm -bm 0.7 ../textures/normal.png\n\
         disp -imfchan m ../textures/height.png\nmap_d ../textures/alpha.png\n\
         newmtl bumpy\nKd 0.5\nillum 1\nbump -bm 2 ../textures/height.png\n\
         newmtl blender\nmap_Bump -bm 0.5 ../textures/normal.png\n",
    );
    let obj = format!(
        "mtllib materials/lib.mtl\n{QUAD}o a\nusemtl brick\nf 1/1 2/2 3/3 4/4\n\
         o b\nusemtl bumpy\nf 1/1 2/2 3/3 4/4\no c\nusemtl blender\nf 1/1 2/2 3/3\n\
         o d\nusemtl nothing\nf 1/1 2/2 3/3\n"
    );
    let scene = load(&write(dir.path(), "m.obj", &obj));
    let mat = |i: usize| &scene.objects[i].material;

    let brick = mat(0);
    assert_eq!(brick.albedo, Vec3::new(0.6, 0.3, 0.2), "Kd is linear");
    assert!((brick.specular_strength - 0.6).abs() < 1e-6);
    assert_eq!(brick.shininess, 1024.0, "Ns clamped");
    assert_eq!(
        (brick.alpha, brick.alpha_blend),
        (0.5, true),
        "d 0.5 sees through"
    );
    let albedo = brick.albedo_map.as_ref().expect("map_Kd");
    assert_eq!(albedo.color_space, ColorSpace::Srgb);
    assert!(albedo.name.contains("albedo.png"), "{}", albedo.name);
    // map_d's clear image (alpha 0 everywhere) is the albedo's alpha; with d 0.5 it blends.
    assert_eq!(albedo.texel(0, 0), [255, 0, 0, 0]);
    assert_eq!(brick.alpha_cutoff, None);
    let normal = brick.normal_map.as_ref().expect("norm");
    assert_eq!(normal.strength, 0.7);
    assert_eq!(normal.texture.color_space, ColorSpace::Linear);
    let height = brick.height_map.as_ref().expect("disp");
    assert_eq!(
        (height.kind, height.channel, height.scale),
        (HeightKind::Height, Channel::A, 0.05)
    );
    // -s 2 3 on map_Kd; the normal map has none and takes precedence: identity.
    assert_eq!(brick.uv_transform, Mat3::IDENTITY);

    let bumpy = mat(1);
    assert_eq!(bumpy.albedo, Vec3::splat(0.5));
    assert!(!bumpy.alpha_blend, "no d: opaque");
    assert_eq!(bumpy.specular_strength, 0.0, "illum 1 has no highlight");
    let h = bumpy.height_map.as_ref().expect("bump as a height map");
    assert!((h.scale - 0.1).abs() < 1e-6, "-bm 2 · 0.05");
    assert!(bumpy.normal_map.is_none());

    let blender = mat(2);
    let n = blender
        .normal_map
        .as_ref()
        .expect("a bluish map_Bump is a normal map");
    assert_eq!(n.strength, 0.5);
    assert!(blender.height_map.is_none());

    assert_eq!(*mat(3), relief_core::Material::default());
    let all = scene.warnings.join("\n");
    assert!(!all.contains("transparency"), "{all}");
    assert!(!all.contains("map_d"), "{all}");
    assert!(
        all.contains("map_Bump ../textures/normal.png: looks like a tangent-space normal map"),
        "{all}"
    );
    assert!(
        all.contains("line 20: usemtl nothing: no such material"),
        "{all}"
    );
    assert!(
        all.contains("albedo and normal maps have different -o/-s"),
        "{all}"
    );
}

#[test]
fn map_options_set_the_uv_transform() {
    let dir = tempdir();
    textures(dir.path());
    write(
        dir.path(),
        "t.mtl",
        "newmtl t\nmap_Kd -o 0.5 0.25 -s 2 4 textures/albedo.png\n",
    );
    let obj = format!("mtllib t.mtl\n{QUAD}usemtl t\nf 1/1 2/2 3/3 4/4\n");
    let m = &load(&write(dir.path(), "t.obj", &obj)).objects[0].material;
    let p = m.uv_transform.transform_point2(Vec2::new(1.0, 1.0));
    assert_eq!(p, Vec2::new(2.5, 4.25));
}

#[test]
fn missing_uvs_with_a_normal_map_warn_and_drop_the_maps() {
    let dir = tempdir();
    textures(dir.path());
    write(dir.path(), "n.mtl", "newmtl n\nnorm textures/normal.png\n");
    let obj = "mtllib n.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl n\nf 1 2 3\n";
    let scene = load(&write(dir.path(), "n.obj", obj));
    let o = &scene.objects[0];
    assert!(o.mesh.uvs.iter().all(|uv| *uv == Vec2::ZERO));
    assert!(o.material.normal_map.is_none());
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.contains("object 0 (unnamed_object) has no texture coordinates")),
        "{:?}",
        scene.warnings
    );
}

#[test]
fn missing_library_is_a_warning_but_a_missing_texture_an_error() {
    let dir = tempdir();
    let obj = format!("mtllib none.mtl\n{QUAD}f 1 2 3\n");
    let scene = load(&write(dir.path(), "a.obj", &obj));
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.contains("material library none.mtl not found"))
    );

    // Two libraries on one line; the unused material's missing texture does not matter.
    write(dir.path(), "two1.mtl", "newmtl one\nKd 1 0 0\n");
    write(
        dir.path(),
        "two2.mtl",
        "newmtl two\nKd 0 1 0\nnewmtl unused\nmap_Kd gone.png\n",
    );
    let obj = format!("mtllib two1.mtl two2.mtl\n{QUAD}usemtl two\nf 1 2 3\nusemtl one\nf 1 3 4\n");
    let scene = load(&write(dir.path(), "two.obj", &obj));
    assert_eq!(scene.objects[0].material.albedo, Vec3::Y);
    assert_eq!(scene.objects[1].material.albedo, Vec3::X);

    write(dir.path(), "b.mtl", "newmtl b\nmap_Kd gone.png\n");
    let obj = format!("mtllib b.mtl\n{QUAD}usemtl b\nf 1/1 2/2 3/3\n");
    let e = crate::chain(&load_err(&write(dir.path(), "b.obj", &obj)));
    assert!(e.contains("b.mtl: missing texture gone.png"), "{e}");

    write(dir.path(), "c.mtl", "newmtl c\nmap_Kd ../../etc/passwd\n");
    let obj = format!("mtllib c.mtl\n{QUAD}usemtl c\nf 1/1 2/2 3/3\n");
    let e = crate::chain(&load_err(&write(dir.path(), "c.obj", &obj)));
    assert!(
        e.contains("../../etc/passwd is outside the asset folder"),
        "{e}"
    );
}

#[test]
fn bad_obj_files_name_the_line() {
    let dir = tempdir();
    let cases = [
        (
            "v 0 0 0\nv 1 0 0\nf 1 2 3\n",
            "line 3: position index 3 is out of range (2 defined)",
        ),
        (
            "v 0 0 0\nf 1 -5 1\n",
            "line 2: position index -5 is out of range (1 defined so far)",
        ),
        (
            "v 0 0 0\nf 1/x 1 1\n",
            "line 2: face vertex '1/x': 'x' is not an index",
        ),
        ("v 0 0 0\nv 0 0\nf 1 1 1\n", "line 2: invalid OBJ"),
        (
            "v 0 nan 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "object 0 (unnamed_object): position of vertex 0 is not finite",
        ),
        ("# nothing\n", "no faces"),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let path = write(dir.path(), &format!("bad{i}.obj"), text);
        let e = crate::chain(&load_err(&path));
        assert!(
            e.starts_with(&path.display().to_string()) && e.contains(want),
            "case {i}: {e}"
        );
    }
    write(dir.path(), "bad.mtl", "newmtl x\nNs many\n");
    let path = write(
        dir.path(),
        "badmtl.obj",
        &format!("mtllib bad.mtl\n{QUAD}f 1 2 3\n"),
    );
    let e = crate::chain(&load_err(&path));
    assert!(
        e.contains("bad.mtl: line 2: Ns: 'many' is not a number"),
        "{e}"
    );
}

#[test]
fn short_colours_in_mtl_do_not_panic() {
    let dir = tempdir();
    write(dir.path(), "g.mtl", "newmtl grey\nKd 0.25\nKs 0.5\n");
    let obj = format!("mtllib g.mtl\n{QUAD}usemtl grey\nf 1 2 3\n");
    let m = &load(&write(dir.path(), "g.obj", &obj)).objects[0].material;
    assert_eq!(m.albedo, Vec3::splat(0.25));
    assert_eq!(m.specular_strength, 0.5);
}

#[test]
fn an_opacity_map_cuts_the_albedo_out() {
    let dir = tempdir();
    textures(dir.path());
    // A 2×1 grey mask, clear on the left, opaque on the right; no map_Kd on the second.
    std::fs::write(
        dir.path().join("textures/mask.png"),
        png(2, 1, &[0, 0, 0, 255, 255, 255, 255, 255]),
    )
    .unwrap();
    write(
        dir.path(),
        "m.mtl",
        "newmtl leaf\nmap_Kd textures/albedo.png\nmap_d textures/mask.png\n\
         newmtl bare\nKd 0.5\nmap_d -imfchan r textures/mask.png\n",
    );
    let obj = format!(
        "mtllib m.mtl\n{QUAD}o a\nusemtl leaf\nf 1/1 2/2 3/3 4/4\no b\nusemtl bare\nf 1/1 2/2 3/3\n"
    );
    let scene = load(&write(dir.path(), "m.obj", &obj));
    let leaf = &scene.objects[0].material;
    assert_eq!(
        leaf.alpha_cutoff,
        Some(0.5),
        "a mask without d is a cut-out"
    );
    assert!(!leaf.alpha_blend);
    // The 1×1 albedo's one texel centre samples the mask halfway: half opaque.
    let a = leaf.albedo_map.as_ref().unwrap();
    assert_eq!((a.width, a.height), (1, 1));
    assert_eq!(a.texel(0, 0), [255, 0, 0, 128]);
    let bare = &scene.objects[1].material;
    let b = bare
        .albedo_map
        .as_ref()
        .expect("a white map carries the mask");
    assert_eq!((b.width, b.height), (2, 1));
    assert_eq!(
        [b.texel(0, 0), b.texel(1, 0)],
        [[255, 255, 255, 0], [255; 4]]
    );
    assert_eq!(bare.albedo, glam::Vec3::splat(0.5), "Kd still tints it");
    assert!(
        scene.warnings.iter().all(|w| !w.contains("map_d")),
        "{:?}",
        scene.warnings
    );
}
