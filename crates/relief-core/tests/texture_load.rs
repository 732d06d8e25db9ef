//! Loading textures from files: formats, bit depths, colour spaces by role, and bad input.

use std::path::{Path, PathBuf};

use image::{DynamicImage, ImageBuffer, ImageFormat, Luma, LumaA, Rgb, Rgba};
use relief_core::bake::HeightField;
use relief_core::material::{Channel, HeightKind};
use relief_core::texture::{MAX_DIMENSION, VOrigin};
use relief_core::{ColorSpace, Texels, Texture, TextureError, TextureRole};

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary folder")
}

fn save(dir: &Path, name: &str, img: DynamicImage) -> PathBuf {
    let p = dir.join(name);
    img.save(&p)
        .unwrap_or_else(|e| panic!("writing {}: {e}", p.display()));
    p
}

/// Asserts a load error is one line naming the file, and returns its text.
fn one_line_error(path: &Path, role: TextureRole) -> String {
    let e = Texture::load_for(path, role).expect_err("loading must fail");
    // The message and its causes, as the binary prints them: each cause exactly once.
    let mut text = e.to_string();
    let mut cause = std::error::Error::source(&e);
    while let Some(c) = cause {
        let line = c.to_string();
        assert!(!text.contains(&line), "cause repeated: {text} / {line}");
        text = format!("{text}: {line}");
        cause = c.source();
    }
    assert!(!text.contains('\n'), "not one line: {text:?}");
    assert!(
        text.contains(&path.display().to_string()),
        "does not name the file: {text}"
    );
    text
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn chunk(png: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    png.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let body = [&kind[..], data].concat();
    png.extend_from_slice(&body);
    png.extend_from_slice(&crc32(&body).to_be_bytes());
}

/// A well-formed PNG claiming `w × h` RGBA8 whose image data is a few bytes of deflate: the
/// shape of a decompression bomb (a real one would inflate to the claimed size).
fn png_claiming(w: u32, h: u32) -> Vec<u8> {
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let ihdr = [&w.to_be_bytes()[..], &h.to_be_bytes(), &[8, 6, 0, 0, 0]].concat();
    chunk(&mut png, b"IHDR", &ihdr);
    // zlib header, one empty stored block, Adler-32 of nothing.
    chunk(
        &mut png,
        b"IDAT",
        &[0x78, 0x01, 0x01, 0x00, 0x00, 0xff, 0xff, 0, 0, 0, 1],
    );
    chunk(&mut png, b"IEND", &[]);
    png
}

#[test]
fn crc_matches_the_png_reference_value() {
    // The CRC of a bare "IEND" chunk type, as every PNG ends with it.
    assert_eq!(crc32(b"IEND"), 0xAE42_6082);
}

#[test]
fn sixteen_bit_grey_and_rgba_keep_every_value() {
    let dir = tmp();
    let values = [0u16, 1, 255, 256, 12345, 40000, 65534, 65535];
    let grey = ImageBuffer::<Luma<u16>, _>::from_raw(4, 2, values.to_vec()).unwrap();
    let p = save(dir.path(), "grey16.png", DynamicImage::ImageLuma16(grey));
    let t = Texture::load_for(&p, TextureRole::Height).unwrap();
    let Texels::Rgba16(v) = &t.texels else {
        panic!("16-bit grey loaded as {}-bit", t.texels.bits())
    };
    for (i, &want) in values.iter().enumerate() {
        assert_eq!(
            &v[i * 4..i * 4 + 4],
            &[want, want, want, 65535],
            "texel {i}"
        );
    }
    assert_eq!(t.texel_raw(1, 0).x, 1.0 / 65535.0);

    let rgba: Vec<u16> = (0..16u16).map(|i| i.wrapping_mul(4099)).collect();
    let img = ImageBuffer::<Rgba<u16>, _>::from_raw(2, 2, rgba.clone()).unwrap();
    let p = save(dir.path(), "rgba16.png", DynamicImage::ImageRgba16(img));
    let t = Texture::load_for(&p, TextureRole::Data).unwrap();
    assert_eq!(t.texels, Texels::Rgba16(rgba));
}

#[test]
fn grey_alpha_rgb_tga_and_exr_load() {
    let dir = tmp();
    let la = ImageBuffer::<LumaA<u8>, _>::from_raw(2, 1, vec![10, 20, 30, 40]).unwrap();
    let p = save(dir.path(), "la.png", DynamicImage::ImageLumaA8(la));
    let t = Texture::load_for(&p, TextureRole::Data).unwrap();
    assert_eq!(t.rgba8().unwrap(), &[10, 10, 10, 20, 30, 30, 30, 40]);

    let rgb = ImageBuffer::<Rgb<u8>, _>::from_raw(2, 1, vec![1, 2, 3, 4, 5, 6]).unwrap();
    let p = save(dir.path(), "rgb.tga", DynamicImage::ImageRgb8(rgb));
    let t = Texture::load_for(&p, TextureRole::Data).unwrap();
    assert_eq!(t.rgba8().unwrap(), &[1, 2, 3, 255, 4, 5, 6, 255]);

    let hdr = ImageBuffer::<Rgba<f32>, _>::from_raw(1, 1, vec![2.5, 0.25, 0.0, 1.0]).unwrap();
    let p = dir.path().join("light.exr");
    DynamicImage::ImageRgba32F(hdr)
        .save_with_format(&p, ImageFormat::OpenExr)
        .unwrap();
    let t = Texture::load_for(&p, TextureRole::Albedo).unwrap();
    assert_eq!(t.texels, Texels::RgbaF32(vec![2.5, 0.25, 0.0, 1.0]));
    // Floating-point files hold linear values: no sRGB decode even as albedo.
    assert_eq!(t.color_space, ColorSpace::Linear);
    assert_eq!(t.texel_value(0, 0).x, 2.5);
}

#[test]
fn the_role_decides_the_colour_space() {
    let dir = tmp();
    let img = ImageBuffer::<Rgb<u8>, _>::from_raw(1, 1, vec![188, 128, 255]).unwrap();
    let p = save(dir.path(), "c.png", DynamicImage::ImageRgb8(img));
    let albedo = Texture::load_for(&p, TextureRole::Albedo).unwrap();
    assert_eq!(albedo.color_space, ColorSpace::Srgb);
    assert!((albedo.texel_value(0, 0).x - 0.5).abs() < 0.003);
    for role in [TextureRole::Normal, TextureRole::Height, TextureRole::Data] {
        let t = Texture::load_for(&p, role).unwrap();
        assert_eq!(t.color_space, ColorSpace::Linear, "{role:?}");
        assert_eq!(t.texel_value(0, 0).x, 188.0 / 255.0);
        assert_eq!(t.v_origin, VOrigin::Bottom);
    }
}

#[test]
fn grey_and_rgb_height_maps_give_the_same_field() {
    let dir = tmp();
    let vals: Vec<u8> = (0..64).map(|i| (i * 4) as u8).collect();
    let grey = ImageBuffer::<Luma<u8>, _>::from_raw(8, 8, vals.clone()).unwrap();
    let rgb_vals: Vec<u8> = vals.iter().flat_map(|&v| [v, 255 - v, 7]).collect();
    let rgb = ImageBuffer::<Rgb<u8>, _>::from_raw(8, 8, rgb_vals).unwrap();
    let pg = save(dir.path(), "g.png", DynamicImage::ImageLuma8(grey));
    let pr = save(dir.path(), "rgb.png", DynamicImage::ImageRgb8(rgb));
    let load = |p: &Path| {
        HeightField::from_texture(
            &Texture::load_for(p, TextureRole::Height).unwrap(),
            HeightKind::Height,
            Channel::R,
        )
    };
    let (g, r) = (load(&pg), load(&pr));
    assert_eq!(g, r);
    assert_eq!(g.get(5, 0), 20.0 / 255.0);
    let depth = HeightField::from_texture(
        &Texture::load_for(&pg, TextureRole::Height).unwrap(),
        HeightKind::Depth,
        Channel::R,
    );
    assert_eq!(depth.get(5, 0), 1.0 - 20.0 / 255.0);
}

#[test]
fn missing_file_is_a_read_error() {
    let dir = tmp();
    let text = one_line_error(&dir.path().join("nothing.png"), TextureRole::Albedo);
    assert!(text.starts_with("cannot read texture"), "{text}");
}

#[test]
fn a_text_file_is_not_an_image() {
    let dir = tmp();
    let p = dir.path().join("notes.txt");
    std::fs::write(&p, "not an image at all").unwrap();
    let text = one_line_error(&p, TextureRole::Albedo);
    assert!(
        text.ends_with("not a PNG, JPEG, TGA, HDR or EXR image"),
        "{text}"
    );
    let p = dir.path().join("liar.png");
    std::fs::write(&p, "not an image at all").unwrap();
    assert!(one_line_error(&p, TextureRole::Albedo).starts_with("cannot decode texture"));
}

#[test]
fn a_truncated_png_is_a_decode_error() {
    let dir = tmp();
    let img =
        ImageBuffer::<Rgb<u8>, _>::from_fn(64, 64, |x, y| Rgb([(x * 4) as u8, (y * 4) as u8, 7]));
    let p = save(dir.path(), "whole.png", DynamicImage::ImageRgb8(img));
    let bytes = std::fs::read(&p).unwrap();
    let cut = dir.path().join("cut.png");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let text = one_line_error(&cut, TextureRole::Albedo);
    assert!(text.starts_with("cannot decode texture"), "{text}");
}

#[test]
fn a_zero_size_png_is_refused() {
    let dir = tmp();
    let p = dir.path().join("zero.png");
    std::fs::write(&p, png_claiming(0, 16)).unwrap();
    let text = one_line_error(&p, TextureRole::Height);
    assert!(text.starts_with("cannot decode texture"), "{text}");
    assert!(text.ends_with("Invalid image dimensions"), "{text}");
}

#[test]
fn absurd_dimensions_are_refused_before_decoding() {
    let dir = tmp();
    let p = dir.path().join("bomb.png");
    std::fs::write(&p, png_claiming(100_000, 100_000)).unwrap();
    let e = Texture::load_for(&p, TextureRole::Albedo).unwrap_err();
    assert!(
        matches!(
            e,
            TextureError::TooLarge {
                width: 100_000,
                height: 100_000,
                max: MAX_DIMENSION,
                ..
            }
        ),
        "{e}"
    );
    let text = one_line_error(&p, TextureRole::Albedo);
    assert!(
        text.contains("100000×100000 exceeds the limit of 16384×16384"),
        "{text}"
    );
}
