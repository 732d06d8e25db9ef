//! Standard output carries data or status, never both, and a closed one is a quiet exit: a PNG
//! written to `-` or `/dev/stdout` is the whole of stdout, with "wrote …" on stderr; a reader
//! that goes away (`relief … | head`) ends relief with status 0 and no message or panic; and a
//! process killed outright while writing leaves no temporary file.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};

fn relief(dir: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_relief"));
    c.current_dir(dir).env("RUST_BACKTRACE", "0");
    c
}

fn height_map(dir: &Path) {
    let h = image::GrayImage::from_fn(32, 32, |x, y| image::Luma([((x * 8) ^ (y * 8)) as u8]));
    h.save(dir.join("h.png")).unwrap();
}

const PNG_MAGIC: &[u8] = b"\x89PNG\r\n\x1a\n";

#[test]
fn a_png_on_stdout_is_all_of_stdout() {
    let dir = tempfile::tempdir().unwrap();
    height_map(dir.path());
    for target in ["-", "/dev/stdout"] {
        let o = relief(dir.path())
            .args(["bake", "h.png", "-o", target])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{target}: {err}");
        assert!(
            o.stdout.starts_with(PNG_MAGIC),
            "{target}: stdout is not a PNG"
        );
        let png = image::load_from_memory(&o.stdout).expect("stdout decodes as one PNG");
        assert_eq!((png.width(), png.height()), (32, 32));
        assert!(err.contains(&format!("wrote {target} (32×32")), "{err}");
    }
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "only the input: {names:?}");
}

/// Runs `args` with a stdout whose reader has already gone.
fn with_closed_stdout(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut child = relief(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (child.wait().unwrap().code(), err)
}

#[test]
fn a_closed_stdout_is_a_quiet_exit() {
    let dir = tempfile::tempdir().unwrap();
    height_map(dir.path());
    for args in [
        &["doctor", "h.png"][..],
        &["bake", "h.png", "-o", "n.png"],
        &["bake", "h.png", "-o", "-"],
        &["tangents", "sphere"],
        &["procedural", "bricks", "--size", "16", "-o", "p"],
    ] {
        let (code, err) = with_closed_stdout(dir.path(), args);
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("error:"),
            "{args:?}: {err}"
        );
    }
    assert!(
        dir.path().join("n.png").is_file(),
        "the file output is complete"
    );
}

/// SIGKILL (which no handler sees) at any moment of a run with several outputs leaves no
/// temporary file: they have no name until they are complete.
#[test]
fn sigkill_at_any_moment_leaves_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    for delay_ms in [50, 150, 300, 600, 1000] {
        let mut child = relief(dir.path())
            .args(["procedural", "bricks", "--size", "1024", "-o", "out"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        child.kill().ok();
        child.wait().unwrap();
        let out = dir.path().join("out");
        let left: Vec<String> = std::fs::read_dir(&out)
            .map(|d| {
                d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                    .filter(|n| n.ends_with(".tmp"))
                    .collect()
            })
            .unwrap_or_default();
        assert!(left.is_empty(), "after {delay_ms} ms: {left:?}");
    }
}
