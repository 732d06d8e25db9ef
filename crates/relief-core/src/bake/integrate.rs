//! Normal map to height map: Frankot–Chellappa integration in the Fourier domain.

use std::f32::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use rayon::prelude::*;
use rustfft::num_complex::Complex32;
use rustfft::{Fft, FftDirection, FftPlanner};

use super::{HeightField, NormalField, Wrap};
use crate::material::NormalConvention;

/// How to read the normals being integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegrateOptions {
    /// The convention the map was stored in.
    pub convention: NormalConvention,
    /// Whether the map tiles ([`Wrap::Repeat`]) or has free edges ([`Wrap::Clamp`]; a
    /// [`Wrap::Mirror`] map's mirrored tiling gives the same heights).
    pub wrap: Wrap,
}

/// The height recovered from a normal map.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegratedHeight {
    /// Normalised to [0, 1] (all 0 for a flat map).
    pub height: HeightField,
    /// The bake strength (central kernel) that turns `height` back into the input normals:
    /// the relief's height range in texel units.
    pub strength: f32,
}

/// Smallest `n.z` trusted when turning normals into slopes: a grazing normal would otherwise
/// imply an unbounded slope and one texel would dominate the whole height field.
const MIN_NZ: f32 = 0.05;

/// Integrates `normals` into a height field: Frankot–Chellappa integration in the Fourier
/// domain.
///
/// A normal `n` implies the slopes `p = ∂h/∂x = −n.x / n.z` and `q = ∂h/∂y = −n.y / n.z`
/// (OpenGL frame, `y` up). A real map's slope field is rarely exactly the gradient of anything
/// (noise, compression, hand painting), so the height sought is the least-squares one: the `h`
/// minimising `Σ |D_x h − p|² + |D_y h − q|²`. Diagonalised by the DFT, with `d_x(ω)` the
/// frequency response of the derivative along x, this is, for every frequency but zero,
///
/// ```text
/// H = (conj(d_x)·P + conj(d_y)·Q) / (|d_x|² + |d_y|²)
/// ```
///
/// The derivative is the baker's central difference, `d(ω) = j·sin ω` (with a sign for `y`,
/// which runs against the row index), so integration undoes [`super::height_to_normal`] exactly
/// where the bake kept information. `sin ω` falls back to 0 at the Nyquist frequency, where
/// dividing by it would amplify noise without bound; beyond `|ω| = π/2` (periods under four
/// texels) the response is held at `±j`, which keeps the amplification at most 1 there.
///
/// The DFT assumes the field tiles. With [`Wrap::Clamp`] (or [`Wrap::Mirror`], whose tiling
/// is that mirror) the slope field is mirrored into a
/// field twice as wide and high first (slopes change sign in the mirror), which makes it tile
/// without a seam and lets the edges take whatever height the slopes say.
///
/// The DC term (the mean height) is unknowable and set to 0; the result is then normalised to
/// [0, 1], and the factor that normalisation removed is returned as the strength that bakes the
/// result back into the same normals.
pub fn normal_to_height(normals: &NormalField, opts: &IntegrateOptions) -> IntegratedHeight {
    let (w, h) = (normals.width as usize, normals.height as usize);
    let solved = Solved::new(w, h, opts, |r, c| normals.get(c as u32, r as u32).into());
    let mut data = vec![0.0f32; w * h];
    data.par_chunks_mut(w).enumerate().for_each(|(r, row)| {
        for (c, v) in row.iter_mut().enumerate() {
            *v = solved.normalised(r, c);
        }
    });
    IntegratedHeight {
        height: HeightField {
            width: normals.width,
            height: normals.height,
            data,
        },
        strength: solved.strength,
    }
}

/// Bytes [`Solved::new`] holds for a `width × height` map: one complex `f32` per texel of the
/// field it transforms (twice as wide and high when mirrored), the only large allocation.
pub(crate) fn working_bytes(width: u32, height: u32, wrap: Wrap) -> u64 {
    let texels = width as u64 * height as u64;
    let mirrored = if wrap == Wrap::Repeat { 1 } else { 4 };
    texels * mirrored * std::mem::size_of::<Complex32>() as u64
}

