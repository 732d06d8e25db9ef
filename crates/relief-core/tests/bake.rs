//! Height-to-normal baking against analytic normals, and the way back.

use std::f32::consts::TAU;

use glam::Vec3;
use relief_core::bake::io::{BakeFileOptions, BakeStage, bake_file, encode_normals, load_normals};
use relief_core::bake::{
    BakeOptions, BitDepth, HeightField, IntegrateOptions, Kernel, NormalField, Wrap,
    height_to_normal, normal_to_height,
};
use relief_core::material::NormalConvention;

/// atan2 of the cross and dot products: acos of a dot near 1 loses all precision in f32.
fn angle_deg(a: Vec3, b: Vec3) -> f32 {
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}

/// The largest angle between the baked and the analytic normal over texels where `keep` holds.
fn worst(n: &NormalField, keep: impl Fn(u32, u32) -> bool, want: impl Fn(u32, u32) -> Vec3) -> f32 {
    let mut worst = 0.0f32;
    for r in 0..n.height {
        for c in 0..n.width {
            if keep(c, r) {
                worst = worst.max(angle_deg(n.get(c, r), want(c, r)));
            }
        }
    }
    worst
}

/// `n = normalize(−s·∂h/∂x, −s·∂h/∂y, 1)`, `y` up.
fn analytic(s: f32, dhdx: f32, dhdy: f32) -> Vec3 {
    Vec3::new(-s * dhdx, -s * dhdy, 1.0).normalize()
}

#[test]
fn paraboloid_bump_matches_its_analytic_normals() {
    // h = A·(1 − ρ²/R²) inside radius R around the centre, with y measured up the image.
    let (size, radius, amp, s) = (65u32, 24.0f32, 1.0f32, 12.0f32);
    let centre = (size / 2) as f32;
    let xy = |c: u32, r: u32| (c as f32 - centre, centre - r as f32);
    let field = HeightField::from_fn(size, size, |c, r| {
        let (x, y) = xy(c, r);
        (amp * (1.0 - (x * x + y * y) / (radius * radius))).max(0.0)
    });
    let inside = |c, r| {
        let (x, y) = xy(c, r);
        (x * x + y * y).sqrt() < radius - 2.0
    };
    let want = |c, r| {
        let (x, y) = xy(c, r);
        analytic(
            s,
            -2.0 * amp * x / (radius * radius),
            -2.0 * amp * y / (radius * radius),
        )
    };
    for kernel in [Kernel::Central, Kernel::Sobel, Kernel::Scharr] {
        let opts = BakeOptions {
            strength: s,
            kernel,
            ..Default::default()
        };
        let n = height_to_normal(&field, &opts);
        // Every kernel is exact on a quadratic: only float rounding is left.
        let err = worst(&n, inside, want);
        assert!(err < 0.01, "{kernel}: {err}°");
        // The bump's right flank faces +x, its top flank +y (green up in OpenGL).
        assert!(n.get(size / 2 + 10, size / 2).x > 0.3);
        assert!(
            n.get(size / 2, size / 2 - 10).y > 0.3,
            "row above the centre must face up"
        );
        let dx = height_to_normal(
            &field,
            &BakeOptions {
                convention: NormalConvention::DirectX,
                ..opts
            },
        );
        assert!(dx.get(size / 2, size / 2 - 10).y < -0.3);
    }
}

#[test]
fn sine_waves_match_their_analytic_normals_within_a_fifth_of_a_degree() {
    // h = A·sin(kx)·cos(ky), period 64 texels, tiling in 128×192. A central difference reads
    // the slope scaled by sin(k)/k = 0.9984; the smoothing kernels add (1 + cos k)/2-like factors.
    let (w, h, period, amp, s) = (128u32, 192u32, 64.0f32, 0.5f32, 20.0f32);
    let k = TAU / period;
    let y_up = |r: u32| -(r as f32);
    let field = HeightField::from_fn(w, h, |c, r| {
        amp * (k * c as f32).sin() * (k * y_up(r)).cos()
    });
    let want = |c: u32, r: u32| {
        let (x, y) = (c as f32, y_up(r));
        analytic(
            s,
            amp * k * (k * x).cos() * (k * y).cos(),
            -amp * k * (k * x).sin() * (k * y).sin(),
        )
    };
    for (kernel, tol) in [
        (Kernel::Central, 0.1),
        (Kernel::Sobel, 0.2),
        (Kernel::Scharr, 0.2),
    ] {
        let n = height_to_normal(
            &field,
            &BakeOptions {
                strength: s,
                kernel,
                ..Default::default()
            },
        );
        // Repeat wrapping: the edges are as good as the middle.
        let err = worst(&n, |_, _| true, want);
        assert!(err < tol, "{kernel}: {err}° (tolerance {tol}°)");
        assert!(
            err > 1e-4,
            "{kernel}: a discrete kernel cannot be exact on a sine ({err}°)"
        );
    }
}

fn smooth_periodic(w: u32, h: u32) -> HeightField {
    let f = HeightField::from_fn(w, h, |c, r| {
        let (u, v) = (c as f32 / w as f32, r as f32 / h as f32);
        (TAU * u).sin() * (TAU * 2.0 * v).cos()
            + 0.5 * (TAU * (3.0 * u + v)).sin()
            + 0.25 * (TAU * 5.0 * v).cos()
    });
    normalised(f)
}

