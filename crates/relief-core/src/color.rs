//! The sRGB transfer functions, shared by texture decoding, mip filtering and the CPU
//! shading (which re-exports them as the twins of the GPU's sRGB formats). A leaf module, so
//! textures need not depend on shading.

use std::sync::OnceLock;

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

/// An 8-bit sRGB code as `(linear_to_srgb(c) * 255.0).round() as u8` gives it, for every `c`
/// (NaN and out-of-range values included), without a `powf` a channel: a cold start encodes
/// every texel of the generated albedo maps. The encoding only grows with `c`, so the code is
/// the count of the 255 thresholds at or below `c`, each the least input giving its code.
pub fn linear_to_srgb8(c: f32) -> u8 {
    static THRESHOLDS: OnceLock<[f32; 255]> = OnceLock::new();
    let t = THRESHOLDS.get_or_init(|| std::array::from_fn(|k| least_input_for(k as u8 + 1)));
    t.partition_point(|&t| t <= c) as u8
}

/// What [`linear_to_srgb8`] stands for.
fn encode_srgb8(c: f32) -> u8 {
    (linear_to_srgb(c) * 255.0).round() as u8
}

/// The least `f32` in [0, 1] that encodes to `code` or more: a bisection over the bit
/// patterns of the positive floats, which are ordered as the floats are.
fn least_input_for(code: u8) -> f32 {
    let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if encode_srgb8(f32::from_bits(mid)) >= code {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    f32::from_bits(lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every threshold's neighbours, a stride through [0, 1] and the odd values: the table
    /// and the formula agree on all of them. (Every float in [0, 1] was compared once, in a
    /// release build: the same.)
    #[test]
    fn the_threshold_table_encodes_as_the_formula() {
        let mut inputs = vec![
            f32::NAN,
            f32::NEG_INFINITY,
            -1.0,
            -0.0,
            0.0,
            1.0,
            1.5,
            f32::INFINITY,
        ];
        for code in 1..=255u8 {
            let t = least_input_for(code).to_bits();
            inputs.extend([t - 1, t, t + 1].map(f32::from_bits));
        }
        inputs.extend((0..1.0f32.to_bits()).step_by(4099).map(f32::from_bits));
        for c in inputs {
            assert_eq!(
                linear_to_srgb8(c),
                encode_srgb8(c),
                "{c} ({:#x})",
                c.to_bits()
            );
        }
        assert_eq!(linear_to_srgb8(0.5), 188);
    }
}
