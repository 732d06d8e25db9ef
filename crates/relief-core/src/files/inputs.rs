//! Input files: opened once, checked on the opened handle, read from that handle, and
//! remembered so that no output of the same run can replace one.
//!
//! Checking a path and then opening it again leaves a gap in which the path can be swapped (a
//! regular file for a FIFO, or for a link out of the asset folder). [`InputFile`] opens first
//! and checks what was opened: its type and size by `fstat`, its real location by the
//! descriptor's own link in `/proc/self/fd`.

use std::fs::{File, Metadata, OpenOptions};
use std::io::Read;
use std::os::fd::AsRawFd;
use std::os::unix::fs::{MetadataExt, OpenOptionsExt};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Input files larger than this are refused before reading (no image or model relief reads
/// comes close; a device or a runaway file could fill memory).
pub const MAX_INPUT_BYTES: u64 = 4 << 30;

/// A file's identity: the same for every path (links, hard links, `..`) that leads to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct FileId {
    dev: u64,
    ino: u64,
}

impl FileId {
    pub(crate) fn of(meta: &Metadata) -> Self {
        Self {
            dev: meta.dev(),
            ino: meta.ino(),
        }
    }
}

/// An input as remembered: its identity and its inode's change time. A deleted input's inode
/// number can be reused by a new file, which has a new change time; so a file with the same
/// identity but another change time is not that input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Seen {
    id: FileId,
    ctime: (i64, i64),
}

impl Seen {
    fn of(meta: &Metadata) -> Self {
        Self {
            id: FileId::of(meta),
            ctime: (meta.ctime(), meta.ctime_nsec()),
        }
    }
}

/// Every file this process has opened as an input, with the path it was opened by.
static INPUTS: Mutex<Vec<(Seen, PathBuf)>> = Mutex::new(Vec::new());

fn inputs() -> MutexGuard<'static, Vec<(Seen, PathBuf)>> {
    INPUTS.lock().unwrap_or_else(|e| e.into_inner())
}

/// The input (as the path it was opened by) that `path` leads to, if `path` names a file this
/// process has read as an input. Compared by device and inode, so any spelling, symbolic link
/// or hard link of an input is recognised.
pub fn input_at(path: &Path) -> Option<PathBuf> {
    let id = Seen::of(&std::fs::metadata(path).ok()?);
    inputs()
        .iter()
        .find(|(i, _)| *i == id)
        .map(|(_, p)| p.clone())
}

/// An input file, open and checked: a regular file of at most [`MAX_INPUT_BYTES`].
#[derive(Debug)]
pub struct InputFile {
    file: File,
    len: u64,
    path: PathBuf,
}

impl InputFile {
    /// Opens `path` for reading without blocking (a FIFO would otherwise wait for a writer),
    /// then refuses what was opened unless it is a regular file small enough to read.
    pub fn open(path: &Path) -> std::io::Result<Self> {
        let file = OpenOptions::new()
            .read(true)
            .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
            .open(path)?;
        let meta = file.metadata()?;
        let what = if meta.is_dir() {
            "it is a directory"
        } else if !meta.is_file() {
            "it is not a regular file"
        } else if meta.len() > MAX_INPUT_BYTES {
            "it is larger than 4 GiB"
        } else {
            inputs().push((Seen::of(&meta), path.to_path_buf()));
            return Ok(Self {
                file,
                len: meta.len(),
                path: path.to_path_buf(),
            });
        };
        Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, what))
    }

    /// Its size in bytes when it was opened.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether it was empty when opened.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Where the opened file really is, whatever links led to it: the descriptor's link in
    /// `/proc/self/fd`, or, without `/proc`, the canonical path, if it still leads to the
    /// same file.
    pub fn real_path(&self) -> std::io::Result<PathBuf> {
        let link = format!("/proc/self/fd/{}", self.file.as_raw_fd());
        if let Ok(p) = std::fs::read_link(link)
            && p.is_absolute()
        {
            return Ok(p);
        }
        let canonical = std::fs::canonicalize(&self.path)?;
        if FileId::of(&std::fs::metadata(&canonical)?) == FileId::of(&self.file.metadata()?) {
            Ok(canonical)
        } else {
            Err(std::io::Error::other(
                "the file was replaced while it was opened",
            ))
        }
    }

    /// Reads the whole file from the handle opened.
    pub fn read_all(self) -> std::io::Result<Vec<u8>> {
        let mut bytes = Vec::with_capacity(self.len as usize);
        // A file that grows while it is read still stops at the limit.
        self.file
            .take(MAX_INPUT_BYTES + 1)
            .read_to_end(&mut bytes)?;
        if bytes.len() as u64 > MAX_INPUT_BYTES {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "it is larger than 4 GiB",
            ));
        }
        Ok(bytes)
    }

    /// The open handle, for readers that stream (image headers).
    pub fn into_file(self) -> File {
        self.file
    }
}

/// Reads a whole input file through [`InputFile`].
pub fn read_input(path: &Path) -> std::io::Result<Vec<u8>> {
    InputFile::open(path)?.read_all()
}

/// Checks that `path` is a regular file that can be read in one go (see [`InputFile::open`]);
/// returns its size.
pub fn check_input_file(path: &Path) -> std::io::Result<u64> {
    InputFile::open(path).map(|f| f.len())
}

/// Whether `a` and `b` name the same existing file (by device and inode: through links, hard
/// links and `..`). A path that does not exist yet is the same as no existing file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(a), Ok(b)) => FileId::of(&a) == FileId::of(&b),
        _ => false,
    }
}
