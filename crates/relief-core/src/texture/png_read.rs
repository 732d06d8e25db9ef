//! Reading a PNG a row at a time from its file, for work that needs each texel once and in row
//! order (integrating a normal map): neither the encoded file nor the decoded image is held,
//! so the work's own buffers are the run's only image-sized memory.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use image::error::{DecodingError, ImageFormatHint};
use image::{ColorType, ImageError, ImageFormat};

use super::{ImageFault, ImageHeader, MAX_DIMENSION, TextureError};

/// A PNG file being decoded row by row, with palette and low bit depths expanded.
pub(crate) struct PngRowReader {
    reader: png::Reader<BufReader<File>>,
    header: ImageHeader,
    channels: usize,
    sixteen: bool,
}

/// The PNG signature: content, not the file's name, decides whether the streaming path applies.
const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

impl PngRowReader {
    /// Opens `path` through the protected-input handle when it is a non-interlaced PNG and asks
    /// `admit` with its header, before any row is decoded. `Ok(None)`: not such a file (an
    /// interlaced PNG's rows arrive in seven passes), so the caller decodes it whole instead.
    pub(crate) fn open<T>(
        path: &Path,
        admit: impl FnOnce(&ImageHeader) -> Result<T, TextureError>,
    ) -> Result<Option<(Self, T)>, TextureError> {
        let shown = path.display().to_string();
        let io = |source| TextureError::Io {
            path: shown.clone(),
            source,
        };
        let input = crate::files::InputFile::open(path).map_err(io)?;
        let mut file = BufReader::new(input.into_file());
        let mut magic = [0u8; 8];
        let is_png = {
            use std::io::{Read, Seek};
            let n = file.read(&mut magic).map_err(io)?;
            file.rewind().map_err(io)?;
            n == magic.len() && magic == SIGNATURE
        };
        if !is_png {
            return Ok(None);
        }
        let mut decoder = png::Decoder::new(file);
        decoder.set_transformations(png::Transformations::EXPAND);
        let reader = decoder.read_info().map_err(|e| decode_err(&shown, e))?;
        let info = reader.info();
        let (width, height, interlaced) = (info.width, info.height, info.interlaced);
        if interlaced {
            return Ok(None);
        }
        if width == 0 || height == 0 {
            return Err(TextureError::Empty {
                name: shown,
                width,
                height,
            });
        }
        if width > MAX_DIMENSION || height > MAX_DIMENSION {
            return Err(TextureError::TooLarge {
                path: shown,
                width,
                height,
                max: MAX_DIMENSION,
            });
        }
        let (color, depth) = reader.output_color_type();
        let sixteen = depth == png::BitDepth::Sixteen;
        let channels = color.samples();
        let color = match (channels, sixteen) {
            (1, false) => ColorType::L8,
            (2, false) => ColorType::La8,
            (3, false) => ColorType::Rgb8,
            (_, false) => ColorType::Rgba8,
            (1, true) => ColorType::L16,
            (2, true) => ColorType::La16,
            (3, true) => ColorType::Rgb16,
            (_, true) => ColorType::Rgba16,
        };
        let header = ImageHeader {
            shown,
            width,
            height,
            color,
            // Streamed: a buffered window of the file, never the whole of it.
            file_bytes: 0,
        };
        let admitted = admit(&header)?;
        Ok(Some((
            Self {
                reader,
                header,
                channels,
                sixteen,
            },
            admitted,
        )))
    }

    pub(crate) fn header(&self) -> &ImageHeader {
        &self.header
    }

    /// Decodes the next row into `out` (`width` texels) as red, green and blue normalised to
    /// [0, 1] (grey as `(l, l, l)`), as [`crate::bake::samples`] reads a decoded image. A file
    /// that ends before its last row is an error, never a short image.
    pub(crate) fn next_rgb(&mut self, out: &mut [[f32; 3]]) -> Result<(), TextureError> {
        let (channels, sixteen) = (self.channels, self.sixteen);
        let shown = &self.header.shown;
        let row = match self.reader.next_row() {
            Ok(Some(row)) => row,
            Ok(None) => {
                return Err(TextureError::Incomplete {
                    path: shown.clone(),
                    fault: "the image data ends before its last row",
                });
            }
            Err(e) => return Err(decode_err(shown, e)),
        };
        let data = row.data();
        let step = channels * if sixteen { 2 } else { 1 };
        for (o, t) in out.iter_mut().zip(data.chunks_exact(step)) {
            let s = |i: usize| -> f32 {
                if sixteen {
                    u16::from_be_bytes([t[2 * i], t[2 * i + 1]]) as f32 / 65535.0
                } else {
                    t[i] as f32 / 255.0
                }
            };
            *o = if channels < 3 {
                let l = s(0);
                [l, l, l]
            } else {
                [s(0), s(1), s(2)]
            };
        }
        Ok(())
    }
}

fn decode_err(shown: &str, e: png::DecodingError) -> TextureError {
    let source = match e {
        png::DecodingError::IoError(io) => ImageError::IoError(io),
        other => ImageError::Decoding(DecodingError::new(
            ImageFormatHint::Exact(ImageFormat::Png),
            other,
        )),
    };
    TextureError::Decode {
        path: shown.to_owned(),
        source: ImageFault(source),
    }
}
