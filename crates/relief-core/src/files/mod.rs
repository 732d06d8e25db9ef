//! Reading input files safely and writing output files so that a crash, a full disk or an
//! interruption never leaves a half-written one, and no output replaces an input.
//!
//! Every input is read through [`InputFile`] (open once, check the handle, read from it),
//! which remembers the file: an output that leads to any of them, by any path or link, is
//! refused ([`input_at`]).
//!
//! Every output goes through [`write_atomic`] or [`write_all_atomic`] (or [`AtomicFile`]): a
//! temporary file in the target's folder, flushed to disk, then renamed over the target (the
//! private `temp` module makes the temporary). While it has a name the temporary file is listed
//! in a process-wide registry, so a signal handler can delete whatever is unfinished with
//! [`abandon_in_flight`] before the process exits.
//!
//! What an output path may be:
//! * `-`, or a path that is the same file as standard output (`/dev/stdout`): the bytes go to
//!   standard output, and [`stdout_carries_data`] turns true so status lines go elsewhere.
//! * A FIFO: written directly if a process is reading it; refused, rather than waited on, if
//!   none is.
//! * Another non-regular file (a device such as `/dev/null` or `/dev/full`): written directly,
//!   never replaced.
//! * A directory, or a file this run has read: refused.
//! * Anything else: written atomically.

mod inputs;
mod temp;
#[cfg(test)]
mod tests;

use std::fs::File;
use std::io::Write;
use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

pub use inputs::{InputFile, MAX_INPUT_BYTES, check_input_file, input_at, read_input, same_file};

/// Temporary files not yet renamed into place; `None` once [`abandon_in_flight`] ran, after
/// which no output may be committed.
static IN_FLIGHT: Mutex<Option<Vec<PathBuf>>> = Mutex::new(Some(Vec::new()));
static NEXT_ID: AtomicU64 = AtomicU64::new(0);
static STDOUT_DATA: AtomicBool = AtomicBool::new(false);
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Whether writing an output to standard output failed because its reader had gone (a
/// broken pipe), however the error was wrapped on its way up.
pub fn stdout_closed() -> bool {
    STDOUT_CLOSED.load(Ordering::Relaxed)
}

fn note_stdout<T>(r: std::io::Result<T>) -> std::io::Result<T> {
    if let Err(e) = &r
        && e.kind() == std::io::ErrorKind::BrokenPipe
    {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
    }
    r
}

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

/// Whether an output of this process is standard output (`-o -`, `-o /dev/stdout`), or a
/// caller declared it will be ([`claim_stdout`]): status lines then belong on stderr.
pub fn stdout_carries_data() -> bool {
    STDOUT_DATA.load(Ordering::Relaxed)
}

/// Declares, before any status line is printed, that `output` will be standard output if it
/// is; returns whether it is.
pub fn claim_stdout(output: &Path) -> bool {
    let is = is_stdout(output);
    if is {
        STDOUT_DATA.store(true, Ordering::Relaxed);
    }
    is
}

/// Whether `path` is `-` or the very file standard output is (by device and inode).
pub fn is_stdout(path: &Path) -> bool {
    if path.as_os_str() == "-" {
        return true;
    }
    use std::os::fd::AsFd;
    let Ok(fd) = std::io::stdout().as_fd().try_clone_to_owned() else {
        return false;
    };
    match (File::from(fd).metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => inputs::FileId::of(&a) == inputs::FileId::of(&b),
        _ => false,
    }
}

fn refuse_input() -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::AlreadyExists,
        "it is also an input of this run; refusing to overwrite it",
    )
}

/// An output file being written: a temporary file until [`AtomicFile::commit`] renames it
/// over the target. Dropping it uncommitted deletes the temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    file: Option<File>,
    /// The temporary's name: taken only at commit when the file is unnamed.
    tmp: PathBuf,
    named: bool,
    target: PathBuf,
}

