//! Where a file named inside a model or scene may be read from.
//!
//! A model or scene file is untrusted input: a texture URI like `../../home/user/.ssh/id_rsa` or
//! `/etc/passwd` must not make relief read (and then display) files outside the folder the user
//! opened. Every reference is checked twice: lexically, after resolving `.` and `..` against
//! the referencing file's folder, and again after canonicalisation, so that a symlink inside the
//! folder pointing outside it is caught as well. The folder is the one of the file the user
//! opened (the *asset root*); models referenced by a scene file share the scene's root.
//!
//! A path checked now may be swapped before it is read (a file for a link out of the folder).
//! So every referenced file is read through [`AssetRoot::read`]: opened once, the opened
//! handle's real location checked against the root, and the bytes read from that handle.

use std::path::{Component, Path, PathBuf};

use super::LoadError;

/// The folder every reference must stay inside, unless outside paths are allowed.
#[derive(Debug, Clone)]
pub(crate) struct AssetRoot {
    lexical: PathBuf,
    canonical: PathBuf,
    allow_outside: bool,
    /// The file the root was made for: the user named it, so it may be a link to anywhere.
    opened: PathBuf,
}

impl AssetRoot {
    /// The root for an opened file: its folder.
    pub(crate) fn for_file(path: &Path, allow_outside: bool) -> Result<Self, LoadError> {
        let dir = absolute(path.parent().unwrap_or(Path::new("")));
        let canonical = std::fs::canonicalize(&dir).map_err(|source| LoadError::Io {
            path: dir.display().to_string(),
            source,
        })?;
        Ok(Self {
            lexical: normalize(&dir),
            canonical,
            allow_outside,
            opened: path.to_path_buf(),
        })
    }

    /// Reads `path` (the file opened, or one [`resolve`](Self::resolve) returned) from one
    /// handle whose real location is checked to be inside the root. `referenced_by` names
    /// the file that referenced it, for the error.
    pub(crate) fn read(&self, path: &Path, referenced_by: &str) -> Result<Vec<u8>, LoadError> {
        let io = |source| LoadError::Io {
            path: path.display().to_string(),
            source,
        };
        let file = crate::files::InputFile::open(path).map_err(io)?;
        if !self.allow_outside && path != self.opened {
            let real = file.real_path().map_err(io)?;
            if !real.starts_with(&self.canonical) {
                return Err(LoadError::OutsideAssetFolder {
                    file: referenced_by.to_owned(),
                    reference: path.display().to_string(),
                    root: self.lexical.display().to_string(),
                });
            }
        }
        file.read_all().map_err(io)
    }

    /// Resolves `reference`, written in `referencing_file`, to an existing file. The path
    /// returned is lexical (it keeps the user's spelling of the root) and absolute.
    ///
    /// `what` names the kind of file in the error ("texture", "buffer", "material library").
    pub(crate) fn resolve(
        &self,
        referencing_file: &Path,
        reference: &str,
        what: &'static str,
    ) -> Result<PathBuf, LoadError> {
        let shown = referencing_file.display().to_string();
        if reference.trim().is_empty() {
            return Err(LoadError::Invalid {
                file: shown,
                element: what.to_owned(),
                message: "empty file name".to_owned(),
            });
        }
        let outside = || LoadError::OutsideAssetFolder {
            file: shown.clone(),
            reference: crate::text::quoted(reference),
            root: self.lexical.display().to_string(),
        };
        let rel = Path::new(reference);
        if !self.allow_outside && (rel.has_root() || rel.is_absolute()) {
            return Err(outside());
        }
        let dir = absolute(referencing_file.parent().unwrap_or(Path::new("")));
        let joined = normalize(&dir.join(rel));
        // A path that came out of an earlier resolution may already be canonical.
        let inside = joined.starts_with(&self.lexical) || joined.starts_with(&self.canonical);
        if !self.allow_outside && !inside {
            return Err(outside());
        }
        let canonical = match std::fs::canonicalize(&joined) {
            Ok(p) => p,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(LoadError::Missing {
                    file: shown,
                    what,
                    reference: crate::text::quoted(reference),
                    path: joined.display().to_string(),
                });
            }
            Err(source) => {
                return Err(LoadError::Io {
                    path: joined.display().to_string(),
                    source,
                });
            }
        };
        if !self.allow_outside && !canonical.starts_with(&self.canonical) {
            return Err(outside());
        }
        if !canonical.is_file() {
            return Err(LoadError::Invalid {
                file: shown,
                element: format!("{what} {}", crate::text::quoted(reference)),
                message: "is not a file".to_owned(),
            });
        }
        Ok(joined)
    }
}

