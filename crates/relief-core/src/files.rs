//! Reading input files safely and writing output files so that a crash, a full disk or an
//! interruption never leaves a half-written one.
//!
//! Every output goes through [`write_atomic`] (or [`AtomicFile`]): a temporary sibling file,
//! flushed to disk, then renamed over the target. While it exists the temporary file is listed
//! in a process-wide registry, so a signal handler can delete whatever is unfinished with
//! [`abandon_in_flight`] before the process exits.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Temporary files not yet renamed into place; `None` once [`abandon_in_flight`] ran, after
/// which no output may be committed.
static IN_FLIGHT: Mutex<Option<Vec<PathBuf>>> = Mutex::new(Some(Vec::new()));
static NEXT_ID: AtomicU64 = AtomicU64::new(0);

fn in_flight() -> MutexGuard<'static, Option<Vec<PathBuf>>> {
    // A panic elsewhere while holding the lock leaves the list itself intact.
    IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner())
}

/// Deletes every temporary output file still being written and refuses all later commits;
/// returns how many it deleted. For signal handlers: call it, then exit. The registry stays
/// locked only for the deletions, and a commit racing with it either finished its rename first
/// (a complete file) or fails.
pub fn abandon_in_flight() -> usize {
    let mut guard = in_flight();
    let paths = guard.take().unwrap_or_default();
    paths
        .iter()
        .filter(|p| std::fs::remove_file(p).is_ok())
        .count()
}

/// An output file being written: a registered temporary file until [`AtomicFile::commit`]
/// renames it over the target. Dropping it uncommitted deletes the temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    file: Option<File>,
    tmp: PathBuf,
    target: PathBuf,
}

impl AtomicFile {
    /// Creates the temporary file beside `path` (or beside the file a link at `path` points to).
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let target = follow_links(path)?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target.file_name().ok_or_else(|| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "output path has no file name",
            )
        })?;
        let tmp = dir.join(format!(
            ".{}.{}-{}.tmp",
            name.to_string_lossy(),
            std::process::id(),
            NEXT_ID.fetch_add(1, Ordering::Relaxed)
        ));
        let mut guard = in_flight();
        let Some(list) = guard.as_mut() else {
            return Err(interrupted());
        };
        // Registered before it exists, so that no moment passes with an unlisted file.
        list.push(tmp.clone());
        let file = File::create(&tmp);
        if file.is_err() {
            list.retain(|p| p != &tmp);
        }
        Ok(Self {
            file: Some(file?),
            tmp,
            target,
        })
    }

    /// Flushes the data to disk and renames the file into place.
    pub fn commit(mut self) -> std::io::Result<()> {
        let file = self.file.take().expect("only commit takes the file");
        file.sync_all()?;
        drop(file);
        let mut guard = in_flight();
        let Some(list) = guard.as_mut() else {
            return Err(interrupted());
        };
        std::fs::rename(&self.tmp, &self.target)?;
        list.retain(|p| p != &self.tmp);
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.as_mut().expect("open until committed").write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.as_mut().expect("open until committed").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        let mut guard = in_flight();
        if let Some(list) = guard.as_mut()
            && let Some(i) = list.iter().position(|p| p == &self.tmp)
        {
            list.swap_remove(i);
            std::fs::remove_file(&self.tmp).ok();
        }
    }
}

/// Where a chain of symbolic links at `path` ends, the last one possibly dangling (an output
/// written through a link replaces its target, not the link).
fn follow_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let dest = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if dest.is_relative() => dir.join(dest),
                    _ => dest,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

fn interrupted() -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::Interrupted,
        "interrupted: outputs are no longer written",
    )
}

/// Writes `bytes` to `path` through an [`OutputFile`]: readers see the old file or the new one,
/// never a torn one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = OutputFile::create(path)?;
    f.write_all(bytes)?;
    f.commit()
}

/// An output written as its data comes (a large image a band of rows at a time), under the
/// rules of [`write_atomic`]: a regular file (or a new one) through an [`AtomicFile`]; a path
/// that exists and is not a regular file (a device such as `/dev/stdout` or `/dev/full`, a
/// FIFO) directly, since renaming over it would replace the device rather than write to it.
#[derive(Debug)]
pub enum OutputFile {
    Atomic(AtomicFile),
    Direct(File),
}

impl OutputFile {
    pub fn create(path: &Path) -> std::io::Result<Self> {
        match std::fs::metadata(path) {
            Ok(m) if m.is_dir() => Err(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "it is a directory",
            )),
            Ok(m) if !m.is_file() => Ok(Self::Direct(
                std::fs::OpenOptions::new().write(true).open(path)?,
            )),
            _ => Ok(Self::Atomic(AtomicFile::create(path)?)),
        }
    }

    /// Puts the finished file in place (or flushes a direct one).
    pub fn commit(self) -> std::io::Result<()> {
        match self {
            Self::Atomic(f) => f.commit(),
            Self::Direct(mut f) => f.flush(),
        }
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Self::Atomic(f) => f.write(buf),
            Self::Direct(f) => f.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Self::Atomic(f) => f.flush(),
            Self::Direct(f) => f.flush(),
        }
    }
}

