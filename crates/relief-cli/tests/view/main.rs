//! `relief view` in a real window under Xvfb, driven with xdotool.
//!
//! These tests start their own X server on a free display, so they need `Xvfb` (package
//! `xvfb`) and `xdotool`; without them they fail and say what to install. The screen is read
//! back over the X protocol itself, so no screenshot tool is needed.

mod harness;

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use harness::*;
use image::RgbaImage;

#[test]
fn window_follows_keys_and_drags_and_its_screenshots_match_render() {
    let display = display();
    let dir = temp_dir();
    let shot: PathBuf = dir.path().join("shot.png");
    let shot_arg = shot.display().to_string();
    let mut viewer = Viewer::start(
        &display,
        &[
            "--preset",
            "phong-cutoff",
            "--size",
            "960x540",
            "--no-light-markers",
            "--screenshot",
            &shot_arg,
        ],
    );
    let size = [viewer.view[2], viewer.view[3]];
    assert!(size[0] >= 400 && size[1] == 540, "view {size:?}");

    let phong = viewer.screenshot(&shot);
    assert_eq!(phong.dimensions(), (size[0], size[1]));
    assert_not_blank(&phong, "the Phong screenshot");
    let want_phong = render(dir.path(), "phong-cutoff", size, &[]);
    assert_same(&phong, &want_phong, "screenshot vs render");
    // The window shows the same pixels as the screenshot.
    assert_same(&viewer.on_screen(), &phong, "window vs screenshot");

    // L switches to Blinn-Phong: the floor's highlight changes, the background above the horizon
    // (the top quarter of this view) does not.
    viewer.key("l");
    let blinn = viewer.screenshot(&shot);
    let want_blinn = render(
        dir.path(),
        "phong-cutoff",
        size,
        &["--lighting", "blinn-phong"],
    );
    assert_same(&blinn, &want_blinn, "Blinn-Phong screenshot vs render");
    let rows = |img: &RgbaImage, from: u32, to: u32| {
        image::imageops::crop_imm(img, 0, from, img.width(), to - from).to_image()
    };
    let (h, quarter) = (size[1], size[1] / 4);
    let floor = changed(&rows(&phong, h / 2, h), &rows(&blinn, h / 2, h), 8);
    assert!(
        floor > 0.05,
        "L changed only {:.1}% of the floor",
        floor * 100.0
    );
    let sky = changed(&rows(&phong, 0, quarter), &rows(&blinn, 0, quarter), 0);
    assert_eq!(sky, 0.0, "L changed the background");

    // A left-drag orbits: the floor's highlight moves on screen.
    let (cx, cy) = (
        viewer.view[0] + viewer.view[2] / 2,
        viewer.view[1] + viewer.view[3] / 2,
    );
    let (x0, x1) = (cx.to_string(), (cx + 150).to_string());
    let y = cy.to_string();
    viewer.xdotool(&["mousemove", &x0, &y, "mousedown", "1"]);
    for step in 1..=5 {
        let x = (cx + 30 * step).to_string();
        viewer.xdotool(&["mousemove", &x, &y]);
        std::thread::sleep(Duration::from_millis(50));
    }
    viewer.xdotool(&["mousemove", &x1, &y, "mouseup", "1"]);
    let orbited = viewer.screenshot(&shot);
    assert_not_blank(&orbited, "the orbited screenshot");
    let moved = changed(&blinn, &orbited, 8);
    assert!(moved > 0.05, "the drag changed only {:.1}%", moved * 100.0);
    // R puts the scene's own camera back.
    viewer.key("r");
    let reset = viewer.screenshot(&shot);
    assert_same(&reset, &blinn, "reset view vs unmoved view");

    // C turns the wipe on (B gets the other lighting model: A is Blinn-Phong since L, so B is
    // Phong); dragging the split line, with no pause between the events, moves it to where the
    // pointer let go.
    viewer.key("c");
    let wiped = viewer.screenshot(&shot);
    let middle = viewer.view[0] + viewer.view[2] / 2;
    let to = viewer.view[0] + viewer.view[2] / 4;
    let (from, to_s) = (middle.to_string(), to.to_string());
    viewer.xdotool(&["mousemove", &from, &y, "mousedown", "1"]);
    viewer.xdotool(&["mousemove", &to_s, &y, "mouseup", "1"]);
    let dragged = viewer.screenshot(&shot);
    let compose = |split: u32| {
        let mut img = want_blinn.clone();
        for (x, y, p) in img.enumerate_pixels_mut() {
            if x >= split {
                *p = *want_phong.get_pixel(x, y);
            }
        }
        img
    };
    assert_same(&wiped, &compose(size[0] / 2), "wipe at the middle");
    assert_same(
        &dragged,
        &compose(to - viewer.view[0]),
        "wipe after the drag",
    );
    assert_same(&viewer.on_screen(), &dragged, "wiped window vs screenshot");
    viewer.key("c");

    // M shows the light's marker: a small white sphere, and nothing else changes.
    viewer.key("m");
    let marked = viewer.screenshot(&shot);
    let marker = changed(&reset, &marked, 8);
    assert!(
        marker > 0.0005 && marker < 0.02,
        "the marker covers {:.2}% of the view",
        marker * 100.0
    );
    let whitest = marked
        .pixels()
        .map(|p| p.0[0].min(p.0[1]).min(p.0[2]))
        .max();
    assert_eq!(whitest, Some(255), "a white light's marker is white");
    // E raises the light: the pool of light on the floor spreads and dims.
    for _ in 0..3 {
        viewer.key("e");
    }
    let raised = viewer.screenshot(&shot);
    let floor = changed(&rows(&marked, h / 2, h), &rows(&raised, h / 2, h), 8);
    assert!(
        floor > 0.05,
        "raising the light changed {:.1}% of the floor",
        floor * 100.0
    );

    viewer.key("Escape");
    let started = Instant::now();
    let status = loop {
        if let Some(s) = viewer.child.try_wait().unwrap() {
            break s;
        }
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "Escape did not close the window"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "relief view exited with {status}");
}

