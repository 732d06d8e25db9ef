//! Repairs for normal and height maps, what `relief fix` writes: flip green (OpenGL ↔ DirectX),
//! renormalise, two ↔ three channels, and stretching a height map to the full range.
//!
//! Each works at the file's own precision (8-bit, 16-bit or float) so that a fix adds no
//! quantisation of its own: flipping green twice gives back the very bytes, and renormalising
//! leaves every texel that is already unit length (within its quantisation) as it was.

use std::path::Path;

use image::DynamicImage;
use thiserror::Error;

use crate::texture::{Content, FormatError, OutputFormat, TextureError};

/// One repair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FixOp {
    /// Green becomes `1 − green`: OpenGL (green up) ↔ DirectX (green down).
    FlipGreen,
    /// Every vector scaled back to unit length (texels already unit are untouched).
    Renormalise,
    /// Blue emptied: a two-channel (RG) map whose z is reconstructed when sampled.
    TwoChannel,
    /// Blue rebuilt as `sqrt(1 − x² − y²)` from a two-channel map.
    ThreeChannel,
    /// Heights (red) stretched to [0, 1]; the height scale to use is multiplied by the range.
    StretchHeight,
}

crate::choice!(FixOp, "fix", {
    FlipGreen => "flip-green",
    Renormalise => "renormalise" | "renormalize",
    TwoChannel => "two-channel",
    ThreeChannel => "three-channel",
    StretchHeight => "stretch-height",
});

