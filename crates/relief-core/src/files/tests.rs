use std::io::Write;
use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
use std::path::Path;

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
    let mut f = AtomicFile::create_in(&p, false).unwrap();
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

/// Abandoning is for the end of a process: tested in a process of its own.
mod abandon_tests {
    #[test]
    fn abandoning_removes_unfinished_files_and_refuses_commits() {
        if std::env::var_os("RELIEF_ABANDON_CHILD").is_none() {
            let exe = std::env::current_exe().unwrap();
            let out = std::process::Command::new(exe)
                .args([
                    "--exact",
                    "files::tests::abandon_tests::abandoning_removes_unfinished_files_and_refuses_commits",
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
        let mut f = crate::files::AtomicFile::create_in(&p, false).unwrap();
        f.write_all(b"partial").unwrap();
        assert_eq!(crate::files::abandon_in_flight(), 1);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        let e = f.commit().unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::Interrupted);
        assert!(!p.exists());
        let e = crate::files::write_atomic(&p, b"late").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::Interrupted);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}

#[test]
fn an_unnamed_temporary_is_invisible_until_committed() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("out.bin");
    let mut f = AtomicFile::create(&p).unwrap();
    f.write_all(b"data").unwrap();
    if temp::open_unnamed(dir.path()).is_some() {
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
    }
    f.commit().unwrap();
    assert_eq!(names(dir.path()), ["out.bin"]);
    assert_eq!(std::fs::read(&p).unwrap(), b"data");
}

/// A process killed by SIGKILL while it writes (no handler runs) leaves no file behind.
#[test]
fn sigkill_while_writing_leaves_nothing() {
    if let Some(dir) = std::env::var_os("RELIEF_SIGKILL_CHILD") {
        let mut f = AtomicFile::create(&Path::new(&dir).join("out.bin")).unwrap();
        f.write_all(&[7; 4096]).unwrap();
        f.flush().unwrap();
        println!("writing");
        std::io::stdout().flush().unwrap();
        std::thread::sleep(std::time::Duration::from_secs(60));
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    if temp::open_unnamed(dir.path()).is_none() {
        return; // the file system cannot make unnamed files: see the sweep test
    }
    let mut child = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "files::tests::sigkill_while_writing_leaves_nothing",
            "--nocapture",
        ])
        .env("RELIEF_SIGKILL_CHILD", dir.path())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    while !line.contains("writing") {
        line.clear();
        let n = std::io::BufRead::read_line(&mut out, &mut line).unwrap();
        assert!(n > 0, "the child ended before writing");
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
}

#[test]
fn temporary_names_stay_short_and_are_recognised() {
    let long = "n".repeat(250) + ".png";
    let name = temp::temp_name(std::ffi::OsStr::new(&long), 4_000_000_000, u64::MAX);
    assert!(name.len() <= 255, "{}", name.len());
    assert_eq!(temp::owner(&name), Some(4_000_000_000));
    for other in [
        ".out.png.12-0.tmp",
        "out.png.12-0.relief.tmp",
        ".a.x-0.relief.tmp",
    ] {
        assert_eq!(temp::owner(std::ffi::OsStr::new(other)), None, "{other}");
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join(&long);
    let mut f = AtomicFile::create_in(&p, false).unwrap();
    f.write_all(b"named").unwrap();
    f.commit().unwrap();
    write_atomic(&p, b"unnamed").unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), b"unnamed");
    assert_eq!(names(dir.path()), [long]);
}

#[test]
fn stale_temporaries_of_dead_processes_are_swept() {
    let dir = tempfile::tempdir().unwrap();
    let old = std::time::SystemTime::now() - temp::STALE_AFTER * 2;
    let make = |name: &str, mtime: std::time::SystemTime| {
        let f = File::create(dir.path().join(name)).unwrap();
        f.set_modified(mtime).unwrap();
    };
    // A dead process's old temporary goes; a young one, a live process's and a stranger stay.
    make(".out.png.4000000000-0.relief.tmp", old);
    make(
        ".out.png.4000000001-0.relief.tmp",
        std::time::SystemTime::now(),
    );
    make(".out.png.1-0.relief.tmp", old);
    make(".notes.4000000000-0.tmp", old);
    let mut f = AtomicFile::create_in(&dir.path().join("new.png"), false).unwrap();
    f.write_all(b"x").unwrap();
    f.commit().unwrap();
    assert_eq!(
        names(dir.path()),
        [
            ".notes.4000000000-0.tmp",
            ".out.png.1-0.relief.tmp",
            ".out.png.4000000001-0.relief.tmp",
            "new.png"
        ]
    );
}

