//! `bake --to-height` reads a PNG a row at a time: its result must be the one the in-memory
//! integration gives, whatever the PNG's layout, and a file cut short must fail cleanly.

use std::f32::consts::TAU;
use std::path::Path;

use relief_core::bake::io::{BakeFileOptions, bake_file, load_height, load_normals};
use relief_core::bake::{
    BakeOptions, BitDepth, HeightField, IntegrateOptions, NormalField, Wrap, height_to_normal,
    normal_to_height,
};
use relief_core::material::NormalConvention;

fn bumps(w: u32, h: u32) -> HeightField {
    HeightField::from_fn(w, h, |c, r| {
        let (u, v) = (c as f32 / w as f32, r as f32 / h as f32);
        0.5 + 0.3 * (TAU * u).sin() * (TAU * 2.0 * v).cos() + 0.2 * (TAU * (3.0 * u + v)).sin()
    })
}

/// Writes `rows` (`channels` samples per texel, 8 or 16 bits) as a PNG with the png crate
/// directly, so the test controls the layout.
fn write_png(path: &Path, (w, h): (u32, u32), color: png::ColorType, sixteen: bool, data: &[u8]) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut enc = png::Encoder::new(file, w, h);
    enc.set_color(color);
    enc.set_depth(if sixteen {
        png::BitDepth::Sixteen
    } else {
        png::BitDepth::Eight
    });
    enc.write_header().unwrap().write_image_data(data).unwrap();
}

fn rgb8(n: &NormalField) -> Vec<u8> {
    n.encode_rgb8()
}

fn rgb16_be(n: &NormalField) -> Vec<u8> {
    n.encode_rgb16()
        .iter()
        .flat_map(|v| v.to_be_bytes())
        .collect()
}

/// What the in-memory integration of the file's own normals gives, quantised as written.
fn expected(input: &Path, opts: &IntegrateOptions) -> HeightField {
    let normals = load_normals(input).unwrap();
    normal_to_height(&normals, opts).height
}

fn to_height(input: &Path, output: &Path, opts: &IntegrateOptions, bits: BitDepth) {
    let bake = BakeFileOptions {
        bake: BakeOptions {
            convention: opts.convention,
            wrap: opts.wrap,
            ..Default::default()
        },
        bits,
        to_height: true,
    };
    bake_file(input, output, &bake, |_| {}).unwrap();
}

fn max_diff(a: &HeightField, b: &HeightField) -> f32 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    a.data
        .iter()
        .zip(&b.data)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

#[test]
fn streamed_png_integrates_exactly_as_the_decoded_map() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (48, 40);
    let normals = height_to_normal(
        &bumps(w, h),
        &BakeOptions {
            strength: 20.0,
            ..Default::default()
        },
    );
    let rgb = dir.path().join("n8.png");
    write_png(&rgb, (w, h), png::ColorType::Rgb, false, &rgb8(&normals));
    let rgb16 = dir.path().join("n16.png");
    write_png(
        &rgb16,
        (w, h),
        png::ColorType::Rgb,
        true,
        &rgb16_be(&normals),
    );
    let rgba = dir.path().join("n8a.png");
    let with_alpha: Vec<u8> = rgb8(&normals)
        .chunks(3)
        .flat_map(|t| [t[0], t[1], t[2], 255])
        .collect();
    write_png(&rgba, (w, h), png::ColorType::Rgba, false, &with_alpha);
    // The same 8-bit texels in a format that is decoded whole: both routes must agree.
    let tga = dir.path().join("n8.tga");
    image::RgbImage::from_raw(w, h, rgb8(&normals))
        .unwrap()
        .save(&tga)
        .unwrap();

    // Every file read is protected for the rest of the process: each output gets a new name.
    let mut n = 0;
    let mut fresh = |stem: &str| {
        n += 1;
        dir.path().join(format!("{stem}{n}.png"))
    };
    for wrap in Wrap::ALL {
        for convention in [NormalConvention::OpenGl, NormalConvention::DirectX] {
            let opts = IntegrateOptions { convention, wrap };
            for (input, bits) in [
                (&rgb, BitDepth::Eight),
                (&rgb16, BitDepth::Sixteen),
                (&rgba, BitDepth::Eight),
                (&tga, BitDepth::Eight),
            ] {
                let out = fresh("h");
                to_height(input, &out, &opts, bits);
                let got = load_height(&out).unwrap();
                let want = expected(input, &opts);
                // Both integrate the same slopes with the same transforms: the difference is
                // the output's quantisation alone (half a step).
                let step = match bits {
                    BitDepth::Eight => 1.0 / 255.0,
                    BitDepth::Sixteen => 1.0 / 65535.0,
                };
                let d = max_diff(&got, &want);
                assert!(
                    d <= 0.5 * step + 1e-6,
                    "{} {wrap:?} {convention:?}: {d} from the in-memory result",
                    input.display()
                );
            }
            // 8-bit PNG (streamed) and TGA (decoded whole) of the same texels: same bytes.
            let (a, b) = (fresh("a"), fresh("b"));
            to_height(&rgb, &a, &opts, BitDepth::Sixteen);
            to_height(&tga, &b, &opts, BitDepth::Sixteen);
            assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        }
    }
}

#[test]
fn grey_png_reads_as_equal_channels() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (16, 12);
    let grey: Vec<u8> = (0..w * h).map(|i| (100 + (i * 7) % 120) as u8).collect();
    let grey_png = dir.path().join("g.png");
    write_png(&grey_png, (w, h), png::ColorType::Grayscale, false, &grey);
    let rgb: Vec<u8> = grey.iter().flat_map(|&l| [l, l, l]).collect();
    let rgb_tga = dir.path().join("g.tga");
    image::RgbImage::from_raw(w, h, rgb)
        .unwrap()
        .save(&rgb_tga)
        .unwrap();
    let opts = IntegrateOptions::default();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
    to_height(&grey_png, &a, &opts, BitDepth::Sixteen);
    to_height(&rgb_tga, &b, &opts, BitDepth::Sixteen);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn png_cut_short_is_an_error_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (64, 64);
    let normals = height_to_normal(&bumps(w, h), &BakeOptions::default());
    let full = dir.path().join("full.png");
    write_png(&full, (w, h), png::ColorType::Rgb, false, &rgb8(&normals));
    let bytes = std::fs::read(&full).unwrap();
    let cut = dir.path().join("cut.png");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let out = dir.path().join("h.png");
    let bake = BakeFileOptions {
        to_height: true,
        ..Default::default()
    };
    let e = bake_file(&cut, &out, &bake, |_| {}).unwrap_err();
    let message = format!("{e:#}");
    assert!(
        message.starts_with(&format!("cannot decode texture {}", cut.display())),
        "{message}"
    );
    assert!(!out.exists());
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 2, "only the two inputs remain");
}
