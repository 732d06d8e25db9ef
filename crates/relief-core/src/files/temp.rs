//! The temporary file an output is written to before it is renamed into place.
//!
//! On Linux it is an unnamed file (`O_TMPFILE`) in the target's folder, linked under a name
//! only for the instant between `linkat` and `rename`: a process killed while writing (even
//! by SIGKILL, which no handler sees) leaves nothing. Where the folder's file system cannot
//! make unnamed files, a named one is used, `.NAME.PID-N.relief.tmp`; one left by a process
//! that no longer exists is swept away by the next write into that folder, whichever kind of
//! temporary that write uses.

use std::ffi::{CString, OsStr, OsString};
use std::fs::{File, OpenOptions};
use std::os::fd::AsRawFd;
use std::os::unix::ffi::{OsStrExt, OsStringExt};
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;
use std::time::Duration;

/// How much of the target's name a temporary name keeps: with the rest of the name it stays
/// far below the 255-byte limit of a file name, whatever the target's length.
const KEPT_NAME_BYTES: usize = 100;
const SUFFIX: &str = ".relief.tmp";

/// A named temporary older than this whose process is gone is stale. The age guards against
/// a writer in another PID namespace, whose process this one cannot see: a live writer keeps
/// its file's modification time fresh.
pub(crate) const STALE_AFTER: Duration = Duration::from_secs(600);

/// The name of temporary number `n` of process `pid` for the target named `target`.
pub(crate) fn temp_name(target: &OsStr, pid: u32, n: u64) -> OsString {
    let bytes = target.as_bytes();
    let mut name = b".".to_vec();
    name.extend_from_slice(&bytes[..bytes.len().min(KEPT_NAME_BYTES)]);
    name.extend_from_slice(format!(".{pid}-{n}{SUFFIX}").as_bytes());
    OsString::from_vec(name)
}

/// The process that made a temporary of relief's naming, or `None` for any other name.
pub(crate) fn owner(name: &OsStr) -> Option<u32> {
    let rest = name
        .as_bytes()
        .strip_prefix(b".")?
        .strip_suffix(SUFFIX.as_bytes())?;
    let dot = rest.iter().rposition(|&b| b == b'.')?;
    let (pid, n) = std::str::from_utf8(&rest[dot + 1..])
        .ok()?
        .split_once('-')?;
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// Deletes the stale temporaries of relief's naming in `dir` (see [`STALE_AFTER`]); returns
/// how many. Without `/proc` no process can be known dead, and nothing is deleted.
pub(crate) fn sweep_stale(dir: &Path) -> usize {
    if !Path::new("/proc/self").exists() {
        return 0;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let me = std::process::id();
    let mut swept = 0;
    for entry in entries.flatten() {
        let Some(pid) = owner(&entry.file_name()) else {
            continue;
        };
        if pid == me || Path::new(&format!("/proc/{pid}")).exists() {
            continue;
        }
        // Not followed: a link of this name is not one of relief's files.
        let Ok(meta) = entry.metadata() else {
            continue;
        };
        let old = meta
            .modified()
            .ok()
            .and_then(|m| m.elapsed().ok())
            .is_some_and(|age| age >= STALE_AFTER);
        if meta.is_file() && old && std::fs::remove_file(entry.path()).is_ok() {
            swept += 1;
        }
    }
    swept
}

/// An unnamed file in `dir`, or `None` where the system or file system cannot make one (or
/// there is no `/proc` to link it into place through).
pub(crate) fn open_unnamed(dir: &Path) -> Option<File> {
    if !Path::new("/proc/self/fd").exists() {
        return None;
    }
    OpenOptions::new()
        .write(true)
        .mode(0o666)
        .custom_flags(libc::O_TMPFILE)
        .open(dir)
        .ok()
}

/// Gives the unnamed `file` the name `at`.
#[allow(unsafe_code)]
pub(crate) fn link_unnamed(file: &File, at: &Path) -> std::io::Result<()> {
    let from = CString::new(format!("/proc/self/fd/{}", file.as_raw_fd()))?;
    let to = CString::new(at.as_os_str().as_bytes())?;
    // SAFETY: both are NUL-terminated strings that live until the call returns.
    let r = unsafe {
        libc::linkat(
            libc::AT_FDCWD,
            from.as_ptr(),
            libc::AT_FDCWD,
            to.as_ptr(),
            libc::AT_SYMLINK_FOLLOW,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// Clears `O_NONBLOCK` on `file` (a FIFO opened without waiting, written to blocking).
#[allow(unsafe_code)]
pub(crate) fn set_blocking(file: &File) -> std::io::Result<()> {
    let fd = file.as_raw_fd();
    // SAFETY: fcntl on a descriptor this function's caller owns, with integer arguments only.
    let r = unsafe {
        let flags = libc::fcntl(fd, libc::F_GETFL);
        if flags < 0 {
            flags
        } else {
            libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK)
        }
    };
    if r < 0 {
        Err(std::io::Error::last_os_error())
    } else {
        Ok(())
    }
}

/// Swaps the directory entries `a` and `b` in one step (`renameat2` with `RENAME_EXCHANGE`):
/// both must exist. Lets a set of outputs be put in place one by one and still be undone.
#[allow(unsafe_code)]
pub(crate) fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    rename2(a, b, libc::RENAME_EXCHANGE)
}

/// Renames `from` to `to` unless `to` exists.
#[allow(unsafe_code)]
pub(crate) fn rename_new(from: &Path, to: &Path) -> std::io::Result<()> {
    rename2(from, to, libc::RENAME_NOREPLACE)
}

#[allow(unsafe_code)]
fn rename2(a: &Path, b: &Path, flags: libc::c_uint) -> std::io::Result<()> {
    let a = CString::new(a.as_os_str().as_bytes())?;
    let b = CString::new(b.as_os_str().as_bytes())?;
    // SAFETY: both are NUL-terminated strings that live until the call returns.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            flags,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}
