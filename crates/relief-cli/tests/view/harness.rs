//! The window tests' harness: an X server of their own, xdotool input, the screen read over the
//! X protocol, and image comparisons.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use image::RgbaImage;

pub const RELIEF: &str = env!("CARGO_BIN_EXE_relief");
/// A screenshot must match `relief render` of the same view to this mean absolute difference
/// per channel; the window's pixels must match the screenshot to the same limit.
pub const SAME: f64 = 2.0 / 255.0;
pub const STARTUP: Duration = Duration::from_secs(60);

pub fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// An X server of our own, stopped on drop.
pub struct Display {
    pub name: String,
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

pub static NEXT_DISPLAY: AtomicU32 = AtomicU32::new(0);

pub fn display() -> Display {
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
pub struct Viewer {
    pub child: Child,
    lines: Receiver<String>,
    display: String,
    window: String,
    pub view: [u32; 4],
}

impl Drop for Viewer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Viewer {
    pub fn start(display: &Display, args: &[&str]) -> Self {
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

    pub fn wait_for(&mut self, prefix: &str, timeout: Duration) -> String {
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

    pub fn xdotool(&self, args: &[&str]) {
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

    pub fn key(&self, key: &str) {
        self.xdotool(&["key", "--delay", "50", key]);
    }

    /// Presses P and returns the PNG the viewer wrote.
    pub fn screenshot(&mut self, path: &Path) -> RgbaImage {
        self.key("p");
        let line = self.wait_for("screenshot:", Duration::from_secs(30));
        assert!(line.contains(&path.display().to_string()), "{line}");
        image::open(path).expect("screenshot PNG").into_rgba8()
    }

    /// The 3D view as the X server shows it.
    pub fn on_screen(&self) -> RgbaImage {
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
pub fn mad(a: &RgbaImage, b: &RgbaImage) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions(), "image sizes differ");
    let sum: u64 = a
        .pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c]) as u64))
        .sum();
    sum as f64 / (a.width() as f64 * a.height() as f64 * 3.0 * 255.0)
}

/// Where a failing comparison leaves both images.
pub fn output_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let dir = target.join("test-output");
    std::fs::create_dir_all(&dir).expect("create target/test-output");
    dir
}

/// Fails unless `actual` is within [`SAME`] of `expected`, leaving both as PNGs if not.
pub fn assert_same(actual: &RgbaImage, expected: &RgbaImage, what: &str) {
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
pub fn changed(a: &RgbaImage, b: &RgbaImage, by: u8) -> f64 {
    let n = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|c| p.0[c].abs_diff(q.0[c]) > by))
        .count();
    n as f64 / (a.width() as f64 * a.height() as f64)
}

pub fn assert_not_blank(img: &RgbaImage, what: &str) {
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

pub fn render(dir: &Path, preset: &str, size: [u32; 2], extra: &[&str]) -> RgbaImage {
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

pub fn temp_dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary folder")
}
