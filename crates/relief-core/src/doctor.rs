//! Diagnosing normal and height maps from their texels alone.
//!
//! # Which way is green?
//! A normal map made from any surface (baked from a mesh or a height map, photographed,
//! sculpted) describes slopes of one height field `h`: with `n` decoded, `p = −n.x / n.z` is
//! `∂h/∂x` and `q = −n.y / n.z` is `∂h/∂y`. A gradient field has no curl:
//! `∂q/∂x − ∂p/∂y = ∂²h/∂x∂y − ∂²h/∂y∂x = 0`. Read with the wrong green convention, `q` changes
//! sign and the curl becomes `−∂q/∂x − ∂p/∂y = −2·∂²h/∂x∂y`, which is large wherever the relief
//! has corners, bumps or noise (anything not made of straight ridges along one axis).
//!
//! So the doctor computes, over the whole map, `A = mean (∂q/∂x − ∂p/∂y)²` (the squared curl
//! if green is up, OpenGL) and `B = mean (∂q/∂x + ∂p/∂y)²` (if green is down, DirectX), and
//! reports the reading with the smaller one, with confidence `|B − A| / (A + B)`: 1 when one
//! reading is a perfect gradient field, 0 when both are equally (in)consistent. Squares let the
//! few texels with strong evidence (corners, bumps) outweigh the many with compression noise,
//! which adds curl to both readings alike and so lowers the confidence without biasing it. A map
//! whose relief runs along the axes only (straight grooves) gives no evidence and is reported as
//! unclear.
//!
//! In practice the doctor uses the tilt `(−n.x, −n.y)` rather than the slope `−n.xy / n.z`:
//! the same direction, bounded, so the steepest texels (where hand edits and compression make
//! maps least consistent, and `1 / n.z` explodes) do not drown the rest. The tilt field is the
//! gradient field scaled by `n.z`, whose curl under the right reading is small where the
//! slope varies smoothly, and the wrong reading still adds the `2·∂²h/∂x∂y` term.
//!
//! Everything is judged in image terms: `x` to the right, `y` up the image as the file is
//! stored. A map sampled with `v = 0` at its top row (LearnOpenGL's loader) has its bitangent
//! pointing down the image, and is therefore a DirectX map in these terms.

use std::borrow::Cow;
use std::path::Path;

use glam::Vec3;
use rayon::prelude::*;

use crate::material::{NormalConvention, NormalEncoding};
use crate::shading::srgb_to_linear;
use crate::texture::{ColorSpace, Texels, Texture, TextureError, TextureRole};

mod classify;
mod examine;
mod finding;
pub use classify::{Looks, classify};
pub use examine::{Examination, examine, examine_file};
pub use finding::Finding;

/// What a map handed to the doctor is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MapKind {
    /// A tangent-space normal map.
    Normal,
    /// A height or depth map.
    Height,
}

crate::choice!(MapKind, "map kind", {
    Normal => "normal",
    Height => "height",
});

/// Loads `path` as linear data and diagnoses it as `kind`, or, without one, as a height map
/// when it is grey and as a normal map otherwise. Returns the kind used and the findings.
pub fn diagnose_file(
    path: &Path,
    kind: Option<MapKind>,
) -> Result<(MapKind, Vec<Finding>), TextureError> {
    let texture = Texture::load_for(path, TextureRole::Data)?;
    let kind = kind.unwrap_or_else(|| {
        if channel_stats(&texture).grey {
            MapKind::Height
        } else {
            MapKind::Normal
        }
    });
    let findings = match kind {
        MapKind::Normal => diagnose_normal_map(&texture),
        MapKind::Height => diagnose_height_map(&texture),
    };
    Ok((kind, findings))
}

/// Confidence under which the convention is reported as unclear.
const MIN_CONFIDENCE: f32 = 0.1;
/// The curl is measured between texels this far apart, on slopes box-blurred over about as
/// many: compression noise (JPEG's 8×8 blocks above all) averages out while relief survives.
const CURL_SCALE: usize = 4;

