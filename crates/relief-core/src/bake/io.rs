//! Files in, files out: what `relief bake` does, as library calls a front end drives stage by
//! stage (to show progress) or in one go with [`bake_file`].

use std::io::{BufWriter, Write};
use std::path::Path;

use rayon::prelude::*;
use thiserror::Error;

use super::bands::{BAND_ROWS, BandBaker, Encoded};
use super::integrate::Solved;
use super::samples::Samples;
use super::{BakeOptions, BitDepth, HeightField, IntegrateOptions, NormalField};
use crate::files::OutputFile;
use crate::material::{Channel, HeightKind};
use crate::texture::{
    ImageHeader, PngRowReader, PngRows, Texture, TextureError, TextureRole, encode_png8,
    encode_png16, write_png,
};

/// Why a bake failed.
#[derive(Debug, Error)]
pub enum BakeError {
    /// The input could not be read or decoded, or the budget refused it.
    #[error(transparent)]
    Texture(#[from] TextureError),
    /// The output path names no format that can hold the map.
    #[error(transparent)]
    Format(#[from] crate::texture::FormatError),
    /// The output path leads to the input file.
    #[error("refusing to overwrite the input {path} with the output")]
    SameFile {
        /// The input, as shown in messages.
        path: String,
    },
    /// The encoder refused the map.
    #[error("cannot encode {path} as PNG")]
    Encode {
        /// The output, as shown in messages.
        path: String,
        /// The encoder's failure.
        source: crate::texture::ImageFault,
    },
    /// The encoded map could not be written.
    #[error("cannot write {path}")]
    Write {
        /// The output, as shown in messages.
        path: String,
        /// The I/O failure.
        source: std::io::Error,
    },
}

/// What a bake turns into what.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BakeFileOptions {
    /// The bake's own settings: strength, kernel, edge handling, convention and inversion.
    pub bake: BakeOptions,
    /// Bits per channel of the written map.
    pub bits: BitDepth,
    /// Integrate a normal map into a height map instead of the other way round.
    pub to_height: bool,
}

/// The steps of [`bake_file`], reported as each begins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BakeStage {
    /// Reading and decoding the input.
    Decode,
    /// Computing the output map.
    Bake,
    /// Encoding the output.
    Encode,
    /// Writing the output file.
    Write,
}

impl BakeStage {
    /// Every stage, in the order they run.
    pub const ALL: [BakeStage; 4] = [Self::Decode, Self::Bake, Self::Encode, Self::Write];

    /// The stage as a progress message shows it: "decoding", "baking", "encoding", "writing".
    pub fn name(self) -> &'static str {
        match self {
            Self::Decode => "decoding",
            Self::Bake => "baking",
            Self::Encode => "encoding",
            Self::Write => "writing",
        }
    }
}

/// Refuses an output that is the input file (by any path that leads to it).
pub fn check_output(input: &Path, output: &Path) -> Result<(), BakeError> {
    if crate::files::same_file(input, output) {
        return Err(BakeError::SameFile {
            path: output.display().to_string(),
        });
    }
    Ok(())
}

/// A height map file's heights, from red (grey files too), linear; `invert` is the bake's.
pub fn load_height(path: &Path) -> Result<HeightField, BakeError> {
    let (img, shown) = crate::texture::decode_file(path)?;
    // Grey files, the usual height maps, skip the widening to RGBA.
    let (w, h) = (img.width(), img.height());
    let data: Vec<f32> = match img {
        image::DynamicImage::ImageLuma8(g) => {
            g.into_raw().par_iter().map(|&v| v as f32 / 255.0).collect()
        }
        image::DynamicImage::ImageLuma16(g) => g
            .into_raw()
            .par_iter()
            .map(|&v| v as f32 / 65535.0)
            .collect(),
        other => {
            let t = Texture::from_image(other, shown, TextureRole::Height.color_space())?;
            return Ok(HeightField::from_texture(
                &t,
                HeightKind::Height,
                Channel::R,
            ));
        }
    };
    Ok(HeightField {
        width: w,
        height: h,
        data,
    })
}

/// A normal map file's stored vectors.
pub fn load_normals(path: &Path) -> Result<NormalField, BakeError> {
    let t = Texture::load_for(path, TextureRole::Normal)?;
    Ok(NormalField::from_texture(&t))
}

