//! `relief preview`: a texture set on a sphere, a cube and a plane; and scene materials put on
//! models, through the binary.

mod common;

use std::path::Path;
use std::process::Command;

use common::{files_in, ok, relief, stderr};

/// A 64² procedural brick set in `dir/maps`.
fn maps(dir: &Path) {
    ok(&relief(
        dir,
        &["procedural", "bricks", "--size", "64", "-o", "maps"],
    ));
}

fn image(dir: &Path, name: &str) -> image::RgbaImage {
    image::open(dir.join(name)).unwrap().into_rgba8()
}

fn differing_pixels(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > 8))
        .count()
}

fn preview(dir: &Path, extra: &[&str], out: &str) -> std::process::Output {
    let mut args = vec![
        "preview",
        "--albedo",
        "maps/bricks_albedo.png",
        "--normal",
        "maps/bricks_normal.png",
        "--size",
        "160x120",
        "-o",
        out,
    ];
    args.extend_from_slice(extra);
    relief(dir, &args)
}

#[test]
fn preview_renders_the_maps_and_a_height_map_turns_parallax_on() {
    let dir = tempfile::tempdir().unwrap();
    maps(dir.path());
    let flat = preview(dir.path(), &[], "flat.png");
    ok(&flat);
    assert!(common::text(&flat.stdout).starts_with("wrote flat.png (160x120"));
    let deep = preview(
        dir.path(),
        &["--height", "maps/bricks_height.png"],
        "deep.png",
    );
    ok(&deep);
    let off = preview(
        dir.path(),
        &["--height", "maps/bricks_height.png", "--parallax", "none"],
        "off.png",
    );
    ok(&off);
    let (flat, deep, off) = (
        image(dir.path(), "flat.png"),
        image(dir.path(), "deep.png"),
        image(dir.path(), "off.png"),
    );
    assert_eq!(flat.dimensions(), (160, 120));
    // The three objects fill much of the frame; the background is near black.
    let lit = flat
        .pixels()
        .filter(|p| p[0] as u32 + p[1] as u32 + p[2] as u32 > 90)
        .count();
    assert!(lit > 160 * 120 / 3, "only {lit} lit pixels");
    let moved = differing_pixels(&flat, &deep);
    assert!(moved > 500, "parallax moved only {moved} pixels");
    assert_eq!(
        differing_pixels(&flat, &off),
        0,
        "--parallax none must give the flat image"
    );
}

/// Parallax moves only where the other maps are read: a height map previewed alone is lit
/// through normals baked from it, so its relief shows where a flat normal map shows none.
#[test]
fn a_height_map_alone_shows_its_relief() {
    let dir = tempfile::tempdir().unwrap();
    maps(dir.path());
    image::RgbImage::from_pixel(64, 64, image::Rgb([128, 128, 255]))
        .save(dir.path().join("flat_normal.png"))
        .unwrap();
    let render = |extra: &[&str], out: &str| {
        let mut args = vec!["preview", "--height", "maps/bricks_height.png"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--size", "160x120", "-o", out]);
        let run = Command::new(env!("CARGO_BIN_EXE_relief"))
            .args(&args)
            .env("RUST_LOG", "info")
            .current_dir(dir.path())
            .output()
            .unwrap();
        ok(&run);
        (image(dir.path(), out), stderr(&run))
    };
    let (alone, log) = render(&[], "alone.png");
    assert!(log.contains("normals baked from the height map"), "{log}");
    let (flat, log) = render(&["--normal", "flat_normal.png"], "flat.png");
    assert!(!log.contains("normals baked"), "{log}");
    let shown = differing_pixels(&alone, &flat);
    assert!(shown > 1000, "the relief changed only {shown} pixels");
}

#[test]
fn the_log_says_which_parallax_method_a_height_map_got() {
    let dir = tempfile::tempdir().unwrap();
    maps(dir.path());
    let out = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args([
            "preview",
            "--normal",
            "maps/bricks_normal.png",
            "--height",
            "maps/bricks_height.png",
            "--size",
            "32x32",
        ])
        .env("RUST_LOG", "info")
        .current_dir(dir.path())
        .output()
        .unwrap();
    ok(&out);
    let log = stderr(&out);
    assert!(
        log.contains("parallax occlusion is on") && log.contains("--parallax none"),
        "{log}"
    );
    assert!(dir.path().join("relief-preview.png").is_file());
}

#[test]
fn preview_without_maps_or_with_a_bad_one_is_one_error_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("broken.png"), b"not a png").unwrap();
    for (args, want) in [
        (
            vec!["preview"],
            "error: nothing to preview: give --albedo, --normal and/or --height",
        ),
        (vec!["preview", "--normal", "missing.png"], "missing.png"),
        (vec!["preview", "--albedo", "broken.png"], "broken.png"),
    ] {
        let o = relief(dir.path(), &args);
        let e = stderr(&o);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
        assert!(
            e.starts_with("error: ") && e.contains(want),
            "{args:?}: {e}"
        );
    }
    assert_eq!(files_in(dir.path()), ["broken.png"], "nothing written");
}

/// A red quad from an OBJ, rendered with a scene material in place of its own: blue.
#[test]
fn a_scene_material_on_a_model_changes_its_pixels_and_unknown_names_list_the_models() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("q.mtl"), "newmtl paint\nKd 1 0 0\n").unwrap();
    std::fs::write(
        dir.path().join("q.obj"),
        "mtllib q.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\n\
         usemtl paint\nf 1//1 2//1 3//1 4//1\n",
    )
    .unwrap();
    let scene = |material: &str| {
        format!(
            "[camera]\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\n\
             [render]\nsize = [32, 32]\n\
             [[lights]]\nkind = \"directional\"\ndirection = [0, 0, -1]\n\
             [materials.blue]\nalbedo = [0.0, 0.0, 0.8]\nspecular = 0\n\
             [[objects]]\nmodel = \"q.obj\"\n{material}\n"
        )
    };
    std::fs::write(dir.path().join("own.toml"), scene("")).unwrap();
    std::fs::write(dir.path().join("blue.toml"), scene("material = \"blue\"")).unwrap();
    std::fs::write(
        dir.path().join("bad.toml"),
        scene("material = { lacquer = \"blue\" }"),
    )
    .unwrap();
    ok(&relief(
        dir.path(),
        &["render", "own.toml", "-o", "own.png"],
    ));
    ok(&relief(
        dir.path(),
        &["render", "blue.toml", "-o", "blue.png"],
    ));
    let centre = |name: &str| *image(dir.path(), name).get_pixel(16, 16);
    let (own, blue) = (centre("own.png"), centre("blue.png"));
    // The model's own material has a white highlight on top of its red.
    assert!(
        own[0] as i32 > own[2] as i32 + 50,
        "own material red: {own:?}"
    );
    assert!(
        blue[2] as i32 > blue[0] as i32 + 50,
        "scene material blue: {blue:?}"
    );
    let o = relief(dir.path(), &["render", "bad.toml", "-o", "bad.png"]);
    let e = stderr(&o);
    assert!(!o.status.success());
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.starts_with("error: ")
            && e.contains("q.obj has no material 'lacquer' (its materials: paint)"),
        "{e}"
    );
    assert!(!dir.path().join("bad.png").exists());
}
