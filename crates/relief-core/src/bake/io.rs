//! Files in, files out: what `relief bake` does, as library calls a front end drives stage by
//! stage (to show progress) or in one go with [`bake_file`].

use std::path::Path;

use rayon::prelude::*;
use thiserror::Error;

use super::{
    BakeOptions, BitDepth, HeightField, IntegrateOptions, NormalField, height_to_normal,
    normal_to_height,
};
use crate::material::{Channel, HeightKind};
use crate::texture::{Texture, TextureError, TextureRole, encode_png8, encode_png16};

#[derive(Debug, Error)]
pub enum BakeError {
    #[error(transparent)]
    Texture(#[from] TextureError),
    #[error("refusing to overwrite the input {path} with the output")]
    SameFile { path: String },
    #[error("cannot encode {path} as PNG")]
    Encode {
        path: String,
        source: crate::texture::ImageFault,
    },
    #[error("cannot write {path}")]
    Write {
        path: String,
        source: std::io::Error,
    },
}

/// What a bake turns into what.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BakeFileOptions {
    pub bake: BakeOptions,
    pub bits: BitDepth,
    /// Integrate a normal map into a height map instead of the other way round.
    pub to_height: bool,
}

/// The steps of [`bake_file`], reported as each begins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BakeStage {
    Decode,
    Bake,
    Encode,
    Write,
}

impl BakeStage {
    pub const ALL: [BakeStage; 4] = [Self::Decode, Self::Bake, Self::Encode, Self::Write];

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
    pub width: u32,
    pub height: u32,
    /// For `to_height`: the strength that bakes the written height back into the input.
    pub strength: Option<f32>,
}

/// The whole of `relief bake`: height map to normal map (or back with `to_height`), calling
/// `stage` as each step begins.
pub fn bake_file(
    input: &Path,
    output: &Path,
    opts: &BakeFileOptions,
    mut stage: impl FnMut(BakeStage),
) -> Result<BakeReport, BakeError> {
    check_output(input, output)?;
    let shown = output.display().to_string();
    stage(BakeStage::Decode);
    let (bytes, report) = if opts.to_height {
        let normals = load_normals(input)?;
        stage(BakeStage::Bake);
        let integrated = normal_to_height(
            &normals,
            &IntegrateOptions {
                convention: opts.bake.convention,
                wrap: opts.bake.wrap,
            },
        );
        let mut height = integrated.height;
        if opts.bake.invert {
            height.data.iter_mut().for_each(|v| *v = 1.0 - *v);
        }
        stage(BakeStage::Encode);
        let report = BakeReport {
            width: height.width,
            height: height.height,
            strength: Some(integrated.strength),
        };
        (encode_height(&height, opts.bits, &shown)?, report)
    } else {
        let height = load_height(input)?;
        stage(BakeStage::Bake);
        let normals = height_to_normal(&height, &opts.bake);
        stage(BakeStage::Encode);
        let report = BakeReport {
            width: normals.width,
            height: normals.height,
            strength: None,
        };
        (encode_normals(&normals, opts.bits, &shown)?, report)
    };
    stage(BakeStage::Write);
    write_output(output, &bytes)?;
    Ok(report)
}
