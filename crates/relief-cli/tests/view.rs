//! `relief view` in a real window under Xvfb, driven with xdotool.
//!
//! These tests start their own X server on a free display, so they need `Xvfb` (package
//! `xvfb`) and `xdotool`; without them they fail and say what to install. The screen is read
//! back over the X protocol itself, so no screenshot tool is needed.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use image::RgbaImage;

const RELIEF: &str = env!("CARGO_BIN_EXE_relief");
/// A screenshot must match `relief render` of the same view to this mean absolute difference
/// per channel; the window's pixels must match the screenshot to the same limit.
const SAME: f64 = 2.0 / 255.0;
const STARTUP: Duration = Duration::from_secs(60);

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// An X server of our own, stopped on drop.
struct Display {
    name: String,
    server: Option<Child>,
}

impl Drop for Display {
    fn drop(&mut self) {
        if let Some(s) = &mut self.server {
            let _ = s.kill();
            let _ = s.wait();
        }
    }
}

static NEXT_DISPLAY: AtomicU32 = AtomicU32::new(0);

fn display() -> Display {
    if !have("Xvfb") {
        if let Ok(name) = std::env::var("DISPLAY") {
            return Display { name, server: None };
        }
        panic!(
            "the window tests need an X server: install Xvfb (apt-get install xvfb) or set DISPLAY"
        );
    }
    let base = 200 + std::process::id() % 500;
    for _ in 0..50 {
        let n = base + NEXT_DISPLAY.fetch_add(1, Ordering::SeqCst);
        if Path::new(&format!("/tmp/.X{n}-lock")).exists()
            || Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
        {
            continue;
        }
        let mut server = Command::new("Xvfb")
            .args([
                &format!(":{n}"),
                "-screen",
                "0",
                "1280x720x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start Xvfb");
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(10) {
            if Path::new(&format!("/tmp/.X11-unix/X{n}")).exists() {
                return Display {
                    name: format!(":{n}"),
                    server: Some(server),
                };
            }
            if server.try_wait().ok().flatten().is_some() {
                break; // another server took the number first
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = server.kill();
        let _ = server.wait();
    }
    panic!("could not start Xvfb on any display");
}

/// A running `relief view` with its stdout lines arriving on a channel.
struct Viewer {
    child: Child,
    lines: Receiver<String>,
    display: String,
    window: String,
    view: [u32; 4],
}

impl Drop for Viewer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Viewer {
    fn start(display: &Display, args: &[&str]) -> Self {
        let mut child = Command::new(RELIEF)
            .arg("view")
            .args(args)
            .env("DISPLAY", &display.name)
            .env_remove("WAYLAND_DISPLAY")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start relief view");
        let stdout = child.stdout.take().unwrap();
        let (tx, lines) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                eprintln!("relief view: {line}");
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let mut v = Self {
            child,
            lines,
            display: display.name.clone(),
            window: String::new(),
            view: [0; 4],
        };
        let ready = v.wait_for("ready:", STARTUP);
        // ready: window 2097154, view at 350,0 size 610x600, <adapter>
        let words: Vec<&str> = ready.split([' ', ',']).filter(|w| !w.is_empty()).collect();
        v.window = words[2].to_owned();
        let at: Vec<u32> = [words[5], words[6]].map(|w| w.parse().unwrap()).to_vec();
        let (w, h) = words[8].split_once('x').unwrap();
        v.view = [at[0], at[1], w.parse().unwrap(), h.parse().unwrap()];
        v.xdotool(&["windowfocus", "--sync", &v.window.clone()]);
        v
    }

    fn wait_for(&mut self, prefix: &str, timeout: Duration) -> String {
        let until = Instant::now() + timeout;
        loop {
            let left = until.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(line) if line.starts_with(prefix) => return line,
                Ok(_) => continue,
                Err(_) => {
                    let status = self.child.try_wait().ok().flatten();
                    panic!(
                        "no '{prefix}' line from relief view within {timeout:?} (exit: {status:?})"
                    )
                }
            }
        }
    }

    fn xdotool(&self, args: &[&str]) {
        assert!(
            have("xdotool"),
            "the window tests need xdotool (apt-get install xdotool)"
        );
        let ok = Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &self.display)
            .status()
            .expect("run xdotool")
            .success();
        assert!(ok, "xdotool {args:?} failed");
    }

    fn key(&self, key: &str) {
        self.xdotool(&["key", "--delay", "50", key]);
    }

    /// Presses P and returns the PNG the viewer wrote.
    fn screenshot(&mut self, path: &Path) -> RgbaImage {
        self.key("p");
        let line = self.wait_for("screenshot:", Duration::from_secs(30));
        assert!(line.contains(&path.display().to_string()), "{line}");
        image::open(path).expect("screenshot PNG").into_rgba8()
    }

    /// The 3D view as the X server shows it.
    fn on_screen(&self) -> RgbaImage {
        use x11rb::connection::Connection;
        use x11rb::protocol::xproto::{ConnectionExt, ImageFormat};
        let (conn, screen) = x11rb::connect(Some(&self.display)).expect("connect to X");
        let root = conn.setup().roots[screen].root;
        let [x, y, w, h] = self.view;
        let reply = conn
            .get_image(
                ImageFormat::Z_PIXMAP,
                root,
                x as i16,
                y as i16,
                w as u16,
                h as u16,
                !0,
            )
            .expect("request image")
            .reply()
            .expect("read image");
        assert_eq!(reply.depth, 24, "a 24-bit screen");
        assert_eq!(reply.data.len(), (w * h * 4) as usize, "32 bits per pixel");
        // Z-pixmap at depth 24 on a little-endian server: B, G, R, pad.
        let rgba = reply
            .data
            .chunks_exact(4)
            .flat_map(|p| [p[2], p[1], p[0], 255])
            .collect();
        RgbaImage::from_raw(w, h, rgba).unwrap()
    }
}

/// Mean absolute difference per RGB channel, as a fraction of full scale.
fn mad(a: &RgbaImage, b: &RgbaImage) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions(), "image sizes differ");
    let sum: u64 = a
        .pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c]) as u64))
        .sum();
    sum as f64 / (a.width() as f64 * a.height() as f64 * 3.0 * 255.0)
}

