//! CPU reference shading: one Rust twin for each WGSL lighting function in
//! `relief-render/src/shaders/lighting.wgsl`, with the same names and the same maths. Tests
//! render a scene on the GPU and compare every pixel with these functions.
//!
//! # The sign trap
//! The course's snippet computes `light_dir = normalize(frag_pos - light_pos)`: that vector points
//! from the light *to* the surface, and with it `N·L` is negative exactly where the surface is
//! lit. Every formula here uses `L = normalize(light_pos - frag_pos)`, the direction from the
//! surface towards the light; see [`light_vector`] and its test.
//!
//! Normal and height maps are read by [`decode_normal`] and [`height_value`].

mod normal;

use glam::{Vec3, Vec4};

pub mod cone;
pub mod maxmip;
pub mod parallax;
pub mod shadow;
pub mod shadow_filter;
pub mod silhouette;
pub mod specular_aa;
pub mod surface;

pub use normal::{decode_normal, encode_normal, height_value, mirrored_normal, uv_tangent};

pub use crate::color::{linear_to_srgb, srgb_to_linear};
use crate::light::{Attenuation, Light, LightKind};
use crate::material::LightingModel;

/// Direction from the surface towards the light and the distance to it (infinite for a
/// directional light).
pub fn light_vector(light: &Light, frag_pos: Vec3) -> (Vec3, f32) {
    match light.kind {
        LightKind::Point { position, .. } | LightKind::Spot { position, .. } => {
            let d = position - frag_pos;
            (d.normalize_or_zero(), d.length())
        }
        LightKind::Directional { direction } => (-direction.normalize_or_zero(), f32::INFINITY),
    }
}

/// The distance falloff `1 / (constant + linear·d + quadratic·d²)`; 1 at infinite distance
/// (directional lights).
pub fn attenuation_factor(a: Attenuation, distance: f32) -> f32 {
    if !distance.is_finite() {
        return 1.0;
    }
    1.0 / (a.constant + a.linear * distance + a.quadratic * distance * distance).max(1e-6)
}

/// 1 inside the inner cone, 0 outside the outer cone, linear in the cosine between them.
pub fn spot_factor(spot_direction: Vec3, l: Vec3, cos_inner: f32, cos_outer: f32) -> f32 {
    let cos_theta = (-l).dot(spot_direction);
    ((cos_theta - cos_outer) / (cos_inner - cos_outer).max(1e-6)).clamp(0.0, 1.0)
}

/// Lambert's cosine term `max(N·L, 0)`.
pub fn diffuse_term(n: Vec3, l: Vec3) -> f32 {
    n.dot(l).max(0.0)
}

/// GLSL's `reflect(i, n) = i − 2·dot(n, i)·n`.
pub fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - 2.0 * n.dot(i) * n
}

/// Phong: `pow(max(V·R, 0), s)` with `R = reflect(−L, N)`. Exactly 0 once the angle between V
/// and R passes 90°, which is the visible cut-off Blinn-Phong was invented to avoid.
pub fn phong_specular(n: Vec3, l: Vec3, v: Vec3, shininess: f32) -> f32 {
    let r = reflect(-l, n);
    v.dot(r).max(0.0).powf(shininess)
}

/// Blinn-Phong: `pow(max(N·H, 0), s)` with the halfway vector `H = normalize(L + V)`.
pub fn blinn_phong_specular(n: Vec3, l: Vec3, v: Vec3, shininess: f32) -> f32 {
    let h = (l + v).normalize_or_zero();
    n.dot(h).max(0.0).powf(shininess)
}

/// The specular term of `model`: [`phong_specular`] or [`blinn_phong_specular`].
pub fn specular_term(model: LightingModel, n: Vec3, l: Vec3, v: Vec3, shininess: f32) -> f32 {
    match model {
        LightingModel::Phong => phong_specular(n, l, v, shininess),
        LightingModel::BlinnPhong => blinn_phong_specular(n, l, v, shininess),
    }
}

/// Everything one fragment's lighting depends on, in one space (world or tangent).
#[derive(Debug, Clone, Copy)]
pub struct Surface {
    /// Fragment position.
    pub position: Vec3,
    /// Unit shading normal.
    pub normal: Vec3,
    /// Linear RGB base colour, the albedo map already applied.
    pub albedo: Vec3,
    /// Ambient term as a fraction of the albedo.
    pub ambient: f32,
    /// Linear RGB specular colour: the material's strength, tinted by the albedo for a metal
    /// ([`surface::specular_colour`]).
    pub specular: Vec3,
    /// Specular exponent.
    pub shininess: f32,
    /// Which specular term is used.
    pub model: LightingModel,
}

impl Surface {
    /// What the BRDF needs of it.
    pub fn brdf_inputs(&self) -> BlinnPhongInputs {
        BlinnPhongInputs {
            albedo: self.albedo,
            specular: self.specular,
            shininess: self.shininess,
            model: self.model,
        }
    }
}

