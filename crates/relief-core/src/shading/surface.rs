//! Surface parameters onto the lighting model: a material keeps the parameters its source
//! gave ([`SurfaceParams`]), and [`blinn_phong_of`] maps them onto relief's Blinn-Phong/Phong
//! inputs when a draw is prepared (the renderer's draw uniform and the CPU reference both call
//! it), so a loader need not know the lighting model.
//!
//! # Metallic-roughness → Blinn-Phong
//! relief shades with `albedo · N·L + specular · (N·H)^shininess`, where `specular` is an RGB
//! colour. With `r` = roughness, `m` = metallic, `c` = base colour factor and `t` the base
//! colour texel:
//!
//! * `shininess = clamp(2 / r⁴ − 2, 1, 1024)`: the Blinn-Phong exponent whose lobe matches a
//!   Beckmann distribution of slope `α = r²` (Walter et al. 2007, `s = 2/α² − 2`).
//! * `specular = F0 · k` with glTF's `F0 = lerp(0.04, c · t, m)` per channel: a metal's
//!   highlight takes its base colour (gold's is gold, not white), a dielectric's is grey.
//!   `k = (s + 8) / 8` is normalised Blinn-Phong's peak `(s + 8) / 8π` with the `1/π` that
//!   relief's diffuse term and lights already carry (see the light conversion of the glTF
//!   loader), capped so that the factor's brightest channel peaks at 1 (a texel, at most
//!   white, only lowers it). Smooth dielectrics thus get sharp, bright highlights and rough
//!   ones faint, broad ones, as under a physically based renderer.
//! * `albedo = c · t · (1 − m / 2)`: a metal has no diffuse reflection, but without the
//!   environment lighting that gives metals their colour a black diffuse term reads as a hole;
//!   half the base colour stands in for it.
//!
//! `F0 · k` is affine in that albedo, `a + b · albedo` ([`specular_colour`]), so a fragment
//! pays one multiply-add for a tinted highlight and nothing for a grey one (`b = 0`).

use glam::Vec3;

use crate::material::{Material, SurfaceParams};

/// What the Blinn-Phong/Phong lighting of a material reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlinnPhongParams {
    /// Linear RGB diffuse colour.
    pub albedo: Vec3,
    /// Scale of the specular term: its grey part (`a` in [`specular_colour`]).
    pub specular_strength: f32,
    /// Share of the fragment's albedo added to the specular colour (`b`): 0 but for metals,
    /// whose highlight takes the base colour.
    pub specular_from_albedo: f32,
    /// Specular exponent.
    pub shininess: f32,
}

/// A fragment's RGB specular colour from its albedo (the albedo map's texel times the factor
/// the lighting model sees) and the material's `strength` and `from_albedo`: the twin of the
/// shader's `specular_colour`.
pub fn specular_colour(albedo: Vec3, strength: f32, from_albedo: f32) -> Vec3 {
    Vec3::splat(strength) + from_albedo * albedo
}

impl BlinnPhongParams {
    /// See [`specular_colour`].
    pub fn specular_at(&self, albedo: Vec3) -> Vec3 {
        specular_colour(albedo, self.specular_strength, self.specular_from_albedo)
    }

    /// The grey strength closest to the highlight of the albedo factor: the mean of its
    /// channels (the strength itself when the highlight is grey).
    pub fn mean_specular(&self) -> f32 {
        if self.specular_from_albedo == 0.0 {
            return self.specular_strength;
        }
        self.specular_at(self.albedo).element_sum() / 3.0
    }
}

/// Blinn-Phong exponent of a Beckmann lobe of perceptual roughness `r`.
pub fn shininess_from_roughness(r: f32) -> f32 {
    let r = r.clamp(0.0, 1.0).max(0.05);
    // α² as two products, not `powi`: that intrinsic is folded at compile time to a value
    // that can differ in the last bit from the one computed at run time.
    let alpha = r * r;
    (2.0 / (alpha * alpha) - 2.0).clamp(1.0, 1024.0)
}

/// The normalised Blinn-Phong specular of base colour factor `base`, as `(a, b)` of
/// [`specular_colour`] in the albedo `base · texel · (1 − metallic / 2)`.
pub fn specular_from(base: Vec3, metallic: f32, shininess: f32) -> (f32, f32) {
    let m = metallic.clamp(0.0, 1.0);
    let f0 = Vec3::splat(0.04 * (1.0 - m)) + m * base;
    let k = ((shininess + 8.0) / 8.0).min(1.0 / f0.max_element().max(1e-6));
    (0.04 * (1.0 - m) * k, m / (1.0 - 0.5 * m) * k)
}

/// The Blinn-Phong parameters `m` is shaded with.
pub fn blinn_phong_of(m: &Material) -> BlinnPhongParams {
    match m.surface {
        SurfaceParams::BlinnPhong => BlinnPhongParams {
            albedo: m.albedo,
            specular_strength: m.specular_strength,
            specular_from_albedo: 0.0,
            shininess: m.shininess,
        },
        SurfaceParams::MetallicRoughness {
            metallic,
            roughness,
        } => {
            let metallic = metallic.clamp(0.0, 1.0);
            let shininess = shininess_from_roughness(roughness);
            let (specular_strength, specular_from_albedo) =
                specular_from(m.albedo, metallic, shininess);
            BlinnPhongParams {
                albedo: m.albedo * (1.0 - 0.5 * metallic),
                specular_strength,
                specular_from_albedo,
                shininess,
            }
        }
    }
}

