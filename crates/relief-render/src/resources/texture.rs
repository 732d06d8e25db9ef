//! Texture upload: the format each kind of texel data is sampled through, the full mip chain,
//! and the row order that puts relief's `v = 0` where the texture says it is.

use relief_core::texture::{
    ColorSpace, Texels, Texture, TextureRole, VOrigin, u16_to_u8, unit_to_u8,
};

use super::GpuTexture;
use super::levels::f16_bytes;

/// The format 8-bit data is sampled through: only colour (albedo) is ever decoded from sRGB.
pub fn texture_format(space: ColorSpace) -> wgpu::TextureFormat {
    match space {
        ColorSpace::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
        ColorSpace::Linear => wgpu::TextureFormat::Rgba8Unorm,
    }
}

/// How a texture's texels go to the GPU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layout {
    Rgba8(wgpu::TextureFormat),
    /// 16-bit data keeps its precision where the device has 16-bit normalised formats.
    Rgba16Unorm,
    /// Float data (HDR, EXR) and 16-bit data on devices without 16-bit normalised formats.
    Rgba16Float,
    /// One channel (its index) of 8-bit data: height maps, which the shader reads from R.
    R8(usize),
    /// The same channel in all four of an RGBA8 texture, for software rasterisers: Mesa's
    /// samplers have a fast path for four 8-bit channels that one channel does not take, so a
    /// parallax step fetching R8 costs about 1.7× one fetching RGBA8 there (llvmpipe,
    /// instructions per fetch). GPUs get [`Layout::R8`], a quarter of the memory.
    R8InRgba8(usize),
    R16Unorm(usize),
    R16Float(usize),
}

impl Layout {
    fn format(self) -> wgpu::TextureFormat {
        match self {
            Self::Rgba8(f) => f,
            Self::Rgba16Unorm => wgpu::TextureFormat::Rgba16Unorm,
            Self::Rgba16Float => wgpu::TextureFormat::Rgba16Float,
            Self::R8(_) => wgpu::TextureFormat::R8Unorm,
            Self::R8InRgba8(_) => wgpu::TextureFormat::Rgba8Unorm,
            Self::R16Unorm(_) => wgpu::TextureFormat::R16Unorm,
            Self::R16Float(_) => wgpu::TextureFormat::R16Float,
        }
    }

    fn bytes_per_texel(self) -> u32 {
        match self {
            Self::Rgba8(_) | Self::R8InRgba8(_) => 4,
            Self::Rgba16Unorm | Self::Rgba16Float => 8,
            Self::R8(_) => 1,
            Self::R16Unorm(_) | Self::R16Float(_) => 2,
        }
    }
}

/// The colour space a texture is sampled in: its own for colour, always linear for data. A
/// normal, height or depth map marked sRGB is a mistake upstream; decoding it would bend every
/// normal, so it is read as stored and the mistake reported.
fn sampled_space(tex: &Texture, role: TextureRole) -> ColorSpace {
    match role {
        TextureRole::Albedo => tex.color_space,
        _ => {
            if tex.color_space == ColorSpace::Srgb {
                log::warn!(
                    "texture {} is marked sRGB but used as {role:?} data: sampling it as linear",
                    tex.name
                );
            }
            ColorSpace::Linear
        }
    }
}

/// `channel`: upload only this channel (0–3), as a one-channel texture.
fn layout_for(
    device: &wgpu::Device,
    tex: &Texture,
    space: ColorSpace,
    channel: Option<usize>,
) -> Layout {
    let unorm16 = device
        .features()
        .contains(wgpu::Features::TEXTURE_FORMAT_16BIT_NORM);
    let software = device.adapter_info().device_type == wgpu::DeviceType::Cpu;
    match (&tex.texels, channel) {
        (Texels::Rgba8(_), Some(c)) if software => Layout::R8InRgba8(c),
        (Texels::Rgba8(_), Some(c)) => Layout::R8(c),
        (Texels::Rgba16(_), Some(c)) if unorm16 => Layout::R16Unorm(c),
        (Texels::Rgba16(_) | Texels::RgbaF32(_), Some(c)) => Layout::R16Float(c),
        (Texels::Rgba8(_), None) => Layout::Rgba8(texture_format(space)),
        // There is no 16-bit sRGB format: 16-bit colour is rare enough to go through 8 bits.
        (Texels::Rgba16(_), None) if space == ColorSpace::Srgb => {
            Layout::Rgba8(texture_format(space))
        }
        (Texels::Rgba16(_), None) if unorm16 => Layout::Rgba16Unorm,
        (Texels::Rgba16(_) | Texels::RgbaF32(_), None) => Layout::Rgba16Float,
    }
}

