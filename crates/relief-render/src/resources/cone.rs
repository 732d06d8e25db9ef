//! Upload of a height map's cone map ([`ConeMap`]) in place of the height map, for materials
//! drawn with cone step mapping: R holds the height channel (what every other read of the
//! height map expects), G the stored cone and B the local bound, so each step of the march is
//! one fetch. 8-bit heights go up as `Rgba8Unorm` (the format software rasterisers fetch
//! fastest, see [`super::texture`]'s `R8InRgba8`), others as `Rgba16Float`.

use relief_core::texture::cone::ConeMap;
use relief_core::texture::{Texture, TextureRole, VOrigin};

use super::GpuTexture;
use super::levels::{Level, f16_bytes, upload_levels};

/// Builds and uploads the cone map of channel `channel` of `tex`, read as depth when
/// `height_is_depth`.
pub fn upload_cones(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    tex: &Texture,
    channel: usize,
    height_is_depth: bool,
) -> GpuTexture {
    let tex = &*super::texture::fitted(device, tex, TextureRole::Height);
    let started = std::time::Instant::now();
    let cones = ConeMap::build(tex, channel, height_is_depth);
    let took = started.elapsed();
    // A long build stalls the first frame (or the viewer): say so where it is seen.
    let level = if took.as_secs_f32() > 1.0 {
        log::Level::Info
    } else {
        log::Level::Debug
    };
    log::log!(
        level,
        "cone map of {} ({}x{}) built in {took:.1?}; `relief bake --cone` shows it",
        tex.name,
        tex.width,
        tex.height,
    );
    let format = if cones.eight_bit {
        (wgpu::TextureFormat::Rgba8Unorm, 4)
    } else {
        (wgpu::TextureFormat::Rgba16Float, 8)
    };
    let levels = cones.levels.iter().map(|level| {
        let (w, h) = (level.width as usize, level.height as usize);
        let mut bytes = Vec::with_capacity(w * h * format.1 as usize);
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
        Level {
            width: level.width,
            height: level.height,
            bytes,
        }
    });
    let label = format!("{} cones", tex.name);
    GpuTexture {
        view: upload_levels(device, queue, &label, format, levels),
        // The accelerated march that reads bounds is another method.
        bounds: None,
    }
}
