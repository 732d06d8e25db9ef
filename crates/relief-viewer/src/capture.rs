//! Screenshots of the 3D view and frame-time statistics.

use std::path::{Path, PathBuf};

use image::RgbaImage;

/// Side A left of column `split`, side B from it on: the wipe as it is seen.
pub fn compose_wipe(a: &RgbaImage, b: &RgbaImage, split: u32) -> RgbaImage {
    let mut out = a.clone();
    let split = split.min(a.width());
    for (x, y, p) in out.enumerate_pixels_mut() {
        if x >= split
            && let Some(q) = b.get_pixel_checked(x, y)
        {
            *p = *q;
        }
    }
    out
}

/// The column where the wipe's split line falls in a view `width` pixels wide.
pub fn split_column(fraction: f32, width: u32) -> u32 {
    (fraction.clamp(0.0, 1.0) * width as f32).round() as u32
}

/// Encodes `image` as PNG and puts it at `path` through a temporary sibling and a rename, so
/// a reader never sees a half-written file.
pub fn write_png_atomically(image: &RgbaImage, path: &Path) -> std::io::Result<()> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(std::io::Error::other)?;
    relief_core::files::write_atomic(path, &bytes)
}

/// `relief-view-N.png` in the working folder, with the first N not taken.
pub fn next_free_path() -> PathBuf {
    (1..)
        .map(|n| PathBuf::from(format!("relief-view-{n}.png")))
        .find(|p| !p.exists())
        .expect("some number is free")
}

/// Minimum, median and maximum of a set of timings in milliseconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub min: f64,
    pub median: f64,
    pub max: f64,
    pub count: usize,
}

impl Summary {
    pub fn of(samples: &[f64]) -> Option<Self> {
        if samples.is_empty() {
            return None;
        }
        let mut s = samples.to_vec();
        s.sort_by(f64::total_cmp);
        let n = s.len();
        let median = if n % 2 == 1 {
            s[n / 2]
        } else {
            (s[n / 2 - 1] + s[n / 2]) / 2.0
        };
        Some(Self {
            min: s[0],
            median,
            max: s[n - 1],
            count: n,
        })
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "min {:.2} / median {:.2} / max {:.2} ms ({} frames)",
            self.min, self.median, self.max, self.count
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    #[test]
    fn wipe_takes_a_left_of_the_split_and_b_from_it() {
        let a = RgbaImage::from_pixel(10, 2, Rgba([1, 1, 1, 255]));
        let b = RgbaImage::from_pixel(10, 2, Rgba([9, 9, 9, 255]));
        let c = compose_wipe(&a, &b, split_column(0.3, 10));
        assert_eq!(c.get_pixel(2, 1).0[0], 1);
        assert_eq!(c.get_pixel(3, 0).0[0], 9);
        assert_eq!(c.get_pixel(9, 1).0[0], 9);
        assert_eq!(compose_wipe(&a, &b, 99), a);
    }

    #[test]
    fn summary_orders_and_takes_the_middle() {
        let s = Summary::of(&[5.0, 1.0, 3.0, 100.0]).unwrap();
        assert_eq!((s.min, s.median, s.max, s.count), (1.0, 4.0, 100.0, 4));
        assert_eq!(Summary::of(&[2.0, 9.0, 4.0]).unwrap().median, 4.0);
        assert!(Summary::of(&[]).is_none());
    }

    #[test]
    fn png_lands_whole_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("relief-viewer-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("shot.png");
        let img = RgbaImage::from_pixel(3, 3, Rgba([10, 20, 30, 255]));
        write_png_atomically(&img, &path).unwrap();
        assert_eq!(image::open(&path).unwrap().into_rgba8(), img);
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(names.len(), 1);
        assert!(write_png_atomically(&img, &dir.join("no/such/dir.png")).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