/// Appends row `y` of a `width`-texel level to `out`, converted to `layout`. Converting row by
/// row keeps what an upload holds to one band, whatever the texture's size.
fn append_row(texels: &Texels, layout: Layout, width: usize, y: usize, out: &mut Vec<u8>) {
    let span = 4 * width * y..4 * width * (y + 1);
    match (texels, layout) {
        (Texels::Rgba8(b), Layout::Rgba8(_)) => out.extend_from_slice(&b[span]),
        (Texels::Rgba8(b), Layout::R8(c)) => out.extend(b[span].chunks_exact(4).map(|p| p[c])),
        (Texels::Rgba8(b), Layout::R8InRgba8(c)) => {
            out.extend(b[span].chunks_exact(4).flat_map(|p| [p[c]; 4]))
        }
        // 16-bit colour sampled as sRGB goes through 8 bits (there is no 16-bit sRGB format).
        (Texels::Rgba16(v), Layout::Rgba8(_)) => out.extend(v[span].iter().map(|&x| u16_to_u8(x))),
        (Texels::Rgba16(v), Layout::Rgba16Unorm) => {
            out.extend_from_slice(bytemuck::cast_slice(&v[span]))
        }
        (Texels::Rgba16(v), Layout::R16Unorm(c)) => {
            out.extend(v[span].chunks_exact(4).flat_map(|p| p[c].to_le_bytes()))
        }
        (Texels::Rgba16(v), Layout::Rgba16Float) => {
            out.extend(v[span].iter().flat_map(|&x| f16_bytes(x as f32 / 65535.0)))
        }
        (Texels::Rgba16(v), Layout::R16Float(c)) => out.extend(
            v[span]
                .chunks_exact(4)
                .flat_map(|p| f16_bytes(p[c] as f32 / 65535.0)),
        ),
        (Texels::RgbaF32(v), Layout::Rgba8(_)) => {
            out.extend(v[span].iter().map(|&x| unit_to_u8(x)))
        }
        (Texels::RgbaF32(v), Layout::Rgba16Float) => {
            out.extend(v[span].iter().flat_map(|&x| f16_bytes(x)))
        }
        (Texels::RgbaF32(v), Layout::R16Float(c)) => {
            out.extend(v[span].chunks_exact(4).flat_map(|p| f16_bytes(p[c])))
        }
        // `layout_for` picks the layout from these very texels.
        _ => unreachable!("layout_for never gives {layout:?} to these texels"),
    }
}

/// Rows are staged in bands of at most this many bytes, each submitted and waited for before
/// the next, so that wgpu frees its staging memory: a large texture never has more than one
/// band of itself in flight, whatever its size.
const BAND_BYTES: usize = 8 << 20;

/// Submits the staged writes and waits for them, which lets wgpu free their staging buffers.
fn flush(device: &wgpu::Device, queue: &wgpu::Queue) {
    queue.submit([]);
    // A lost device fails the next frame with its own error; here there is nothing to wait for.
    while let Err(wgpu::PollError::Timeout) = device.poll(wgpu::PollType::wait_indefinitely()) {}
}