/// The inputs of the Blinn-Phong/Phong BRDF, all explicit: the twin of the shader's struct of
/// the same name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlinnPhongInputs {
    /// Linear RGB base colour.
    pub albedo: Vec3,
    /// Linear RGB specular colour.
    pub specular: Vec3,
    /// Specular exponent.
    pub shininess: f32,
    /// Which specular term is used.
    pub model: LightingModel,
}

/// Reflected light for a unit light from `l` seen from `v`, the cosine term included:
/// `diffuse · albedo + specular term · specular colour`.
pub fn brdf(n: Vec3, l: Vec3, v: Vec3, s: &BlinnPhongInputs) -> Vec3 {
    let diffuse = diffuse_term(n, l) * s.albedo;
    diffuse + specular_term(s.model, n, l, v, s.shininess) * s.specular
}

/// Whether a cut-out surface is missing where its `coverage` (albedo alpha times the
/// material's) is under `cutoff`: glTF's `MASK`.
pub fn alpha_masked(coverage: f32, cutoff: f32) -> bool {
    coverage < cutoff
}

/// Distance and cone falloff of `light` at `position`.
pub fn light_falloff(light: &Light, position: Vec3) -> f32 {
    let (l, distance) = light_vector(light, position);
    match light.kind {
        LightKind::Point { attenuation, .. } => attenuation_factor(attenuation, distance),
        LightKind::Spot {
            direction,
            inner,
            outer,
            attenuation,
            ..
        } => {
            attenuation_factor(attenuation, distance)
                * spot_factor(direction.normalize_or_zero(), l, inner.cos(), outer.cos())
        }
        LightKind::Directional { .. } => 1.0,
    }
}

/// The contribution of one light: `brdf · colour · falloff`, seen from `eye` (a position with
/// w = 1, or the direction towards an orthographic camera with w = 0: [`Camera::eye`]).
///
/// [`Camera::eye`]: crate::Camera::eye
pub fn shade_light(s: &Surface, light: &Light, eye: Vec4) -> Vec3 {
    let (l, _) = light_vector(light, s.position);
    let v = crate::camera::towards_eye(eye, s.position);
    brdf(s.normal, l, v, &s.brdf_inputs()) * light.color * light_falloff(light, s.position)
}

/// glTF's occlusion: `1 + strength · (r − 1)` for an occlusion texel's R, so strength 0
/// leaves ambient light whole.
pub fn occlusion_factor(r: f32, strength: f32) -> f32 {
    1.0 + strength * (r - 1.0)
}

/// Ambient light, darkened by occlusion (which darkens nothing else).
pub fn ambient_term(albedo: Vec3, ambient: f32, occlusion: f32) -> Vec3 {
    ambient * albedo * occlusion
}

/// Ambient plus every light: what the fragment shader's `shade` sums for a surface without
/// occlusion or emission maps (see [`shade_point`]).
pub fn shade_surface(s: &Surface, lights: &[Light], eye: Vec4) -> Vec3 {
    shade_point(s, lights, eye, 1.0, Vec3::ZERO)
}

/// The fragment shader's sum in full: ambient darkened by `occlusion` ([`occlusion_factor`]),
/// every light, and `emission` (the emissive factor times the emissive map's colour) added.
pub fn shade_point(
    s: &Surface,
    lights: &[Light],
    eye: Vec4,
    occlusion: f32,
    emission: Vec3,
) -> Vec3 {
    let lit = lights.iter().fold(
        ambient_term(s.albedo, s.ambient, occlusion),
        |acc, light| acc + shade_light(s, light, eye),
    );
    lit + emission
}

