//! Which file format an output path asks for, and encoding a finished image into it.
//!
//! The format follows the extension, so `-o rock.tga` never holds PNG bytes. What each format
//! may hold is checked before any work: TGA has 8 bits per channel, JPEG is lossy and only fit
//! for colour (its blocks and chroma subsampling bend normals and terrace heights), and EXR
//! stores 32-bit floats, the one format for heights beyond 16 bits.

use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageEncoder};
use thiserror::Error;

use super::ImageFault;

/// A written image's file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutputFormat {
    /// PNG: lossless, 8 or 16 bits per channel.
    Png,
    /// TGA: lossless, 8 bits per channel.
    Tga,
    /// OpenEXR: floating point, for heights and data beyond 16 bits.
    Exr,
    /// JPEG: lossy, so colour maps only.
    Jpeg,
}

/// The extensions [`OutputFormat::from_path`] accepts, for messages.
pub const SUPPORTED_EXTENSIONS: &str = ".png, .tga, .exr, .jpg/.jpeg";

/// What an output holds, which decides the formats it may be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Content {
    /// sRGB colour (albedo): any format.
    Colour,
    /// Linear data (normals, heights, masks): no JPEG.
    Data,
}

/// Why an image cannot be written in the format its path asks for.
#[derive(Debug, Error)]
pub enum FormatError {
    /// The extension names no supported format.
    #[error(
        "cannot write {path}: unknown output format {ext:?} (supported: {SUPPORTED_EXTENSIONS})"
    )]
    Unknown {
        /// The file to be written.
        path: String,
        /// The extension found, with its dot.
        ext: String,
    },
    /// The path has no extension to choose a format by.
    #[error(
        "cannot write {path}: no extension to choose the format by (supported: {SUPPORTED_EXTENSIONS})"
    )]
    NoExtension {
        /// The file to be written.
        path: String,
    },
    /// JPEG was asked for a normal, height or other data map, which its lossy compression would
    /// corrupt.
    #[error(
        "cannot write {path}: JPEG is lossy and for colour maps only; write normal and height maps as .png, .tga or .exr"
    )]
    JpegData {
        /// The file to be written.
        path: String,
    },
    /// 16-bit data was asked for in a format that holds only 8 bits per channel.
    #[error("cannot write {path}: {format} holds 8 bits per channel; use .png or .exr for 16-bit")]
    EightBitOnly {
        /// The file to be written.
        path: String,
        /// The format's name.
        format: &'static str,
    },
    /// The encoder refused the image.
    #[error("cannot encode {path} as {format}")]
    Encode {
        /// The file to be written.
        path: String,
        /// The format's name.
        format: &'static str,
        /// The encoder's failure.
        source: ImageFault,
    },
}