fn normalised(mut f: HeightField) -> HeightField {
    let (lo, hi) = f.range();
    f.data.iter_mut().for_each(|v| *v = (*v - lo) / (hi - lo));
    f
}

#[test]
fn normal_to_height_to_normal_round_trip_is_tight() {
    let h0 = smooth_periodic(128, 96);
    for convention in [NormalConvention::OpenGl, NormalConvention::DirectX] {
        let bake = BakeOptions {
            strength: 30.0,
            convention,
            ..Default::default()
        };
        let n0 = height_to_normal(&h0, &bake);
        let back = normal_to_height(
            &n0,
            &IntegrateOptions {
                convention,
                wrap: Wrap::Repeat,
            },
        );
        let err = h0
            .data
            .iter()
            .zip(&back.height.data)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max);
        assert!(err < 2e-3, "{convention:?}: height error {err}");
        assert!(
            (back.strength - 30.0).abs() < 0.1,
            "strength {}",
            back.strength
        );
        let n1 = height_to_normal(
            &back.height,
            &BakeOptions {
                strength: back.strength,
                ..bake
            },
        );
        let e = (0..n0.x.len()).map(|i| {
            let (c, r) = (i as u32 % n0.width, i as u32 / n0.width);
            angle_deg(n0.get(c, r), n1.get(c, r))
        });
        let worst = e.fold(0.0, f32::max);
        assert!(worst < 0.1, "{convention:?}: normals differ by {worst}°");
    }
}

#[test]
fn round_trip_with_free_edges_and_reading_the_wrong_convention_fails() {
    // Not periodic: a tilted bowl. Clamp mirrors it so the FFT sees no seam.
    let h0 = normalised(HeightField::from_fn(80, 60, |c, r| {
        let (x, y) = (c as f32 / 80.0 - 0.3, r as f32 / 60.0 - 0.6);
        x * x + 0.7 * y * y + 0.3 * x
    }));
    let n0 = height_to_normal(
        &h0,
        &BakeOptions {
            strength: 40.0,
            wrap: Wrap::Clamp,
            ..Default::default()
        },
    );
    let back = normal_to_height(
        &n0,
        &IntegrateOptions {
            wrap: Wrap::Clamp,
            ..Default::default()
        },
    );
    let err = |h: &HeightField| {
        h0.data
            .iter()
            .zip(&h.data)
            .map(|(a, b)| (a - b).abs())
            .sum::<f32>()
            / h0.data.len() as f32
    };
    assert!(
        err(&back.height) < 0.01,
        "mean height error {}",
        err(&back.height)
    );
    let wrong = normal_to_height(
        &n0,
        &IntegrateOptions {
            convention: NormalConvention::DirectX,
            wrap: Wrap::Clamp,
        },
    );
    assert!(
        err(&wrong.height) > 0.1,
        "the wrong convention should not integrate back: {}",
        err(&wrong.height)
    );
}

#[test]
fn sixteen_bit_files_hold_normals_finer_than_eight() {
    let dir = tempfile::tempdir().unwrap();
    let n = height_to_normal(
        &smooth_periodic(64, 64),
        &BakeOptions {
            strength: 10.0,
            ..Default::default()
        },
    );
    let mut errs = Vec::new();
    for bits in [BitDepth::Eight, BitDepth::Sixteen] {
        let p = dir.path().join(format!("n{bits:?}.png"));
        std::fs::write(&p, encode_normals(&n, bits, "n").unwrap()).unwrap();
        let m = load_normals(&p).unwrap();
        let e =
            n.x.iter()
                .zip(&m.x)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f32::max);
        errs.push(e);
    }
    assert!(
        errs[0] <= 1.0 / 255.0 + 1e-6 && errs[0] > 1e-3,
        "8-bit error {}",
        errs[0]
    );
    assert!(errs[1] <= 1.0 / 65535.0 + 1e-6, "16-bit error {}", errs[1]);
}

#[test]
fn bake_file_writes_atomically_reports_stages_and_refuses_its_input() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("h.png");
    smooth_periodic(32, 16)
        .to_texture("h", BitDepth::Sixteen)
        .save_png(&input, relief_core::texture::PngLayout::Grey)
        .unwrap();
    let output = dir.path().join("n.png");
    let mut stages = Vec::new();
    let opts = BakeFileOptions::default();
    let report = bake_file(&input, &output, &opts, |s| stages.push(s)).unwrap();
    assert_eq!(stages, BakeStage::ALL);
    assert_eq!((report.width, report.height), (32, 16));
    assert_eq!(load_normals(&output).unwrap().width, 32);

    let e = bake_file(&input, &dir.path().join(".").join("h.png"), &opts, |_| {}).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "refusing to overwrite the input {} with the output",
            dir.path().join(".").join("h.png").display()
        )
    );

    let back = dir.path().join("back.png");
    let r = bake_file(
        &output,
        &back,
        &BakeFileOptions {
            to_height: true,
            ..opts
        },
        |_| {},
    )
    .unwrap();
    assert!(r.strength.unwrap() > 0.0);
    // Only the three files: no temporary left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 3);
}
