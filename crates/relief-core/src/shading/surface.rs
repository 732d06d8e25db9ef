//! Surface parameters onto the lighting model: a material keeps the parameters its source
//! gave ([`SurfaceParams`]), and [`blinn_phong_of`] maps them onto relief's Blinn-Phong/Phong
//! inputs when a draw is prepared (the renderer's draw uniform and the CPU reference both call
//! it), so a loader need not know the lighting model.
//!
//! # Metallic-roughness → Blinn-Phong
//! relief shades with `albedo · N·L + specular_strength · (N·H)^shininess`. With
//! `r` = roughness, `m` = metallic and `c` = base colour factor:
//!
//! * `shininess = clamp(2 / r⁴ − 2, 1, 1024)`: the Blinn-Phong exponent whose lobe matches a
//!   Beckmann distribution of slope `α = r²` (Walter et al. 2007, `s = 2/α² − 2`).
//! * `specular_strength = clamp(F0 · (shininess + 8) / 8, 0, 1)` with
//!   `F0 = lerp(0.04, mean(c), m)`: normalised Blinn-Phong has a peak of `(s + 8) / 8π · F0`,
//!   and relief's diffuse term, like its lights, already carries glTF's `1/π` (see the light
//!   conversion of the glTF loader), which leaves `(s + 8) / 8 · F0`. Smooth dielectrics thus
//!   get sharp, bright highlights and rough ones faint, broad ones, as under a physically based
//!   renderer.
//! * `albedo = c · (1 − m / 2)`: a metal has no diffuse reflection, but without the
//!   environment lighting that gives metals their colour a black diffuse term reads as a hole;
//!   half the base colour stands in for it.

use glam::Vec3;

use crate::material::{Material, SurfaceParams};

/// What the Blinn-Phong/Phong lighting of a material reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlinnPhongParams {
    /// Linear RGB diffuse colour.
    pub albedo: Vec3,
    /// Scale of the specular term.
    pub specular_strength: f32,
    /// Specular exponent.
    pub shininess: f32,
}

/// Blinn-Phong exponent of a Beckmann lobe of perceptual roughness `r`.
pub fn shininess_from_roughness(r: f32) -> f32 {
    let r = r.clamp(0.0, 1.0).max(0.05);
    (2.0 / r.powi(4) - 2.0).clamp(1.0, 1024.0)
}

/// Peak specular strength of normalised Blinn-Phong for base colour `base`.
pub fn specular_from(base: Vec3, metallic: f32, shininess: f32) -> f32 {
    let m = metallic.clamp(0.0, 1.0);
    let f0 = 0.04 + (base.element_sum() / 3.0 - 0.04) * m;
    (f0 * (shininess + 8.0) / 8.0).clamp(0.0, 1.0)
}

/// The Blinn-Phong parameters `m` is shaded with.
pub fn blinn_phong_of(m: &Material) -> BlinnPhongParams {
    match m.surface {
        SurfaceParams::BlinnPhong => BlinnPhongParams {
            albedo: m.albedo,
            specular_strength: m.specular_strength,
            shininess: m.shininess,
        },
        SurfaceParams::MetallicRoughness {
            metallic,
            roughness,
        } => {
            let metallic = metallic.clamp(0.0, 1.0);
            let shininess = shininess_from_roughness(roughness);
            BlinnPhongParams {
                albedo: m.albedo * (1.0 - 0.5 * metallic),
                specular_strength: specular_from(m.albedo, metallic, shininess),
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
    /// makes the material a Blinn-Phong one, which shades the same: for editors that change
    /// those fields.
    pub fn make_blinn_phong(&mut self) {
        let p = self.blinn_phong();
        self.albedo = p.albedo;
        self.specular_strength = p.specular_strength;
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
        // Dielectric, roughness 0.5: F0 0.04 · 38 / 8.
        assert!((specular_from(Vec3::ONE, 0.0, 30.0) - 0.19).abs() < 1e-6);
        assert_eq!(specular_from(Vec3::ONE, 1.0, 1024.0), 1.0);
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
        assert_eq!(p.specular_strength, 1.0);
        assert!((p.shininess - (2.0 / 0.3f32.powi(4) - 2.0)).abs() < 1e-2);
        gold.make_blinn_phong();
        assert_eq!(gold.surface, SurfaceParams::BlinnPhong);
        assert_eq!(gold.blinn_phong(), p, "converting keeps the shading");
    }
}
