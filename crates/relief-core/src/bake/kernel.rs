//! The height-to-normal kernel: one pass over three input rows per output row, rows in
//! parallel, three `f32` output planes, no allocation inside the loop. The interior of a row
//! is a straight loop over slices the compiler vectorises; only the two edge texels go
//! through the wrap logic.

use std::borrow::Cow;

use rayon::prelude::*;

use super::{BakeOptions, HeightField, NormalField, Wrap};
use crate::material::NormalConvention;

/// Bakes the normal map of `height` (see the [module docs](super) for the maths and frames):
///
/// `n = normalize(−s·∂h/∂x, −s·∂h/∂y, 1)` with `s = strength` (negated when `invert`), the
/// derivatives estimated by `opts.kernel` in height units per texel with `y` up the image, and
/// `n.y` negated for a DirectX map. For central differences at row `r`, column `c`:
/// `∂h/∂x = (h[r][c+1] − h[r][c−1]) / 2` and `∂h/∂y = (h[r−1][c] − h[r+1][c]) / 2`, row `r − 1`
/// being the one above.
pub fn height_to_normal(height: &HeightField, opts: &BakeOptions) -> NormalField {
    let mut out = NormalField {
        width: 0,
        height: 0,
        x: Vec::new(),
        y: Vec::new(),
        z: Vec::new(),
    };
    height_to_normal_into(height, opts, &mut out);
    out
}

/// [`height_to_normal`] into an existing field, reusing its planes' memory: baking again at the
/// same size (an interactive strength slider) allocates nothing.
pub fn height_to_normal_into(height: &HeightField, opts: &BakeOptions, out: &mut NormalField) {
    let (w, h) = (height.width as usize, height.height as usize);
    let n = w * h;
    for plane in [&mut out.x, &mut out.y, &mut out.z] {
        // Every value is overwritten below: only the length matters.
        plane.resize(n, 0.0);
    }
    (out.width, out.height) = (height.width, height.height);
    let NormalField { x, y, z, .. } = out;
    let params = Params::new(opts);
    // One read pass decides whether the heights need capping; real maps never do.
    let rows: Cow<'_, [f32]> = if height.data.par_iter().all(|v| v.abs() <= MAX_HEIGHT) {
        Cow::Borrowed(&height.data)
    } else {
        Cow::Owned(
            height
                .data
                .par_iter()
                .map(|&v| finite_within(v, MAX_HEIGHT))
                .collect(),
        )
    };
    x.par_chunks_mut(w)
        .zip(y.par_chunks_mut(w))
        .zip(z.par_chunks_mut(w))
        .enumerate()
        .for_each(|(r, ((ox, oy), oz))| {
            let (ru, rd) = neighbours(r, h, opts.wrap);
            let row = |i: usize| &rows[i * w..(i + 1) * w];
            bake_row(row(ru), row(r), row(rd), ox, oy, oz, &params);
        });
}

/// Heights and strengths are capped at these (NaN read as 0): within them the squares of the
/// normalisation cannot overflow `f32` (|s·∂h| ≤ 1e18), so every normal comes out unit length,
/// and no real map or strength comes near them.
const MAX_HEIGHT: f32 = 1e9;
const MAX_STRENGTH: f32 = 1e9;

/// A height as the kernel reads it: capped at [`MAX_HEIGHT`], NaN as 0. Identity for every
/// real map.
#[inline]
pub(crate) fn capped_height(v: f32) -> f32 {
    finite_within(v, MAX_HEIGHT)
}

fn finite_within(v: f32, max: f32) -> f32 {
    if v.is_nan() { 0.0 } else { v.clamp(-max, max) }
}

pub(crate) struct Params {
    /// `(a, b)` of [`super::Kernel`].
    weights: (f32, f32),
    /// Factors turning `∂h/∂x` and `∂h/∂y` into the stored vector's x and y before
    /// normalising: `−s`, and `−s` or `s` by convention.
    sx: f32,
    sy: f32,
    wrap: Wrap,
}

impl Params {
    pub(crate) fn new(opts: &BakeOptions) -> Self {
        let strength = finite_within(opts.strength, MAX_STRENGTH);
        let s = if opts.invert { -strength } else { strength };
        Self {
            weights: opts.kernel.weights(),
            sx: -s,
            sy: match opts.convention {
                NormalConvention::OpenGl => -s,
                NormalConvention::DirectX => s,
            },
            wrap: opts.wrap,
        }
    }
}

