//! Bounded-memory paths give what the whole-image paths give: `bake_file` (banded bake,
//! streamed PNG, texels read in place) against loading, baking and encoding whole images, and
//! `procedural::write_pngs` against `generate` + `save`; and the budget's accounting of an
//! image from its header against what decoding it allocates.

use std::path::Path;

use image::{DynamicImage, ImageBuffer, Luma, LumaA, Rgb, Rgba};
use relief_core::bake::io::{
    BakeFileOptions, bake_file, encode_height, encode_normals, load_height, load_normals,
};
use relief_core::bake::{
    BakeOptions, BitDepth, IntegrateOptions, Kernel, Wrap, height_to_normal, normal_to_height,
};
use relief_core::material::NormalConvention;
use relief_core::procedural::{ProceduralKind, generate, write_pngs};
use relief_core::texture::{Texels, Texture, decode_file_admitted};

fn pixels(bytes: &[u8]) -> DynamicImage {
    image::load_from_memory(bytes).expect("a PNG")
}

fn file_pixels(path: &Path) -> DynamicImage {
    pixels(&std::fs::read(path).expect("written"))
}

/// Height and normal maps of every layout `bake` reads, 70 rows (more than one band).
fn inputs(dir: &Path) -> Vec<std::path::PathBuf> {
    let (w, h) = (45u32, 70u32);
    let f = |x: u32, y: u32, k: u32| ((x * 7919 + y * 104_729 + k * 31) % 251) as u8;
    let g = |x: u32, y: u32, k: u32| ((x * 7919 + y * 104_729 + k * 31) % 65_521) as u16;
    let images: Vec<(&str, DynamicImage)> = vec![
        (
            "l8.png",
            ImageBuffer::from_fn(w, h, |x, y| Luma([f(x, y, 0)])).into(),
        ),
        (
            "la8.png",
            ImageBuffer::from_fn(w, h, |x, y| LumaA([f(x, y, 0), f(x, y, 1)])).into(),
        ),
        (
            "l16.png",
            ImageBuffer::from_fn(w, h, |x, y| Luma([g(x, y, 0)])).into(),
        ),
        (
            "rgb8.png",
            ImageBuffer::from_fn(w, h, |x, y| Rgb([f(x, y, 0), f(x, y, 1), f(x, y, 2)])).into(),
        ),
        (
            "rgba16.png",
            ImageBuffer::from_fn(w, h, |x, y| {
                Rgba([g(x, y, 0), g(x, y, 1), g(x, y, 2), g(x, y, 3)])
            })
            .into(),
        ),
    ];
    images
        .into_iter()
        .map(|(name, img)| {
            let p = dir.join(name);
            img.save(&p).expect("write input");
            p
        })
        .collect()
}

#[test]
fn banded_bake_files_equal_whole_image_bakes() {
    let dir = tempfile::tempdir().unwrap();
    for input in inputs(dir.path()) {
        for (kernel, wrap, convention, invert, bits) in [
            (
                Kernel::Central,
                Wrap::Repeat,
                NormalConvention::OpenGl,
                false,
                BitDepth::Eight,
            ),
            (
                Kernel::Sobel,
                Wrap::Clamp,
                NormalConvention::DirectX,
                true,
                BitDepth::Sixteen,
            ),
            (
                Kernel::Scharr,
                Wrap::Repeat,
                NormalConvention::OpenGl,
                false,
                BitDepth::Sixteen,
            ),
        ] {
            let bake = BakeOptions {
                strength: 3.0,
                kernel,
                wrap,
                convention,
                invert,
            };
            let out = dir.path().join("out.png");
            let opts = BakeFileOptions {
                bake,
                bits,
                to_height: false,
            };
            bake_file(&input, &out, &opts, |_| {}).unwrap();
            let whole = height_to_normal(&load_height(&input).unwrap(), &bake);
            let want = encode_normals(&whole, bits, "want").unwrap();
            assert_eq!(
                file_pixels(&out),
                pixels(&want),
                "{} {kernel} {wrap}",
                input.display()
            );

            let to_height = BakeFileOptions {
                to_height: true,
                ..opts
            };
            let report = bake_file(&input, &out, &to_height, |_| {}).unwrap();
            let integrated = normal_to_height(
                &load_normals(&input).unwrap(),
                &IntegrateOptions { convention, wrap },
            );
            let mut height = integrated.height;
            if invert {
                height.data.iter_mut().for_each(|v| *v = 1.0 - *v);
            }
            let want = encode_height(&height, bits, "want").unwrap();
            assert_eq!(file_pixels(&out), pixels(&want), "{}", input.display());
            assert_eq!(report.strength, Some(integrated.strength));
        }
    }
}

#[test]
fn streamed_materials_equal_generated_ones() {
    let dir = tempfile::tempdir().unwrap();
    for (kind, size) in [
        (ProceduralKind::Bricks, 130),
        (ProceduralKind::Cobblestones, 64),
        (ProceduralKind::Rivets, 1),
        (ProceduralKind::Tiles, 3),
    ] {
        let (paths, strength) = write_pngs(kind, size, 7, dir.path(), "streamed").unwrap();
        let material = generate(kind, size, 7);
        let saved = material.save(dir.path(), "whole").unwrap();
        assert_eq!(strength, material.strength);
        for (streamed, whole) in paths.iter().zip(&saved) {
            assert_eq!(
                file_pixels(streamed),
                file_pixels(whole),
                "{kind} at {size}: {}",
                streamed.display()
            );
        }
    }
}

/// What the budget is charged for an image, from its header, is what decoding allocates: the
/// decoded image's bytes, and for a texture the bytes of its RGBA texels.
#[test]
fn header_accounting_matches_decoded_sizes() {
    let dir = tempfile::tempdir().unwrap();
    for input in inputs(dir.path()) {
        let (img, _, header) = decode_file_admitted(&input, |h| Ok(h.clone())).unwrap();
        assert_eq!(header.decoded_bytes(), img.as_bytes().len() as u64);
        assert_eq!(header.file_bytes, std::fs::metadata(&input).unwrap().len());
        let texture =
            Texture::from_image(img, "t", relief_core::texture::ColorSpace::Linear).unwrap();
        let held = match &texture.texels {
            Texels::Rgba8(v) => v.len(),
            Texels::Rgba16(v) => v.len() * 2,
            Texels::RgbaF32(v) => v.len() * 4,
        };
        assert_eq!(header.rgba_bytes(), held as u64, "{}", input.display());
    }
}