/// Checks a tangent-space normal map: convention (see the [module docs](self)), encoding
/// (two-channel, sRGB), and whether its vectors are unit length.
pub fn diagnose_normal_map(texture: &Texture) -> Vec<Finding> {
    let mut findings = Vec::new();
    let (texture, non_finite) = finite(texture);
    let texture = &*texture;
    if non_finite > 0 {
        findings.push(Finding::NonFinite { count: non_finite });
    }
    let stats = channel_stats(texture);
    if texture.color_space == ColorSpace::Srgb {
        findings.push(Finding::TaggedSrgb);
    }
    if stats.grey {
        findings.push(Finding::Grey);
    }
    let two_channel = stats.mean_b < 0.1;
    let encoding = if two_channel {
        NormalEncoding::Xy
    } else {
        NormalEncoding::Xyz
    };
    if two_channel {
        findings.push(Finding::TwoChannel);
    }
    let normals = decode_all(texture, encoding, false);
    if !two_channel {
        let srgb_normals = decode_all(texture, encoding, true);
        let error_linear = mean_length_error(&normals);
        let error_srgb = mean_length_error(&srgb_normals);
        let flat_rgb = stats.flat_rgb;
        // sRGB stores 0.5 as 188: the flat texels say it as clearly as the lengths do.
        let srgb = error_srgb < 0.5 * error_linear && flat_rgb[0] > 160 && flat_rgb[1] > 160;
        findings.push(Finding::Encoding {
            srgb,
            flat_rgb,
            error_linear,
            error_srgb,
        });
        let lengths: Vec<f32> = normals.par_iter().map(|n| n.length()).collect();
        let mean_length = crate::stats::mean(lengths.iter().copied()).unwrap_or(0.0);
        let within = lengths.iter().filter(|l| (*l - 1.0).abs() <= 0.05).count() as f32
            / lengths.len() as f32;
        findings.push(Finding::Normalisation {
            mean_length,
            within,
        });
    }
    if let Some(t) = crate::bake::tilt_stats(&crate::bake::NormalField {
        width: texture.width,
        height: texture.height,
        x: normals.iter().map(|n| n.x).collect(),
        y: normals.iter().map(|n| n.y).collect(),
        z: normals.iter().map(|n| n.z).collect(),
    }) {
        findings.push(Finding::Tilt(t));
    }
    findings.push(convention_finding(
        &normals,
        texture.width as usize,
        texture.height as usize,
    ));
    findings
}

/// Only the convention finding of [`diagnose_normal_map`].
pub fn detect_convention(texture: &Texture) -> Finding {
    let texture = &*finite(texture).0;
    let two_channel = channel_stats(texture).mean_b < 0.1;
    let encoding = if two_channel {
        NormalEncoding::Xy
    } else {
        NormalEncoding::Xyz
    };
    let normals = decode_all(texture, encoding, false);
    convention_finding(&normals, texture.width as usize, texture.height as usize)
}

/// Checks a height (or depth) map read from red: range used, colour, and whether it is in fact
/// a normal map.
pub fn diagnose_height_map(texture: &Texture) -> Vec<Finding> {
    let mut findings = Vec::new();
    let (texture, non_finite) = finite(texture);
    let texture = &*texture;
    if non_finite > 0 {
        findings.push(Finding::NonFinite { count: non_finite });
    }
    let stats = channel_stats(texture);
    if stats.looks_normal {
        findings.push(Finding::LooksLikeNormalMap);
    } else if !stats.grey {
        findings.push(Finding::ColourHeight);
    }
    let n = texture.width as usize * texture.height as usize;
    let (min, max) = (0..n)
        .into_par_iter()
        .map(|i| texture.texels.raw(i).x)
        .fold(
            || (f32::INFINITY, f32::NEG_INFINITY),
            |(lo, hi), v| (lo.min(v), hi.max(v)),
        )
        .reduce(
            || (f32::INFINITY, f32::NEG_INFINITY),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        );
    let levels = distinct_levels(texture);
    findings.push(Finding::HeightRange { min, max, levels });
    findings
}

/// Float values beyond this are capped: squared in the curl sums, larger ones would overflow
/// `f32` and turn every statistic into NaN.
const MAX_FLOAT_VALUE: f32 = 1e6;