/// The indices before and after `i` in `0..n` under `wrap`.
#[inline]
pub(crate) fn neighbours(i: usize, n: usize, wrap: Wrap) -> (usize, usize) {
    match wrap {
        Wrap::Repeat => ((i + n - 1) % n, (i + 1) % n),
        // One texel beyond a mirrored edge is the edge texel itself, as when clamped.
        Wrap::Clamp | Wrap::Mirror => (i.saturating_sub(1), (i + 1).min(n - 1)),
    }
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn texel(
    (ul, uc, ur): (f32, f32, f32),
    (ml, mr): (f32, f32),
    (dl, dc, dr): (f32, f32, f32),
    p: &Params,
) -> (f32, f32, f32) {
    let (a, b) = p.weights;
    let gx = a * (ur - ul) + b * (mr - ml) + a * (dr - dl);
    let gy = a * (ul - dl) + b * (uc - dc) + a * (ur - dr);
    let (nx, ny) = (p.sx * gx, p.sy * gy);
    let inv = 1.0 / (nx * nx + ny * ny + 1.0).sqrt();
    (nx * inv, ny * inv, inv)
}

pub(crate) fn bake_row(
    up: &[f32],
    mid: &[f32],
    down: &[f32],
    ox: &mut [f32],
    oy: &mut [f32],
    oz: &mut [f32],
    p: &Params,
) {
    let w = mid.len();
    let edge = |c: usize, ox: &mut [f32], oy: &mut [f32], oz: &mut [f32]| {
        let (l, r) = neighbours(c, w, p.wrap);
        let t = texel(
            (up[l], up[c], up[r]),
            (mid[l], mid[r]),
            (down[l], down[c], down[r]),
            p,
        );
        (ox[c], oy[c], oz[c]) = t;
    };
    if w < 3 {
        for c in 0..w {
            edge(c, ox, oy, oz);
        }
        return;
    }
    // Equal lengths stated up front let the compiler drop the bounds checks below.
    let (up, mid, down) = (&up[..w], &mid[..w], &down[..w]);
    let (ix, iy, iz) = (&mut ox[1..w - 1], &mut oy[1..w - 1], &mut oz[1..w - 1]);
    for i in 0..w - 2 {
        let (nx, ny, nz) = texel(
            (up[i], up[i + 1], up[i + 2]),
            (mid[i], mid[i + 2]),
            (down[i], down[i + 1], down[i + 2]),
            p,
        );
        ix[i] = nx;
        iy[i] = ny;
        iz[i] = nz;
    }
    edge(0, ox, oy, oz);
    edge(w - 1, ox, oy, oz);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::Kernel;
    use glam::Vec3;

    fn ramp(w: u32, h: u32, kx: f32, ky_up: f32) -> HeightField {
        // y up: the row index grows downwards, so height falls by ky_up per row.
        HeightField::from_fn(w, h, |c, r| kx * c as f32 - ky_up * r as f32)
    }

    #[test]
    fn every_kernel_reads_a_ramp_exactly_in_both_conventions() {
        for kernel in [Kernel::Central, Kernel::Sobel, Kernel::Scharr] {
            let opts = BakeOptions {
                strength: 2.0,
                kernel,
                wrap: Wrap::Clamp,
                ..Default::default()
            };
            let n = height_to_normal(&ramp(7, 5, 0.1, 0.05), &opts);
            let want = Vec3::new(-0.2, -0.1, 1.0).normalize();
            assert!(
                n.get(3, 2).abs_diff_eq(want, 1e-6),
                "{kernel}: {}",
                n.get(3, 2)
            );
            let dx = height_to_normal(
                &ramp(7, 5, 0.1, 0.05),
                &BakeOptions {
                    convention: NormalConvention::DirectX,
                    ..opts
                },
            );
            assert!(
                dx.get(3, 2)
                    .abs_diff_eq(want * Vec3::new(1.0, -1.0, 1.0), 1e-6)
            );
            let inv = height_to_normal(
                &ramp(7, 5, 0.1, 0.05),
                &BakeOptions {
                    invert: true,
                    ..opts
                },
            );
            assert!(
                inv.get(3, 2)
                    .abs_diff_eq(want * Vec3::new(-1.0, -1.0, 1.0), 1e-6)
            );
        }
    }

    #[test]
    fn wrap_decides_the_edges() {
        let f = ramp(4, 3, 0.25, 0.0);
        let opts = BakeOptions {
            wrap: Wrap::Repeat,
            ..Default::default()
        };
        // Repeat: column 0's left neighbour is column 3 (0.75): a steep step down to the right.
        let rep = height_to_normal(&f, &opts).get(0, 1);
        assert!((rep.x / rep.z - (0.75 - 0.25) / 2.0).abs() < 1e-6, "{rep}");
        let cl = height_to_normal(
            &f,
            &BakeOptions {
                wrap: Wrap::Clamp,
                ..opts
            },
        )
        .get(0, 1);
        assert!((cl.x / cl.z + 0.25 / 2.0).abs() < 1e-6, "{cl}");
    }

    #[test]
    fn tiny_images_bake_without_panicking() {
        for (w, h) in [(1, 1), (2, 1), (1, 3), (2, 2)] {
            let n = height_to_normal(
                &HeightField::from_fn(w, h, |c, _| c as f32),
                &BakeOptions::default(),
            );
            assert_eq!(n.x.len(), (w * h) as usize);
            assert!(n.z.iter().all(|z| z.is_finite() && *z > 0.0));
        }
    }

    /// Found by the property tests: heights of 1e20 overflowed the squared length and baked
    /// (0, 0, 0); NaN heights and strengths baked NaN.
    #[test]
    fn huge_and_nan_inputs_still_bake_unit_normals() {
        let data = vec![
            0.0,
            1e20,
            f32::NAN,
            -3e38,
            0.5,
            f32::INFINITY,
            0.0,
            1.0,
            2.0,
        ];
        let field = HeightField::new(3, 3, data).unwrap();
        for strength in [1.0, 1e30, f32::NAN, f32::NEG_INFINITY] {
            let opts = BakeOptions {
                strength,
                ..BakeOptions::default()
            };
            let n = height_to_normal(&field, &opts);
            for i in 0..9 {
                let v = glam::Vec3::new(n.x[i], n.y[i], n.z[i]);
                assert!(
                    (v.length() - 1.0).abs() < 1e-5,
                    "strength {strength}: {i} = {v}"
                );
            }
        }
    }
}
