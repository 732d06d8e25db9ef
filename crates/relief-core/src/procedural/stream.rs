//! Generating a material straight into its three PNG files a band of rows at a time, so that
//! no map is ever held whole: what `relief procedural` does at any size. The files decode to
//! exactly what [`super::generate`] followed by [`super::ProceduralMaterial::save`] writes.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::{ProceduralKind, Recipe, albedo8, bake_options, sampler};
use crate::bake::{BAND_ROWS, BandBaker, BitDepth, band_bytes, quantize16};
use crate::budget::Reservation;
use crate::files::OutputFile;
use crate::texture::{PngRows, TextureError, write_png};

/// Bytes [`write_pngs`] holds at `size`, whatever the size of the maps: one band of heights,
/// normals and samples for each map, and the writers' buffers.
pub fn stream_bytes(size: u32) -> u64 {
    let w = size.max(1) as u64;
    let rows = BAND_ROWS as u64;
    band_bytes(size.max(1)) + rows * w * (3 + 2 + 4) + 3 * (2 << 20)
}

/// Charges [`stream_bytes`] to the run's budget for as long as the reservation lives: what
/// [`write_pngs`] does first, and a front end may do before it creates any folder.
pub fn reserve(
    kind: ProceduralKind,
    size: u32,
) -> Result<Reservation<'static>, crate::budget::BudgetError> {
    let size = size.max(1);
    crate::budget::run().reserve(stream_bytes(size), || {
        format!("generating {kind} at {size}²")
    })
}

/// Writes `NAME_albedo.png` (sRGB RGB8), `NAME_height.png` (grey 16-bit) and
/// `NAME_normal.png` (RGB8) of `kind` at `size × size` into `dir`, each atomically, generating
/// and encoding a band of rows at a time; returns the paths and the normals' bake strength.
pub fn write_pngs(
    kind: ProceduralKind,
    size: u32,
    seed: u64,
    dir: &Path,
    name: &str,
) -> Result<([PathBuf; 3], f32), TextureError> {
    let path = |map: &str| dir.join(format!("{name}_{map}.png"));
    let paths = [path("albedo"), path("height"), path("normal")];
    let strength = write_pngs_to(kind, size, seed, &paths)?;
    Ok((paths, strength))
}

/// [`write_pngs`] to the three given paths (albedo, height, normal); returns the strength.
pub fn write_pngs_to(
    kind: ProceduralKind,
    size: u32,
    seed: u64,
    paths: &[PathBuf; 3],
) -> Result<f32, TextureError> {
    write_recipe(&Recipe::new(kind, size, seed), paths)
}

/// Writes the material of `recipe` to the three given paths (albedo, height, normal) as
/// [`write_pngs_to`] does; the normal map in the recipe's convention and bit depth. Returns
/// the normals' bake strength.
pub fn write_recipe(recipe: &Recipe, paths: &[PathBuf; 3]) -> Result<f32, TextureError> {
    let recipe = recipe.sized(recipe.width, recipe.height);
    let reservation = reserve(recipe.kind, recipe.width.max(recipe.height))?;
    let err = |i: usize| {
        let shown = paths[i].display().to_string();
        move |source| TextureError::Write {
            path: shown.clone(),
            source,
        }
    };
    let mut fa = OutputFile::create(&paths[0]).map_err(err(0))?;
    let mut fh = OutputFile::create(&paths[1]).map_err(err(1))?;
    let mut fn_ = OutputFile::create(&paths[2]).map_err(err(2))?;
    let (mut oa, mut oh, mut on) = (
        BufWriter::with_capacity(1 << 20, &mut fa),
        BufWriter::with_capacity(1 << 20, &mut fh),
        BufWriter::with_capacity(1 << 20, &mut fn_),
    );
    let dims = (recipe.width, recipe.height);
    let sixteen = recipe.bits == BitDepth::Sixteen;
    write_png(&mut oa, dims, 3, false, err(0), |albedo_png| {
        write_png(&mut oh, dims, 1, true, err(1), |height_png| {
            write_png(&mut on, dims, 3, sixteen, err(2), |normal_png| {
                bands(&recipe, albedo_png, height_png, normal_png, &err)
            })
        })
    })?;
    oa.flush().map_err(err(0))?;
    oh.flush().map_err(err(1))?;
    on.flush().map_err(err(2))?;
    drop((oa, oh, on));
    // All three or none: a failure on the last leaves the first two unwritten.
    crate::files::commit_all(vec![fa, fh, fn_]).map_err(|(i, e)| err(i)(e))?;
    drop(reservation);
    Ok(bake_options(&recipe).strength)
}

/// Generates, bakes and encodes the material band by band into the three PNGs.
fn bands<W: Write + Send, F: Fn(std::io::Error) -> TextureError>(
    recipe: &Recipe,
    albedo_png: &mut PngRows<'_, W>,
    height_png: &mut PngRows<'_, W>,
    normal_png: &mut PngRows<'_, W>,
    err: &impl Fn(usize) -> F,
) -> Result<(), TextureError> {
    let sample = sampler(recipe);
    let (width, rows) = (recipe.width, recipe.height);
    let mut baker = BandBaker::new(width, rows, &bake_options(recipe));
    let w = width as usize;
    let mut heights = Vec::new();
    let mut albedo = Vec::new();
    let mut height16 = Vec::new();
    for r0 in (0..rows).step_by(BAND_ROWS as usize) {
        let r1 = (r0 + BAND_ROWS).min(rows);
        let n = (r1 - r0) as usize;
        heights.resize(n * w, 0.0f32);
        albedo.resize(n * w * 3, 0u8);
        heights
            .par_chunks_mut(w)
            .zip(albedo.par_chunks_mut(w * 3))
            .enumerate()
            .for_each(|(i, (hrow, arow))| {
                let r = r0 + i as u32;
                for (c, (h, a)) in hrow.iter_mut().zip(arow.chunks_exact_mut(3)).enumerate() {
                    let s = sample(c as u32, r);
                    *h = s.height.clamp(0.0, 1.0);
                    a.copy_from_slice(&albedo8(s.albedo));
                }
            });
        height16.clear();
        height16.extend(heights.iter().map(|&v| quantize16(v)));
        let band = &heights;
        // The rows just outside the band are sampled again rather than kept from the band
        // before (the last band's neighbour below is the first row).
        baker.bake(r0, r1, |r, out| match (r as u32).checked_sub(r0) {
            Some(i) if (i as usize) < n => out.copy_from_slice(&band[i as usize * w..][..w]),
            _ => {
                for (c, o) in out.iter_mut().enumerate() {
                    *o = sample(c as u32, r as u32).height.clamp(0.0, 1.0);
                }
            }
        });
        let write_normals = |png: &mut PngRows<'_, W>| match recipe.bits {
            BitDepth::Eight => png.write8(&baker.encode_rgb8()),
            BitDepth::Sixteen => png.write16(&baker.encode_rgb16()),
        };
        let (ra, (rh, rn)) = rayon::join(
            || albedo_png.write8(&albedo),
            || {
                rayon::join(
                    || height_png.write16(&height16),
                    || write_normals(normal_png),
                )
            },
        );
        ra.map_err(err(0))?;
        rh.map_err(err(1))?;
        rn.map_err(err(2))?;
    }
    Ok(())
}
