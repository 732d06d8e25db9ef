//! Textures whose every mip level is computed on the CPU and uploaded whole: a height map's
//! bounds and cone map.

/// A value as the little-endian bytes of a 16-bit float, the layout of `*16Float` formats.
pub fn f16_bytes(x: f32) -> [u8; 2] {
    half::f16::from_f32(x).to_le_bytes()
}

/// One mip level: width, height and its rows of texels in `format`, v = 0 first.
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub bytes: Vec<u8>,
}

/// A sampled 2D texture of `format` (`texel` bytes a texel) with `levels` as its mips.
pub fn upload_levels(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    (format, texel): (wgpu::TextureFormat, u32),
    levels: impl ExactSizeIterator<Item = Level>,
) -> wgpu::TextureView {
    let mut levels = levels.peekable();
    let (width, height) = levels.peek().map_or((1, 1), |l| (l.width, l.height));
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (j, level) in levels.enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: j as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &level.bytes,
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