impl Material {
    /// See [`blinn_phong_of`].
    pub fn blinn_phong(&self) -> BlinnPhongParams {
        blinn_phong_of(self)
    }

    /// Writes the mapped parameters into `albedo`, `specular_strength` and `shininess` and
    /// makes the material a Blinn-Phong one, for editors that change those fields. A
    /// dielectric shades the same; a metal's tinted highlight becomes a grey one of the mean
    /// strength over its albedo factor (relief's Blinn-Phong specular is grey).
    pub fn make_blinn_phong(&mut self) {
        let p = self.blinn_phong();
        self.albedo = p.albedo;
        self.specular_strength = p.mean_specular();
        self.shininess = p.shininess;
        self.surface = SurfaceParams::BlinnPhong;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roughness_maps_to_beckmann_shininess() {
        assert_eq!(shininess_from_roughness(1.0), 1.0);
        assert!((shininess_from_roughness(0.5) - 30.0).abs() < 1e-4);
        assert_eq!(shininess_from_roughness(0.0), 1024.0);
        // Dielectric, roughness 0.5: F0 0.04 · 38 / 8, grey.
        let (a, b) = specular_from(Vec3::ONE, 0.0, 30.0);
        assert!((a - 0.19).abs() < 1e-6 && b == 0.0, "{a} {b}");
        // A smooth white metal: k capped at 1 / F0 = 1; the albedo is half the base colour.
        assert_eq!(specular_from(Vec3::ONE, 1.0, 1024.0), (0.0, 2.0));
        // A rough dielectric's normalisation is its own: k = 9/8 stays under 1/0.04.
        let (a, b) = specular_from(Vec3::ONE, 0.0, 1.0);
        assert!((a - 0.045).abs() < 1e-7 && b == 0.0, "{a} {b}");
    }

    #[test]
    fn a_metal_highlight_takes_the_base_colour_texel_by_texel() {
        // glTF's default material: fully metallic, fully rough; here red.
        let red = Material {
            albedo: Vec3::new(0.8, 0.0, 0.0),
            surface: SurfaceParams::MetallicRoughness {
                metallic: 1.0,
                roughness: 1.0,
            },
            ..Material::default()
        };
        let p = red.blinn_phong();
        // F0 = the base colour, k = 9/8 (under 1 / 0.8).
        assert!(
            p.specular_at(p.albedo)
                .abs_diff_eq(Vec3::new(0.9, 0.0, 0.0), 1e-6)
        );
        // A half-grey texel halves the base colour, so the highlight.
        let texel = Vec3::splat(0.5);
        let at = p.specular_at(p.albedo * texel);
        assert!(at.abs_diff_eq(Vec3::new(0.45, 0.0, 0.0), 1e-6), "{at}");
        // Half metallic: F0 = lerp(0.04, base, 0.5) in every channel.
        let half = Material {
            surface: SurfaceParams::MetallicRoughness {
                metallic: 0.5,
                roughness: 1.0,
            },
            ..red
        };
        let p = half.blinn_phong();
        let f0 = Vec3::new(0.42, 0.02, 0.02);
        assert!(p.specular_at(p.albedo).abs_diff_eq(f0 * 9.0 / 8.0, 1e-6));
    }

    #[test]
    fn blinn_phong_materials_are_read_as_they_are_and_metals_are_mapped() {
        let plain = Material::default();
        let p = plain.blinn_phong();
        assert_eq!(
            (p.albedo, p.specular_strength, p.shininess),
            (plain.albedo, plain.specular_strength, plain.shininess)
        );
        let mut gold = Material {
            albedo: Vec3::new(1.0, 0.8, 0.4),
            surface: SurfaceParams::MetallicRoughness {
                metallic: 1.0,
                roughness: 0.3,
            },
            ..Material::default()
        };
        let p = gold.blinn_phong();
        assert!(p.albedo.abs_diff_eq(Vec3::new(0.5, 0.4, 0.2), 1e-6));
        // Gold's highlight is gold, at most 1 in its brightest channel.
        let highlight = p.specular_at(p.albedo);
        assert!(
            highlight.abs_diff_eq(Vec3::new(1.0, 0.8, 0.4), 1e-6),
            "{highlight}"
        );
        assert!((p.shininess - (2.0 / 0.3f32.powi(4) - 2.0)).abs() < 1e-2);
        gold.make_blinn_phong();
        assert_eq!(gold.surface, SurfaceParams::BlinnPhong);
        let q = gold.blinn_phong();
        assert_eq!((q.albedo, q.shininess), (p.albedo, p.shininess));
        assert!(
            (q.specular_strength - 2.2 / 3.0).abs() < 1e-6,
            "the highlight's mean"
        );
        // A dielectric converts without a change.
        let mut plastic = Material {
            surface: SurfaceParams::MetallicRoughness {
                metallic: 0.0,
                roughness: 0.5,
            },
            ..gold.clone()
        };
        let before = plastic.blinn_phong();
        plastic.make_blinn_phong();
        assert_eq!(
            plastic.blinn_phong(),
            before,
            "converting keeps the shading"
        );
    }
}