/// The integrated field before it is normalised: read row by row by whoever writes it.
pub(crate) struct Solved {
    /// After the inverse transform: the heights in the real parts, `fw` values per row.
    field: Vec<Complex32>,
    fw: usize,
    scale: f32,
    lo: f32,
    inv: f32,
    /// The relief's height range in texel units (see [`IntegratedHeight::strength`]).
    pub(crate) strength: f32,
}

impl Solved {
    /// Integrates the `w × h` normals that `normal(row, column)` gives as stored (`rgb · 2 − 1`);
    /// `normal` is called in parallel, once per texel.
    pub(crate) fn new(
        w: usize,
        h: usize,
        opts: &IntegrateOptions,
        normal: impl Fn(usize, usize) -> [f32; 3] + Sync,
    ) -> Self {
        let (fw, fh, y_sign) = frame(w, h, opts);
        // Both real slope fields travel in one complex field z = p + j·q, halving the FFT work.
        let mut field = vec![Complex32::default(); fw * fh];
        field.par_chunks_mut(fw).enumerate().for_each(|(r, row)| {
            let (sr, qs) = if r < h { (r, 1.0) } else { (fh - 1 - r, -1.0) };
            for (c, out) in row.iter_mut().enumerate() {
                let (sc, ps) = if c < w { (c, 1.0) } else { (fw - 1 - c, -1.0) };
                *out = slopes(normal(sr, sc), y_sign, ps, qs);
            }
        });
        Self::solve(field, w, h, fw, fh)
    }

    /// [`Solved::new`] fed a row at a time, in order: `next_row` fills the `w` normals of the
    /// next row as stored (`rgb · 2 − 1`). The slopes go straight into the transform's field, so
    /// a streamed input is never held whole beside it.
    pub(crate) fn from_rows<E>(
        w: usize,
        h: usize,
        opts: &IntegrateOptions,
        mut next_row: impl FnMut(&mut [[f32; 3]]) -> Result<(), E>,
    ) -> Result<Self, E> {
        let (fw, fh, y_sign) = frame(w, h, opts);
        let mut field = vec![Complex32::default(); fw * fh];
        let mut normals = vec![[0.0f32; 3]; w];
        for r in 0..h {
            next_row(&mut normals)?;
            let (head, tail) = field.split_at_mut(h * fw);
            let row = &mut head[r * fw..][..fw];
            for (c, out) in row.iter_mut().enumerate() {
                let (sc, ps) = if c < w { (c, 1.0) } else { (fw - 1 - c, -1.0) };
                *out = slopes(normals[sc], y_sign, ps, 1.0);
            }
            if fh > h {
                // The mirror image below: the same row, its y slope reversed.
                let mirrored = &mut tail[(fh - 1 - r - h) * fw..][..fw];
                for (m, z) in mirrored.iter_mut().zip(row.iter()) {
                    *m = Complex32::new(z.re, -z.im);
                }
            }
        }
        Ok(Self::solve(field, w, h, fw, fh))
    }

    /// Transforms the slope field, solves for the height spectrum and transforms back.
    fn solve(mut field: Vec<Complex32>, w: usize, h: usize, fw: usize, fh: usize) -> Self {
        let mut planner = FftPlanner::<f32>::new();
        fft2(&mut field, fw, fh, &mut planner, FftDirection::Forward);
        solve_in_place(&mut field, fw, fh);
        fft2(&mut field, fw, fh, &mut planner, FftDirection::Inverse);

        let scale = 1.0 / (fw * fh) as f32;
        let (lo, hi) = field
            .par_chunks(fw)
            .take(h)
            .map(|row| {
                row[..w]
                    .iter()
                    .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), z| {
                        let v = z.re * scale;
                        (lo.min(v), hi.max(v))
                    })
            })
            .reduce(
                || (f32::INFINITY, f32::NEG_INFINITY),
                |a, b| (a.0.min(b.0), a.1.max(b.1)),
            );
        let strength = hi - lo;
        let inv = if strength > 1e-9 { 1.0 / strength } else { 0.0 };
        Self {
            field,
            fw,
            scale,
            lo,
            inv,
            strength,
        }
    }

    /// The height at `(row, column)`, normalised to [0, 1].
    #[inline]
    pub(crate) fn normalised(&self, r: usize, c: usize) -> f32 {
        (self.field[r * self.fw + c].re * self.scale - self.lo) * self.inv
    }
}