impl AtomicFile {
    /// Creates the temporary file in the folder of `path` (or of the file a link at `path`
    /// points to). Refuses a target that is one of this run's inputs.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        Self::create_in(path, true)
    }

    /// [`AtomicFile::create`], with an unnamed temporary only if `unnamed` (and possible).
    fn create_in(path: &Path, unnamed: bool) -> std::io::Result<Self> {
        let target = follow_links(path)?;
        if input_at(&target).is_some() {
            return Err(refuse_input());
        }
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
        let id = NEXT_ID.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(temp::temp_name(name, std::process::id(), id));
        // Leftovers of killed runs (of older versions, or of a file system without unnamed
        // files) go whichever temporary this run makes.
        temp::sweep_stale(&dir);
        if let Some(file) = unnamed.then(|| temp::open_unnamed(&dir)).flatten() {
            return Ok(Self {
                file: Some(file),
                tmp,
                named: false,
                target,
            });
        }
        let mut guard = in_flight();
        let Some(list) = guard.as_mut() else {
            return Err(interrupted());
        };
        // Registered before it exists, so that no moment passes with an unlisted file.
        list.push(tmp.clone());
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp);
        if file.is_err() {
            list.retain(|p| p != &tmp);
        }
        Ok(Self {
            file: Some(file?),
            tmp,
            named: true,
            target,
        })
    }

    /// Writes the data to disk, so that a later failure elsewhere can still abandon it.
    fn sync(&mut self) -> std::io::Result<()> {
        self.file.as_mut().expect("open until committed").sync_all()
    }

    /// Flushes the data to disk and renames the file into place.
    pub fn commit(mut self) -> std::io::Result<()> {
        self.sync()?;
        self.rename_into_place()
    }

    fn rename_into_place(&mut self) -> std::io::Result<()> {
        self.name_it()?;
        let mut guard = in_flight();
        let Some(list) = guard.as_mut() else {
            return Err(interrupted());
        };
        std::fs::rename(&self.tmp, &self.target)?;
        list.retain(|p| p != &self.tmp);
        Ok(())
    }

    /// Refuses a target that has become an input, and gives an unnamed temporary its name: the
    /// steps of putting a file in place that can fail for reasons of the file system.
    fn name_it(&mut self) -> std::io::Result<()> {
        if input_at(&self.target).is_some() {
            return Err(refuse_input());
        }
        let Some(file) = self.file.take() else {
            return Ok(());
        };
        let mut guard = in_flight();
        let Some(list) = guard.as_mut() else {
            return Err(interrupted());
        };
        if !self.named {
            list.push(self.tmp.clone());
            if let Err(e) = temp::link_unnamed(&file, &self.tmp) {
                list.retain(|p| p != &self.tmp);
                self.file = Some(file);
                return Err(e);
            }
            self.named = true;
        }
        Ok(())
    }

    /// Puts the named temporary in place so that [`AtomicFile::undo`] can reverse it: a file
    /// it replaces is swapped to the temporary's name (and deleted with it when this is
    /// dropped) rather than unlinked.
    fn swap_in(&mut self) -> std::io::Result<Placed> {
        let mut guard = in_flight();
        let Some(list) = guard.as_mut() else {
            return Err(interrupted());
        };
        match std::fs::symlink_metadata(&self.target) {
            Ok(m) if m.is_dir() => return Err(std::io::ErrorKind::IsADirectory.into()),
            Ok(_) => match temp::exchange(&self.tmp, &self.target) {
                Ok(()) => return Ok(Placed::Swapped),
                // A file system without exchange: replaced for good, as a lone commit is.
                Err(e) if e.raw_os_error() == Some(libc::EINVAL) => {}
                Err(e) => return Err(e),
            },
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                temp::rename_new(&self.tmp, &self.target)?;
                list.retain(|p| p != &self.tmp);
                return Ok(Placed::Created);
            }
            Err(e) => return Err(e),
        }
        std::fs::rename(&self.tmp, &self.target)?;
        list.retain(|p| p != &self.tmp);
        Ok(Placed::Replaced)
    }

    /// Reverses [`AtomicFile::swap_in`] as far as it can.
    fn undo(&mut self, placed: Placed) {
        match placed {
            Placed::Swapped => {
                temp::exchange(&self.tmp, &self.target).ok();
            }
            Placed::Created => {
                std::fs::remove_file(&self.target).ok();
            }
            Placed::Replaced => {}
        }
    }
}

/// How [`AtomicFile::swap_in`] put a file in place.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Placed {
    /// The previous file now has the temporary's name.
    Swapped,
    /// There was no previous file.
    Created,
    /// The previous file is gone (no exchange on this file system).
    Replaced,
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

/// Where one output's bytes go (see the [module docs](self) for the rule).
#[derive(Debug)]
enum Sink {
    Stdout,
    Direct(File),
    Atomic(AtomicFile),
}

fn open_sink(path: &Path) -> std::io::Result<Sink> {
    if is_stdout(path) {
        STDOUT_DATA.store(true, Ordering::Relaxed);
        return Ok(Sink::Stdout);
    }
    if input_at(path).is_some() {
        return Err(refuse_input());
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "it is a directory",
        )),
        Ok(m) if m.file_type().is_fifo() => {
            // Opening a FIFO for writing waits for a reader, perhaps forever: don't.
            let f = std::fs::OpenOptions::new()
                .write(true)
                .custom_flags(libc::O_NONBLOCK)
                .open(path)
                .map_err(|e| match e.raw_os_error() {
                    Some(libc::ENXIO) => std::io::Error::new(
                        std::io::ErrorKind::WouldBlock,
                        "it is a FIFO that no process is reading",
                    ),
                    _ => e,
                })?;
            temp::set_blocking(&f)?;
            Ok(Sink::Direct(f))
        }
        // Renaming over a device would replace the device rather than write to it.
        Ok(m) if !m.is_file() => Ok(Sink::Direct(
            std::fs::OpenOptions::new().write(true).open(path)?,
        )),
        _ => Ok(Sink::Atomic(AtomicFile::create(path)?)),
    }
}