impl OutputFormat {
    /// The format `path`'s extension names. Standard output (`-`) and paths that are not
    /// regular files (devices, FIFOs) are written as PNG, the format they always were.
    pub fn from_path(path: &Path) -> Result<Self, FormatError> {
        let shown = || path.display().to_string();
        let Some(ext) = path.extension() else {
            let special = crate::files::is_stdout(path)
                || std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir());
            return if special {
                Ok(Self::Png)
            } else {
                Err(FormatError::NoExtension { path: shown() })
            };
        };
        let ext = ext.to_string_lossy();
        Ok(match ext.to_ascii_lowercase().as_str() {
            "png" => Self::Png,
            "tga" => Self::Tga,
            "exr" => Self::Exr,
            "jpg" | "jpeg" => Self::Jpeg,
            _ => {
                return Err(FormatError::Unknown {
                    path: shown(),
                    ext: format!(".{ext}"),
                });
            }
        })
    }

    /// The format's name in messages: "PNG", "TGA", "EXR" or "JPEG".
    pub fn name(self) -> &'static str {
        match self {
            Self::Png => "PNG",
            Self::Tga => "TGA",
            Self::Exr => "EXR",
            Self::Jpeg => "JPEG",
        }
    }

    /// The usual extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Tga => "tga",
            Self::Exr => "exr",
            Self::Jpeg => "jpg",
        }
    }

    /// Refuses, before any work, what this format cannot hold.
    pub fn check(self, path: &Path, content: Content, sixteen: bool) -> Result<(), FormatError> {
        let path = path.display().to_string();
        match self {
            Self::Jpeg if content == Content::Data => Err(FormatError::JpegData { path }),
            Self::Tga | Self::Jpeg if sixteen => Err(FormatError::EightBitOnly {
                path,
                format: self.name(),
            }),
            _ => Ok(()),
        }
    }

    /// `img` encoded in this format: EXR as 32-bit float RGB(A), JPEG at quality 92, PNG and
    /// TGA at the image's own channels.
    pub fn encode(self, img: &DynamicImage, shown: &str) -> Result<Vec<u8>, FormatError> {
        let mut out = Cursor::new(Vec::new());
        let r = match self {
            Self::Png => img.write_to(&mut out, image::ImageFormat::Png),
            Self::Tga => img.write_to(&mut out, image::ImageFormat::Tga),
            Self::Jpeg => {
                let rgb = img.to_rgb8();
                image::codecs::jpeg::JpegEncoder::new_with_quality(&mut out, 92).write_image(
                    rgb.as_raw(),
                    rgb.width(),
                    rgb.height(),
                    image::ExtendedColorType::Rgb8,
                )
            }
            Self::Exr => {
                let f = if img.color().has_alpha() {
                    DynamicImage::ImageRgba32F(img.to_rgba32f())
                } else {
                    DynamicImage::ImageRgb32F(img.to_rgb32f())
                };
                f.write_to(&mut out, image::ImageFormat::OpenExr)
            }
        };
        r.map_err(|e| FormatError::Encode {
            path: shown.to_owned(),
            format: self.name(),
            source: e.into(),
        })?;
        Ok(out.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extension_picks_the_format_and_unknown_ones_are_named() {
        assert_eq!(
            OutputFormat::from_path(Path::new("a.TGA")).unwrap(),
            OutputFormat::Tga
        );
        assert_eq!(
            OutputFormat::from_path(Path::new("a.jpeg")).unwrap(),
            OutputFormat::Jpeg
        );
        assert_eq!(
            OutputFormat::from_path(Path::new("-")).unwrap(),
            OutputFormat::Png
        );
        let e = OutputFormat::from_path(Path::new("a.bmp"))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "cannot write a.bmp: unknown output format \".bmp\" (supported: .png, .tga, .exr, .jpg/.jpeg)"
        );
        assert!(
            OutputFormat::Jpeg
                .check(Path::new("n.jpg"), Content::Data, false)
                .is_err()
        );
        assert!(
            OutputFormat::Jpeg
                .check(Path::new("a.jpg"), Content::Colour, false)
                .is_ok()
        );
        assert!(
            OutputFormat::Tga
                .check(Path::new("n.tga"), Content::Data, true)
                .is_err()
        );
    }

    #[test]
    fn every_format_decodes_to_what_was_encoded() {
        let img = DynamicImage::ImageRgb8(image::RgbImage::from_fn(8, 8, |x, y| {
            image::Rgb([(x * 30) as u8, (y * 30) as u8, 200])
        }));
        for (f, format) in [
            (OutputFormat::Png, image::ImageFormat::Png),
            (OutputFormat::Tga, image::ImageFormat::Tga),
            (OutputFormat::Exr, image::ImageFormat::OpenExr),
        ] {
            let bytes = f.encode(&img, "t").unwrap();
            let back = image::load_from_memory_with_format(&bytes, format)
                .unwrap()
                .to_rgb8();
            assert_eq!(back.as_raw(), img.to_rgb8().as_raw(), "{f:?}");
        }
        let jpeg = OutputFormat::Jpeg.encode(&img, "t").unwrap();
        assert_eq!(
            image::guess_format(&jpeg).unwrap(),
            image::ImageFormat::Jpeg
        );
    }
}