/// The transformed field's size (twice the map's when mirrored) and the sign that turns the
/// map's green channel into an upward y slope.
fn frame(w: usize, h: usize, opts: &IntegrateOptions) -> (usize, usize, f32) {
    let mirror = opts.wrap != Wrap::Repeat;
    let (fw, fh) = if mirror { (2 * w, 2 * h) } else { (w, h) };
    let y_sign = match opts.convention {
        NormalConvention::OpenGl => 1.0,
        NormalConvention::DirectX => -1.0,
    };
    (fw, fh, y_sign)
}

/// `p + j·q` for one normal, with the mirror's signs `ps` (x) and `qs` (y).
#[inline]
fn slopes([nx, ny, nz]: [f32; 3], y_sign: f32, ps: f32, qs: f32) -> Complex32 {
    let nz = nz.max(MIN_NZ);
    let p = -nx / nz;
    let q = -y_sign * ny / nz;
    Complex32::new(ps * p, qs * q)
}

/// The least-squares height spectrum from the slopes' spectrum, in place: each frequency and
/// its conjugate partner `(−ky, −kx)` are read together and written together.
fn solve_in_place(field: &mut [Complex32], fw: usize, fh: usize) {
    let resp = |k: usize, n: usize| {
        let omega = 2.0 * PI * k as f32 / n as f32;
        let omega = if omega > PI { omega - 2.0 * PI } else { omega };
        if omega.abs() <= FRAC_PI_2 {
            omega.sin()
        } else {
            omega.signum()
        }
    };
    let rx: Vec<f32> = (0..fw).map(|k| resp(k, fw)).collect();
    // y runs against the row index: d_y = −j·sin(ω_row).
    let ry: Vec<f32> = (0..fh).map(|k| -resp(k, fh)).collect();
    // zn is the partner's value, conjugated.
    let solve = |ky: usize, kx: usize, zk: Complex32, zn: Complex32| {
        let p = (zk + zn) * 0.5;
        // (zk − zn) / 2j
        let d = (zk - zn) * 0.5;
        let q = Complex32::new(d.im, -d.re);
        let (dx, dy) = (rx[kx], ry[ky]);
        let den = dx * dx + dy * dy;
        // conj(j·dx)·P + conj(j·dy)·Q = −j·(dx·P + dy·Q)
        if den > 1e-12 {
            let s = (p * dx + q * dy) / den;
            Complex32::new(s.im, -s.re)
        } else {
            Complex32::default()
        }
    };
    let partner = |kx: usize| (fw - kx) % fw;
    // Rows pair with rows: 0 with itself, ky with fh − ky, and fh/2 with itself when fh is even.
    let self_paired = |ky: usize, row: &mut [Complex32]| {
        for kx in 0..fw {
            let kxn = partner(kx);
            if kxn < kx {
                continue;
            }
            let (a, b) = (row[kx], row[kxn]);
            row[kx] = solve(ky, kx, a, b.conj());
            if kxn != kx {
                row[kxn] = solve(ky, kxn, b, a.conj());
            }
        }
    };
    let pairs = (fh - 1) / 2;
    let (first, rest) = field.split_at_mut(fw);
    let (top, rest) = rest.split_at_mut(pairs * fw);
    let (middle, bottom) = rest.split_at_mut(rest.len() - pairs * fw);
    self_paired(0, first);
    if !middle.is_empty() {
        self_paired(fh / 2, middle);
    }
    top.par_chunks_mut(fw)
        .zip(bottom.par_chunks_mut(fw).rev())
        .enumerate()
        .for_each(|(i, (ra, rb))| {
            let (ka, kb) = (1 + i, fh - 1 - i);
            for (kx, za) in ra.iter_mut().enumerate() {
                let kxn = partner(kx);
                let (a, b) = (*za, rb[kxn]);
                *za = solve(ka, kx, a, b.conj());
                rb[kxn] = solve(kb, kxn, b, a.conj());
            }
        });
}

