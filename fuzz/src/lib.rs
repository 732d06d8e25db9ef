//! What the fuzz targets share: a private scratch folder for readers that take paths, and a
//! cap on the images a target decodes in full.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Images with more texels than this are only checked up to their header: the decoder itself
/// is exercised as well on small ones, and a fuzzer that decodes gigabyte images finds nothing
/// faster.
pub const MAX_FUZZ_TEXELS: u64 = 1 << 20;

/// A folder of this process's own, so that fuzzers running side by side never share a file.
pub fn scratch_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = std::env::var_os("RELIEF_FUZZ_SCRATCH")
            .map(PathBuf::from)
            .unwrap_or_else(std::env::temp_dir);
        let dir = base.join(format!("relief-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("cannot create the scratch folder");
        dir
    })
}

/// Writes `bytes` to `name` in the scratch folder and returns its path.
pub fn write_scratch(name: &str, bytes: &[u8]) -> PathBuf {
    let path = scratch_dir().join(name);
    std::fs::write(&path, bytes).expect("cannot write a scratch file");
    path
}

/// Splits `data` at the first occurrence of `sep`: the part before and the part after.
pub fn split_at_marker<'a>(data: &'a [u8], sep: &[u8]) -> (&'a [u8], &'a [u8]) {
    match data.windows(sep.len()).position(|w| w == sep) {
        Some(i) => (&data[..i], &data[i + sep.len()..]),
        None => (data, &[]),
    }
}

/// Whether an image of this size is decoded in full (see [`MAX_FUZZ_TEXELS`]).
pub fn small_enough(path: &Path) -> bool {
    match relief_core::texture::dimensions(path) {
        Ok((w, h)) => (w as u64) * (h as u64) <= MAX_FUZZ_TEXELS,
        // A header the probe cannot read still goes to the decoder: that is an error path too.
        Err(_) => true,
    }
}