/// An output written as its data comes (a large image a band of rows at a time), under the
/// rules of the [module docs](self): standard output, a FIFO or a device written directly, a
/// regular file through an [`AtomicFile`].
#[derive(Debug)]
pub struct OutputFile(Sink);

impl OutputFile {
    /// Opens `path` for writing as the [module docs](self) describe: directly for streams and
    /// devices, atomically for regular files.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        open_sink(path).map(Self)
    }

    /// Puts the finished file in place (or flushes a direct one).
    pub fn commit(self) -> std::io::Result<()> {
        commit_all(vec![self]).map_err(|(_, e)| e)
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.0 {
            Sink::Stdout => note_stdout(std::io::stdout().write(buf)),
            Sink::Direct(f) => f.write(buf),
            Sink::Atomic(f) => f.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.0 {
            Sink::Stdout => note_stdout(std::io::stdout().flush()),
            Sink::Direct(f) => f.flush(),
            Sink::Atomic(f) => f.flush(),
        }
    }
}

/// Finishes several outputs all or nothing: every regular file goes to disk first, the direct
/// ones are flushed, and only when all of that worked are the temporaries put into place, each
/// swapped with the file it replaces so that a failure part-way swaps the earlier ones back.
/// The error gives the index of the output that failed; on any error no regular file has been
/// replaced (except on a file system that cannot exchange two names, where a failure in the
/// last step leaves the outputs before it).
pub fn commit_all(outputs: Vec<OutputFile>) -> Result<(), (usize, std::io::Error)> {
    let mut sinks: Vec<Sink> = outputs.into_iter().map(|o| o.0).collect();
    for (i, sink) in sinks.iter_mut().enumerate() {
        let done = match sink {
            Sink::Atomic(f) => f.flush().and_then(|()| f.sync()),
            Sink::Direct(f) => f.flush(),
            Sink::Stdout => note_stdout(std::io::stdout().flush()),
        };
        done.map_err(|e| (i, e))?;
    }
    for (i, sink) in sinks.iter_mut().enumerate() {
        if let Sink::Atomic(f) = sink {
            f.name_it().map_err(|e| (i, e))?;
        }
    }
    // Put in place one by one; a failure (the target turned into a folder meanwhile, say)
    // swaps the earlier ones back, so the set is still all or nothing.
    let mut placed = Vec::with_capacity(sinks.len());
    for i in 0..sinks.len() {
        if let Sink::Atomic(f) = &mut sinks[i] {
            match f.swap_in() {
                Ok(p) => placed.push((i, p)),
                Err(e) => {
                    for (j, p) in placed.into_iter().rev() {
                        if let Sink::Atomic(f) = &mut sinks[j] {
                            f.undo(p);
                        }
                    }
                    return Err((i, e));
                }
            }
        }
    }
    Ok(())
}

/// Writes `bytes` to `path`: atomically for a regular file (readers see the old file or the
/// new one, never a torn one), directly for standard output, a FIFO or a device; see the
/// [module docs](self).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_all_atomic(&[(path, bytes)]).map_err(|(_, e)| e)
}

/// Writes several outputs all or nothing: every regular file's bytes go to its temporary file
/// first, then the direct outputs are written, and only when all of that worked are the
/// temporaries renamed into place ([`commit_all`]). A failure (a full disk on the third file,
/// say) leaves none of the regular files written or changed; the error gives the index of the
/// output that failed.
pub fn write_all_atomic(outputs: &[(&Path, &[u8])]) -> Result<(), (usize, std::io::Error)> {
    let mut files = Vec::with_capacity(outputs.len());
    for (i, (path, _)) in outputs.iter().enumerate() {
        files.push(OutputFile::create(path).map_err(|e| (i, e))?);
    }
    // Regular files first: a failure there leaves the direct outputs unwritten too.
    for direct in [false, true] {
        for (i, (f, (_, bytes))) in files.iter_mut().zip(outputs).enumerate() {
            if matches!(f.0, Sink::Atomic(_)) != direct {
                f.write_all(bytes).map_err(|e| (i, e))?;
            }
        }
    }
    commit_all(files)
}
