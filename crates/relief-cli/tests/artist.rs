//! The artist's toolkit through the binary: a size-independent bake with its tilt printed,
//! output formats by extension, batches with a bad file among good ones, the doctor's
//! classification, `--strict` and `--json`, and `relief fix` round trips.

mod common;

use std::path::Path;

use common::{ok, relief, stderr, text};

/// Generates `kind` at `size` into `dir/mat-SIZE/`.
fn procedural(dir: &Path, kind: &str, size: u32) -> String {
    let out = format!("mat-{size}");
    ok(&relief(
        dir,
        &["procedural", kind, "--size", &size.to_string(), "-o", &out],
    ));
    format!("{out}/{kind}")
}

/// The mean tilt a bake's status line reports.
fn mean_tilt(line: &str) -> f32 {
    let after = line
        .split("tilt mean ")
        .nth(1)
        .unwrap_or_else(|| panic!("{line}"));
    after.split('°').next().unwrap().parse().unwrap()
}

#[test]
fn depth_is_size_independent_and_the_default_tilt_is_sensible() {
    let dir = tempfile::tempdir().unwrap();
    let mut tilts = Vec::new();
    for size in [64, 256] {
        let base = procedural(dir.path(), "cobblestones", size);
        let o = relief(
            dir.path(),
            &["bake", &format!("{base}_height.png"), "-o", "n.png"],
        );
        ok(&o);
        let line = text(&o.stdout);
        assert!(line.contains("depth 0.02"), "{line}");
        tilts.push(mean_tilt(&line));
    }
    // The same relief at four times the resolution keeps its look (the old per-texel strength
    // made the larger map four times flatter).
    assert!((tilts[0] - tilts[1]).abs() < 0.25 * tilts[1], "{tilts:?}");
    assert!((5.0..30.0).contains(&tilts[1]), "{tilts:?}");
    // --strength keeps its old meaning, per texel.
    let o = relief(
        dir.path(),
        &[
            "bake",
            "mat-256/cobblestones_height.png",
            "-o",
            "s.png",
            "--strength",
            "1",
        ],
    );
    ok(&o);
    assert!(mean_tilt(&text(&o.stdout)) < tilts[1] / 2.0);
}

#[test]
fn the_output_format_follows_the_extension() {
    let dir = tempfile::tempdir().unwrap();
    let base = procedural(dir.path(), "bricks", 32);
    let h = format!("{base}_height.png");
    for (name, format) in [
        ("n.tga", image::ImageFormat::Tga),
        ("n.exr", image::ImageFormat::OpenExr),
        ("n.png", image::ImageFormat::Png),
    ] {
        ok(&relief(dir.path(), &["bake", &h, "-o", name]));
        let bytes = std::fs::read(dir.path().join(name)).unwrap();
        let img = image::load_from_memory_with_format(&bytes, format).unwrap();
        assert_eq!((img.width(), img.height()), (32, 32), "{name}");
    }
    // TGA and PNG hold the same 8-bit normals.
    let a = image::open(dir.path().join("n.tga")).unwrap().to_rgb8();
    let b = image::open(dir.path().join("n.png")).unwrap().to_rgb8();
    assert_eq!(a, b);
    for (name, want) in [
        ("n.jpg", "JPEG is lossy and for colour maps only"),
        (
            "n.bmp",
            "unknown output format \".bmp\" (supported: .png, .tga, .exr, .jpg/.jpeg)",
        ),
    ] {
        let o = relief(dir.path(), &["bake", &h, "-o", name]);
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains(want), "{}", stderr(&o));
        assert!(!dir.path().join(name).exists());
    }
    let o = relief(
        dir.path(),
        &["procedural", "tiles", "--size", "8", "-o", "p.png"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("looks like a file name"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("p.png").exists());
    ok(&relief(
        dir.path(),
        &[
            "procedural",
            "tiles",
            "--size",
            "8",
            "-o",
            "pat/{kind}-{map}.png",
        ],
    ));
    assert!(dir.path().join("pat/tiles-normal.png").is_file());
}

#[test]
fn a_batch_writes_the_good_files_and_fails_for_the_bad_one() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("heights")).unwrap();
    for kind in ["bricks", "tiles"] {
        let base = procedural(d, kind, 16);
        std::fs::copy(
            d.join(format!("{base}_height.png")),
            d.join(format!("heights/{kind}.png")),
        )
        .unwrap();
    }
    std::fs::write(d.join("heights/broken.png"), "not a png").unwrap();
    let o = relief(d, &["bake", "heights", "-o", "normals/{stem}_n.png"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("failed: relief bake heights/broken.png"),
        "{err}"
    );
    let errors: Vec<_> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(
        errors,
        ["error: 1 of 3 files failed: heights/broken.png"],
        "{err}"
    );
    assert!(text(&o.stdout).contains("baked 2 of 3 files"));
    assert_eq!(
        common::files_in(&d.join("normals")),
        ["bricks_n.png", "tiles_n.png"]
    );
    // The doctor and the fixes take the same batch.
    let o = relief(d, &["doctor", "normals"]);
    ok(&o);
    assert!(text(&o.stdout).contains("examined 2 of 2 files"));
    let o = relief(d, &["fix", "flip-green", "normals", "-o", "dx/"]);
    ok(&o);
    assert_eq!(
        common::files_in(&d.join("dx")),
        ["bricks_n_fixed.png", "tiles_n_fixed.png"]
    );
}