/// Input files larger than this are refused before reading (no image or model relief reads
/// comes close; a device or a runaway file could fill memory).
pub const MAX_INPUT_BYTES: u64 = 4 << 30;

/// Checks that `path` is a regular file that can be read in one go, so that a directory, a
/// FIFO (which would block) or a device (which may never end) is an error rather than a hang.
pub fn check_input_file(path: &Path) -> std::io::Result<u64> {
    let meta = std::fs::metadata(path)?;
    let what = if meta.is_dir() {
        "it is a directory"
    } else if !meta.is_file() {
        "it is not a regular file"
    } else if meta.len() > MAX_INPUT_BYTES {
        "it is larger than 4 GiB"
    } else {
        return Ok(meta.len());
    };
    Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, what))
}

/// Reads a whole input file after [`check_input_file`].
pub fn read_input(path: &Path) -> std::io::Result<Vec<u8>> {
    check_input_file(path)?;
    std::fs::read(path)
}

/// Whether `a` and `b` name the same file (through links and `..`), for refusing to overwrite
/// an input with an output. A path that does not exist yet is the same as no existing file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.bin");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(names(dir.path()), ["out.bin"]);
        assert!(same_file(&p, &dir.path().join(".").join("out.bin")));
        assert!(!same_file(&p, &dir.path().join("other.bin")));
        let e = write_atomic(&dir.path().join("missing/out.bin"), b"x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::NotFound);
        let e = write_atomic(dir.path(), b"x").unwrap_err();
        assert_eq!(e.to_string(), "it is a directory");
    }

    #[test]
    fn an_uncommitted_file_is_removed_and_a_link_is_written_through() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.bin");
        let mut f = AtomicFile::create(&p).unwrap();
        f.write_all(b"half").unwrap();
        assert_eq!(names(dir.path()).len(), 1, "the temporary file exists");
        drop(f);
        assert!(names(dir.path()).is_empty());

        let real = dir.path().join("real.bin");
        std::os::unix::fs::symlink(&real, dir.path().join("link.bin")).unwrap();
        write_atomic(&dir.path().join("link.bin"), b"through").unwrap();
        assert_eq!(std::fs::read(&real).unwrap(), b"through");
        assert!(
            std::fs::symlink_metadata(dir.path().join("link.bin"))
                .unwrap()
                .file_type()
                .is_symlink()
        );
    }

    #[test]
    fn devices_are_written_directly_and_a_full_disk_is_an_error() {
        let e = write_atomic(Path::new("/dev/full"), b"x").unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}");
        use std::os::unix::fs::FileTypeExt;
        let kind = std::fs::metadata("/dev/full").unwrap().file_type();
        assert!(
            kind.is_char_device(),
            "the device itself must not be replaced"
        );
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
    }

    #[test]
    fn inputs_must_be_regular_files() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_input(dir.path()).unwrap_err();
        assert_eq!(e.to_string(), "it is a directory");
        let e = read_input(Path::new("/dev/zero")).unwrap_err();
        assert_eq!(e.to_string(), "it is not a regular file");
        let p = dir.path().join("f");
        std::fs::write(&p, b"abc").unwrap();
        assert_eq!(read_input(&p).unwrap(), b"abc");
    }
}

/// Abandoning is for the end of a process: tested in a process of its own.
#[cfg(test)]
mod abandon_tests {
    #[test]
    fn abandoning_removes_unfinished_files_and_refuses_commits() {
        if std::env::var_os("RELIEF_ABANDON_CHILD").is_none() {
            let exe = std::env::current_exe().unwrap();
            let out = std::process::Command::new(exe)
                .args([
                    "--exact",
                    "files::abandon_tests::abandoning_removes_unfinished_files_and_refuses_commits",
                    "--nocapture",
                ])
                .env("RELIEF_ABANDON_CHILD", "1")
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&out.stdout);
            assert!(out.status.success() && text.contains("1 passed"), "{text}");
            return;
        }
        use std::io::Write;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.bin");
        let mut f = super::AtomicFile::create(&p).unwrap();
        f.write_all(b"partial").unwrap();
        assert_eq!(super::abandon_in_flight(), 1);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        let e = f.commit().unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::Interrupted);
        assert!(!p.exists());
        let e = super::write_atomic(&p, b"late").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::Interrupted);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