/// PNG bytes of a normal field: RGB, 8 or 16 bits.
pub fn encode_normals(n: &NormalField, bits: BitDepth, shown: &str) -> Result<Vec<u8>, BakeError> {
    let r = match bits {
        BitDepth::Eight => encode_png8(&n.encode_rgb8(), n.width, n.height, 3),
        BitDepth::Sixteen => encode_png16(&n.encode_rgb16(), n.width, n.height, 3),
    };
    r.map_err(|source| BakeError::Encode {
        path: shown.to_owned(),
        source: source.into(),
    })
}

/// PNG bytes of a height field: grey, 8 or 16 bits, clamped to [0, 1].
pub fn encode_height(h: &HeightField, bits: BitDepth, shown: &str) -> Result<Vec<u8>, BakeError> {
    let r = match bits {
        BitDepth::Eight => {
            let v: Vec<u8> = h.data.iter().map(|&x| super::quantize8(x)).collect();
            encode_png8(&v, h.width, h.height, 1)
        }
        BitDepth::Sixteen => {
            let v: Vec<u16> = h.data.iter().map(|&x| super::quantize16(x)).collect();
            encode_png16(&v, h.width, h.height, 1)
        }
    };
    r.map_err(|source| BakeError::Encode {
        path: shown.to_owned(),
        source: source.into(),
    })
}

/// Writes `bytes` atomically (temporary file in the same folder, then rename).
pub fn write_output(path: &Path, bytes: &[u8]) -> Result<(), BakeError> {
    crate::files::write_atomic(path, bytes).map_err(|source| BakeError::Write {
        path: path.display().to_string(),
        source,
    })
}

/// What [`bake_file`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakeReport {
    /// Width of the written map in texels.
    pub width: u32,
    /// Height of the written map in texels.
    pub height: u32,
    /// For `to_height`: the strength that bakes the written height back into the input.
    pub strength: Option<f32>,
    /// For a normal bake: how steep the written normals are.
    pub tilt: Option<super::tilt::TiltStats>,
}

/// The whole of `relief bake`: height map to normal map (or back with `to_height`), calling
/// `stage` as each step begins.
///
/// The run's budget is charged from the input's header before it is decoded: the encoded
/// file, the decoded image at its own channels and precision, and the bake's working set (a
/// band of rows for a normal bake, one complex `f32` per texel for an integration). Nothing
/// else of image size is held: heights and normals are read from the decoded image in place,
/// baked a band at a time, and the PNG is encoded and written as the rows come.
pub fn bake_file(
    input: &Path,
    output: &Path,
    opts: &BakeFileOptions,
    mut stage: impl FnMut(BakeStage),
) -> Result<BakeReport, BakeError> {
    check_output(input, output)?;
    stage(BakeStage::Decode);
    let budget = crate::budget::run();
    let work = |header: &ImageHeader| {
        if opts.to_height {
            super::integrate::working_bytes(header.width, header.height, opts.bake.wrap)
        } else {
            super::bands::band_bytes(header.width)
        }
    };
    if opts.to_height {
        // A PNG's rows go straight into the integration: the slope field is then the only
        // image-sized allocation, not the encoded file plus the decoded image beside it.
        let streamed = PngRowReader::open(input, |header| {
            let rows = header.width as u64 * (4 * 3 + header.color.bytes_per_pixel() as u64);
            budget
                .reserve(work(header) + rows, || {
                    format!("integrating {}", header.describe())
                })
                .map_err(TextureError::from)
        })?;
        if let Some((mut rows, reservation)) = streamed {
            let size = (rows.header().width, rows.header().height);
            let report = integrate_to(size, output, opts, stage, |row| rows.next_rgb(row))?;
            drop(reservation);
            return Ok(report);
        }
    }
    let (img, _, reservation) = crate::texture::decode_file_admitted(input, |header| {
        let bytes = header.file_bytes + header.decoded_bytes() + work(header);
        budget
            .reserve(bytes, || format!("baking {}", header.describe()))
            .map_err(TextureError::from)
    })?;
    let (w, h) = (img.width(), img.height());
    if opts.to_height {
        let samples = Samples::of(&img);
        let mut r = 0;
        let report = integrate_to((w, h), output, opts, stage, |row| {
            for (c, n) in row.iter_mut().enumerate() {
                *n = samples.rgb(w as usize, r, c);
            }
            r += 1;
            Ok(())
        })?;
        drop(reservation);
        return Ok(report);
    }
    let write_err = |source| BakeError::Write {
        path: output.display().to_string(),
        source,
    };
    let mut file = OutputFile::create(output).map_err(write_err)?;
    let mut out = BufWriter::with_capacity(1 << 20, &mut file);
    let sixteen = opts.bits == BitDepth::Sixteen;
    let mut tilts = super::tilt::TiltHistogram::default();
    stage(BakeStage::Bake);
    let samples = Samples::of(&img);
    let mut baker = BandBaker::new(w, h, &opts.bake);
    write_png(&mut out, (w, h), 3, sixteen, write_err, |png| {
        baker
            .bake_all(
                opts.bits,
                |r, row| samples.red_row(w as usize, r, row),
                |band| match band {
                    Encoded::Eight(v) => {
                        tilts.add_encoded(v, 255.0);
                        png.write8(v)
                    }
                    Encoded::Sixteen(v) => {
                        tilts.add_encoded(v, 65535.0);
                        png.write16(v)
                    }
                },
            )
            .map_err(write_err)
    })?;
    stage(BakeStage::Encode);
    out.flush().map_err(write_err)?;
    drop(out);
    stage(BakeStage::Write);
    file.commit().map_err(write_err)?;
    drop(reservation);
    Ok(BakeReport {
        width: w,
        height: h,
        strength: None,
        tilt: tilts.stats(),
    })
}

