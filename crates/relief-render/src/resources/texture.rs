//! Texture upload: the format each kind of texel data is sampled through, the full mip chain,
//! and the row order that puts relief's `v = 0` where the texture says it is.

use std::borrow::Cow;

use relief_core::texture::{ColorSpace, MipLevel, Texels, Texture, TextureRole, VOrigin};

use super::GpuTexture;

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
}

impl Layout {
    fn format(self) -> wgpu::TextureFormat {
        match self {
            Self::Rgba8(f) => f,
            Self::Rgba16Unorm => wgpu::TextureFormat::Rgba16Unorm,
            Self::Rgba16Float => wgpu::TextureFormat::Rgba16Float,
        }
    }

    fn bytes_per_texel(self) -> u32 {
        match self {
            Self::Rgba8(_) => 4,
            Self::Rgba16Unorm | Self::Rgba16Float => 8,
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

fn layout_for(device: &wgpu::Device, tex: &Texture, space: ColorSpace) -> Layout {
    match &tex.texels {
        Texels::Rgba8(_) => Layout::Rgba8(texture_format(space)),
        // There is no 16-bit sRGB format: 16-bit colour is rare enough to go through 8 bits.
        Texels::Rgba16(_) if space == ColorSpace::Srgb => Layout::Rgba8(texture_format(space)),
        Texels::Rgba16(_)
            if device
                .features()
                .contains(wgpu::Features::TEXTURE_FORMAT_16BIT_NORM) =>
        {
            Layout::Rgba16Unorm
        }
        Texels::Rgba16(_) | Texels::RgbaF32(_) => Layout::Rgba16Float,
    }
}

/// The bytes of one mip level in `layout`, rows in upload order.
fn level_bytes(level: &MipLevel, layout: Layout, v_origin: VOrigin, space: ColorSpace) -> Vec<u8> {
    let bytes: Cow<'_, [u8]> = match (&level.texels, layout) {
        (Texels::Rgba8(b), Layout::Rgba8(_)) => Cow::Borrowed(b.as_slice()),
        (Texels::Rgba16(v), Layout::Rgba16Unorm) => Cow::Borrowed(bytemuck::cast_slice(v)),
        (Texels::Rgba16(v), Layout::Rgba16Float) => Cow::Owned(
            v.iter()
                .flat_map(|&x| half::f16::from_f32(x as f32 / 65535.0).to_le_bytes())
                .collect(),
        ),
        (Texels::RgbaF32(v), Layout::Rgba16Float) => Cow::Owned(
            v.iter()
                .flat_map(|&x| half::f16::from_f32(x).to_le_bytes())
                .collect(),
        ),
        (texels, _) => Cow::Owned(
            Texture::from_texels("level", level.width, level.height, texels.clone(), space)
                .map(|t| t.to_rgba8().into_owned())
                .unwrap_or_default(),
        ),
    };
    let row = (level.width * layout.bytes_per_texel()) as usize;
    match v_origin {
        VOrigin::Top => bytes.into_owned(),
        // wgpu samples v = 0 from the first row uploaded; relief's v = 0 is the image's
        // bottom row, so rows go up bottom first.
        VOrigin::Bottom => bytes.chunks_exact(row).rev().flatten().copied().collect(),
    }
}

/// Uploads `tex` with its whole mip chain, filtered for `role` (colour averaged in linear
/// space, normals renormalised). Textures larger than the device allows are halved first.
pub fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    tex: &Texture,
    role: TextureRole,
) -> GpuTexture {
    let limit = device.limits().max_texture_dimension_2d;
    let fitted;
    let tex = if tex.width > limit || tex.height > limit {
        let mut t = tex.clone();
        t.downsample_to_fit(limit, role);
        fitted = t;
        &fitted
    } else {
        tex
    };
    let space = sampled_space(tex, role);
    let layout = layout_for(device, tex, space);
    let levels = tex.mip_chain(role);
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&tex.name),
        size: wgpu::Extent3d {
            width: tex.width,
            height: tex.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: layout.format(),
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (i, level) in levels.iter().enumerate() {
        let data = level_bytes(level, layout, tex.v_origin, space);
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: i as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(level.width * layout.bytes_per_texel()),
                rows_per_image: Some(level.height),
            },
            wgpu::Extent3d {
                width: level.width,
                height: level.height,
                depth_or_array_layers: 1,
            },
        );
    }
    log::debug!(
        "uploaded {} as {:?} with {} mip levels",
        tex.name,
        layout.format(),
        levels.len()
    );
    GpuTexture {
        view: texture.create_view(&wgpu::TextureViewDescriptor::default()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The format `upload` gives `tex` in `role` (uploading it too, so the path is exercised).
    fn upload_as(tex: &Texture, role: TextureRole) -> wgpu::TextureFormat {
        let ctx = crate::GpuContext::headless(None).unwrap_or_else(|e| panic!("{e}"));
        upload(&ctx.device, &ctx.queue, tex, role);
        layout_for(&ctx.device, tex, sampled_space(tex, role)).format()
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
