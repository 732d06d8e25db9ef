//! Image decoding under size limits, shared by every loader.
//!
//! A 100-byte PNG can declare a 100 000 × 100 000 image; decoding it unchecked would try to
//! allocate 40 GB. The header's size is checked against [`LoadOptions`] before decoding, and
//! the decoder runs under the same [`image::Limits`], so such a file is an error naming it
//! instead of an abort. Texels keep their file's precision ([`Texture::from_image`]).

use std::collections::HashMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use image::{DynamicImage, GenericImageView, ImageFormat, ImageReader};
use rayon::prelude::*;

use super::paths::AssetRoot;
use super::{LoadError, LoadOptions};
use crate::texture::{ColorSpace, HeaderFault, Texels, Texture, check_header};

/// A decoded image at its file's precision, before it is given a role (and so a colour space).
#[derive(Debug, Clone)]
pub(crate) struct Decoded {
    image: Arc<DynamicImage>,
    /// Textures made so far: the first was charged with the decode, each further one is
    /// charged as it is made.
    textures: Arc<AtomicU32>,
}

impl Decoded {
    pub(crate) fn texture(
        &self,
        name: &str,
        color_space: ColorSpace,
    ) -> Result<Texture, crate::budget::BudgetError> {
        if self.textures.fetch_add(1, Ordering::Relaxed) > 0 {
            let (w, h) = self.image.dimensions();
            let bytes = super::admit::texture_bytes(w, h, self.image.color());
            crate::budget::run().charge(bytes, || {
                format!("a second texture of it, as {color_space} data,")
            })?;
        }
        // The size was checked when decoding, so this cannot fail; a 1×1 magenta stands in if
        // it ever did, rather than a panic.
        let mut t = Texture::from_image((*self.image).clone(), name, color_space)
            .unwrap_or_else(|_| Texture::solid(name, [255, 0, 255, 255], color_space));
        // HDR and EXR files hold linear values whatever their role (as `Texture::load_for`).
        if matches!(t.texels, Texels::RgbaF32(_)) {
            t.color_space = ColorSpace::Linear;
        }
        Ok(t)
    }

    /// Mean of each channel in [0, 1] (8-bit scale), over at most 64 × 64 evenly spread texels.
    pub(crate) fn mean(&self) -> [f32; 4] {
        let (w, h) = self.image.dimensions();
        let (sx, sy) = ((w / 64).max(1), (h / 64).max(1));
        let mut sum = [0f64; 4];
        let mut count = 0f64;
        for y in (0..h).step_by(sy as usize) {
            for x in (0..w).step_by(sx as usize) {
                let px = self.image.get_pixel(x, y).0;
                for (s, c) in sum.iter_mut().zip(px) {
                    *s += c as f64 / 255.0;
                }
                count += 1.0;
            }
        }
        sum.map(|s| (s / count.max(1.0)) as f32)
    }
}

/// Decodes an encoded image (PNG, JPEG, TGA, HDR, EXR; 8-bit, 16-bit or float) under the
/// option's limits. `name` (a file name or URI) supplies the format when the content cannot:
/// TGA has no magic number.
pub(crate) fn decode(
    bytes: &[u8],
    name: Option<&Path>,
    opts: &LoadOptions,
) -> Result<Decoded, String> {
    let reader = |limited: bool| -> Result<ImageReader<Cursor<&[u8]>>, String> {
        let mut r = ImageReader::new(Cursor::new(bytes));
        if let Some(format) = name.and_then(|n| ImageFormat::from_path(n).ok()) {
            r.set_format(format);
        }
        let mut r = r.with_guessed_format().map_err(|e| e.to_string())?;
        if r.format().is_none() {
            return Err("unknown image format (supported: PNG, JPEG, TGA, HDR, EXR)".to_owned());
        }
        if limited {
            r.limits(limits_of(opts));
        } else {
            r.no_limits();
        }
        Ok(r)
    };
    let max = opts.max_texture_dim;
    let max_bytes = opts.max_texture_bytes;
    let (w, h, _, color) =
        check_header(reader(false)?, bytes, max, max_bytes).map_err(|fault| match fault {
            HeaderFault::Image(e) => e.to_string(),
            HeaderFault::Empty { width, height } => format!("image is empty ({width}×{height})"),
            HeaderFault::TooLarge { width, height } => {
                format!("{width}×{height} is over the limit of {max}×{max} pixels")
            }
            HeaderFault::TooManyBytes {
                width,
                height,
                bytes,
            } => format!(
                "{width}×{height} decodes to {bytes} bytes, over the limit of {max_bytes} decoded bytes"
            ),
            HeaderFault::Incomplete(fault) => fault.to_owned(),
        })?;
    crate::budget::run()
        .charge(super::admit::image_bytes(w, h, color), || {
            format!("a {w}×{h} {color:?} image")
        })
        .map_err(|e| e.to_string())?;
    let image = reader(true)?.decode().map_err(|e| e.to_string())?;
    Ok(Decoded {
        image: Arc::new(image),
        textures: Arc::default(),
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
        root: &AssetRoot,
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
                let bytes = root.read(path, referenced_by)?;
                let d = decode(&bytes, Some(path), opts).map_err(|message| LoadError::Image {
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
    /// must have seen the path (`Ok(None)` if it has not). `referenced_by` names the file that
    /// uses it, for the error when the budget refuses a second texture of one image.
    pub(crate) fn texture(
        &mut self,
        path: &Path,
        color_space: ColorSpace,
        referenced_by: &str,
    ) -> Result<Option<Arc<Texture>>, LoadError> {
        let key = (path.to_path_buf(), color_space);
        if let Some(t) = self.textures.get(&key) {
            return Ok(Some(t.clone()));
        }
        let Some(decoded) = self.decoded.get(path) else {
            return Ok(None);
        };
        let shown = path.display().to_string();
        let t = decoded
            .texture(&shown, color_space)
            .map_err(|e| LoadError::Image {
                file: referenced_by.to_owned(),
                image: shown,
                message: e.to_string(),
            })?;
        let t = Arc::new(t);
        self.textures.insert(key, t.clone());
        Ok(Some(t))
    }

    pub(crate) fn decoded(&self, path: &Path) -> Option<&Decoded> {
        self.decoded.get(path)
    }
}
