//! What scripts and CI rely on: `relief diff` and its exit codes, the exit codes in `--help`,
//! `--quiet`, `--json`, and the scene's own size for `bench`.

mod common;

use common::{files_in, ok, relief, stderr, text};

use std::path::Path;

use image::{Rgba, RgbaImage};
use serde_json::Value;

/// A 64×48 gradient, and the same with a bright 8×8 square at (16, 16) and one pixel 14/255
/// off at (60, 40).
fn write_pair(dir: &Path) {
    let a = RgbaImage::from_fn(64, 48, |x, y| Rgba([x as u8 * 3, y as u8 * 4, 90, 255]));
    let mut b = a.clone();
    for y in 16..24 {
        for x in 16..24 {
            b.put_pixel(x, y, Rgba([250, 250, 250, 255]));
        }
    }
    let p = *a.get_pixel(60, 40);
    b.put_pixel(60, 40, Rgba([p[0], p[1], p[2] + 14, 255]));
    a.save(dir.join("a.png")).unwrap();
    b.save(dir.join("b.png")).unwrap();
}

fn json(o: &std::process::Output) -> Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", text(&o.stdout)))
}

#[test]
fn diff_of_identical_images_is_zero_and_succeeds() {
    let dir = tempfile::tempdir().unwrap();
    write_pair(dir.path());
    let o = relief(
        dir.path(),
        &[
            "diff",
            "a.png",
            "a.png",
            "--max-flip",
            "0",
            "--max-channel",
            "0",
        ],
    );
    ok(&o);
    let out = text(&o.stdout);
    assert_eq!(
        out.trim_end(),
        "a.png vs a.png (64x48): mean FLIP 0.0000, max FLIP 0.0000; max channel difference \
         0/255; 0 of 3072 pixels differ (0.00%)"
    );
}

#[test]
fn diff_reports_flip_and_channels_as_json_and_exits_1_over_a_limit() {
    let dir = tempfile::tempdir().unwrap();
    write_pair(dir.path());
    let o = relief(dir.path(), &["diff", "a.png", "b.png", "--json"]);
    ok(&o);
    let v = json(&o);
    assert_eq!(v["width"], 64);
    assert_eq!(v["height"], 48);
    assert_eq!(v["differing_pixels"], 65);
    assert_eq!(v["pixels"], 3072);
    assert_eq!(v["max_channel_difference"], 250 - 16 * 3);
    assert_eq!(v["pass"], true);
    let (mean, max) = (
        v["mean_flip"].as_f64().unwrap(),
        v["max_flip"].as_f64().unwrap(),
    );
    assert!(
        mean > 0.0 && mean < 0.1 && max > 0.5,
        "mean {mean}, max {max}"
    );
    let pct = v["differing_percent"].as_f64().unwrap();
    assert!((pct - 65.0 * 100.0 / 3072.0).abs() < 1e-9, "{pct}");

    // Over --max-channel: the report still comes, then one error line and status 1.
    let o = relief(
        dir.path(),
        &["diff", "a.png", "b.png", "--json", "--max-channel", "10"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(json(&o)["pass"], false);
    assert_eq!(
        stderr(&o).trim_end(),
        "error: over the limit: max channel difference 202 > --max-channel 10"
    );
    // Over --max-flip.
    let o = relief(
        dir.path(),
        &["diff", "a.png", "b.png", "--max-flip", "0.0001"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).starts_with("error: over the limit: mean FLIP "),
        "{}",
        stderr(&o)
    );
    // Within generous limits.
    ok(&relief(
        dir.path(),
        &[
            "diff",
            "a.png",
            "b.png",
            "--max-flip",
            "0.5",
            "--max-channel",
            "202",
        ],
    ));
    // Usage errors are status 2.
    for limit in ["300", "inf", "2.5"] {
        let o = relief(
            dir.path(),
            &["diff", "a.png", "b.png", "--max-channel", limit],
        );
        assert_eq!(o.status.code(), Some(2), "{limit}");
        let err = text(&o.stderr);
        assert!(
            err.contains(&format!(
                "invalid channel limit '{limit}': expected a whole number from 0 to 255"
            )),
            "{err}"
        );
    }
}

#[test]
fn diff_writes_a_heat_map_hot_where_the_images_differ() {
    let dir = tempfile::tempdir().unwrap();
    write_pair(dir.path());
    let o = relief(dir.path(), &["diff", "a.png", "b.png", "-o", "heat.png"]);
    ok(&o);
    assert!(
        text(&o.stdout).contains("wrote heat.png"),
        "{}",
        text(&o.stdout)
    );
    let heat = image::open(dir.path().join("heat.png"))
        .unwrap()
        .into_rgba8();
    assert_eq!(heat.dimensions(), (64, 48));
    let (hot, cold) = (heat.get_pixel(20, 20), heat.get_pixel(40, 5));
    assert_eq!(
        cold,
        &Rgba([0, 0, 4, 255]),
        "no difference is magma's black"
    );
    assert!(hot[0] > 150, "the square is hot: {hot:?}");
    assert_eq!(files_in(dir.path()), ["a.png", "b.png", "heat.png"]);
}

#[test]
fn help_lists_exit_codes_and_render_help_lists_every_preset() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(dir.path(), &["--help"]);
    ok(&o);
    let help = text(&o.stdout);
    for line in [
        "0    success",
        "1    error",
        "2    usage",
        "130  interrupted",
        "143  terminated",
    ] {
        assert!(help.contains(line), "no {line:?} in:\n{help}");
    }
    let o = relief(dir.path(), &["render", "--help"]);
    ok(&o);
    let help = text(&o.stdout);
    for p in relief_core::presets::PRESETS {
        let row = help
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{} ", p.name)))
            .unwrap_or_else(|| panic!("{} not listed:\n{help}", p.name));
        assert!(row.trim_end().ends_with(p.summary), "{row}");
    }
}

#[test]
fn quiet_prints_no_status_but_still_the_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &["--quiet", "render", "--size", "32x24", "-o", "q.png"],
    );
    ok(&o);
    assert_eq!(text(&o.stdout), "");
    assert_eq!(stderr(&o), "");
    assert_eq!(files_in(dir.path()), ["q.png"]);
    let o = relief(dir.path(), &["render", "-q", "--preset", "nope"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).starts_with("error: cannot load preset 'nope'"));
}