#[test]
fn no_output_replaces_an_input_by_any_name() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.bin");
    std::fs::write(&input, b"input").unwrap();
    let hard = dir.path().join("hard.bin");
    std::fs::hard_link(&input, &hard).unwrap();
    let soft = dir.path().join("soft.bin");
    std::os::unix::fs::symlink(&input, &soft).unwrap();
    assert!(input_at(&input).is_none());
    assert_eq!(read_input(&input).unwrap(), b"input");
    for p in [&input, &hard, &soft, &dir.path().join(".").join("in.bin")] {
        assert_eq!(input_at(p).as_deref(), Some(input.as_path()), "{p:?}");
        let e = write_atomic(p, b"output").unwrap_err();
        assert!(e.to_string().contains("also an input"), "{p:?}: {e}");
    }
    assert!(same_file(&input, &hard));
    assert_eq!(std::fs::read(&input).unwrap(), b"input");
    write_atomic(&dir.path().join("other.bin"), b"fine").unwrap();
}

#[test]
fn an_input_is_checked_on_the_handle_it_is_read_from() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real.bin");
    std::fs::write(&real, b"abc").unwrap();
    let link = dir.path().join("link.bin");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let f = InputFile::open(&link).unwrap();
    assert_eq!(f.len(), 3);
    // Swapping the link after the open changes nothing: the handle is the file checked.
    std::fs::remove_file(&link).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    assert_eq!(
        f.real_path().unwrap(),
        std::fs::canonicalize(&real).unwrap()
    );
    assert_eq!(f.read_all().unwrap(), b"abc");
    let e = InputFile::open(&link).unwrap_err();
    assert_eq!(e.to_string(), "it is not a regular file");
}

#[test]
fn a_fifo_without_a_reader_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.fifo");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    if !made {
        return;
    }
    let e = write_atomic(&fifo, b"x").unwrap_err();
    assert_eq!(e.to_string(), "it is a FIFO that no process is reading");
    // Opening a FIFO for reading without blocking makes a reader.
    let mut reader = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(&fifo)
        .unwrap();
    write_atomic(&fifo, b"through the fifo").unwrap();
    let mut got = String::new();
    std::io::Read::read_to_string(&mut reader, &mut got).unwrap();
    assert_eq!(got, "through the fifo");
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn several_outputs_are_written_all_or_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first.png");
    let third = dir.path().join("third.png");
    std::fs::write(&third, b"old").unwrap();
    let outputs: [(&Path, &[u8]); 3] = [
        (&first, b"one"),
        (Path::new("/dev/full"), b"two"),
        (&third, b"three"),
    ];
    let (i, e) = write_all_atomic(&outputs).unwrap_err();
    assert_eq!((i, e.raw_os_error()), (1, Some(libc::ENOSPC)), "{e}");
    assert_eq!(names(dir.path()), ["third.png"]);
    assert_eq!(std::fs::read(&third).unwrap(), b"old");
    let missing = dir.path().join("no/such/second.png");
    let (i, _) = write_all_atomic(&[(&first, b"one"), (&missing, b"two")]).unwrap_err();
    assert_eq!(i, 1);
    assert_eq!(names(dir.path()), ["third.png"]);
    write_all_atomic(&[(&first, b"one"), (&third, b"three")]).unwrap();
    assert_eq!(std::fs::read(&third).unwrap(), b"three");
    assert_eq!(names(dir.path()), ["first.png", "third.png"]);
}

#[test]
fn a_set_failing_while_put_in_place_puts_back_what_it_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, c) = (
        dir.path().join("a.png"),
        dir.path().join("b.png"),
        dir.path().join("c.png"),
    );
    std::fs::write(&a, b"old a").unwrap();
    let mut outputs = Vec::new();
    for (path, bytes) in [(&a, b"new a"), (&b, b"new b"), (&c, b"new c")] {
        let mut f = OutputFile::create(path).unwrap();
        f.write_all(bytes).unwrap();
        outputs.push(f);
    }
    // Written and synced, then the third target turns into a folder before it is renamed.
    std::fs::create_dir(&c).unwrap();
    let (i, e) = commit_all(outputs).unwrap_err();
    assert_eq!((i, e.kind()), (2, std::io::ErrorKind::IsADirectory), "{e}");
    assert_eq!(
        std::fs::read(&a).unwrap(),
        b"old a",
        "the replaced file is back"
    );
    assert!(!b.exists(), "the created file is gone again");
    assert_eq!(
        names(dir.path()),
        ["a.png", "c.png"],
        "no temporary is left"
    );

    std::fs::remove_dir(&c).unwrap();
    let mut outputs = Vec::new();
    for (path, bytes) in [(&a, b"new a"), (&b, b"new b")] {
        let mut f = OutputFile::create(path).unwrap();
        f.write_all(bytes).unwrap();
        outputs.push(f);
    }
    commit_all(outputs).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), b"new a");
    assert_eq!(std::fs::read(&b).unwrap(), b"new b");
    assert_eq!(names(dir.path()), ["a.png", "b.png"]);
}