#[test]
fn frames_mode_reports_frame_times_and_writes_a_final_screenshot() {
    let display = display();
    let dir = temp_dir();
    let shot = dir.path().join("final.png");
    let out = Command::new(RELIEF)
        .args([
            "view",
            "--preset",
            "default",
            "--size",
            "640x400",
            "--frames",
            "8",
            "--report",
            "--wipe",
            "lighting",
            "--no-light-markers",
            "--screenshot",
        ])
        .arg(&shot)
        .env("DISPLAY", &display.name)
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run relief view");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "exit {}: {}{stdout}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let line = stdout
        .lines()
        .find(|l| l.starts_with("frame (wall): "))
        .unwrap_or_else(|| panic!("no frame line in:\n{stdout}"));
    // frame (wall): min 1.00 / median 2.00 / max 3.00 ms (8 frames)
    let nums: Vec<f64> = line
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert_eq!(nums.len(), 3, "{line}");
    assert!(
        nums[0] > 0.0 && nums[0] <= nums[1] && nums[1] <= nums[2],
        "{line}"
    );
    assert!(line.ends_with("(8 frames)"), "{line}");
    let img = image::open(&shot).expect("final screenshot").into_rgba8();
    assert_eq!(img.height(), 400);
    assert_not_blank(&img, "the final screenshot");
    let shot_line = stdout
        .lines()
        .find(|l| l.starts_with("screenshot: "))
        .unwrap();
    assert!(
        shot_line.ends_with(&format!("{}x400", img.width())),
        "{shot_line}"
    );
    // The wipe starts over the sphere (the first object smaller than the floor), left of the
    // middle, with Phong on the left and Blinn-Phong on the right.
    let size = [img.width(), img.height()];
    let phong = render(dir.path(), "default", size, &["--lighting", "phong"]);
    let blinn = render(dir.path(), "default", size, &["--lighting", "blinn-phong"]);
    let aspect = size[0] as f32 / size[1] as f32;
    let fraction = relief_viewer::wipe_start(&relief_core::presets::default_scene(), aspect);
    assert!(fraction < 0.45, "split at {fraction}");
    let split = (fraction * size[0] as f32).round() as u32;
    let mut want = phong.clone();
    for (x, y, p) in want.enumerate_pixels_mut() {
        if x >= split {
            *p = *blinn.get_pixel(x, y);
        }
    }
    assert_same(&img, &want, "wipe screenshot vs renders");
    let differ = changed(&phong, &blinn, 8);
    assert!(
        differ > 0.002,
        "Phong and Blinn-Phong differ in only {:.2}% of pixels",
        differ * 100.0
    );
}

#[test]
fn without_a_display_it_fails_with_one_line() {
    let out = Command::new(RELIEF)
        .args(["view", "--preset", "default"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .expect("run relief view");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.is_empty()).collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    assert!(
        lines[0].starts_with("error: cannot open a window: "),
        "{stderr}"
    );
    assert!(lines[0].contains("DISPLAY"), "{stderr}");
}