/// In-place 2-D DFT (unnormalised), rows then columns, each pass parallel over lines. Columns
/// go through a small buffer a batch at a time rather than through a transposed copy of the
/// whole field.
fn fft2(
    buf: &mut [Complex32],
    w: usize,
    h: usize,
    planner: &mut FftPlanner<f32>,
    dir: FftDirection,
) {
    let rows = planner.plan_fft(w, dir);
    let cols = planner.plan_fft(h, dir);
    fft_lines(buf, w, &rows);
    const BATCH: usize = 64;
    let mut columns = vec![Complex32::default(); BATCH.min(w) * h];
    for c0 in (0..w).step_by(BATCH) {
        let n = BATCH.min(w - c0);
        let batch = &mut columns[..n * h];
        let src: &[Complex32] = buf;
        batch.par_chunks_mut(h).enumerate().for_each(|(j, col)| {
            for (r, v) in col.iter_mut().enumerate() {
                *v = src[r * w + c0 + j];
            }
        });
        fft_lines(batch, h, &cols);
        let batch: &[Complex32] = batch;
        buf.par_chunks_mut(w).enumerate().for_each(|(r, row)| {
            for (j, v) in row[c0..c0 + n].iter_mut().enumerate() {
                *v = batch[j * h + r];
            }
        });
    }
}

