//! Upload of a height map's cone map ([`ConeMap`]) in place of the height map, for materials
//! drawn with cone step mapping: R holds the height channel (what every other read of the
//! height map expects), G the stored cone, so each step of the march is one fetch. 8-bit
//! heights go up as `Rg8Unorm`, or as `Rgba8Unorm` on software rasterisers (for the same
//! reason as one-channel heights, [`super::texture`]'s `R8InRgba8`); others as 16-bit floats.

use relief_core::texture::cone::ConeMap;
use relief_core::texture::{Texture, TextureRole, VOrigin};

use super::GpuTexture;

fn f16_bytes(x: f32) -> [u8; 2] {
    half::f16::from_f32(x).to_le_bytes()
}

/// Builds and uploads the cone map of channel `channel` of `tex`, read as depth when
/// `height_is_depth`.
pub fn upload_cones(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    tex: &Texture,
    channel: usize,
    height_is_depth: bool,
) -> GpuTexture {
    let limit = device.limits().max_texture_dimension_2d;
    let fitted;
    let tex = if tex.width > limit || tex.height > limit {
        let mut t = tex.clone();
        t.downsample_to_fit(limit, TextureRole::Height);
        fitted = t;
        &fitted
    } else {
        tex
    };
    let started = std::time::Instant::now();
    let cones = ConeMap::build(tex, channel, height_is_depth);
    log::debug!(
        "cone map of {} ({}x{}) built in {:.0?}",
        tex.name,
        tex.width,
        tex.height,
        started.elapsed()
    );
    let (format, texel) = if cones.eight_bit {
        (wgpu::TextureFormat::Rgba8Unorm, 4)
    } else {
        (wgpu::TextureFormat::Rgba16Float, 8)
    };
    let first = &cones.levels[0];
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&format!("{} cones", tex.name)),
        size: wgpu::Extent3d {
            width: first.width,
            height: first.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: cones.levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (j, level) in cones.levels.iter().enumerate() {
        let (w, h) = (level.width as usize, level.height as usize);
        let mut bytes = Vec::with_capacity(w * h * texel as usize);
        // wgpu samples v = 0 from the first row uploaded (as the height map's own upload).
        for y in 0..h {
            let src = match tex.v_origin {
                VOrigin::Top => y,
                VOrigin::Bottom => h - 1 - y,
            };
            for &[height, up, down] in &level.texels[src * w..(src + 1) * w] {
                if cones.eight_bit {
                    let [a, b, c] = [height, up, down].map(|x| (x * 255.0).round() as u8);
                    bytes.extend_from_slice(&[a, b, c, 255]);
                } else {
                    for x in [height, up, down, 1.0] {
                        bytes.extend_from_slice(&f16_bytes(x));
                    }
                }
            }
        }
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
    GpuTexture {
        view: texture.create_view(&wgpu::TextureViewDescriptor::default()),
        // The accelerated march that reads bounds is another method.
        bounds: None,
    }
}
