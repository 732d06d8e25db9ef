//! Reading normal and height maps: [`decode_normal`] is the CPU twin of the shader's
//! `decode_normal`, with the same maths; [`height_value`] is what the shader gets from the
//! height texture's R (where the uploader puts the material's channel) after its `texel_depth`.

use glam::{Vec3, Vec4};

use crate::material::{Channel, HeightKind, NormalConvention, NormalEncoding};

/// A normal-map texel (linear, [0, 1]) to a unit tangent-space normal, in OpenGL's frame
/// (+X along +u, +Y along +v, +Z out of the surface):
///
/// 1. `xy = texel.xy · 2 − 1`; DirectX maps store −Y, so their green is negated.
/// 2. `z = texel.z · 2 − 1` for [`NormalEncoding::Xyz`]; for [`NormalEncoding::Xy`] (two-channel
///    maps) `z = sqrt(max(0, 1 − x² − y²))`, reconstructed before the strength applies.
/// 3. `n = normalize(strength · x, strength · y, z)`: strength tilts the relief without
///    changing where the surface faces straight out. A zero vector decodes as `(0, 0, 1)`.
pub fn decode_normal(
    texel: Vec4,
    convention: NormalConvention,
    encoding: NormalEncoding,
    strength: f32,
) -> Vec3 {
    let mut x = texel.x * 2.0 - 1.0;
    let mut y = texel.y * 2.0 - 1.0;
    if convention == NormalConvention::DirectX {
        y = -y;
    }
    let z = match encoding {
        NormalEncoding::Xyz => texel.z * 2.0 - 1.0,
        NormalEncoding::Xy => (1.0 - x * x - y * y).max(0.0).sqrt(),
    };
    x *= strength;
    y *= strength;
    let n = Vec3::new(x, y, z);
    let len2 = n.length_squared();
    if len2 > 1e-12 {
        n / len2.sqrt()
    } else {
        Vec3::Z
    }
}

/// The inverse of [`decode_normal`] at strength 1 for [`NormalEncoding::Xyz`]: a unit normal in
/// OpenGL's frame to the RGB a map of `convention` stores, in [0, 1].
pub fn encode_normal(n: Vec3, convention: NormalConvention) -> Vec3 {
    let y = match convention {
        NormalConvention::OpenGl => n.y,
        NormalConvention::DirectX => -n.y,
    };
    Vec3::new(n.x, y, n.z) * 0.5 + 0.5
}

/// The height a height-map texel gives, in [0, 1] with 1 the top of the relief: the value of
/// `channel`, or one minus it for a depth map (white = deep).
pub fn height_value(texel: Vec4, kind: HeightKind, channel: Channel) -> f32 {
    let v = match channel {
        Channel::R => texel.x,
        Channel::A => texel.w,
    };
    match kind {
        HeightKind::Height => v,
        HeightKind::Depth => 1.0 - v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GL: NormalConvention = NormalConvention::OpenGl;
    const DX: NormalConvention = NormalConvention::DirectX;

    #[test]
    fn flat_texel_is_straight_out_in_every_reading() {
        let flat = Vec4::new(0.5, 0.5, 1.0, 1.0);
        for c in [GL, DX] {
            for e in [NormalEncoding::Xyz, NormalEncoding::Xy] {
                assert!(decode_normal(flat, c, e, 3.0).abs_diff_eq(Vec3::Z, 1e-6));
            }
        }
    }

    #[test]
    fn directx_flips_green_only() {
        let t = Vec4::new(0.75, 0.75, 0.9, 1.0);
        let gl = decode_normal(t, GL, NormalEncoding::Xyz, 1.0);
        let dx = decode_normal(t, DX, NormalEncoding::Xyz, 1.0);
        assert!(gl.y > 0.0 && dx.y < 0.0);
        assert!(Vec3::new(gl.x, -gl.y, gl.z).abs_diff_eq(dx, 1e-6));
        assert!(encode_normal(dx, DX).abs_diff_eq(encode_normal(gl, GL), 1e-6));
    }

    #[test]
    fn xy_encoding_reconstructs_z_and_ignores_blue() {
        let (x, y) = (0.3f32, -0.4f32);
        let t = Vec4::new(x * 0.5 + 0.5, y * 0.5 + 0.5, 0.0, 1.0);
        let n = decode_normal(t, GL, NormalEncoding::Xy, 1.0);
        assert!(n.abs_diff_eq(Vec3::new(x, y, (1.0 - x * x - y * y).sqrt()), 1e-6));
    }

    #[test]
    fn strength_scales_the_tilt_then_renormalises() {
        // 45° tilt about Y: (sin, 0, cos). Strength 2 doubles tan(tilt).
        let n0 = Vec3::new(0.5f32.sqrt(), 0.0, 0.5f32.sqrt());
        let t = (n0 * 0.5 + 0.5).extend(1.0);
        let n = decode_normal(t, GL, NormalEncoding::Xyz, 2.0);
        assert!((n.length() - 1.0).abs() < 1e-6);
        assert!((n.x / n.z - 2.0).abs() < 1e-5, "{n}");
        assert_eq!(
            decode_normal(Vec4::new(0.5, 0.5, 0.5, 1.0), GL, NormalEncoding::Xyz, 1.0),
            Vec3::Z
        );
    }

    #[test]
    fn height_reads_its_channel_and_inverts_depth() {
        let t = Vec4::new(0.2, 0.0, 0.0, 0.9);
        assert_eq!(height_value(t, HeightKind::Height, Channel::R), 0.2);
        assert_eq!(height_value(t, HeightKind::Depth, Channel::R), 0.8);
        assert_eq!(height_value(t, HeightKind::Height, Channel::A), 0.9);
        assert!((height_value(t, HeightKind::Depth, Channel::A) - 0.1).abs() < 1e-6);
    }
}
