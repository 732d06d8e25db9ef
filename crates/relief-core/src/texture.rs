//! Texture data as the CPU holds it, tagged with how its values are to be read.
//!
//! The colour space belongs to the data's role, not its file: albedo is sRGB-encoded colour,
//! while normal, height and depth maps are linear data and must never pass through an sRGB
//! decode (that would bend every normal and lift every height).

use std::path::Path;

use glam::{Vec2, Vec4};
use thiserror::Error;

use crate::shading::srgb_to_linear;

#[derive(Debug, Error)]
pub enum TextureError {
    #[error("cannot read texture {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot decode texture {path}: {source}")]
    Decode {
        path: String,
        source: image::ImageError,
    },
    #[error("texture {name} is empty ({width}×{height})")]
    Empty {
        name: String,
        width: u32,
        height: u32,
    },
    #[error("texture {name}: {found} bytes for {width}×{height} RGBA8, expected {expected}")]
    Size {
        name: String,
        width: u32,
        height: u32,
        found: usize,
        expected: usize,
    },
}

/// How stored values map to shading values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// sRGB-encoded colour, decoded to linear when sampled (albedo).
    Srgb,
    /// Data used as stored (normals, heights, depths; also LearnOpenGL's albedo, which the
    /// tutorial loads without decoding).
    Linear,
}

/// Which image row lands at `v = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VOrigin {
    /// relief's convention and OpenGL's: `v = 0` is the bottom row of the image.
    Bottom,
    /// The file's first (top) row at `v = 0`, as LearnOpenGL's loader (no vertical flip) does.
    Top,
}

/// An RGBA8 image, rows stored top row first as in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
    pub color_space: ColorSpace,
    pub v_origin: VOrigin,
}

impl Texture {
    pub fn from_rgba8(
        name: impl Into<String>,
        width: u32,
        height: u32,
        rgba8: Vec<u8>,
        color_space: ColorSpace,
    ) -> Result<Self, TextureError> {
        let name = name.into();
        if width == 0 || height == 0 {
            return Err(TextureError::Empty {
                name,
                width,
                height,
            });
        }
        let expected = width as usize * height as usize * 4;
        if rgba8.len() != expected {
            return Err(TextureError::Size {
                name,
                width,
                height,
                found: rgba8.len(),
                expected,
            });
        }
        Ok(Self {
            name,
            width,
            height,
            rgba8,
            color_space,
            v_origin: VOrigin::Bottom,
        })
    }

    /// A 1×1 texture of one colour, given as stored bytes.
    pub fn solid(name: impl Into<String>, rgba: [u8; 4], color_space: ColorSpace) -> Self {
        Self {
            name: name.into(),
            width: 1,
            height: 1,
            rgba8: rgba.to_vec(),
            color_space,
            v_origin: VOrigin::Bottom,
        }
    }

    /// Decodes an image file (PNG, JPEG, TGA, ...) into RGBA8.
    pub fn load(path: &Path, color_space: ColorSpace) -> Result<Self, TextureError> {
        let shown = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| TextureError::Io {
            path: shown.clone(),
            source,
        })?;
        let img = image::load_from_memory(&bytes)
            .map_err(|source| TextureError::Decode {
                path: shown.clone(),
                source,
            })?
            .into_rgba8();
        let (w, h) = img.dimensions();
        Self::from_rgba8(shown, w, h, img.into_raw(), color_space)
    }

    pub fn with_v_origin(mut self, v_origin: VOrigin) -> Self {
        self.v_origin = v_origin;
        self
    }

    /// The stored bytes of texel `(x, y)`, `y` counted from the top row of the image.
    pub fn texel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = (y as usize * self.width as usize + x as usize) * 4;
        [
            self.rgba8[i],
            self.rgba8[i + 1],
            self.rgba8[i + 2],
            self.rgba8[i + 3],
        ]
    }

    /// The value a shader would read for texel `(x, y)`: linear, in [0, 1].
    pub fn texel_value(&self, x: u32, y: u32) -> Vec4 {
        let [r, g, b, a] = self.texel(x, y).map(|c| c as f32 / 255.0);
        match self.color_space {
            ColorSpace::Srgb => {
                Vec4::new(srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b), a)
            }
            ColorSpace::Linear => Vec4::new(r, g, b, a),
        }
    }

    /// Bilinear sample with repeat wrapping at `uv`, the CPU twin of a linear, repeating
    /// sampler on the base mip level (texel centres at half-integers).
    pub fn sample_bilinear(&self, uv: Vec2) -> Vec4 {
        let v = match self.v_origin {
            VOrigin::Bottom => 1.0 - uv.y,
            VOrigin::Top => uv.y,
        };
        let (w, h) = (self.width as f32, self.height as f32);
        let (x, y) = (uv.x * w - 0.5, v * h - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let wrap = |i: f32, n: u32| (i as i64).rem_euclid(n as i64) as u32;
        let at = |dx: f32, dy: f32| {
            self.texel_value(wrap(x0 + dx, self.width), wrap(y0 + dy, self.height))
        };
        let top = at(0.0, 0.0).lerp(at(1.0, 0.0), fx);
        let bottom = at(0.0, 1.0).lerp(at(1.0, 1.0), fx);
        top.lerp(bottom, fy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_wrong_sizes_and_empty_images() {
        let e = Texture::from_rgba8("t", 2, 2, vec![0; 15], ColorSpace::Linear).unwrap_err();
        assert_eq!(
            e.to_string(),
            "texture t: 15 bytes for 2×2 RGBA8, expected 16"
        );
        let e = Texture::from_rgba8("t", 0, 2, vec![], ColorSpace::Linear).unwrap_err();
        assert_eq!(e.to_string(), "texture t is empty (0×2)");
    }

    #[test]
    fn missing_and_corrupt_files_are_errors_naming_the_file() {
        let e = Texture::load(Path::new("/nonexistent/x.png"), ColorSpace::Srgb).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("cannot read texture /nonexistent/x.png"),
            "{e}"
        );
        let dir = std::env::temp_dir().join(format!("relief-tex-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.png");
        std::fs::write(&bad, b"\x89PNG\r\n\x1a\nnot really").unwrap();
        let e = Texture::load(&bad, ColorSpace::Srgb).unwrap_err();
        assert!(e.to_string().starts_with("cannot decode texture"), "{e}");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn srgb_decodes_and_linear_does_not() {
        let s = Texture::solid("s", [188, 188, 188, 255], ColorSpace::Srgb);
        let l = Texture::solid("l", [188, 188, 188, 255], ColorSpace::Linear);
        assert!((s.texel_value(0, 0).x - 0.5).abs() < 0.003);
        assert!((l.texel_value(0, 0).x - 188.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn v_origin_decides_which_row_is_at_the_bottom() {
        // Row 0 (top of the file) black, row 1 white.
        let t = Texture::from_rgba8(
            "rows",
            1,
            2,
            vec![0, 0, 0, 255, 255, 255, 255, 255],
            ColorSpace::Linear,
        )
        .unwrap();
        let bottom = Vec2::new(0.5, 0.25);
        assert_eq!(t.sample_bilinear(bottom).x, 1.0);
        assert_eq!(
            t.clone()
                .with_v_origin(VOrigin::Top)
                .sample_bilinear(bottom)
                .x,
            0.0
        );
    }
}