/// `t` with NaN and infinities read as 0 and float magnitudes capped at [`MAX_FLOAT_VALUE`], and
/// how many values were not finite. Integer maps are borrowed as they are.
fn finite(t: &Texture) -> (Cow<'_, Texture>, usize) {
    let Texels::RgbaF32(v) = &t.texels else {
        return (Cow::Borrowed(t), 0);
    };
    let non_finite = v.par_iter().filter(|x| !x.is_finite()).count();
    if non_finite == 0 && v.par_iter().all(|x| x.abs() <= MAX_FLOAT_VALUE) {
        return (Cow::Borrowed(t), 0);
    }
    let mut owned = t.clone();
    if let Texels::RgbaF32(v) = &mut owned.texels {
        v.par_iter_mut().for_each(|x| {
            *x = if x.is_finite() {
                x.clamp(-MAX_FLOAT_VALUE, MAX_FLOAT_VALUE)
            } else {
                0.0
            }
        });
    }
    (Cow::Owned(owned), non_finite)
}

fn distinct_levels(t: &Texture) -> u32 {
    let mut seen = std::collections::HashSet::new();
    match &t.texels {
        Texels::Rgba8(v) => v.chunks_exact(4).for_each(|p| {
            seen.insert(p[0] as u32);
        }),
        Texels::Rgba16(v) => v.chunks_exact(4).for_each(|p| {
            seen.insert(p[0] as u32);
        }),
        Texels::RgbaF32(v) => v.chunks_exact(4).for_each(|p| {
            seen.insert(p[0].to_bits());
        }),
    }
    seen.len() as u32
}

struct ChannelStats {
    mean_b: f32,
    grey: bool,
    looks_normal: bool,
    /// What the map stores for "flat" (see [`flat_texel`]).
    flat_rgb: [u8; 3],
}

/// Statistics of a strided sample of the texels whose red, green and blue are all finite
/// (a float map may hold NaN anywhere); a map with none reads as black.
fn channel_stats(t: &Texture) -> ChannelStats {
    use crate::stats::{mean, median};
    // A strided sample is plenty for medians and means, and keeps this cheap on 16k maps.
    let samples = classify::sample(t);
    let channel = |k: usize| samples.iter().map(move |s| s[k]);
    let [mr, mg, mb] = [0, 1, 2].map(|k| median(channel(k)).unwrap_or(0.0));
    let flat = flat_texel(&samples);
    let mean_b = mean(channel(2)).unwrap_or(0.0);
    let grey = samples
        .iter()
        .all(|s| (s[0] - s[1]).abs() < 0.02 && (s[1] - s[2]).abs() < 0.02);
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    ChannelStats {
        mean_b,
        grey,
        looks_normal: !grey && mb > 0.75 && (mr - 0.5).abs() < 0.15 && (mg - 0.5).abs() < 0.15,
        flat_rgb: flat.map(q),
    }
}

/// What a map stores for a flat surface: the median stored red, green and blue of the tenth
/// of the texels whose renormalised direction is nearest the median direction. Most of a
/// surface is flat, and renormalising first makes this work on maps whose vectors are not unit
/// length, where "the most blue" picks a bevel (a long vector tilted towards green can hold
/// more blue than a short flat one).
fn flat_texel(samples: &[[f32; 3]]) -> [f32; 3] {
    use crate::stats::median;
    let dirs: Vec<(glam::Vec2, &[f32; 3])> = samples
        .iter()
        .filter_map(|s| {
            let n = (Vec3::new(s[0], s[1], s[2]) * 2.0 - 1.0).try_normalize()?;
            Some((n.truncate(), s))
        })
        .collect();
    if dirs.is_empty() {
        return [0.0; 3];
    }
    let centre = glam::Vec2::new(
        median(dirs.iter().map(|d| d.0.x)).unwrap_or(0.0),
        median(dirs.iter().map(|d| d.0.y)).unwrap_or(0.0),
    );
    let mut by_distance: Vec<(f32, &[f32; 3])> = dirs
        .iter()
        .map(|(d, s)| (d.distance_squared(centre), *s))
        .collect();
    by_distance.sort_by(|a, b| a.0.total_cmp(&b.0));
    let near = &by_distance[..(by_distance.len() / 10).max(1)];
    [0, 1, 2].map(|k| median(near.iter().map(|(_, s)| s[k])).unwrap_or(0.0))
}

