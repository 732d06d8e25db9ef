//! Writing results: PNGs written atomically, and labelled side-by-side figures.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use image::{ImageEncoder, Rgba, RgbaImage};

/// Refuses an output that would overwrite one of the inputs.
pub fn check_not_input(output: &Path, inputs: &[PathBuf]) -> Result<()> {
    let out = canonical_or_absolute(output);
    for input in inputs {
        if canonical_or_absolute(input) == out {
            bail!(
                "output {} is also an input; refusing to overwrite it",
                output.display()
            );
        }
    }
    Ok(())
}

fn canonical_or_absolute(p: &Path) -> PathBuf {
    p.canonicalize()
        .unwrap_or_else(|_| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()))
}

/// Encodes `image` as PNG and writes it to `path` through a temporary file in the same folder
/// and a rename, so a failure or an interruption never leaves a half-written PNG behind.
pub fn write_png(image: &RgbaImage, path: &Path) -> Result<()> {
    write_atomically(path, &encode_png(image)?)
}

/// PNG bytes of `image`.
pub fn encode_png(image: &RgbaImage) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(
            image.as_raw(),
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgba8,
        )
        .context("cannot encode PNG")?;
    Ok(bytes)
}

/// Writes `bytes` to `path` with relief-core's one atomic writer (temporary sibling file and
/// a rename; removed by the signal handler if interrupted).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    relief_core::files::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

const LABEL_SCALE: u32 = 2;
const LABEL_HEIGHT: u32 = 8 * LABEL_SCALE + 12;

/// Draws `text` with the 8×8 public-domain bitmap font at `(x, y)`, scaled.
pub fn draw_text(img: &mut RgbaImage, x: u32, y: u32, text: &str, color: Rgba<u8>, scale: u32) {
    use font8x8::UnicodeFonts;
    let mut cx = x;
    for ch in text.chars() {
        let glyph = font8x8::BASIC_FONTS
            .get(ch)
            .or_else(|| font8x8::LATIN_FONTS.get(ch))
            .unwrap_or([0; 8]);
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let (px, py) = (cx + col * scale + dx, y + row as u32 * scale + dy);
                        if px < img.width() && py < img.height() {
                            img.put_pixel(px, py, color);
                        }
                    }
                }
            }
        }
        cx += 8 * scale;
    }
}

/// Lays `panels` out left to right, each under a header with its label.
pub fn labelled_row(panels: &[(String, RgbaImage)]) -> RgbaImage {
    let gap = 4;
    let height = panels.iter().map(|(_, p)| p.height()).max().unwrap_or(0) + LABEL_HEIGHT;
    let width = panels.iter().map(|(_, p)| p.width()).sum::<u32>()
        + gap * panels.len().saturating_sub(1) as u32;
    let mut out = RgbaImage::from_pixel(width.max(1), height, Rgba([24, 24, 28, 255]));
    let mut x = 0;
    for (label, panel) in panels {
        image::imageops::replace(&mut out, panel, x as i64, LABEL_HEIGHT as i64);
        let text_width = label.chars().count() as u32 * 8 * LABEL_SCALE;
        let tx = x + panel.width().saturating_sub(text_width) / 2;
        draw_text(
            &mut out,
            tx,
            6,
            label,
            Rgba([235, 235, 235, 255]),
            LABEL_SCALE,
        );
        x += panel.width() + gap;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_nothing_on_failure_and_replaces_on_success() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.png");
        write_atomically(&target, b"first").unwrap();
        write_atomically(&target, b"second").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"second");
        let missing = dir.path().join("no/such/dir/out.png");
        let e = format!("{:#}", write_atomically(&missing, b"x").unwrap_err());
        assert!(
            e.starts_with("cannot write ") && e.contains("No such file"),
            "{e}"
        );
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(
            names,
            vec![std::ffi::OsString::from("out.png")],
            "no temporary file may remain"
        );
    }

    #[test]
    fn output_equal_to_input_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.png");
        std::fs::write(&input, b"x").unwrap();
        let via_dots = dir.path().join(".").join("in.png");
        let e = check_not_input(&via_dots, std::slice::from_ref(&input))
            .unwrap_err()
            .to_string();
        assert!(e.contains("is also an input"), "{e}");
        assert!(check_not_input(&dir.path().join("other.png"), &[input]).is_ok());
    }

    #[test]
    fn labels_are_drawn_in_the_header() {
        let panel = RgbaImage::from_pixel(64, 32, Rgba([0, 0, 255, 255]));
        let row = labelled_row(&[("A".into(), panel.clone()), ("B".into(), panel)]);
        assert_eq!((row.width(), row.height()), (64 * 2 + 4, 32 + LABEL_HEIGHT));
        let header_lit = (0..row.width())
            .flat_map(|x| (0..LABEL_HEIGHT).map(move |y| (x, y)))
            .filter(|&(x, y)| row.get_pixel(x, y)[0] > 200)
            .count();
        assert!(header_lit > 20, "label text must be drawn");
        assert_eq!(row.get_pixel(10, LABEL_HEIGHT + 5), &Rgba([0, 0, 255, 255]));
    }
}