/// Where a failing comparison leaves both images.
fn output_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let dir = target.join("test-output");
    std::fs::create_dir_all(&dir).expect("create target/test-output");
    dir
}

/// Fails unless `actual` is within [`SAME`] of `expected`, leaving both as PNGs if not.
fn assert_same(actual: &RgbaImage, expected: &RgbaImage, what: &str) {
    let d = if actual.dimensions() == expected.dimensions() {
        mad(actual, expected)
    } else {
        f64::INFINITY
    };
    if d >= SAME {
        let dir = output_dir();
        let stem = what.replace(' ', "-");
        actual
            .save(dir.join(format!("view-{stem}-actual.png")))
            .unwrap();
        expected
            .save(dir.join(format!("view-{stem}-expected.png")))
            .unwrap();
        panic!(
            "{what}: mean difference {d:.5} (limit {SAME:.5}); images in {}",
            dir.display()
        );
    }
}

/// Fraction of pixels where some channel differs by more than `by`.
fn changed(a: &RgbaImage, b: &RgbaImage, by: u8) -> f64 {
    let n = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|c| p.0[c].abs_diff(q.0[c]) > by))
        .count();
    n as f64 / (a.width() as f64 * a.height() as f64)
}

fn assert_not_blank(img: &RgbaImage, what: &str) {
    let lum: Vec<f64> = img
        .pixels()
        .map(|p| 0.2126 * p.0[0] as f64 + 0.7152 * p.0[1] as f64 + 0.0722 * p.0[2] as f64)
        .collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    let var = lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64;
    let max = lum.iter().copied().fold(0.0, f64::max);
    assert!(
        var.sqrt() > 10.0 && max > 120.0,
        "{what} looks blank: mean {mean:.1}, std dev {:.1}, max {max:.1}",
        var.sqrt()
    );
}