fn decode_all(t: &Texture, encoding: NormalEncoding, srgb: bool) -> Vec<Vec3> {
    let n = t.width as usize * t.height as usize;
    (0..n)
        .into_par_iter()
        .map(|i| {
            let mut c = t.texels.raw(i);
            if srgb {
                c = glam::Vec4::new(
                    srgb_to_linear(c.x),
                    srgb_to_linear(c.y),
                    srgb_to_linear(c.z),
                    c.w,
                );
            }
            let x = c.x * 2.0 - 1.0;
            let y = c.y * 2.0 - 1.0;
            let z = match encoding {
                NormalEncoding::Xyz => c.z * 2.0 - 1.0,
                NormalEncoding::Xy => (1.0 - x * x - y * y).max(0.0).sqrt(),
            };
            Vec3::new(x, y, z)
        })
        .collect()
}

fn mean_length_error(v: &[Vec3]) -> f32 {
    v.par_iter().map(|n| (n.length() - 1.0).abs()).sum::<f32>() / v.len() as f32
}

/// Mean squared curl of the tilt field under each reading (see the module docs), at the scale
/// [`CURL_SCALE`], over the interior.
fn convention_finding(normals: &[Vec3], w: usize, h: usize) -> Finding {
    let k = CURL_SCALE;
    if w < 2 * k + 1 || h < 2 * k + 1 {
        return Finding::ConventionUnclear {
            curl_gl: 0.0,
            curl_dx: 0.0,
        };
    }
    let p = box_blur(
        &normals.par_iter().map(|n| -n.x).collect::<Vec<_>>(),
        w,
        h,
        k / 2,
    );
    let q = box_blur(
        &normals.par_iter().map(|n| -n.y).collect::<Vec<_>>(),
        w,
        h,
        k / 2,
    );
    let (a, b) = (k..h - k)
        .into_par_iter()
        .map(|r| {
            let (mut a, mut b) = (0.0f64, 0.0f64);
            for c in k..w - k {
                // ∂q/∂x along the row, ∂p/∂y up the image (the row above minus the row below).
                let dq_dx = (q[r * w + c + k] - q[r * w + c - k]) as f64;
                let dp_dy = (p[(r - k) * w + c] - p[(r + k) * w + c]) as f64;
                a += (dq_dx - dp_dy).powi(2);
                b += (dq_dx + dp_dy).powi(2);
            }
            (a, b)
        })
        .reduce(|| (0.0, 0.0), |x, y| (x.0 + y.0, x.1 + y.1));
    let count = ((w - 2 * k) * (h - 2 * k)) as f64;
    let (curl_gl, curl_dx) = ((a / count) as f32, (b / count) as f32);
    let total = curl_gl + curl_dx;
    let confidence = if total > 1e-9 {
        (curl_dx - curl_gl).abs() / total
    } else {
        0.0
    };
    if confidence < MIN_CONFIDENCE {
        return Finding::ConventionUnclear { curl_gl, curl_dx };
    }
    let convention = if curl_gl < curl_dx {
        NormalConvention::OpenGl
    } else {
        NormalConvention::DirectX
    };
    Finding::Convention {
        convention,
        confidence,
        curl_gl,
        curl_dx,
    }
}

/// Box blur of radius `r` (window 2r + 1), edges clamped, separable.
fn box_blur(v: &[f32], w: usize, h: usize, r: usize) -> Vec<f32> {
    if r == 0 {
        return v.to_vec();
    }
    let norm = 1.0 / (2 * r + 1) as f32;
    let mut rows = vec![0.0f32; w * h];
    rows.par_chunks_mut(w).enumerate().for_each(|(y, out)| {
        let src = &v[y * w..(y + 1) * w];
        for (x, o) in out.iter_mut().enumerate() {
            let mut s = 0.0;
            for d in 0..=2 * r {
                let i = (x + d).saturating_sub(r).min(w - 1);
                s += src[i];
            }
            *o = s * norm;
        }
    });
    let mut out = vec![0.0f32; w * h];
    out.par_chunks_mut(w).enumerate().for_each(|(y, o)| {
        for d in 0..=2 * r {
            let yy = (y + d).saturating_sub(r).min(h - 1);
            for (x, v) in o.iter_mut().enumerate() {
                *v += rows[yy * w + x];
            }
        }
        o.iter_mut().for_each(|v| *v *= norm);
    });
    out
}
