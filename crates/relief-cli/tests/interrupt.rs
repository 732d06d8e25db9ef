//! SIGINT and SIGTERM in the middle of a long job: relief exits with 128 + the signal's number
//! and leaves neither its output nor a temporary file.

mod common;

use common::files_in;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn spawn(dir: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run relief")
}

/// Resident memory of `pid` in MiB (0 once it is gone).
fn rss_mib(pid: u32) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmRSS:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        })
        .map_or(0, |kb| kb / 1024)
}

/// Waits until the job is busy (`busy` says so), sends `signal`, and returns the exit code and
/// stderr.
fn interrupt(
    mut child: Child,
    busy: impl Fn(&Child) -> bool,
    signal: &str,
) -> (Option<i32>, String) {
    let started = Instant::now();
    while !busy(&child) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "relief finished before it could be interrupted: make the job bigger"
        );
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "relief never got busy"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "relief finished before it could be interrupted"
    );
    let sent = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn sigint_during_procedural_generation_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let child = spawn(
        dir.path(),
        &["procedural", "bricks", "--size", "4096", "-o", "out"],
    );
    // Generation streams in bands, so its memory stays small: the output folder is made once
    // the budget admits the job, just before the first band.
    let out = dir.path().join("out");
    let (code, err) = interrupt(child, |_| out.is_dir(), "-INT");
    assert_eq!(code, Some(130), "{err}");
    assert!(err.starts_with("error: interrupted by SIGINT"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        files_in(&dir.path().join("out")).is_empty(),
        "{:?}",
        files_in(&dir.path().join("out"))
    );
}

#[test]
fn sigterm_during_a_bake_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    // A flat normal map compresses to almost nothing but integrates as slowly as any other.
    let size = 6144;
    image::RgbImage::from_pixel(size, size, image::Rgb([128, 128, 255]))
        .save(dir.path().join("n.png"))
        .unwrap();
    let child = spawn(dir.path(), &["bake", "--to-height", "n.png", "-o", "h.png"]);
    // The PNG's rows stream into the integration's field of 8 bytes a texel (288 MiB): past
    // 200 MiB resident, the job is well inside it.
    let (code, err) = interrupt(child, |c| rss_mib(c.id()) >= 200, "-TERM");
    assert_eq!(code, Some(143), "{err}");
    assert!(err.starts_with("error: interrupted by SIGTERM"), "{err}");
    assert_eq!(files_in(dir.path()), ["n.png"]);
}
