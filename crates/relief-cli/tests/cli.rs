//! The `relief` binary as a user runs it: outputs, messages and exit codes.

mod common;

use common::{files_in, relief, stderr};

use std::process::Command;

#[test]
fn no_arguments_renders_the_default_scene_and_says_where() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(dir.path(), &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.starts_with("wrote relief.png (1024x768, "), "{out}");
    let img = image::open(dir.path().join("relief.png")).unwrap();
    assert_eq!((img.width(), img.height()), (1024, 768));
    assert_eq!(files_in(dir.path()), ["relief.png"]);
}

#[test]
fn render_size_and_output_are_honoured() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &[
            "render",
            "--preset",
            "phong-cutoff",
            "--size",
            "64x48",
            "--msaa",
            "1",
            "-o",
            "p.png",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(dir.path().join("p.png")).unwrap();
    assert_eq!((img.width(), img.height()), (64, 48));
}

#[test]
fn unknown_preset_is_one_clear_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(dir.path(), &["render", "--preset", "nope"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.starts_with(
            "error: cannot load preset 'nope': unknown preset 'nope'; known presets: default,"
        ),
        "{e}"
    );
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn malformed_size_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(dir.path(), &["render", "--size", "800by600"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("invalid size '800by600': expected WIDTHxHEIGHT"),
        "{}",
        stderr(&o)
    );
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn unwritable_output_is_an_error_and_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &["render", "--size", "32x32", "-o", "missing/dir/out.png"],
    );
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.starts_with("error: cannot write missing/dir/out.png: "),
        "{e}"
    );
    assert!(files_in(dir.path()).is_empty());

    let o = relief(dir.path(), &["render", "--size", "32x32", "-o", "."]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("it is a directory"), "{}", stderr(&o));
}

#[test]
fn output_equal_to_an_input_is_refused() {
    let wood = relief_core::assets::learnopengl_dir().join("wood.png");
    assert!(
        wood.is_file(),
        "LearnOpenGL textures missing at {} (set RELIEF_SHARED)",
        wood.display()
    );
    let before = std::fs::metadata(&wood).unwrap().modified().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &[
            "render",
            "--preset",
            "learnopengl-blinn",
            "-o",
            wood.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("is also an input; refusing to overwrite it"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::metadata(&wood).unwrap().modified().unwrap(),
        before
    );
}

#[test]
fn no_adapter_names_the_package_to_install() {
    let dir = tempfile::tempdir().unwrap();
    // No DirectX 12 on Linux: the same path as a machine without any driver.
    let o = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(["render", "--size", "8x8"])
        .env("WGPU_BACKEND", "dx12")
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    let last = e.trim_end().lines().last().unwrap_or_default();
    assert!(last.starts_with("error: no graphics adapter found"), "{e}");
    assert!(last.contains("apt-get install mesa-vulkan-drivers"), "{e}");
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn compare_lighting_writes_one_labelled_figure() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &["compare", "--lighting", "--size", "160x120", "-o", "c.png"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(dir.path().join("c.png")).unwrap().into_rgba8();
    assert_eq!(img.width(), 160 * 2 + 4);
    // Phong's panel has a hard-edged dark region beyond the cut-off that Blinn-Phong lacks:
    // compare the same pixel, just below the horizon, in both panels.
    let header = img.height() - 120;
    let (x, y) = (80, header + 50);
    let phong = img.get_pixel(x, y)[0];
    let blinn = img.get_pixel(x + 164, y)[0];
    assert!(
        blinn > phong + 20,
        "Phong {phong} vs Blinn-Phong {blinn} beyond the cut-off"
    );
}

#[test]
fn bench_prints_min_median_max() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &[
            "bench",
            "--preset",
            "phong-cutoff",
            "--size",
            "64x64",
            "--frames",
            "5",
            "--warmup",
            "1",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.starts_with("phong-cutoff 64x64 on "), "{out}");
    assert!(
        out.contains("min ") && out.contains("/ median ") && out.contains("/ max "),
        "{out}"
    );
}

/// `--quality` scores a parallax scene against its 256-layer relief render: occlusion is close
/// to it, plain offset mapping (`--parallax offset`) measurably further; scenes without
/// parallax have no score.
#[test]
fn bench_quality_scores_parallax_methods_against_the_relief_reference() {
    let dir = tempfile::tempdir().unwrap();
    let flip = |args: &[&str]| -> Option<f64> {
        let mut all = vec![
            "bench",
            "--size",
            "96x72",
            "--frames",
            "2",
            "--warmup",
            "0",
            "--quality",
        ];
        all.extend_from_slice(args);
        let o = relief(dir.path(), &all);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        let value = out
            .split("FLIP vs 256-layer relief ")
            .nth(1)
            .unwrap_or_else(|| panic!("no FLIP figure: {out}"))
            .trim_end_matches(|c: char| c == ')' || c.is_whitespace());
        value.parse().ok()
    };
    let occlusion = flip(&["--preset", "parallax-wall"]).expect("a score");
    let offset = flip(&["--preset", "parallax-wall", "--parallax", "offset"]).expect("a score");
    assert!(occlusion < 0.02, "occlusion FLIP {occlusion}");
    assert!(
        offset > 2.0 * occlusion,
        "offset {offset} vs occlusion {occlusion}"
    );
    assert_eq!(flip(&["--preset", "phong-cutoff"]), None);
}

#[test]
fn self_shadows_takes_on_or_off() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(dir.path(), &["render", "--self-shadows", "yes"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("invalid value 'yes': use on or off"),
        "{}",
        stderr(&o)
    );
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn compare_parallax_writes_the_three_panel_course_figure() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &["compare", "--parallax", "--size", "96x72", "-o", "p.png"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(dir.path().join("p.png")).unwrap().into_rgba8();
    assert_eq!(img.width(), 96 * 3 + 2 * 4);
    // Each panel differs from the next: the normal map and then the displacement change pixels.
    let panel =
        |i: u32| image::imageops::crop_imm(&img, i * 100, img.height() - 72, 96, 72).to_image();
    assert_ne!(panel(0), panel(1));
    assert_ne!(panel(1), panel(2));
}

#[test]
fn compare_needs_a_figure_and_takes_only_one() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(dir.path(), &["compare"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o)
            .contains("choose a comparison: --lighting, --parallax, --parallax-all or --shadows"),
        "{}",
        stderr(&o)
    );
    let o = relief(dir.path(), &["compare", "--lighting", "--parallax"]);
    assert!(!o.status.success());
    assert!(files_in(dir.path()).is_empty());
}