fn fft_lines(buf: &mut [Complex32], len: usize, plan: &Arc<dyn Fft<f32>>) {
    let scratch_len = plan.get_inplace_scratch_len();
    buf.par_chunks_mut(len).for_each_init(
        || vec![Complex32::default(); scratch_len],
        |scratch, line| plan.process_with_scratch(line, scratch),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The integration as it was before it ran in place (a transposed copy for the column
    /// pass, a second field for the spectrum): what the in-place version must reproduce bit
    /// for bit.
    fn old_normal_to_height(normals: &NormalField, opts: &IntegrateOptions) -> IntegratedHeight {
        let (w, h) = (normals.width as usize, normals.height as usize);
        let mirror = opts.wrap != Wrap::Repeat;
        let (fw, fh) = if mirror { (2 * w, 2 * h) } else { (w, h) };
        let y_sign = match opts.convention {
            NormalConvention::OpenGl => 1.0,
            NormalConvention::DirectX => -1.0,
        };

        // Both real slope fields travel in one complex field z = p + j·q, halving the FFT work.
        let mut field = vec![Complex32::default(); fw * fh];
        field.par_chunks_mut(fw).enumerate().for_each(|(r, row)| {
            let (sr, qs) = if r < h { (r, 1.0) } else { (fh - 1 - r, -1.0) };
            for (c, out) in row.iter_mut().enumerate() {
                let (sc, ps) = if c < w { (c, 1.0) } else { (fw - 1 - c, -1.0) };
                let i = sr * w + sc;
                let nz = normals.z[i].max(MIN_NZ);
                let p = -normals.x[i] / nz;
                let q = -y_sign * normals.y[i] / nz;
                *out = Complex32::new(ps * p, qs * q);
            }
        });

        let mut planner = FftPlanner::<f32>::new();
        fft2(&mut field, fw, fh, &mut planner, FftDirection::Forward);

        let resp = |k: usize, n: usize| {
            let omega = 2.0 * PI * k as f32 / n as f32;
            let omega = if omega > PI { omega - 2.0 * PI } else { omega };
            if omega.abs() <= FRAC_PI_2 {
                omega.sin()
            } else {
                omega.signum()
            }
        };
        let rx: Vec<f32> = (0..fw).map(|k| resp(k, fw)).collect();
        // y runs against the row index: d_y = −j·sin(ω_row).
        let ry: Vec<f32> = (0..fh).map(|k| -resp(k, fh)).collect();
        let mut spectrum = vec![Complex32::default(); fw * fh];
        spectrum
            .par_chunks_mut(fw)
            .enumerate()
            .for_each(|(ky, row)| {
                let kyn = (fh - ky) % fh;
                for (kx, out) in row.iter_mut().enumerate() {
                    let kxn = (fw - kx) % fw;
                    let zk = field[ky * fw + kx];
                    let zn = field[kyn * fw + kxn].conj();
                    let p = (zk + zn) * 0.5;
                    // (zk − zn) / 2j
                    let d = (zk - zn) * 0.5;
                    let q = Complex32::new(d.im, -d.re);
                    let (dx, dy) = (rx[kx], ry[ky]);
                    let den = dx * dx + dy * dy;
                    // conj(j·dx)·P + conj(j·dy)·Q = −j·(dx·P + dy·Q)
                    *out = if den > 1e-12 {
                        let s = (p * dx + q * dy) / den;
                        Complex32::new(s.im, -s.re)
                    } else {
                        Complex32::default()
                    };
                }
            });
        drop(field);
        fft2(&mut spectrum, fw, fh, &mut planner, FftDirection::Inverse);

        let scale = 1.0 / (fw * fh) as f32;
        let mut data = vec![0.0f32; w * h];
        data.par_chunks_mut(w).enumerate().for_each(|(r, row)| {
            for (c, v) in row.iter_mut().enumerate() {
                *v = spectrum[r * fw + c].re * scale;
            }
        });
        let mut height = HeightField {
            width: normals.width,
            height: normals.height,
            data,
        };
        let (lo, hi) = height.range();
        let strength = hi - lo;
        let inv = if strength > 1e-9 { 1.0 / strength } else { 0.0 };
        height
            .data
            .par_iter_mut()
            .for_each(|v| *v = (*v - lo) * inv);
        IntegratedHeight { height, strength }
    }

    /// In-place 2-D DFT (unnormalised), rows then columns, each pass parallel over lines.
    fn fft2(
        buf: &mut [Complex32],
        w: usize,
        h: usize,
        planner: &mut FftPlanner<f32>,
        dir: FftDirection,
    ) {
        let rows = planner.plan_fft(w, dir);
        let cols = planner.plan_fft(h, dir);
        fft_lines(buf, w, &rows);
        let mut t = transpose(buf, w, h);
        fft_lines(&mut t, h, &cols);
        buf.copy_from_slice(&transpose(&t, h, w));
    }

    fn fft_lines(buf: &mut [Complex32], len: usize, plan: &Arc<dyn Fft<f32>>) {
        let scratch_len = plan.get_inplace_scratch_len();
        buf.par_chunks_mut(len).for_each_init(
            || vec![Complex32::default(); scratch_len],
            |scratch, line| plan.process_with_scratch(line, scratch),
        );
    }

    /// `w × h` (row-major) to `h × w`, in 64-wide column tiles so each task reads a cache-friendly
    /// band of the source.
    fn transpose(src: &[Complex32], w: usize, h: usize) -> Vec<Complex32> {
        const TILE: usize = 64;
        let mut out = vec![Complex32::default(); w * h];
        out.par_chunks_mut(TILE * h)
            .enumerate()
            .for_each(|(t, band)| {
                let c0 = t * TILE;
                let cols = band.len() / h;
                for r in 0..h {
                    let src_row = &src[r * w + c0..r * w + c0 + cols];
                    for (dc, &v) in src_row.iter().enumerate() {
                        band[dc * h + r] = v;
                    }
                }
            });
        out
    }

    #[test]
    fn in_place_integration_equals_the_copying_one_bit_for_bit() {
        for (w, h) in [(37u32, 23u32), (64, 64), (1, 5), (6, 1), (2, 2), (130, 3)] {
            let n = (w * h) as usize;
            let v =
                |i: usize, k: usize| (((i * 2654435761 + k * 40503) % 1000) as f32 / 500.0) - 1.0;
            let normals = NormalField {
                width: w,
                height: h,
                x: (0..n).map(|i| v(i, 1) * 0.6).collect(),
                y: (0..n).map(|i| v(i, 2) * 0.6).collect(),
                z: (0..n).map(|i| v(i, 3).abs()).collect(),
            };
            for wrap in Wrap::ALL {
                for convention in [NormalConvention::OpenGl, NormalConvention::DirectX] {
                    let opts = IntegrateOptions { convention, wrap };
                    let new = normal_to_height(&normals, &opts);
                    let old = old_normal_to_height(&normals, &opts);
                    assert_eq!(new.strength.to_bits(), old.strength.to_bits(), "{w}×{h}");
                    assert!(
                        new.height
                            .data
                            .iter()
                            .zip(&old.height.data)
                            .all(|(a, b)| a.to_bits() == b.to_bits()),
                        "{w}×{h} {wrap} {convention:?}"
                    );
                }
            }
        }
    }
}
