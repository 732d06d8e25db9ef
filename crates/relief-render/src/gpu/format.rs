//! Which texture format a rendered image goes into.

use relief_core::OutputEncoding;

/// The colour format a scene with `output` renders into off screen: sRGB output into an sRGB
/// texture (the hardware encodes, and MSAA resolves in linear light), linear output into plain
/// UNORM, so no shader-side transfer is needed.
pub fn target_format(output: OutputEncoding) -> wgpu::TextureFormat {
    match output {
        OutputEncoding::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
        OutputEncoding::Linear => wgpu::TextureFormat::Rgba8Unorm,
    }
}

/// The surface format a window presents in, from those it offers: egui blends in gamma space,
/// so a non-sRGB format is preferred; `fallback` when there is none.
pub fn surface_format(
    offered: &[wgpu::TextureFormat],
    fallback: wgpu::TextureFormat,
) -> wgpu::TextureFormat {
    offered
        .iter()
        .copied()
        .find(|f| !f.is_srgb())
        .unwrap_or(fallback)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::TextureFormat as F;

    #[test]
    fn formats_follow_the_encoding() {
        assert!(target_format(OutputEncoding::Srgb).is_srgb());
        assert!(!target_format(OutputEncoding::Linear).is_srgb());
        assert_eq!(
            surface_format(&[F::Bgra8UnormSrgb, F::Bgra8Unorm], F::Rgba8Unorm),
            F::Bgra8Unorm
        );
        assert_eq!(
            surface_format(&[F::Bgra8UnormSrgb], F::Rgba8Unorm),
            F::Rgba8Unorm
        );
    }
}
