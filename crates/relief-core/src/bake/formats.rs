//! Bakes into any output format: PNG streams through [`bake_file`] a band at a time, the other
//! formats (TGA, EXR) are baked whole and encoded by `image`, which has no row-by-row encoders
//! for them.

use std::path::Path;

use image::{DynamicImage, ImageBuffer, Luma, Rgb};

use super::io::{BakeError, BakeFileOptions, BakeReport, BakeStage, bake_file, check_output};
use super::{BitDepth, IntegrateOptions, normal_to_height, tilt_stats};
use crate::texture::{Content, OutputFormat, TextureError};

/// [`bake_file`] into the format `output`'s extension names (see [`OutputFormat::from_path`]);
/// refused before anything is read when the format cannot hold the result.
pub fn bake_to(
    input: &Path,
    output: &Path,
    opts: &BakeFileOptions,
    stage: impl FnMut(BakeStage),
) -> Result<BakeReport, BakeError> {
    let format = OutputFormat::from_path(output)?;
    format.check(
        output,
        Content::Data,
        opts.bits == BitDepth::Sixteen && format != OutputFormat::Exr,
    )?;
    match format {
        OutputFormat::Png => bake_file(input, output, opts, stage),
        _ => bake_whole(input, output, opts, format, stage),
    }
}

fn bake_whole(
    input: &Path,
    output: &Path,
    opts: &BakeFileOptions,
    format: OutputFormat,
    mut stage: impl FnMut(BakeStage),
) -> Result<BakeReport, BakeError> {
    check_output(input, output)?;
    stage(BakeStage::Decode);
    let (w, h) = crate::texture::dimensions(input)?;
    let texels = w as u64 * h as u64;
    // The decoded input (RGBA f32 at most), the field baked from it and the encoded output.
    let _reservation = crate::budget::run()
        .reserve(texels * (16 + 12 + 12), || {
            format!("baking {} ({w}×{h}) as {}", input.display(), format.name())
        })
        .map_err(TextureError::from)?;
    let shown = output.display().to_string();
    let (img, report) = if opts.to_height {
        let normals = super::io::load_normals(input)?;
        stage(BakeStage::Bake);
        let solved = normal_to_height(
            &normals,
            &IntegrateOptions {
                convention: opts.bake.convention,
                wrap: opts.bake.wrap,
            },
        );
        let v = |x: f32| if opts.bake.invert { 1.0 - x } else { x };
        let data = &solved.height.data;
        let img = match (format, opts.bits) {
            (OutputFormat::Exr, _) => {
                DynamicImage::ImageRgb32F(ImageBuffer::from_fn(w, h, |c, r| {
                    let x = v(data[(r * w + c) as usize]);
                    Rgb([x, x, x])
                }))
            }
            (_, BitDepth::Sixteen) => {
                DynamicImage::ImageLuma16(ImageBuffer::from_fn(w, h, |c, r| {
                    Luma([super::quantize16(v(data[(r * w + c) as usize]))])
                }))
            }
            (_, BitDepth::Eight) => DynamicImage::ImageLuma8(ImageBuffer::from_fn(w, h, |c, r| {
                Luma([super::quantize8(v(data[(r * w + c) as usize]))])
            })),
        };
        let report = BakeReport {
            width: w,
            height: h,
            strength: Some(solved.strength),
            tilt: None,
        };
        (img, report)
    } else {
        let heights = super::io::load_height(input)?;
        stage(BakeStage::Bake);
        let n = super::height_to_normal(&heights, &opts.bake);
        let img = match (format, opts.bits) {
            (OutputFormat::Exr, _) => {
                let enc = |v: f32| v * 0.5 + 0.5;
                DynamicImage::ImageRgb32F(ImageBuffer::from_fn(w, h, |c, r| {
                    let p = n.get(c, r);
                    Rgb([enc(p.x), enc(p.y), enc(p.z)])
                }))
            }
            (_, BitDepth::Sixteen) => DynamicImage::ImageRgb16(
                ImageBuffer::from_raw(w, h, n.encode_rgb16()).expect("three samples a texel"),
            ),
            (_, BitDepth::Eight) => DynamicImage::ImageRgb8(
                ImageBuffer::from_raw(w, h, n.encode_rgb8()).expect("three samples a texel"),
            ),
        };
        let report = BakeReport {
            width: w,
            height: h,
            strength: None,
            tilt: tilt_stats(&n),
        };
        (img, report)
    };
    stage(BakeStage::Encode);
    let bytes = format.encode(&img, &shown)?;
    drop(img);
    stage(BakeStage::Write);
    super::io::write_output(output, &bytes)?;
    Ok(report)
}