#[test]
fn doctor_classifies_and_strict_fails_on_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = procedural(d, "bricks", 64);
    for (map, looks) in [
        ("albedo", "looks like a colour photo (albedo)"),
        ("height", "looks like a height map"),
        ("normal", "looks like a normal map"),
    ] {
        let o = relief(d, &["doctor", &format!("{base}_{map}.png")]);
        ok(&o);
        assert!(
            text(&o.stdout).contains(looks),
            "{map}: {}",
            text(&o.stdout)
        );
    }
    let normal = format!("{base}_normal.png");
    ok(&relief(d, &["doctor", "--strict", &normal]));
    let o = relief(d, &["doctor", "--strict", &format!("{base}_albedo.png")]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--strict: 1 of 1 maps have warnings"),
        "{}",
        stderr(&o)
    );
    let o = relief(
        d,
        &["doctor", "--json", &normal, &format!("{base}_albedo.png")],
    );
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let looks: Vec<_> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["looks"].as_str().unwrap())
        .collect();
    assert_eq!(looks, ["colour-photo", "normal-map"]);
    assert_eq!(v[1]["warnings"], 0);
}

#[test]
fn to_height_takes_the_convention_from_the_doctor() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = procedural(d, "cobblestones", 64);
    ok(&relief(
        d,
        &[
            "bake",
            &format!("{base}_height.png"),
            "-o",
            "dx.png",
            "--convention",
            "dx",
        ],
    ));
    let o = relief(d, &["bake", "--to-height", "dx.png", "-o", "h.png"]);
    ok(&o);
    assert!(
        text(&o.stdout).contains("read as DirectX"),
        "{}",
        text(&o.stdout)
    );
}

/// Pixels of an image file as 8-bit RGB.
fn rgb(p: &Path) -> image::RgbImage {
    image::open(p).unwrap().to_rgb8()
}

