//! The material samplers: one per anisotropy and wrapping, shared by every draw that asks for
//! the same.

use std::collections::HashMap;

use relief_core::texture::{Magnification, Wrap};

/// What tells two material samplers apart: the anisotropy (clamped to 1–16), the wrapping
/// along u and v, and the magnification.
pub type SamplerKey = (u16, [Wrap; 2], Magnification);

#[derive(Debug, Default)]
pub struct Samplers(HashMap<SamplerKey, wgpu::Sampler>);

impl Samplers {
    /// The key of the sampler of a material `m` drawn with `anisotropy`. Anisotropic
    /// filtering needs linear magnification, so a nearest-magnifying sampler has none.
    pub fn key(anisotropy: u16, m: &relief_core::Material) -> SamplerKey {
        let anisotropy = match m.magnification {
            Magnification::Linear => anisotropy.clamp(1, 16),
            Magnification::Nearest => 1,
        };
        (anisotropy, m.wrap, m.magnification)
    }

    /// Trilinear (and anisotropic, above 1), with the key's address modes and magnification.
    pub fn get(&mut self, device: &wgpu::Device, key: SamplerKey) -> &wgpu::Sampler {
        let mode = |w: Wrap| match w {
            Wrap::Repeat => wgpu::AddressMode::Repeat,
            Wrap::Clamp => wgpu::AddressMode::ClampToEdge,
            Wrap::Mirror => wgpu::AddressMode::MirrorRepeat,
        };
        self.0.entry(key).or_insert_with(|| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("material"),
                address_mode_u: mode(key.1[0]),
                address_mode_v: mode(key.1[1]),
                mag_filter: match key.2 {
                    Magnification::Linear => wgpu::FilterMode::Linear,
                    Magnification::Nearest => wgpu::FilterMode::Nearest,
                },
                min_filter: wgpu::FilterMode::Linear,
                mipmap_filter: wgpu::MipmapFilterMode::Linear,
                anisotropy_clamp: key.0,
                ..Default::default()
            })
        })
    }
}
