//! Writes the fuzz targets' seed corpora: small valid inputs of every kind each target reads,
//! made here rather than downloaded, so a fresh checkout can start fuzzing at once.
//!
//! `cargo run -p relief-fuzz-seeds -- CORPUS_DIR` fills `CORPUS_DIR/TARGET/`.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::{DynamicImage, ImageBuffer, ImageFormat, Luma, LumaA, Rgb, Rgb32FImage, Rgba, Rgba32FImage};

/// A bump in the middle of a `size × size` map: its height and its OpenGL normal.
fn bump(size: u32) -> (Vec<f32>, Vec<[f32; 3]>) {
    let h = |x: f32, y: f32| {
        let (dx, dy) = (x / size as f32 - 0.5, y / size as f32 - 0.5);
        (-(dx * dx + dy * dy) * 12.0).exp()
    };
    let mut heights = Vec::new();
    let mut normals = Vec::new();
    for y in 0..size {
        for x in 0..size {
            let (xf, yf) = (x as f32, y as f32);
            heights.push(h(xf, yf));
            let gx = (h(xf + 1.0, yf) - h(xf - 1.0, yf)) * 0.5 * size as f32 * 0.2;
            let gy = (h(xf, yf - 1.0) - h(xf, yf + 1.0)) * 0.5 * size as f32 * 0.2;
            let len = (gx * gx + gy * gy + 1.0).sqrt();
            normals.push([-gx / len, -gy / len, 1.0 / len]);
        }
    }
    (heights, normals)
}

fn images() -> Vec<(String, DynamicImage)> {
    let mut out = Vec::new();
    for size in [1u32, 3, 8, 17] {
        let (heights, normals) = bump(size);
        let q8 = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        let q16 = |v: f32| (v.clamp(0.0, 1.0) * 65535.0).round() as u16;
        let enc = |n: [f32; 3]| n.map(|c| c * 0.5 + 0.5);
        let grey8 = ImageBuffer::from_fn(size, size, |x, y| {
            Luma([q8(heights[(y * size + x) as usize])])
        });
        let grey16 = ImageBuffer::from_fn(size, size, |x, y| {
            Luma([q16(heights[(y * size + x) as usize])])
        });
        let grey_alpha = ImageBuffer::from_fn(size, size, |x, y| {
            LumaA([q8(heights[(y * size + x) as usize]), 200])
        });
        let normal8 = ImageBuffer::from_fn(size, size, |x, y| {
            Rgb(enc(normals[(y * size + x) as usize]).map(q8))
        });
        let normal_rgba16 = ImageBuffer::from_fn(size, size, |x, y| {
            let [r, g, b] = enc(normals[(y * size + x) as usize]).map(q16);
            Rgba([r, g, b, 65535])
        });
        let colour = ImageBuffer::from_fn(size, size, |x, y| {
            Rgba([(x * 40) as u8, (y * 40) as u8, 128, 255])
        });
        let float_rgb: Rgb32FImage = ImageBuffer::from_fn(size, size, |x, y| {
            Rgb(enc(normals[(y * size + x) as usize]).map(|c| c * 3.0))
        });
        let float_rgba: Rgba32FImage = ImageBuffer::from_fn(size, size, |x, y| {
            let [r, g, b] = enc(normals[(y * size + x) as usize]);
            Rgba([r, g, b, 1.0])
        });
        out.push((format!("grey8-{size}"), DynamicImage::ImageLuma8(grey8)));
        out.push((format!("grey16-{size}"), DynamicImage::ImageLuma16(grey16)));
        out.push((format!("greyalpha-{size}"), DynamicImage::ImageLumaA8(grey_alpha)));
        out.push((format!("normal8-{size}"), DynamicImage::ImageRgb8(normal8)));
        out.push((format!("normal16-{size}"), DynamicImage::ImageRgba16(normal_rgba16)));
        out.push((format!("colour-{size}"), DynamicImage::ImageRgba8(colour)));
        out.push((format!("float-rgb-{size}"), DynamicImage::ImageRgb32F(float_rgb)));
        out.push((format!("float-rgba-{size}"), DynamicImage::ImageRgba32F(float_rgba)));
    }
    out
}

/// The file bytes of `img` in every format that can hold it, with the texture target's
/// selector for that format's extension.
fn encodings(img: &DynamicImage) -> Vec<(u8, &'static str, Vec<u8>)> {
    let formats = [
        (0u8, "png", ImageFormat::Png),
        (1, "jpg", ImageFormat::Jpeg),
        (2, "tga", ImageFormat::Tga),
        (3, "hdr", ImageFormat::Hdr),
        (4, "exr", ImageFormat::OpenExr),
    ];
    let mut out = Vec::new();
    for (selector, ext, format) in formats {
        let converted = match format {
            ImageFormat::Jpeg => DynamicImage::ImageRgb8(img.to_rgb8()),
            ImageFormat::Hdr => DynamicImage::ImageRgb32F(img.to_rgb32f()),
            ImageFormat::OpenExr => DynamicImage::ImageRgba32F(img.to_rgba32f()),
            ImageFormat::Tga if img.color().bytes_per_pixel() > 4 => {
                DynamicImage::ImageRgba8(img.to_rgba8())
            }
            ImageFormat::Png if img.color().has_color() && img.color().bytes_per_pixel() > 8 => {
                DynamicImage::ImageRgba16(img.to_rgba16())
            }
            _ => img.clone(),
        };
        let mut bytes = Vec::new();
        if converted.write_to(&mut Cursor::new(&mut bytes), format).is_ok() {
            out.push((selector, ext, bytes));
        }
    }
    out
}

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::write(dir.join(name), bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
}

fn main() {
    let root = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "corpus".into()));
    let texture = root.join("texture");
    let doctor = root.join("doctor");
    for d in [&texture, &doctor] {
        std::fs::create_dir_all(d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
    }
    let mut count = 0;
    for (name, img) in images() {
        for (selector, ext, bytes) in encodings(&img) {
            // The texture target's roles cycle every 7 selectors: seed two of them.
            for role in [0u8, 1] {
                let mut seed = vec![selector + role * 7];
                seed.extend_from_slice(&bytes);
                write(&texture, &format!("{name}-r{role}.{ext}"), &seed);
                count += 1;
            }
            if ext == "png" || ext == "tga" {
                // Doctor mode byte: kind in bits 0–1, file (bit 2 clear), TGA in bit 6.
                let tga = if ext == "tga" { 0x40 } else { 0 };
                for kind in [0u8, 1, 2] {
                    let mut seed = vec![kind | tga];
                    seed.extend_from_slice(&bytes);
                    write(&doctor, &format!("{name}-k{kind}.{ext}"), &seed);
                    count += 1;
                }
            }
        }
        // Raw-texel doctor seeds: bit 2 set, precision in bits 3–4, then a width byte.
        let raw = img.to_rgba8();
        let mut seed = vec![0x04 | 0x01, raw.width() as u8 - 1];
        seed.extend_from_slice(raw.as_raw());
        write(&doctor, &format!("{name}-raw8"), &seed);
        let f = img.to_rgba32f();
        let mut seed = vec![0x04 | (2 << 3), f.width() as u8 - 1];
        seed.extend(f.as_raw().iter().flat_map(|v| v.to_le_bytes()));
        write(&doctor, &format!("{name}-rawf32"), &seed);
        count += 2;
    }
    println!("wrote {count} seeds under {}", root.display());
}