#[test]
fn fixes_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = procedural(d, "rivets", 64);
    let normal = format!("{base}_normal.png");
    ok(&relief(d, &["fix", "flip-green", &normal, "-o", "dx.png"]));
    ok(&relief(d, &["fix", "flip-green", "dx.png", "-o", "gl.png"]));
    assert_eq!(rgb(&d.join("gl.png")), rgb(&d.join(&normal)));
    assert_ne!(rgb(&d.join("dx.png")), rgb(&d.join(&normal)));
    // Baked normals are unit: renormalising changes none.
    let o = relief(d, &["fix", "renormalise", &normal, "-o", "re.png"]);
    ok(&o);
    assert!(
        text(&o.stdout).contains(": 0 of 4096 texels changed"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(rgb(&d.join("re.png")), rgb(&d.join(&normal)));
    // Two channels and back rebuild blue within a level or two.
    ok(&relief(d, &["fix", "two-channel", &normal, "-o", "rg.png"]));
    ok(&relief(
        d,
        &["fix", "three-channel", "rg.png", "-o", "rgb.png"],
    ));
    let (a, b) = (rgb(&d.join("rgb.png")), rgb(&d.join(&normal)));
    assert!(
        a.pixels()
            .zip(b.pixels())
            .all(|(p, q)| p[2].abs_diff(q[2]) <= 2)
    );
    assert!(rgb(&d.join("rg.png")).pixels().all(|p| p[2] == 0));
    // A half-range height map is stretched, and the scale to use is said.
    let half = image::GrayImage::from_fn(16, 16, |x, _| image::Luma([64 + x as u8 * 8]));
    half.save(d.join("half.png")).unwrap();
    let o = relief(d, &["fix", "stretch-height", "half.png", "-o", "full.png"]);
    ok(&o);
    assert!(
        text(&o.stdout).contains("multiply the height scale by 0.4706"),
        "{}",
        text(&o.stdout)
    );
    let full = image::open(d.join("full.png")).unwrap().to_luma8();
    assert_eq!(
        (full.get_pixel(0, 0)[0], full.get_pixel(15, 0)[0]),
        (0, 255)
    );
}

/// Mean absolute difference between columns `a` and `b`, over every channel.
fn column_step(img: &image::DynamicImage, a: u32, b: u32) -> f32 {
    let img = img.to_rgb32f();
    let mut s = 0.0;
    for y in 0..img.height() {
        for k in 0..3 {
            s += (img.get_pixel(a, y).0[k] - img.get_pixel(b, y).0[k]).abs();
        }
    }
    s / (3 * img.height()) as f32
}

#[test]
fn procedural_sizes_bits_conventions_and_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(&relief(
        d,
        &["procedural", "bricks", "--size", "300x200", "-o", "wide"],
    ));
    for map in ["albedo", "height", "normal"] {
        let img = image::open(d.join(format!("wide/bricks_{map}.png"))).unwrap();
        assert_eq!((img.width(), img.height()), (300, 200), "{map}");
        // Seamless across: the wrap-around step is no larger than the largest inside one.
        let inner = (0..299)
            .map(|c| column_step(&img, c, c + 1))
            .fold(0.0, f32::max);
        let seam = column_step(&img, 299, 0);
        assert!(seam <= inner * 1.05 + 1e-4, "{map}: {seam} vs {inner}");
        let rotated = img.rotate90();
        let inner = (0..199)
            .map(|c| column_step(&rotated, c, c + 1))
            .fold(0.0, f32::max);
        let seam = column_step(&rotated, 199, 0);
        assert!(seam <= inner * 1.05 + 1e-4, "{map} down: {seam} vs {inner}");
    }
    // 16-bit normals, and DirectX is OpenGL with green flipped.
    ok(&relief(
        d,
        &["procedural", "rivets", "--size", "64", "-o", "gl"],
    ));
    ok(&relief(
        d,
        &[
            "procedural",
            "rivets",
            "--size",
            "64",
            "--bits",
            "16",
            "-o",
            "b16",
        ],
    ));
    ok(&relief(
        d,
        &[
            "procedural",
            "rivets",
            "--size",
            "64",
            "--convention",
            "dx",
            "-o",
            "dx",
        ],
    ));
    let n16 = image::open(d.join("b16/rivets_normal.png")).unwrap();
    assert_eq!(n16.color(), image::ColorType::Rgb16);
    let gl = image::open(d.join("gl/rivets_normal.png"))
        .unwrap()
        .into_rgb8();
    let dx = image::open(d.join("dx/rivets_normal.png"))
        .unwrap()
        .into_rgb8();
    let n16 = n16.into_rgb16();
    for ((a, b), c) in gl.pixels().zip(dx.pixels()).zip(n16.pixels()) {
        assert_eq!((a.0[0], a.0[2]), (b.0[0], b.0[2]));
        assert!(
            (a.0[1] as i32 + b.0[1] as i32 - 255).abs() <= 1,
            "{a:?} {b:?}"
        );
        assert!(
            (c.0[1] as f32 / 257.0 - a.0[1] as f32).abs() <= 0.51,
            "{a:?} {c:?}"
        );
    }
    // The defaults spelled out give the same bytes; other values another pattern.
    let defaults = [
        "--count",
        "10",
        "--per-row",
        "4",
        "--joint",
        "0.0055",
        "--bevel",
        "0.010",
        "--roughness",
        "1",
    ];
    let mut args = vec!["procedural", "bricks", "--size", "64", "-o", "spelled"];
    args.extend(defaults);
    ok(&relief(d, &args));
    ok(&relief(
        d,
        &["procedural", "bricks", "--size", "64", "-o", "plain"],
    ));
    ok(&relief(
        d,
        &[
            "procedural",
            "bricks",
            "--size",
            "64",
            "--count",
            "5",
            "--roughness",
            "0",
            "-o",
            "other",
        ],
    ));
    let read = |p: &str| std::fs::read(d.join(p)).unwrap();
    for map in ["albedo", "height", "normal"] {
        let f = format!("bricks_{map}.png");
        assert_eq!(
            read(&format!("spelled/{f}")),
            read(&format!("plain/{f}")),
            "{map}"
        );
        assert_ne!(
            read(&format!("other/{f}")),
            read(&format!("plain/{f}")),
            "{map}"
        );
    }
    // A parameter the pattern has no use for is named.
    let o = relief(d, &["procedural", "tiles", "--rivets", "3", "-o", "x"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--rivets does not apply to tiles, whose parameters are --count, --joint, --bevel, --roughness"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("x").exists());
}