#[test]
fn render_json_says_what_was_written() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &[
            "render", "--size", "40x30", "--msaa", "1", "-o", "r.png", "--json",
        ],
    );
    ok(&o);
    let v = json(&o);
    assert_eq!(v["output"], "r.png");
    assert_eq!(
        (v["width"].as_u64(), v["height"].as_u64()),
        (Some(40), Some(30))
    );
    let bytes = std::fs::metadata(dir.path().join("r.png")).unwrap().len();
    assert_eq!(v["bytes"].as_u64(), Some(bytes));
    assert!(v["total_ms"].as_f64().unwrap() > 0.0);
    assert!(
        v["phases_ms"]["draw and readback"].as_f64().is_some(),
        "{v}"
    );
    let o = relief(dir.path(), &["render", "-o", "-", "--json"]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn bench_uses_the_scenes_size_unless_told_and_prints_json() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("small.toml"),
        "[render]\nsize = [40, 30]\nmsaa = 1\n\n[[objects]]\nprimitive = \"sphere\"\n",
    )
    .unwrap();
    let bench = |extra: &[&str]| {
        let mut args = vec![
            "bench",
            "small.toml",
            "--frames",
            "2",
            "--warmup",
            "0",
            "--json",
        ];
        args.extend_from_slice(extra);
        let o = relief(dir.path(), &args);
        ok(&o);
        let v = json(&o);
        assert_eq!(v["frames"], 2);
        assert!(v["median_ms"].as_f64().unwrap() > 0.0);
        (v["width"].as_u64().unwrap(), v["height"].as_u64().unwrap())
    };
    assert_eq!(bench(&[]), (40, 30));
    assert_eq!(bench(&["--size", "16x8"]), (16, 8));
}

#[test]
fn doctor_json_lists_the_findings() {
    let dir = tempfile::tempdir().unwrap();
    let flat = RgbaImage::from_pixel(16, 16, Rgba([128, 128, 255, 255]));
    flat.save(dir.path().join("n.png")).unwrap();
    let plain = relief(dir.path(), &["doctor", "n.png"]);
    ok(&plain);
    let o = relief(dir.path(), &["doctor", "n.png", "--json"]);
    ok(&o);
    let v = json(&o);
    let report = &v.as_array().expect("one object per map")[0];
    assert_eq!(report["file"], "n.png");
    assert_eq!(report["looks"], "normal-map");
    let plain = String::from_utf8_lossy(&plain.stdout).into_owned();
    let findings = report["findings"].as_array().unwrap();
    assert!(!findings.is_empty());
    for f in findings {
        let text = f["text"].as_str().unwrap();
        assert!(
            plain.contains(text),
            "the JSON holds the same findings as the text: {text:?} not in {plain}"
        );
    }
    let warnings = findings.iter().filter(|f| f["warning"] == true).count();
    assert_eq!(report["warnings"], warnings);
}

/// The scene is about Phong's cut-off, so Phong is what it renders; `--lighting` still wins.
#[test]
fn phong_cutoff_renders_phong_unless_told_otherwise() {
    let dir = tempfile::tempdir().unwrap();
    let render = |name: &str, extra: &[&str]| {
        let mut args = vec![
            "render",
            "--preset",
            "phong-cutoff",
            "--size",
            "64x48",
            "-o",
            name,
        ];
        args.extend_from_slice(extra);
        ok(&relief(dir.path(), &args));
        image::open(dir.path().join(name)).unwrap().into_rgba8()
    };
    let plain = render("plain.png", &[]);
    assert_eq!(plain, render("phong.png", &["--lighting", "phong"]));
    assert_ne!(plain, render("blinn.png", &["--lighting", "blinn-phong"]));
}
