//! Upload of a height map's maximum mipmap ([`HeightBounds`]): one texture whose mip level `j`
//! holds the bounds of cells of 2^(j + 1) texels, least in R and greatest in G. 8-bit heights
//! go up as `Rg8Unorm` (their bounds are exact multiples of 1/255), others as `Rg16Float`
//! (within the march's `BOUND_MARGIN`); both filter, so the one layout serves them and the
//! fallback.

use relief_core::texture::Texture;
use relief_core::texture::bounds::HeightBounds;

use super::levels::{Level, f16_bytes, upload_levels};

/// Builds and uploads the bounds of channel `channel` of `tex` (already fitted to the device).
pub fn upload_bounds(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    tex: &Texture,
    channel: usize,
) -> wgpu::TextureView {
    let bounds = HeightBounds::build(tex, channel);
    upload(device, queue, &bounds, &tex.name)
}

/// The bounds bound where a material has no height map: everything from 0 to 1, so nothing
/// is ever skipped.
pub fn fallback(device: &wgpu::Device, queue: &wgpu::Queue) -> wgpu::TextureView {
    let bounds = HeightBounds {
        width: 1,
        height: 1,
        eight_bit: true,
        levels: vec![relief_core::texture::bounds::BoundsLevel {
            width: 1,
            height: 1,
            texels: vec![[0.0, 1.0]],
        }],
    };
    upload(device, queue, &bounds, "no height map")
}

fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    bounds: &HeightBounds,
    name: &str,
) -> wgpu::TextureView {
    let format = if bounds.eight_bit {
        (wgpu::TextureFormat::Rg8Unorm, 2)
    } else {
        (wgpu::TextureFormat::Rg16Float, 4)
    };
    let levels = bounds.levels.iter().map(|level| Level {
        width: level.width,
        height: level.height,
        bytes: if bounds.eight_bit {
            level
                .texels
                .iter()
                .flat_map(|[lo, hi]| [(lo * 255.0).round() as u8, (hi * 255.0).round() as u8])
                .collect()
        } else {
            level
                .texels
                .iter()
                .flat_map(|[lo, hi]| {
                    let [a, b] = f16_bytes(*lo);
                    let [c, d] = f16_bytes(*hi);
                    [a, b, c, d]
                })
                .collect()
        },
    });
    upload_levels(device, queue, &format!("{name} bounds"), format, levels)
}