/// Writes one mip level in bands of rows. wgpu samples v = 0 from the first row uploaded;
/// relief's v = 0 is the image's bottom row when `v_origin` is `Bottom`, so rows then go up
/// bottom first.
fn write_level(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    (mip_level, width, height): (u32, u32, u32),
    texels: &Texels,
    layout: Layout,
    v_origin: VOrigin,
) {
    let row = (width * layout.bytes_per_texel()) as usize;
    let band_rows = (BAND_BYTES / row).clamp(1, height as usize);
    let mut band = Vec::with_capacity(band_rows * row);
    for y0 in (0..height as usize).step_by(band_rows) {
        let rows = band_rows.min(height as usize - y0);
        band.clear();
        for y in y0..y0 + rows {
            let src = match v_origin {
                VOrigin::Top => y,
                VOrigin::Bottom => height as usize - 1 - y,
            };
            append_row(texels, layout, width as usize, src, &mut band);
        }
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level,
                origin: wgpu::Origin3d {
                    x: 0,
                    y: y0 as u32,
                    z: 0,
                },
                aspect: wgpu::TextureAspect::All,
            },
            &band,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row as u32),
                rows_per_image: Some(rows as u32),
            },
            wgpu::Extent3d {
                width,
                height: rows as u32,
                depth_or_array_layers: 1,
            },
        );
        flush(device, queue);
    }
}

/// `tex` halved until the device takes it (filtered for `role`), or `tex` itself.
pub(super) fn fitted<'a>(
    device: &wgpu::Device,
    tex: &'a Texture,
    role: TextureRole,
) -> std::borrow::Cow<'a, Texture> {
    let limit = device.limits().max_texture_dimension_2d;
    if tex.width <= limit && tex.height <= limit {
        return std::borrow::Cow::Borrowed(tex);
    }
    let mut t = tex.clone();
    t.downsample_to_fit(limit, role);
    std::borrow::Cow::Owned(t)
}

