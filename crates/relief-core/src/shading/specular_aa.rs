//! Specular anti-aliasing of normal maps (Toksvig 2005): CPU twins of the shader's
//! `normal_length` and `toksvig_shininess` (`normal_map.wgsl`).
//!
//! # Why the mip chain keeps averaged normals unnormalised
//! The shader needs, per fetched texel, how much the map's normals under the pixel disagree.
//! The length of their average says exactly that, so a normal map's mip levels store the average
//! as it is ([`crate::texture::Texture::mip_chain`]) and the shader normalises after the fetch
//! (it always did, for the strength). The alternative, unit normals plus `|Nₐ|` in a texture of
//! its own, costs another binding and upload per normal map and misses what trilinear and
//! anisotropic filtering add between levels; storing the length in the normals' spare channel is
//! not possible, since alpha holds packed heights. Short vectors survive the 8-bit remap (their
//! components stay in [−1, 1]); DirectX maps only flip green, which keeps the length. Two-channel
//! ([`NormalEncoding::Xy`]) maps reconstruct `z` as `sqrt(1 − x² − y²)`, which is unit length
//! again: they get averaged XY (better than before) but no widening.

use glam::Vec4;

use crate::material::NormalEncoding;

/// How far an 8-bit texel's vector can miss unit length from rounding alone: each component is
/// off by up to 1/255 in [−1, 1], so the length by up to √3/255 ≈ 0.0068. Lengths within it of
/// one count as one, so the full-resolution map keeps its exponent exactly.
pub const LENGTH_ALLOWANCE: f32 = 0.007;

/// The length `|Nₐ|` of a fetched normal-map texel's vector before strength applies, with
/// [`LENGTH_ALLOWANCE`] taken off and clamped to [0, 1]: 1 where the texels under the pixel
/// agree, shorter the more they spread. [`NormalEncoding::Xy`] maps always give 1.
///
/// At minification the filtered vector is the mean over the pixel's footprint, which is what
/// Toksvig's formula wants. At magnification bilinear filtering between two unit normals an
/// angle Δ apart shortens the blend by `1 − cos(Δ/2)`, under the allowance for Δ up to 13°, so
/// a smooth map magnified keeps its exponent.
pub fn normal_length(texel: Vec4, encoding: NormalEncoding) -> f32 {
    let x = texel.x * 2.0 - 1.0;
    let y = texel.y * 2.0 - 1.0;
    let len = match encoding {
        NormalEncoding::Xyz => {
            let z = texel.z * 2.0 - 1.0;
            (x * x + y * y + z * z).sqrt()
        }
        NormalEncoding::Xy => (x * x + y * y).sqrt().max(1.0),
    };
    (len / (1.0 - LENGTH_ALLOWANCE)).clamp(0.0, 1.0)
}

/// Toksvig's effective Blinn-Phong exponent for a normal of length `len` (in [0, 1]):
/// `s' = len / (len + s·(1 − len)) · s`. It is `s` at length 1, falls monotonically with the
/// length and reaches 0 at length 0. (Derived for Blinn-Phong's `N·H` lobe; Phong's `V·R` lobe
/// gets the same widening, an approximation.)
pub fn toksvig_shininess(shininess: f32, len: f32) -> f32 {
    let len = len.clamp(0.0, 1.0);
    len / (len + shininess * (1.0 - len)).max(1e-6) * shininess
}

/// The scale of the specular term that keeps the widened lobe's energy: relief's Blinn-Phong
/// term `(N·H)^s` has a peak of 1 whatever `s`, while as a distribution of half vectors it
/// integrates (cosine-weighted) to `2π/(s + 2)`. A lobe widened from `s` to `s'` without this
/// would reflect `(s + 2)/(s' + 2)` times the light (Toksvig's paper scales the same way, with
/// `s + 1`, for Phong's lobe).
pub fn toksvig_scale(shininess: f32, widened: f32) -> f32 {
    (2.0 + widened) / (2.0 + shininess).max(1e-6)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn toksvig_keeps_unit_normals_and_widens_short_ones_monotonically() {
        for s in [1.0, 8.0, 32.0, 256.0] {
            assert!((toksvig_shininess(s, 1.0) - s).abs() < 1e-5 * s);
            assert!(toksvig_shininess(s, 1e-4) < 0.01 * s);
            assert_eq!(toksvig_shininess(s, 0.0), 0.0);
            let mut prev = 0.0;
            for i in 1..=100 {
                let v = toksvig_shininess(s, i as f32 / 100.0);
                assert!(
                    v > prev,
                    "s = {s}: not increasing at |N| = {}",
                    i as f32 / 100.0
                );
                prev = v;
            }
        }
        // |N| = 0.9 at s = 32: 0.9 / (0.9 + 3.2) · 32.
        assert!((toksvig_shininess(32.0, 0.9) - 0.9 / 4.1 * 32.0).abs() < 1e-4);
        assert_eq!(toksvig_scale(32.0, 32.0), 1.0);
        assert!((toksvig_scale(32.0, 6.5) - 0.25).abs() < 1e-6);
    }

    #[test]
    fn lengths_of_texels_within_rounding_count_as_one() {
        let texel = |n: Vec3| (n * 0.5 + 0.5).extend(1.0);
        let q = |v: Vec4| (v * 255.0).round() / 255.0;
        for n in [
            Vec3::Z,
            Vec3::new(0.3, -0.4, 0.866),
            Vec3::new(0.6, 0.6, 0.53),
        ] {
            let n = n.normalize();
            assert_eq!(normal_length(q(texel(n)), NormalEncoding::Xyz), 1.0);
        }
        let short = normal_length(texel(Vec3::new(0.0, 0.3, 0.4)), NormalEncoding::Xyz);
        assert!((short - 0.5 / (1.0 - LENGTH_ALLOWANCE)).abs() < 1e-6);
        assert_eq!(
            normal_length(texel(Vec3::new(0.0, 0.3, 0.4)), NormalEncoding::Xy),
            1.0
        );
    }
}