/// A shaded colour as the 8-bit pixel the GPU would store, with or without sRGB encoding.
pub fn to_rgba8(c: Vec4, srgb: bool) -> [u8; 4] {
    let enc = |x: f32| {
        if srgb {
            linear_to_srgb(x)
        } else {
            x.clamp(0.0, 1.0)
        }
    };
    let q = |x: f32| (x * 255.0).round() as u8;
    [
        q(enc(c.x)),
        q(enc(c.y)),
        q(enc(c.z)),
        q(c.w.clamp(0.0, 1.0)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: Vec3 = Vec3::Y;

    fn at_angle_from_normal(deg: f32) -> Vec3 {
        let r = deg.to_radians();
        Vec3::new(r.sin(), r.cos(), 0.0)
    }

    #[test]
    fn light_vector_points_from_surface_to_light_not_the_course_sign() {
        let light = Light::point(Vec3::new(0.0, 2.0, 0.0), Vec3::ONE);
        let (l, d) = light_vector(&light, Vec3::ZERO);
        assert_eq!(l, Vec3::Y);
        assert_eq!(d, 2.0);
        // The course's `frag_pos - light_pos` would make a surface facing its light unlit.
        let course = (Vec3::ZERO - Vec3::new(0.0, 2.0, 0.0)).normalize();
        assert_eq!(diffuse_term(N, course), 0.0);
        assert_eq!(diffuse_term(N, l), 1.0);
    }

    #[test]
    fn diffuse_head_on_at_60_degrees_and_behind() {
        assert_eq!(diffuse_term(N, Vec3::Y), 1.0);
        assert!((diffuse_term(N, at_angle_from_normal(60.0)) - 0.5).abs() < 1e-6);
        assert_eq!(diffuse_term(N, -Vec3::Y), 0.0);
        assert_eq!(diffuse_term(N, at_angle_from_normal(120.0)), 0.0);
    }

    #[test]
    fn mirror_direction_gives_full_specular_for_both_models() {
        let l = at_angle_from_normal(30.0);
        let v = at_angle_from_normal(-30.0);
        assert!((phong_specular(N, l, v, 32.0) - 1.0).abs() < 1e-5);
        assert!((blinn_phong_specular(N, l, v, 32.0) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn phong_is_exactly_zero_past_90_degrees_while_blinn_phong_is_not() {
        // Light and eye both grazing on the same side: the angle between V and R is 160°.
        let l = at_angle_from_normal(80.0);
        let v = at_angle_from_normal(80.0);
        let r = reflect(-l, N);
        assert!(v.dot(r) < 0.0, "the view-reflection angle must exceed 90°");
        assert_eq!(phong_specular(N, l, v, 8.0), 0.0);
        let blinn = blinn_phong_specular(N, l, v, 8.0);
        // H = normalize(L + V) = L here, so N·H = cos 80°.
        assert!((blinn - 80f32.to_radians().cos().powf(8.0)).abs() < 1e-7);
        assert!(blinn > 0.0);
    }

    #[test]
    fn attenuation_and_spot_cone() {
        let a = Attenuation {
            constant: 1.0,
            linear: 0.09,
            quadratic: 0.032,
        };
        assert!((attenuation_factor(a, 10.0) - 1.0 / (1.0 + 0.9 + 3.2)).abs() < 1e-6);
        assert_eq!(attenuation_factor(Attenuation::NONE, 123.0), 1.0);
        let (ci, co) = (10f32.to_radians().cos(), 20f32.to_radians().cos());
        let down = -Vec3::Y;
        assert_eq!(spot_factor(down, Vec3::Y, ci, co), 1.0);
        assert_eq!(spot_factor(down, at_angle_from_normal(30.0), ci, co), 0.0);
        let mid = spot_factor(down, at_angle_from_normal(15.0), ci, co);
        assert!(mid > 0.0 && mid < 1.0);
    }

    #[test]
    fn shade_surface_sums_ambient_and_lights() {
        let s = Surface {
            position: Vec3::ZERO,
            normal: N,
            albedo: Vec3::new(1.0, 0.5, 0.25),
            ambient: 0.05,
            specular: Vec3::splat(0.3),
            shininess: 32.0,
            model: LightingModel::BlinnPhong,
        };
        let light = Light::point(Vec3::new(0.0, 1.0, 0.0), Vec3::ONE);
        // Light and eye straight above: diffuse 1, specular 1.
        let c = shade_surface(&s, &[light], Vec4::new(0.0, 5.0, 0.0, 1.0));
        assert!(c.abs_diff_eq(Vec3::new(1.05 + 0.3, 0.525 + 0.3, 0.2625 + 0.3), 1e-5));
        let dark = shade_surface(&s, &[], Vec4::new(0.0, 1.0, 0.0, 1.0));
        assert!(dark.abs_diff_eq(s.albedo * 0.05, 1e-7));
    }

    #[test]
    fn occlusion_darkens_ambient_only_and_emission_adds() {
        let s = Surface {
            position: Vec3::ZERO,
            normal: N,
            albedo: Vec3::new(1.0, 0.5, 0.25),
            ambient: 0.2,
            specular: Vec3::splat(0.3),
            shininess: 32.0,
            model: LightingModel::BlinnPhong,
        };
        assert_eq!(occlusion_factor(0.25, 1.0), 0.25);
        assert_eq!(occlusion_factor(0.25, 0.0), 1.0);
        assert_eq!(occlusion_factor(0.25, 0.5), 0.625);
        let light = Light::point(Vec3::Y, Vec3::ONE);
        let eye = Vec4::new(0.0, 5.0, 0.0, 1.0);
        let full = shade_surface(&s, &[light], eye);
        let occluded = shade_point(&s, &[light], eye, 0.25, Vec3::ZERO);
        // Only the ambient part (0.2 · albedo) loses three quarters.
        assert!((full - occluded).abs_diff_eq(0.75 * 0.2 * s.albedo, 1e-6));
        let glowing = shade_point(&s, &[light], eye, 1.0, Vec3::new(0.0, 0.5, 0.0));
        assert!((glowing - full).abs_diff_eq(Vec3::new(0.0, 0.5, 0.0), 1e-6));
    }

    #[test]
    fn srgb_round_trip() {
        for i in 0..=255 {
            let x = i as f32 / 255.0;
            assert!((srgb_to_linear(linear_to_srgb(x)) - x).abs() < 1e-5);
        }
        assert_eq!(
            to_rgba8(Vec4::new(0.5, 0.0, 1.0, 1.0), true),
            [188, 0, 255, 255]
        );
        assert_eq!(
            to_rgba8(Vec4::new(0.5, 0.0, 1.0, 1.0), false),
            [128, 0, 255, 255]
        );
    }
}