/// Uploads `tex` with its whole mip chain, filtered for `role` (colour averaged in linear
/// space, normals averaged and kept unnormalised). Textures larger than the device allows are
/// halved first.
/// With `channel`, only that channel (0–3) goes up, into R: of a one-channel texture on a GPU
/// (a quarter of the memory and of the bytes each parallax step fetches), replicated into
/// RGBA8 on a software rasteriser (see [`Layout::R8InRgba8`]).
///
/// Peak memory is kept near the GPU texture's own size: levels are computed one at a time and
/// rows are converted and staged one band ([`BAND_BYTES`]) at a time.
pub fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    tex: &Texture,
    role: TextureRole,
    channel: Option<usize>,
) -> GpuTexture {
    let tex = &*fitted(device, tex, role);
    let space = sampled_space(tex, role);
    let layout = layout_for(device, tex, space, channel);
    // Each level halves (rounding down, at least 1) until 1×1.
    let level_count = 32 - tex.width.max(tex.height).max(1).leading_zeros();
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&tex.name),
        size: wgpu::Extent3d {
            width: tex.width,
            height: tex.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: level_count,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: layout.format(),
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let mut level = 0;
    tex.visit_mip_chain(role, |width, height, texels| {
        let at = (level, width, height);
        write_level(device, queue, &texture, at, texels, layout, tex.v_origin);
        level += 1;
    });
    debug_assert_eq!(level, level_count, "mip chain length");
    log::debug!(
        "uploaded {} as {:?} with {level_count} mip levels",
        tex.name,
        layout.format(),
    );
    // Built from the fitted texture, so its cells match what the march samples.
    let bounds = match (role, channel) {
        (TextureRole::Height, Some(c)) => Some(super::bounds::upload_bounds(device, queue, tex, c)),
        _ => None,
    };
    GpuTexture {
        view: texture.create_view(&wgpu::TextureViewDescriptor::default()),
        bounds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The format `upload` gives `tex` in `role` (uploading it too, so the path is exercised).
    fn upload_as(tex: &Texture, role: TextureRole) -> wgpu::TextureFormat {
        upload_channel_as(tex, role, None)
    }

    fn upload_channel_as(
        tex: &Texture,
        role: TextureRole,
        channel: Option<usize>,
    ) -> wgpu::TextureFormat {
        let ctx = crate::GpuContext::headless(None).unwrap_or_else(|e| panic!("{e}"));
        upload(&ctx.device, &ctx.queue, tex, role, channel);
        layout_for(&ctx.device, tex, sampled_space(tex, role), channel).format()
    }

    #[test]
    fn sixteen_bit_colour_goes_through_eight_bit_srgb_row_by_row() {
        let t = Texture::from_rgba16(
            "16 srgb",
            1,
            1,
            vec![0, 32896, 65535, 65535],
            ColorSpace::Srgb,
        )
        .unwrap();
        assert_eq!(
            upload_as(&t, TextureRole::Albedo),
            wgpu::TextureFormat::Rgba8UnormSrgb
        );
        let mut bytes = Vec::new();
        let layout = Layout::Rgba8(wgpu::TextureFormat::Rgba8UnormSrgb);
        append_row(&t.texels, layout, 1, 0, &mut bytes);
        assert_eq!(bytes, [0, 128, 255, 255]);
    }

    #[test]
    fn one_channel_uploads_take_that_channel_at_its_depth() {
        let t8 = Texture::solid("8", [1, 2, 3, 4], ColorSpace::Linear);
        assert!(matches!(
            upload_channel_as(&t8, TextureRole::Height, Some(3)),
            wgpu::TextureFormat::R8Unorm | wgpu::TextureFormat::Rgba8Unorm
        ));
        let mut bytes = Vec::new();
        append_row(&t8.texels, Layout::R8(3), 1, 0, &mut bytes);
        assert_eq!(bytes, [4]);
        bytes.clear();
        append_row(&t8.texels, Layout::R8InRgba8(3), 1, 0, &mut bytes);
        assert_eq!(bytes, [4, 4, 4, 4]);
        let t16 =
            Texture::from_rgba16("16", 1, 1, vec![1, 2, 3000, 4], ColorSpace::Linear).unwrap();
        let f = upload_channel_as(&t16, TextureRole::Height, Some(2));
        assert!(matches!(
            f,
            wgpu::TextureFormat::R16Unorm | wgpu::TextureFormat::R16Float
        ));
        let mut bytes = Vec::new();
        append_row(&t16.texels, Layout::R16Unorm(2), 1, 0, &mut bytes);
        assert_eq!(bytes, 3000u16.to_le_bytes());
    }

    #[test]
    fn data_maps_are_never_sampled_through_srgb() {
        let srgb = Texture::solid("marked srgb", [128, 128, 255, 255], ColorSpace::Srgb);
        let linear = Texture::solid("linear", [128, 128, 255, 255], ColorSpace::Linear);
        for role in [TextureRole::Normal, TextureRole::Height, TextureRole::Data] {
            for tex in [&srgb, &linear] {
                let f = upload_as(tex, role);
                assert!(
                    !f.is_srgb(),
                    "{role:?} from a {:?} texture uploaded as {f:?}",
                    tex.color_space
                );
            }
        }
        assert_eq!(
            upload_as(&srgb, TextureRole::Albedo),
            wgpu::TextureFormat::Rgba8UnormSrgb
        );
        assert_eq!(
            upload_as(&linear, TextureRole::Albedo),
            wgpu::TextureFormat::Rgba8Unorm
        );
    }

    #[test]
    fn sixteen_bit_and_float_data_keep_more_than_eight_bits() {
        let t16 = Texture::from_rgba16(
            "16",
            1,
            1,
            vec![1000, 2000, 65535, 65535],
            ColorSpace::Linear,
        )
        .unwrap();
        assert_ne!(
            upload_as(&t16, TextureRole::Height),
            wgpu::TextureFormat::Rgba8Unorm
        );
        let tf = Texture::from_rgba_f32("f", 1, 1, vec![2.5, 0.1, 0.0, 1.0], ColorSpace::Linear)
            .unwrap();
        assert_eq!(
            upload_as(&tf, TextureRole::Data),
            wgpu::TextureFormat::Rgba16Float
        );
    }
}
