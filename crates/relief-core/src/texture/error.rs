//! What can go wrong reading, decoding and writing textures.

use thiserror::Error;

/// Messages never repeat their `source`: error chains (`{:#}` in the binary) print it once.
#[derive(Debug, Error)]
pub enum TextureError {
    /// The file could not be read.
    #[error("cannot read texture {path}")]
    Io {
        /// The file, as shown in messages.
        path: String,
        /// The I/O failure.
        source: std::io::Error,
    },
    /// The file was read but its contents would not decode.
    #[error("cannot decode texture {path}")]
    Decode {
        /// The file, as shown in messages.
        path: String,
        /// The decoder's failure.
        source: ImageFault,
    },
    /// The file's bytes match none of the supported image formats.
    #[error("cannot decode texture {path}: not a PNG, JPEG, TGA, HDR or EXR image")]
    UnknownFormat {
        /// The file, as shown in messages.
        path: String,
    },
    /// A texture with no texels, which no sampler can read.
    #[error("texture {name} is empty ({width}×{height})")]
    Empty {
        /// The texture's name.
        name: String,
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
    },
    /// The header declares an image wider or taller than the limit, refused before decoding.
    #[error(
        "texture {path} is too large: {width}×{height} exceeds the limit of {max}×{max} pixels"
    )]
    TooLarge {
        /// The file, as shown in messages.
        path: String,
        /// Width in texels, from the header.
        width: u32,
        /// Height in texels, from the header.
        height: u32,
        /// The largest width or height accepted.
        max: u32,
    },
    /// The header declares an image whose decoded size exceeds the byte limit, refused before
    /// decoding.
    #[error(
        "texture {path} is too large: {width}×{height} decodes to {bytes} bytes, over the limit of {max_bytes} decoded bytes"
    )]
    TooManyBytes {
        /// The file, as shown in messages.
        path: String,
        /// Width in texels, from the header.
        width: u32,
        /// Height in texels, from the header.
        height: u32,
        /// Bytes the image would take once decoded.
        bytes: u64,
        /// The most decoded bytes accepted.
        max_bytes: u64,
    },
    /// The file decoded only partly (its image data ends before its last row, for one).
    #[error("cannot decode texture {path}: {fault}")]
    Incomplete {
        /// The file, as shown in messages.
        path: String,
        /// What was wrong with the data.
        fault: &'static str,
    },
    /// The texel buffer's length does not match four values per texel of the given size.
    #[error("texture {name}: {found} values for {width}×{height} RGBA, expected {expected}")]
    Size {
        /// The texture's name.
        name: String,
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
        /// Values supplied.
        found: usize,
        /// Values needed: width × height × 4.
        expected: usize,
    },
    /// The PNG encoder refused the texture.
    #[error("cannot encode texture {name} as PNG")]
    Encode {
        /// The texture's name.
        name: String,
        /// The encoder's failure.
        source: ImageFault,
    },
    /// The encoded image could not be written.
    #[error("cannot write {path}")]
    Write {
        /// The file, as shown in messages.
        path: String,
        /// The I/O failure.
        source: std::io::Error,
    },
    /// Decoding would exceed the run's memory budget.
    #[error(transparent)]
    Budget(#[from] crate::budget::BudgetError),
}

/// An `image` crate error as one cause. Its message already ends with its own cause
/// ("Format error decoding Png: Invalid PNG signature."), so it reports no further source: an
/// error chain would print that cause a second time.
#[derive(Debug)]
pub struct ImageFault(pub image::ImageError);

impl std::fmt::Display for ImageFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for ImageFault {}

impl From<image::ImageError> for ImageFault {
    fn from(e: image::ImageError) -> Self {
        Self(e)
    }
}

/// Writes each of `bytes` to the path beside it, all or none ([`crate::files::write_all_atomic`]),
/// a failure named by the file it was writing.
pub(crate) fn write_all_or_none(
    paths: &[std::path::PathBuf],
    bytes: &[Vec<u8>],
) -> Result<(), TextureError> {
    let outputs: Vec<(&std::path::Path, &[u8])> = paths
        .iter()
        .zip(bytes)
        .map(|(p, b)| (p.as_path(), b.as_slice()))
        .collect();
    crate::files::write_all_atomic(&outputs).map_err(|(i, source)| TextureError::Write {
        path: paths[i].display().to_string(),
        source,
    })
}
