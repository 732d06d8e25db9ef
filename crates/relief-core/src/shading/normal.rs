//! Reading normal and height maps: [`decode_normal`] is the CPU twin of the shader's
//! `decode_normal`, with the same maths; [`height_value`] is what the shader gets from the
//! height texture's R (where the uploader puts the material's channel) after its `texel_depth`.

use glam::{Mat3, Vec2, Vec3, Vec4};

use crate::material::{Channel, HeightKind, NormalConvention, NormalEncoding};
use crate::texture::Wrap;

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

/// A decoded normal `n` of a map sampled at `uv` with `wrap` along u and v. Mirrored repeat
/// ([`Wrap::Mirror`]) shows every other copy of the map reflected, and a reflected copy's
/// slopes run the other way: `n.x` turns over where `floor(u)` is odd, `n.y` where `floor(v)`
/// is, so a mirrored copy of a bump is lit as a bump. (A parallax march needs nothing of the
/// kind: a reflected height field is still a height field.) The twin of the shader's
/// `mirrored_normal`.
pub fn mirrored_normal(n: Vec3, uv: Vec2, wrap: [Wrap; 2]) -> Vec3 {
    // fract as WGSL has it (x − floor x): at least a half for an odd floor, negative u too.
    let odd = |t: f32| t * 0.5 - (t * 0.5).floor() >= 0.5;
    let turn = |c: f32, t: f32, w: Wrap| if w == Wrap::Mirror && odd(t) { -c } else { c };
    Vec3::new(turn(n.x, uv.x, wrap[0]), turn(n.y, uv.y, wrap[1]), n.z)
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

/// The tangent of the material's texture space: the twin of `uv_tangent` in the renderer's
/// WGSL. Maps are sampled at `uv' = A·uv + offset` (`A` the 2×2 linear part of
/// `uv_transform`), so a normal map's +X runs along `dP/du'`, not along the mesh's `dP/du`.
/// With `T = dP/du` and `B = dP/dv = w·cross(N, T)`, `dP/du' = T·(A⁻¹)₀₀ + B·(A⁻¹)₁₀`: a
/// rotation turns T and B with it, a non-uniform scale (with a rotation) bends T towards the
/// squeezed axis, a mirror (`det A < 0`) flips the handedness `w`. The result keeps the length
/// of `t` (which carries the model's scale), so the identity returns `t` itself; a singular
/// transform or a zero tangent is kept.
pub fn uv_tangent(n: Vec3, t: Vec4, uv_transform: Mat3) -> Vec4 {
    let a = uv_transform;
    let det = a.x_axis.x * a.y_axis.y - a.y_axis.x * a.x_axis.y;
    if det.abs() < 1e-12 {
        return t;
    }
    let s = det.signum();
    let t3 = t.truncate();
    let b = t.w * n.normalize_or_zero().cross(t3);
    let d = s * (a.y_axis.y * t3 - a.x_axis.y * b);
    let len2 = d.length_squared();
    if len2 < 1e-24 {
        return t;
    }
    (d * (t3.length() / len2.sqrt())).extend(s * t.w)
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

    /// dP/du' by finite differences on the plane P(u, v) = u·X + v·Y, against the closed form.
    #[test]
    fn uv_tangent_is_the_derivative_along_the_transformed_u() {
        let cases = [
            Mat3::from_scale(glam::Vec2::new(-1.0, 1.0)),
            Mat3::from_scale(glam::Vec2::new(1.0, -1.0)),
            Mat3::from_angle(90f32.to_radians()),
            Mat3::from_angle(180f32.to_radians()),
            Mat3::from_translation(glam::Vec2::new(0.3, 0.1))
                * Mat3::from_angle(37f32.to_radians())
                * Mat3::from_scale(glam::Vec2::new(3.0, 0.5)),
        ];
        for a in cases {
            let got = uv_tangent(Vec3::Z, Vec4::new(1.0, 0.0, 0.0, 1.0), a);
            // uv = A⁻¹(uv' − offset); P = (u, v, 0). Step u' by h with v' fixed.
            let inv = a.inverse();
            let p = |uvp: glam::Vec2| inv.transform_point2(uvp).extend(0.0);
            let base = glam::Vec2::new(0.2, 0.4);
            let dp_du = (p(base + glam::Vec2::X * 1e-3) - p(base)) / 1e-3;
            let dp_dv = (p(base + glam::Vec2::Y * 1e-3) - p(base)) / 1e-3;
            let t = got.truncate().normalize();
            assert!(
                t.abs_diff_eq(dp_du.normalize(), 1e-3),
                "{a}: {t} vs {dp_du}"
            );
            // The handedness says on which side of T the texture's +v runs.
            let side = Vec3::Z.cross(t).dot(dp_dv).signum();
            assert_eq!(got.w, side, "{a}: handedness");
        }
        let t = Vec4::new(0.6, 0.8, 0.0, -1.0);
        assert!(uv_tangent(Vec3::Z, t, Mat3::IDENTITY).abs_diff_eq(t, 1e-6));
        let long = Vec4::new(1.8, 2.4, 0.0, -1.0);
        let scaled = uv_tangent(Vec3::Z, long, Mat3::from_scale(glam::Vec2::splat(5.0)));
        assert!(
            (scaled.truncate().length() - 3.0).abs() < 1e-5,
            "keeps the length"
        );
        assert_eq!(uv_tangent(Vec3::Z, t, Mat3::ZERO), t);
    }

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

    #[test]
    fn mirrored_copies_turn_their_normals_over() {
        let n = Vec3::new(0.6, -0.48, 0.64);
        // u's copy: 0 kept, 1 reflected, −1 reflected, 2 kept, −2 kept.
        for (u, flipped) in [
            (0.2, false),
            (1.2, true),
            (-0.2, true),
            (2.7, false),
            (-1.3, false),
        ] {
            let m = mirrored_normal(n, Vec2::new(u, 0.5), [Wrap::Mirror, Wrap::Repeat]);
            let x = if flipped { -n.x } else { n.x };
            assert_eq!(m, Vec3::new(x, n.y, n.z), "u {u}");
        }
        let both = mirrored_normal(n, Vec2::new(1.5, 1.5), [Wrap::Mirror; 2]);
        assert_eq!(both, Vec3::new(-n.x, -n.y, n.z));
        for w in [Wrap::Repeat, Wrap::Clamp] {
            assert_eq!(mirrored_normal(n, Vec2::new(1.5, -0.5), [w; 2]), n, "{w}");
        }
    }
}