fn absolute(path: &Path) -> PathBuf {
    let path = if path.as_os_str().is_empty() {
        Path::new(".")
    } else {
        path
    };
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Resolves `.` and `..` without touching the file system. `..` at the file-system root stays
/// there, as the operating system does.
fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// Decodes `%XX` escapes of a URI reference (glTF URIs are RFC 3986 references).
pub(crate) fn percent_decode(uri: &str) -> Result<String, String> {
    if !uri.contains('%') {
        return Ok(uri.to_owned());
    }
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape in URI {uri}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("URI {uri} does not decode to UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_resolves_dots() {
        assert_eq!(
            normalize(Path::new("/a/b/../c/./d")),
            PathBuf::from("/a/c/d")
        );
        assert_eq!(normalize(Path::new("/a/../../x")), PathBuf::from("/x"));
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("my%20tex.png").unwrap(), "my tex.png");
        assert_eq!(percent_decode("plain.png").unwrap(), "plain.png");
        assert!(percent_decode("bad%2").is_err());
        assert!(percent_decode("bad%zz").is_err());
        assert!(percent_decode("%ff%fe").is_err());
    }

    #[test]
    fn references_stay_inside_the_root() {
        let dir = tempfile::tempdir().unwrap();
        let base = dir.path().join("asset");
        std::fs::create_dir_all(base.join("tex")).unwrap();
        std::fs::write(base.join("tex/a.png"), b"x").unwrap();
        std::fs::write(dir.path().join("secret.png"), b"x").unwrap();
        let model = base.join("m.gltf");
        let root = AssetRoot::for_file(&model, false).unwrap();
        let ok = root.resolve(&model, "tex/./a.png", "texture").unwrap();
        assert!(ok.ends_with("tex/a.png"));
        for bad in ["../secret.png", "tex/../../secret.png"] {
            let e = root.resolve(&model, bad, "texture").unwrap_err();
            assert!(
                matches!(e, LoadError::OutsideAssetFolder { .. }),
                "{bad}: {e}"
            );
        }
        let abs = dir.path().join("secret.png");
        let e = root
            .resolve(&model, abs.to_str().unwrap(), "texture")
            .unwrap_err();
        assert!(matches!(e, LoadError::OutsideAssetFolder { .. }), "{e}");
        let e = root
            .resolve(&model, "tex/missing.png", "texture")
            .unwrap_err();
        assert!(
            e.to_string().contains("missing texture tex/missing.png"),
            "{e}"
        );

        let open = AssetRoot::for_file(&model, true).unwrap();
        assert!(open.resolve(&model, "../secret.png", "texture").is_ok());
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_out_of_the_root_is_caught_after_canonicalisation() {
        let dir = tempfile::tempdir().unwrap();
        let base = dir.path().join("asset");
        std::fs::create_dir_all(&base).unwrap();
        std::fs::write(dir.path().join("secret.png"), b"x").unwrap();
        std::os::unix::fs::symlink(dir.path().join("secret.png"), base.join("link.png")).unwrap();
        let model = base.join("m.obj");
        let root = AssetRoot::for_file(&model, false).unwrap();
        let e = root.resolve(&model, "link.png", "texture").unwrap_err();
        assert!(matches!(e, LoadError::OutsideAssetFolder { .. }), "{e}");
    }

    /// A file that flips between a regular file and a link out of the folder, thousands of
    /// times while it is loaded: what is read is always the inside file, or an error.
    #[cfg(unix)]
    #[test]
    fn a_path_swapped_after_its_check_is_never_read_from_outside() {
        use std::sync::atomic::{AtomicBool, Ordering};
        let dir = tempfile::tempdir().unwrap();
        let base = dir.path().join("asset");
        std::fs::create_dir_all(&base).unwrap();
        std::fs::write(dir.path().join("secret.png"), b"secret").unwrap();
        let flip = base.join("flip.png");
        std::fs::write(&flip, b"inside").unwrap();
        let stop = AtomicBool::new(false);
        let model = base.join("m.gltf");
        let root = AssetRoot::for_file(&model, false).unwrap();
        // Which of the two each attempt meets depends on the scheduler; what is read never
        // comes from outside.
        let (mut read_inside, mut refused) = (0, 0);
        std::thread::scope(|s| {
            s.spawn(|| {
                let (link, file) = (base.join("next-link"), base.join("next-file"));
                while !stop.load(Ordering::Relaxed) {
                    std::os::unix::fs::symlink(dir.path().join("secret.png"), &link).unwrap();
                    std::fs::rename(&link, &flip).unwrap();
                    std::fs::write(&file, b"inside").unwrap();
                    std::fs::rename(&file, &flip).unwrap();
                }
            });
            // Bounded by time, not attempts: on a loaded machine the swapping thread can sleep
            // through thousands of attempts with the link in place.
            let start = std::time::Instant::now();
            while start.elapsed() < std::time::Duration::from_secs(20) {
                if read_inside >= 300 && refused >= 300 {
                    break;
                }
                let read = root
                    .resolve(&model, "flip.png", "texture")
                    .and_then(|p| root.read(&p, "m.gltf"));
                match read {
                    Ok(bytes) => {
                        assert_eq!(bytes, b"inside");
                        read_inside += 1;
                    }
                    Err(e) => {
                        assert!(
                            matches!(
                                e,
                                LoadError::OutsideAssetFolder { .. }
                                    | LoadError::Io { .. }
                                    | LoadError::Missing { .. }
                            ),
                            "{e}"
                        );
                        refused += 1
                    }
                }
            }
            stop.store(true, Ordering::Relaxed);
        });
        assert!(
            read_inside > 0 && refused > 0,
            "{read_inside} read, {refused} refused"
        );
    }
}
