//! Image decoding under size limits, shared by every loader.
//!
//! A 100-byte PNG can declare a 100 000 × 100 000 image; decoding it unchecked would try to
//! allocate 40 GB. The decoder is given [`image::Limits`] from [`LoadOptions`], so such a file
//! is an error naming it instead of an abort.

use std::collections::HashMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;

use super::{LoadError, LoadOptions};
use crate::texture::{ColorSpace, Texture};

/// A decoded RGBA8 image, before it is given a role (and so a colour space).
#[derive(Debug, Clone)]
pub(crate) struct Decoded {
    pub width: u32,
    pub height: u32,
    pub rgba8: Arc<Vec<u8>>,
}

impl Decoded {
    pub(crate) fn texture(&self, name: &str, color_space: ColorSpace) -> Texture {
        // The size was checked when decoding, so this cannot fail; a 1×1 magenta stands in if
        // it ever did, rather than a panic.
        Texture::from_rgba8(
            name,
            self.width,
            self.height,
            self.rgba8.to_vec(),
            color_space,
        )
        .unwrap_or_else(|_| Texture::solid(name, [255, 0, 255, 255], color_space))
    }

    /// Mean of each channel in [0, 1], over at most ~4096 evenly spread texels.
    pub(crate) fn mean(&self) -> [f32; 4] {
        let n = (self.width as usize) * (self.height as usize);
        let step = (n / 4096).max(1);
        let mut sum = [0f64; 4];
        let mut count = 0f64;
        for px in self.rgba8.chunks_exact(4).step_by(step) {
            for (s, &c) in sum.iter_mut().zip(px) {
                *s += c as f64 / 255.0;
            }
            count += 1.0;
        }
        sum.map(|s| (s / count.max(1.0)) as f32)
    }
}

/// Decodes an encoded image (PNG, JPEG, TGA, HDR, EXR) with the option's limits.
pub(crate) fn decode(bytes: &[u8], opts: &LoadOptions) -> Result<Decoded, String> {
    let mut reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    if reader.format().is_none() {
        return Err("unknown image format (supported: PNG, JPEG, TGA, HDR, EXR)".to_owned());
    }
    reader.limits(limits_of(opts));
    let img = reader.decode().map_err(|e| e.to_string())?.into_rgba8();
    let (width, height) = img.dimensions();
    if width == 0 || height == 0 {
        return Err(format!("image is empty ({width}×{height})"));
    }
    Ok(Decoded {
        width,
        height,
        rgba8: Arc::new(img.into_raw()),
    })
}

fn limits_of(opts: &LoadOptions) -> image::Limits {
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(opts.max_texture_dim);
    limits.max_image_height = Some(opts.max_texture_dim);
    limits.max_alloc = Some(opts.max_texture_bytes);
    limits
}

/// Image files decoded once each, whatever number of materials use them.
#[derive(Debug, Default)]
pub(crate) struct FileImages {
    decoded: HashMap<PathBuf, Decoded>,
    textures: HashMap<(PathBuf, ColorSpace), Arc<Texture>>,
}

impl FileImages {
    /// Reads and decodes every file in `paths` not decoded yet, in parallel. `referenced_by`
    /// names, for each path, the file that referenced it, for the error message.
    pub(crate) fn decode_all(
        &mut self,
        paths: &[(PathBuf, String)],
        opts: &LoadOptions,
    ) -> Result<(), LoadError> {
        let mut todo: Vec<&(PathBuf, String)> = paths
            .iter()
            .filter(|(p, _)| !self.decoded.contains_key(p))
            .collect();
        todo.sort_by(|a, b| a.0.cmp(&b.0));
        todo.dedup_by(|a, b| a.0 == b.0);
        let results: Vec<Result<(PathBuf, Decoded), LoadError>> = todo
            .par_iter()
            .map(|(path, referenced_by)| {
                let bytes = std::fs::read(path).map_err(|source| LoadError::Io {
                    path: path.display().to_string(),
                    source,
                })?;
                let d = decode(&bytes, opts).map_err(|message| LoadError::Image {
                    file: referenced_by.clone(),
                    image: path.display().to_string(),
                    message,
                })?;
                Ok((path.clone(), d))
            })
            .collect();
        for r in results {
            let (p, d) = r?;
            self.decoded.insert(p, d);
        }
        Ok(())
    }

    /// The texture of a decoded file in one colour space; [`decode_all`](Self::decode_all)
    /// must have seen the path.
    pub(crate) fn texture(&mut self, path: &Path, color_space: ColorSpace) -> Option<Arc<Texture>> {
        let key = (path.to_path_buf(), color_space);
        if let Some(t) = self.textures.get(&key) {
            return Some(t.clone());
        }
        let decoded = self.decoded.get(path)?;
        let t = Arc::new(decoded.texture(&path.display().to_string(), color_space));
        self.textures.insert(key, t.clone());
        Some(t)
    }

    pub(crate) fn decoded(&self, path: &Path) -> Option<&Decoded> {
        self.decoded.get(path)
    }
}
