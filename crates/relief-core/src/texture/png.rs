//! PNG output of textures and raw planes, keeping 16-bit precision where the data has it.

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
    GreyAlpha,
    Rgb,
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
