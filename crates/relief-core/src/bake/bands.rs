//! Baking a band of rows at a time: the height-to-normal kernel reads three rows for each row
//! it writes, so a band needs only its own rows and one more on either side. Large bakes and
//! generated materials go through here so that neither the whole height field in `f32` nor
//! the whole normal field (three `f32` planes) is ever held; each band is encoded and written
//! before the next is baked. The results are those of [`super::height_to_normal`], texel for
//! texel.

use rayon::prelude::*;

use super::kernel::{Params, bake_row, capped_height, neighbours};
use super::{BakeOptions, BitDepth, quantize8, quantize16};

/// Rows per band: a 16384-wide band of 64 rows is 4 MiB per `f32` plane.
pub(crate) const BAND_ROWS: u32 = 64;

/// Bytes a [`BandBaker`] holds for a `width`-wide image: the band's heights with their two
/// neighbour rows, three normal planes and the encoded samples (16-bit RGB at most).
pub(crate) fn band_bytes(width: u32) -> u64 {
    let w = width as u64;
    let rows = BAND_ROWS as u64;
    (rows + 2) * w * 4 + rows * w * 12 + rows * w * 6
}

/// Reusable band buffers for baking one `width × height` field.
pub(crate) struct BandBaker {
    params: Params,
    wrap: super::Wrap,
    width: usize,
    height: usize,
    heights: Vec<f32>,
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
}

impl BandBaker {
    pub(crate) fn new(width: u32, height: u32, opts: &BakeOptions) -> Self {
        Self {
            params: Params::new(opts),
            wrap: opts.wrap,
            width: width as usize,
            height: height as usize,
            heights: Vec::new(),
            x: Vec::new(),
            y: Vec::new(),
            z: Vec::new(),
        }
    }

    /// Bakes rows `r0..r1`. `fill(row, out)` writes one row of heights (called in parallel,
    /// for the band's rows and the neighbours above and below it).
    pub(crate) fn bake(&mut self, r0: u32, r1: u32, fill: impl Fn(usize, &mut [f32]) + Sync) {
        let (w, h) = (self.width, self.height);
        let (r0, r1) = (r0 as usize, r1 as usize);
        let n = r1 - r0;
        // Slot 0 holds the row above r0, slots 1..=n the band, slot n + 1 the row below.
        let source = |slot: usize| match slot {
            0 => neighbours(r0, h, self.wrap).0,
            s if s == n + 1 => neighbours(r1 - 1, h, self.wrap).1,
            s => r0 + s - 1,
        };
        self.heights.resize((n + 2) * w, 0.0);
        self.heights
            .par_chunks_mut(w)
            .enumerate()
            .for_each(|(slot, row)| {
                fill(source(slot), row);
                row.iter_mut().for_each(|v| *v = capped_height(*v));
            });
        for plane in [&mut self.x, &mut self.y, &mut self.z] {
            plane.resize(n * w, 0.0);
        }
        let heights = &self.heights;
        let params = &self.params;
        let row = |slot: usize| &heights[slot * w..(slot + 1) * w];
        // Inside the band the rows above and below are the plain neighbours: only the
        // band's first and last rows can wrap or clamp, and slots 0 and n + 1 hold those.
        self.x
            .par_chunks_mut(w)
            .zip(self.y.par_chunks_mut(w))
            .zip(self.z.par_chunks_mut(w))
            .enumerate()
            .for_each(|(i, ((ox, oy), oz))| {
                bake_row(row(i), row(i + 1), row(i + 2), ox, oy, oz, params);
            });
    }

    /// The last band's normals as interleaved RGB samples, `n · 0.5 + 0.5` quantised as
    /// [`super::NormalField::encode_rgb8`] does.
    pub(crate) fn encode_rgb8(&self) -> Vec<u8> {
        self.encode(quantize8)
    }

    pub(crate) fn encode_rgb16(&self) -> Vec<u16> {
        self.encode(quantize16)
    }

    fn encode<T: Copy + Default + Send>(&self, q: impl Fn(f32) -> T + Sync) -> Vec<T> {
        let w = self.width;
        let mut out = vec![T::default(); self.x.len() * 3];
        out.par_chunks_mut(w * 3).enumerate().for_each(|(r, row)| {
            let base = r * w;
            for (c, px) in row.chunks_exact_mut(3).enumerate() {
                let i = base + c;
                px[0] = q(self.x[i] * 0.5 + 0.5);
                px[1] = q(self.y[i] * 0.5 + 0.5);
                px[2] = q(self.z[i] * 0.5 + 0.5);
            }
        });
        out
    }

    /// Bakes the whole field band by band, handing each band's encoded rows to `write`.
    pub(crate) fn bake_all<E>(
        &mut self,
        bits: BitDepth,
        fill: impl Fn(usize, &mut [f32]) + Sync,
        mut write: impl FnMut(Encoded<'_>) -> Result<(), E>,
    ) -> Result<(), E> {
        let h = self.height as u32;
        for r0 in (0..h).step_by(BAND_ROWS as usize) {
            let r1 = (r0 + BAND_ROWS).min(h);
            self.bake(r0, r1, &fill);
            match bits {
                BitDepth::Eight => write(Encoded::Eight(&self.encode_rgb8()))?,
                BitDepth::Sixteen => write(Encoded::Sixteen(&self.encode_rgb16()))?,
            }
        }
        Ok(())
    }
}

/// A band's encoded samples.
pub(crate) enum Encoded<'a> {
    Eight(&'a [u8]),
    Sixteen(&'a [u16]),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::{HeightField, Kernel, Wrap, height_to_normal};
    use crate::material::NormalConvention;

    /// Banded and whole-image bakes agree bit for bit, at band edges, image edges and for
    /// images shorter than a band, in every kernel, wrap and convention.
    #[test]
    fn banded_bake_equals_whole_image_bake() {
        for (w, h) in [(37, 150), (5, 64), (3, 65), (1, 1), (2, 130), (17, 2)] {
            let field = HeightField::from_fn(w, h, |c, r| {
                let v = ((c * 7919 + r * 104729) % 1000) as f32 / 1000.0;
                if (c + r) % 23 == 0 { f32::NAN } else { v * 3.0 }
            });
            for kernel in [Kernel::Central, Kernel::Sobel, Kernel::Scharr] {
                for wrap in Wrap::ALL {
                    for convention in [NormalConvention::OpenGl, NormalConvention::DirectX] {
                        let opts = BakeOptions {
                            strength: 2.5,
                            kernel,
                            wrap,
                            convention,
                            invert: convention == NormalConvention::DirectX,
                        };
                        let whole = height_to_normal(&field, &opts);
                        let mut baker = BandBaker::new(w, h, &opts);
                        let (mut x, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
                        for r0 in (0..h).step_by(BAND_ROWS as usize) {
                            let r1 = (r0 + BAND_ROWS).min(h);
                            baker.bake(r0, r1, |r, out| {
                                out.copy_from_slice(&field.data[r * w as usize..][..w as usize])
                            });
                            x.extend_from_slice(&baker.x);
                            y.extend_from_slice(&baker.y);
                            z.extend_from_slice(&baker.z);
                        }
                        let same = |a: &[f32], b: &[f32]| {
                            a.len() == b.len()
                                && a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits())
                        };
                        assert!(
                            same(&x, &whole.x) && same(&y, &whole.y) && same(&z, &whole.z),
                            "{w}×{h} {kernel} {wrap} {convention:?}"
                        );
                    }
                }
            }
        }
    }
}