fn render(dir: &Path, preset: &str, size: [u32; 2], extra: &[&str]) -> RgbaImage {
    let out = dir.join(format!("{preset}{}.png", extra.join("")));
    let status = Command::new(RELIEF)
        .args(["render", "--preset", preset, "--size"])
        .arg(format!("{}x{}", size[0], size[1]))
        .args(extra)
        .arg("-o")
        .arg(&out)
        .stdout(Stdio::null())
        .status()
        .expect("run relief render");
    assert!(status.success(), "relief render {extra:?} failed");
    image::open(&out).unwrap().into_rgba8()
}

fn temp_dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary folder")
}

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

    let blinn = viewer.screenshot(&shot);
    assert_eq!(blinn.dimensions(), (size[0], size[1]));
    assert_not_blank(&blinn, "the Blinn-Phong screenshot");
    let want_blinn = render(dir.path(), "phong-cutoff", size, &[]);
    assert_same(&blinn, &want_blinn, "screenshot vs render");
    // The window shows the same pixels as the screenshot.
    assert_same(&viewer.on_screen(), &blinn, "window vs screenshot");

    // L switches to Phong: the floor's highlight changes, the background above the horizon
    // (the top quarter of this view) does not.
    viewer.key("l");
    let phong = viewer.screenshot(&shot);
    let want_phong = render(dir.path(), "phong-cutoff", size, &["--lighting", "phong"]);
    assert_same(&phong, &want_phong, "Phong screenshot vs render");
    let rows = |img: &RgbaImage, from: u32, to: u32| {
        image::imageops::crop_imm(img, 0, from, img.width(), to - from).to_image()
    };
    let (h, quarter) = (size[1], size[1] / 4);
    let floor = changed(&rows(&blinn, h / 2, h), &rows(&phong, h / 2, h), 8);
    assert!(
        floor > 0.05,
        "L changed only {:.1}% of the floor",
        floor * 100.0
    );
    let sky = changed(&rows(&blinn, 0, quarter), &rows(&phong, 0, quarter), 0);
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
    let moved = changed(&phong, &orbited, 8);
    assert!(moved > 0.05, "the drag changed only {:.1}%", moved * 100.0);
    // R puts the scene's own camera back.
    viewer.key("r");
    let reset = viewer.screenshot(&shot);
    assert_same(&reset, &phong, "reset view vs unmoved view");

    // C turns the wipe on (B gets the other lighting model, here Blinn-Phong); dragging the
    // split line, with no pause between the events, moves it to where the pointer let go.
    viewer.key("c");
    let wiped = viewer.screenshot(&shot);
    let middle = viewer.view[0] + viewer.view[2] / 2;
    let to = viewer.view[0] + viewer.view[2] / 4;
    let (from, to_s) = (middle.to_string(), to.to_string());
    viewer.xdotool(&["mousemove", &from, &y, "mousedown", "1"]);
    viewer.xdotool(&["mousemove", &to_s, &y, "mouseup", "1"]);
    let dragged = viewer.screenshot(&shot);
    let compose = |split: u32| {
        let mut img = want_phong.clone();
        for (x, y, p) in img.enumerate_pixels_mut() {
            if x >= split {
                *p = *want_blinn.get_pixel(x, y);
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
    // The wipe starts in the middle with Phong on the left and Blinn-Phong on the right.
    let size = [img.width(), img.height()];
    let phong = render(dir.path(), "default", size, &["--lighting", "phong"]);
    let blinn = render(dir.path(), "default", size, &["--lighting", "blinn-phong"]);
    let split = (size[0] as f32 * 0.5).round() as u32;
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
