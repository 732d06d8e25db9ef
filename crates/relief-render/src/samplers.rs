//! The material samplers: one per anisotropy and wrapping, shared by every draw that asks for
//! the same.

use std::collections::HashMap;

use relief_core::texture::Wrap;

/// What tells two material samplers apart: the anisotropy (clamped to 1–16) and the
/// wrapping along u and v.
pub type SamplerKey = (u16, [Wrap; 2]);

#[derive(Debug, Default)]
pub struct Samplers(HashMap<SamplerKey, wgpu::Sampler>);

impl Samplers {
    /// The key of a sampler with `anisotropy` and `wrap`, as [`Samplers::get`] makes it.
    pub fn key(anisotropy: u16, wrap: [Wrap; 2]) -> SamplerKey {
        (anisotropy.clamp(1, 16), wrap)
    }

    /// Trilinear (and anisotropic, above 1), with `wrap`'s address modes.
    pub fn get(&mut self, device: &wgpu::Device, key: SamplerKey) -> &wgpu::Sampler {
        let mode = |w: Wrap| match w {
            Wrap::Repeat => wgpu::AddressMode::Repeat,
            Wrap::Clamp => wgpu::AddressMode::ClampToEdge,
        };
        self.0.entry(key).or_insert_with(|| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("material"),
                address_mode_u: mode(key.1[0]),
                address_mode_v: mode(key.1[1]),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                mipmap_filter: wgpu::MipmapFilterMode::Linear,
                anisotropy_clamp: key.0,
                ..Default::default()
            })
        })
    }
}
