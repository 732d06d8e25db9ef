//! PNG output of textures and raw planes, keeping 16-bit precision where the data has it.

use std::io::Write;
use std::path::Path;

use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageError};

use super::{Texels, Texture, TextureError};

/// Which of a texture's RGBA channels go into the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PngLayout {
    /// Red only (height maps).
    Grey,
    /// Red and alpha.
    GreyAlpha,
    /// Red, green and blue (normal maps, opaque colour).
    Rgb,
    /// All four channels.
    Rgba,
}

impl PngLayout {
    fn channels(self) -> &'static [usize] {
        match self {
            Self::Grey => &[0],
            Self::GreyAlpha => &[0, 3],
            Self::Rgb => &[0, 1, 2],
            Self::Rgba => &[0, 1, 2, 3],
        }
    }
}

/// Encodes interleaved 8-bit samples (`channels` of 1–4 per pixel).
pub(crate) fn encode_png8(
    data: &[u8],
    w: u32,
    h: u32,
    channels: usize,
) -> Result<Vec<u8>, ImageError> {
    let color = match channels {
        1 => ExtendedColorType::L8,
        2 => ExtendedColorType::La8,
        3 => ExtendedColorType::Rgb8,
        _ => ExtendedColorType::Rgba8,
    };
    let mut out = Vec::new();
    // Fast deflate: textures are written once and the better levels cost several times the
    // time for a few percent of size.
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(data, w, h, color)?;
    Ok(out)
}

/// Encodes interleaved 16-bit samples.
pub(crate) fn encode_png16(
    data: &[u16],
    w: u32,
    h: u32,
    channels: usize,
) -> Result<Vec<u8>, ImageError> {
    let color = match channels {
        1 => ExtendedColorType::L16,
        2 => ExtendedColorType::La16,
        3 => ExtendedColorType::Rgb16,
        _ => ExtendedColorType::Rgba16,
    };
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(bytemuck::cast_slice(data), w, h, color)?;
    Ok(out)
}

fn pick<T: Copy>(v: &[T], channels: &[usize]) -> Vec<T> {
    v.chunks_exact(4)
        .flat_map(|t| channels.iter().map(move |&c| t[c]))
        .collect()
}

impl Texture {
    /// The texture as a PNG file's bytes: 8 bits per channel for 8-bit storage, 16 otherwise
    /// (float data is clamped to [0, 1]).
    pub fn encode_png(&self, layout: PngLayout) -> Result<Vec<u8>, TextureError> {
        let ch = layout.channels();
        let (w, h) = (self.width, self.height);
        let encoded = match &self.texels {
            Texels::Rgba8(v) => encode_png8(&pick(v, ch), w, h, ch.len()),
            Texels::Rgba16(v) => encode_png16(&pick(v, ch), w, h, ch.len()),
            Texels::RgbaF32(v) => {
                let q: Vec<u16> = v
                    .iter()
                    .map(|&c| (c.clamp(0.0, 1.0) * 65535.0).round() as u16)
                    .collect();
                encode_png16(&pick(&q, ch), w, h, ch.len())
            }
        };
        encoded.map_err(|source| TextureError::Encode {
            name: self.name.clone(),
            source: source.into(),
        })
    }

    /// Writes [`Texture::encode_png`]'s bytes to `path` atomically.
    pub fn save_png(&self, path: &Path, layout: PngLayout) -> Result<(), TextureError> {
        let bytes = self.encode_png(layout)?;
        crate::files::write_atomic(path, &bytes).map_err(|source| TextureError::Write {
            path: path.display().to_string(),
            source,
        })
    }
}

/// A PNG being encoded as its rows arrive (see [`write_png`]).
pub(crate) struct PngRows<'a, W: Write> {
    stream: ::png::StreamWriter<'a, W>,
    scratch: Vec<u8>,
}

impl<W: Write> PngRows<'_, W> {
    /// Appends whole rows of 8-bit samples.
    pub(crate) fn write8(&mut self, samples: &[u8]) -> std::io::Result<()> {
        self.stream.write_all(samples)
    }

    /// Appends whole rows of 16-bit samples (PNG stores them big-endian).
    pub(crate) fn write16(&mut self, samples: &[u16]) -> std::io::Result<()> {
        self.scratch.clear();
        self.scratch
            .extend(samples.iter().flat_map(|v| v.to_be_bytes()));
        self.stream.write_all(&self.scratch)
    }
}

/// Encodes a `w × h` PNG of `channels` (1–4) samples per pixel, 16 bits each when `sixteen`,
/// else 8, into `out` as `body` hands it rows: images too large to hold twice (the samples
/// and their encoding) are written a band of rows at a time. Same colour types, compression
/// and filters as [`encode_png8`] and [`encode_png16`], so the pixels decode the same. It is an
/// error for `body` to write fewer rows than declared; `io_err` turns the encoder's errors
/// into `body`'s.
pub(crate) fn write_png<W: Write, T, E>(
    out: W,
    (w, h): (u32, u32),
    channels: usize,
    sixteen: bool,
    io_err: impl Fn(std::io::Error) -> E,
    body: impl FnOnce(&mut PngRows<'_, W>) -> Result<T, E>,
) -> Result<T, E> {
    let mut encoder = ::png::Encoder::new(out, w, h);
    encoder.set_color(match channels {
        1 => ::png::ColorType::Grayscale,
        2 => ::png::ColorType::GrayscaleAlpha,
        3 => ::png::ColorType::Rgb,
        _ => ::png::ColorType::Rgba,
    });
    encoder.set_depth(if sixteen {
        ::png::BitDepth::Sixteen
    } else {
        ::png::BitDepth::Eight
    });
    encoder.set_compression(::png::Compression::Fast);
    encoder.set_filter(::png::Filter::Adaptive);
    let mut writer = encoder.write_header().map_err(|e| io_err(e.into()))?;
    let value = {
        let stream = writer
            .stream_writer_with_size(1 << 20)
            .map_err(|e| io_err(e.into()))?;
        let mut rows = PngRows {
            stream,
            scratch: Vec::new(),
        };
        let value = body(&mut rows)?;
        rows.stream.finish().map_err(|e| io_err(e.into()))?;
        value
    };
    writer.finish().map_err(|e| io_err(e.into()))?;
    Ok(value)
}