/// Why a fix failed.
#[derive(Debug, Error)]
pub enum FixError {
    /// The input could not be read or decoded, or the budget refused it.
    #[error(transparent)]
    Texture(#[from] TextureError),
    /// The output path names no format that can hold the map.
    #[error(transparent)]
    Format(#[from] FormatError),
    /// The output path leads to the input file.
    #[error("refusing to overwrite the input {path} with the output")]
    SameFile {
        /// The input, as shown in messages.
        path: String,
    },
    /// The fixed map could not be encoded or written.
    #[error("cannot write {path}")]
    Write {
        /// The output, as shown in messages.
        path: String,
        /// The I/O failure.
        source: std::io::Error,
    },
}

/// What a fix did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixReport {
    /// Width of the map in texels.
    pub width: u32,
    /// Height of the map in texels.
    pub height: u32,
    /// Texels changed.
    pub changed: u64,
    /// For [`FixOp::StretchHeight`]: the range `(min, max)` stretched to [0, 1].
    pub range: Option<(f32, f32)>,
}

/// Applies `op` to `img` at its own precision (grey images come back RGB for normal fixes).
pub fn apply(op: FixOp, img: DynamicImage) -> (DynamicImage, FixReport) {
    let (w, h) = (img.width(), img.height());
    let mut report = FixReport {
        width: w,
        height: h,
        changed: 0,
        range: None,
    };
    let out = match img {
        DynamicImage::ImageRgb8(_)
        | DynamicImage::ImageRgba8(_)
        | DynamicImage::ImageLuma8(_)
        | DynamicImage::ImageLumaA8(_) => {
            let mut v = img.into_rgb8();
            fix_samples(op, &mut v, 255.0, &mut report);
            DynamicImage::ImageRgb8(v)
        }
        DynamicImage::ImageRgb16(_)
        | DynamicImage::ImageRgba16(_)
        | DynamicImage::ImageLuma16(_)
        | DynamicImage::ImageLumaA16(_) => {
            let mut v = img.into_rgb16();
            fix_samples(op, &mut v, 65535.0, &mut report);
            DynamicImage::ImageRgb16(v)
        }
        other => {
            let mut v = other.into_rgb32f();
            fix_samples(op, &mut v, 1.0, &mut report);
            DynamicImage::ImageRgb32F(v)
        }
    };
    let out = if op == FixOp::StretchHeight {
        // Heights are grey: written as one channel at their precision.
        match out {
            DynamicImage::ImageRgb8(_) => DynamicImage::ImageLuma8(out.into_luma8()),
            DynamicImage::ImageRgb16(_) => DynamicImage::ImageLuma16(out.into_luma16()),
            f => f,
        }
    } else {
        out
    };
    (out, report)
}

/// A sample type with its conversions to and from `[0, 1]`.
trait Sample: Copy + PartialEq + Send + Sync {
    fn unit(self, max: f32) -> f32;
    fn from_unit(v: f32, max: f32) -> Self;
}

impl Sample for u8 {
    fn unit(self, max: f32) -> f32 {
        self as f32 / max
    }
    fn from_unit(v: f32, max: f32) -> Self {
        (v.clamp(0.0, 1.0) * max + 0.5) as u8
    }
}

impl Sample for u16 {
    fn unit(self, max: f32) -> f32 {
        self as f32 / max
    }
    fn from_unit(v: f32, max: f32) -> Self {
        (v.clamp(0.0, 1.0) * max + 0.5) as u16
    }
}

impl Sample for f32 {
    fn unit(self, _: f32) -> f32 {
        self
    }
    fn from_unit(v: f32, _: f32) -> Self {
        v
    }
}

fn fix_samples<T: Sample>(op: FixOp, rgb: &mut [T], max: f32, report: &mut FixReport) {
    use rayon::prelude::*;
    // The length error one quantisation step per component can make: √3 · (2 / max) / 2.
    let unit_tolerance = if max > 1.0 { 3f32.sqrt() / max } else { 1e-5 };
    if op == FixOp::StretchHeight {
        let (lo, hi) = rgb
            .par_chunks_exact(3)
            .map(|p| p[0].unit(max))
            .filter(|v| v.is_finite())
            .fold(
                || (f32::INFINITY, f32::NEG_INFINITY),
                |(a, b), v| (a.min(v), b.max(v)),
            )
            .reduce(
                || (f32::INFINITY, f32::NEG_INFINITY),
                |x, y| (x.0.min(y.0), x.1.max(y.1)),
            );
        let span = hi - lo;
        report.range = Some((lo, hi));
        let map = |v: f32| if span > 0.0 { (v - lo) / span } else { 0.0 };
        for p in rgb.chunks_exact_mut(3) {
            let v = T::from_unit(map(p[0].unit(max)), max);
            if v != p[0] {
                report.changed += 1;
            }
            p.fill(v);
        }
        return;
    }
    let changed: u64 = rgb
        .par_chunks_exact_mut(3)
        .map(|p| {
            let before = [p[0], p[1], p[2]];
            let d = |v: T| v.unit(max) * 2.0 - 1.0;
            let e = |v: f32| T::from_unit(v * 0.5 + 0.5, max);
            match op {
                FixOp::FlipGreen => p[1] = T::from_unit(1.0 - p[1].unit(max), max),
                FixOp::Renormalise => {
                    let n = glam::Vec3::new(d(p[0]), d(p[1]), d(p[2]));
                    let len = n.length();
                    if (len - 1.0).abs() > unit_tolerance {
                        let n = n.try_normalize().unwrap_or(glam::Vec3::Z);
                        (p[0], p[1], p[2]) = (e(n.x), e(n.y), e(n.z));
                    }
                }
                FixOp::TwoChannel => p[2] = T::from_unit(0.0, max),
                FixOp::ThreeChannel => {
                    let (x, y) = (d(p[0]), d(p[1]));
                    p[2] = e((1.0 - x * x - y * y).max(0.0).sqrt());
                }
                FixOp::StretchHeight => unreachable!("handled above"),
            }
            u64::from(before != [p[0], p[1], p[2]])
        })
        .sum();
    report.changed = changed;
}

/// Reads `input`, applies `op` and writes `output` atomically in the format its extension
/// names (no JPEG: these are data).
pub fn fix_file(op: FixOp, input: &Path, output: &Path) -> Result<FixReport, FixError> {
    let format = OutputFormat::from_path(output)?;
    if crate::files::same_file(input, output) {
        return Err(FixError::SameFile {
            path: output.display().to_string(),
        });
    }
    let (img, _) = crate::texture::decode_file(input)?;
    let sixteen = !matches!(
        img.color(),
        image::ColorType::L8
            | image::ColorType::La8
            | image::ColorType::Rgb8
            | image::ColorType::Rgba8
    );
    let float = matches!(
        img.color(),
        image::ColorType::Rgb32F | image::ColorType::Rgba32F
    );
    format.check(
        output,
        Content::Data,
        sixteen && format != OutputFormat::Exr,
    )?;
    if float && format != OutputFormat::Exr {
        log::warn!(
            "{}: float texels are clamped to [0, 1] in a {} file",
            output.display(),
            format.name()
        );
    }
    let (fixed, report) = apply(op, img);
    let shown = output.display().to_string();
    let bytes = format.encode(&fixed, &shown)?;
    crate::files::write_atomic(output, &bytes).map_err(|source| FixError::Write {
        path: shown,
        source,
    })?;
    Ok(report)
}
