//! Writing results: PNGs written atomically, and the lines relief prints.
//!
//! Standard output carries either data (a report, a table, or the PNG of `-o -`) or status
//! ("wrote …"); status goes to stderr whenever an output is standard output. A closed
//! standard output (a reader such as `head` gone) ends relief quietly with status 0: nobody
//! is left to read what it would say.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};
use image::{ImageEncoder, RgbaImage};

/// Refuses, before any work, an output that would overwrite a file this run has read (by
/// device and inode: any path, link or hard link to it). The writer refuses it again.
pub fn check_not_input(output: &Path) -> Result<()> {
    if !relief_core::files::is_stdout(output) && relief_core::files::input_at(output).is_some() {
        bail!(
            "output {} is also an input; refusing to overwrite it",
            output.display()
        );
    }
    Ok(())
}

/// Prints one line of data to standard output (see the [module docs](self) for a closed one).
pub fn out_line(args: std::fmt::Arguments) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{args}").and_then(|()| out.flush()) {
        stdout_failed(&e);
    }
}

static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// `--quiet`: status lines and progress bars off for the rest of the run.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, std::sync::atomic::Ordering::Relaxed);
}

/// Whether `--quiet` was given.
pub fn quiet() -> bool {
    QUIET.load(std::sync::atomic::Ordering::Relaxed)
}

/// Prints a status line: on standard output, or on stderr when standard output carries data;
/// nowhere under `--quiet`.
pub fn status_line(args: std::fmt::Arguments) {
    if quiet() {
        return;
    }
    if relief_core::files::stdout_carries_data() {
        let _ = writeln!(std::io::stderr(), "{args}");
    } else {
        out_line(args);
    }
}

/// Ends the process after standard output failed: quietly (status 0) when its reader has
/// gone, with one error line otherwise.
pub fn stdout_failed(e: &std::io::Error) -> ! {
    relief_core::files::abandon_in_flight();
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    let _ = writeln!(
        std::io::stderr(),
        "error: cannot write to standard output: {e}"
    );
    std::process::exit(1);
}

/// `println!` for data: see [`out_line`].
macro_rules! out {
    () => { $crate::output::out_line(format_args!("")) };
    ($($t:tt)*) => { $crate::output::out_line(format_args!($($t)*)) };
}
/// `println!` for status: see [`status_line`].
macro_rules! status {
    ($($t:tt)*) => { $crate::output::status_line(format_args!($($t)*)) };
}
pub(crate) use {out, status};

/// Encodes `image` as PNG and writes it to `path` through a temporary file in the same folder
/// and a rename, so a failure or an interruption never leaves a half-written PNG behind.
pub fn write_png(image: &RgbaImage, path: &Path) -> Result<()> {
    write_atomically(path, &encode_png(image)?)
}

/// PNG bytes of `image`.
pub fn encode_png(image: &RgbaImage) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(
            image.as_raw(),
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgba8,
        )
        .context("cannot encode PNG")?;
    Ok(bytes)
}

/// Writes `bytes` to `path` with relief-core's one atomic writer (temporary sibling file and
/// a rename; removed by the signal handler if interrupted).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    relief_core::files::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_nothing_on_failure_and_replaces_on_success() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.png");
        write_atomically(&target, b"first").unwrap();
        write_atomically(&target, b"second").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"second");
        let missing = dir.path().join("no/such/dir/out.png");
        let e = format!("{:#}", write_atomically(&missing, b"x").unwrap_err());
        assert!(
            e.starts_with("cannot write ") && e.contains("No such file"),
            "{e}"
        );
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(
            names,
            vec![std::ffi::OsString::from("out.png")],
            "no temporary file may remain"
        );
    }

    #[test]
    fn output_equal_to_input_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.png");
        std::fs::write(&input, b"x").unwrap();
        let via_dots = dir.path().join(".").join("in.png");
        assert!(check_not_input(&via_dots).is_ok(), "not read yet");
        relief_core::files::read_input(&input).unwrap();
        let e = check_not_input(&via_dots).unwrap_err().to_string();
        assert!(e.contains("is also an input"), "{e}");
        assert!(check_not_input(&dir.path().join("other.png")).is_ok());
    }
}
