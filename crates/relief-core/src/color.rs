//! The sRGB transfer functions, shared by texture decoding, mip filtering and the CPU
//! shading (which re-exports them as the twins of the GPU's sRGB formats). A leaf module, so
//! textures need not depend on shading.

/// The sRGB transfer function a `*UnormSrgb` render target applies on write.
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Its inverse, applied by the sampler when an albedo map is stored as sRGB.
pub fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}