/// `--to-height`: integrates the `w × h` normals `next_row` gives a row at a time, in order
/// (red, green and blue in [0, 1]), and writes the heights.
fn integrate_to(
    (w, h): (u32, u32),
    output: &Path,
    opts: &BakeFileOptions,
    mut stage: impl FnMut(BakeStage),
    mut next_row: impl FnMut(&mut [[f32; 3]]) -> Result<(), TextureError>,
) -> Result<BakeReport, BakeError> {
    let write_err = |source| BakeError::Write {
        path: output.display().to_string(),
        source,
    };
    let mut file = OutputFile::create(output).map_err(write_err)?;
    let mut out = BufWriter::with_capacity(1 << 20, &mut file);
    stage(BakeStage::Bake);
    let integrate = IntegrateOptions {
        convention: opts.bake.convention,
        wrap: opts.bake.wrap,
    };
    let solved = Solved::from_rows(w as usize, h as usize, &integrate, |normals| {
        next_row(normals)?;
        for n in normals.iter_mut() {
            *n = n.map(|v| v * 2.0 - 1.0);
        }
        Ok::<_, TextureError>(())
    })?;
    stage(BakeStage::Encode);
    let sixteen = opts.bits == BitDepth::Sixteen;
    write_png(&mut out, (w, h), 1, sixteen, write_err, |png| {
        write_heights(&solved, w, h, opts, png).map_err(write_err)
    })?;
    out.flush().map_err(write_err)?;
    drop(out);
    stage(BakeStage::Write);
    file.commit().map_err(write_err)?;
    Ok(BakeReport {
        width: w,
        height: h,
        strength: Some(solved.strength),
        tilt: None,
    })
}

/// The integrated heights, normalised (and inverted for depth), a band of rows at a time.
fn write_heights<W: Write>(
    solved: &Solved,
    w: u32,
    h: u32,
    opts: &BakeFileOptions,
    png: &mut PngRows<W>,
) -> std::io::Result<()> {
    let (w, h) = (w as usize, h as usize);
    let value = |r: usize, c: usize| {
        let v = solved.normalised(r, c);
        if opts.bake.invert { 1.0 - v } else { v }
    };
    let rows = BAND_ROWS as usize;
    for r0 in (0..h).step_by(rows) {
        let r1 = (r0 + rows).min(h);
        match opts.bits {
            BitDepth::Eight => {
                let mut band = vec![0u8; (r1 - r0) * w];
                band.par_chunks_mut(w).enumerate().for_each(|(i, row)| {
                    for (c, q) in row.iter_mut().enumerate() {
                        *q = super::quantize8(value(r0 + i, c));
                    }
                });
                png.write8(&band)?;
            }
            BitDepth::Sixteen => {
                let mut band = vec![0u16; (r1 - r0) * w];
                band.par_chunks_mut(w).enumerate().for_each(|(i, row)| {
                    for (c, q) in row.iter_mut().enumerate() {
                        *q = super::quantize16(value(r0 + i, c));
                    }
                });
                png.write16(&band)?;
            }
        }
    }
    Ok(())
}
