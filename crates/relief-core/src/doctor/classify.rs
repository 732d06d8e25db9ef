//! What an image is, from its texels: a colour photo (albedo), a height map or a normal map.

use crate::texture::Texture;

/// The doctor's opinion of what an image holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Looks {
    /// A colour photograph: albedo rather than data.
    ColourPhoto,
    /// Grey data: a height or depth map.
    HeightMap,
    /// A tangent-space normal map.
    NormalMap,
}

impl Looks {
    /// The opinion as prose, for messages: "a colour photo (albedo)".
    pub fn describe(self) -> &'static str {
        match self {
            Self::ColourPhoto => "a colour photo (albedo)",
            Self::HeightMap => "a height map",
            Self::NormalMap => "a normal map",
        }
    }

    /// The short name used in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::ColourPhoto => "colour-photo",
            Self::HeightMap => "height-map",
            Self::NormalMap => "normal-map",
        }
    }
}

/// Share of sampled texels that must agree for a verdict of grey or of normals.
const AGREE: f32 = 0.9;

/// A strided sample of at most 65536 finite RGB texels (the same sampling as the doctor's
/// channel statistics).
pub(crate) fn sample(t: &Texture) -> Vec<[f32; 3]> {
    let n = t.width as usize * t.height as usize;
    let step = (n / 65536).max(1);
    (0..n)
        .step_by(step)
        .map(|i| {
            let c = t.texels.raw(i);
            [c.x, c.y, c.z]
        })
        .filter(|s| s.iter().all(|v| v.is_finite()))
        .collect()
}

/// What `t` looks like: a colour photo (albedo), a height map or a normal map.
///
/// Judged on a strided sample: grey data (red, green and blue within a few levels of each
/// other almost everywhere) is a height map; a map whose decoded vectors nearly all point out
/// of the surface (`z ≥ 0`) with lengths near one, and whose median is close to the flat
/// `(0.5, 0.5, 1)`, is a normal map (two-channel maps: blue empty, `x² + y² ≤ 1`); anything
/// else is colour, which for a texture means a photo or a painted albedo.
pub fn classify(t: &Texture) -> Looks {
    classify_samples(&sample(t))
}

pub(crate) fn classify_samples(samples: &[[f32; 3]]) -> Looks {
    use crate::stats::median;
    if samples.is_empty() {
        return Looks::HeightMap;
    }
    let share = |f: &dyn Fn(&[f32; 3]) -> bool| {
        samples.iter().filter(|s| f(s)).count() as f32 / samples.len() as f32
    };
    // JPEG'd grey maps drift by a level or two between channels.
    let grey = share(&|s| (s[0] - s[1]).abs() < 0.03 && (s[1] - s[2]).abs() < 0.03);
    if grey >= 0.98 {
        return Looks::HeightMap;
    }
    let med = |k: usize| median(samples.iter().map(|s| s[k])).unwrap_or(0.0);
    let (mr, mg, mb) = (med(0), med(1), med(2));
    let centred = (mr - 0.5).abs() < 0.15 && (mg - 0.5).abs() < 0.15;
    let mean_b = samples.iter().map(|s| s[2]).sum::<f32>() / samples.len() as f32;
    if mean_b < 0.1 && centred {
        let inside = share(&|s| {
            let (x, y) = (s[0] * 2.0 - 1.0, s[1] * 2.0 - 1.0);
            x * x + y * y <= 1.05
        });
        if inside >= AGREE {
            return Looks::NormalMap;
        }
    }
    let unit_outward = share(&|s| {
        let v = glam::Vec3::new(s[0], s[1], s[2]) * 2.0 - 1.0;
        v.z >= -0.02 && (0.7..=1.3).contains(&v.length())
    });
    if centred && mb > 0.7 && unit_outward >= AGREE {
        return Looks::NormalMap;
    }
    Looks::ColourPhoto
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grey_blue_and_colour_are_told_apart() {
        let grey: Vec<[f32; 3]> = (0..100).map(|i| [i as f32 / 100.0; 3]).collect();
        assert_eq!(classify_samples(&grey), Looks::HeightMap);
        let normals: Vec<[f32; 3]> = (0..100)
            .map(|i| {
                let a = i as f32 * 0.1;
                let n = glam::Vec3::new(0.3 * a.cos(), 0.3 * a.sin(), 1.0).normalize();
                let e = n * 0.5 + 0.5;
                [e.x, e.y, e.z]
            })
            .collect();
        assert_eq!(classify_samples(&normals), Looks::NormalMap);
        let photo: Vec<[f32; 3]> = (0..100)
            .map(|i| [0.6 + 0.002 * i as f32, 0.4, 0.25])
            .collect();
        assert_eq!(classify_samples(&photo), Looks::ColourPhoto);
    }

    #[test]
    fn the_flat_texel_of_an_unnormalised_map_is_the_common_direction() {
        // Short flat vectors (blue 230) on most of the map, long bevels tilted towards green
        // with more blue (the toy box's (133, 213, 248)): "most blue" would call the bevel flat.
        let e = |v: u8| v as f32 / 255.0;
        let mut samples = vec![[e(128), e(128), e(230)]; 70];
        samples.extend(vec![[e(133), e(213), e(248)]; 30]);
        let flat = super::super::flat_texel(&samples).map(|v| (v * 255.0).round() as u8);
        assert_eq!(flat, [128, 128, 230]);
    }
}
