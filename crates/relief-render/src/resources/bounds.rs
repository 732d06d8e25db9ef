//! Upload of a height map's maximum mipmap ([`HeightBounds`]): one texture whose mip level `j`
//! holds the bounds of cells of 2^(j + 1) texels, least in R and greatest in G. 8-bit heights
//! go up as `Rg8Unorm` (their bounds are exact multiples of 1/255), others as `Rg16Float`
//! (within the march's `BOUND_MARGIN`); both filter, so the one layout serves them and the
//! fallback.

use relief_core::texture::Texture;
use relief_core::texture::bounds::HeightBounds;

fn f16_bytes(x: f32) -> [u8; 2] {
    half::f16::from_f32(x).to_le_bytes()
}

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
        wgpu::TextureFormat::Rg8Unorm
    } else {
        wgpu::TextureFormat::Rg16Float
    };
    let first = &bounds.levels[0];
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&format!("{name} bounds")),
        size: wgpu::Extent3d {
            width: first.width,
            height: first.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: bounds.levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (j, level) in bounds.levels.iter().enumerate() {
        let bytes: Vec<u8> = if bounds.eight_bit {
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
        };
        let texel = if bounds.eight_bit { 2 } else { 4 };
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: j as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(level.width * texel),
                rows_per_image: Some(level.height),
            },
            wgpu::Extent3d {
                width: level.width,
                height: level.height,
                depth_or_array_layers: 1,
            },
        );
    }
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}
