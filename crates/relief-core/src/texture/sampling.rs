//! How a texture is read between and beyond its texels: the wrap and magnification choices
//! of a material's sampler, and the CPU twins of those samplers.

use glam::{Vec2, Vec4};

use super::{Texture, VOrigin};

/// What lies beyond the image's edges: for a bake, and for a material's sampler.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Wrap {
    /// The image tiles: the column left of 0 is the last one.
    #[default]
    Repeat,
    /// The edge texel repeats outwards (so edges read as flat across the border).
    Clamp,
    /// The image tiles mirrored, every other copy flipped: the column left of 0 is column 0,
    /// so each edge meets its own reflection (glTF's `MIRRORED_REPEAT`).
    Mirror,
}

crate::choice!(Wrap, "wrap mode", {
    Repeat => "repeat",
    Clamp => "clamp",
    Mirror => "mirror",
});

impl Wrap {
    /// The texel of a row or column of `n` (at least 1) that index `i`, possibly outside
    /// `0..n`, reads. One definition for the CPU sampler, the bakes and the photo tools, and
    /// the one GPUs use for these address modes.
    #[inline]
    pub fn index(self, i: i64, n: usize) -> usize {
        let n = n as i64;
        (match self {
            Self::Repeat => i.rem_euclid(n),
            Self::Clamp => i.clamp(0, n - 1),
            Self::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m < n { m } else { 2 * n - 1 - m }
            }
        }) as usize
    }
}

/// How a material's maps are filtered where a texel covers more than a pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Magnification {
    /// Bilinear: texels blend smoothly into each other.
    #[default]
    Linear,
    /// Nearest: each texel a sharp square (glTF's `magFilter: NEAREST`, pixel art, voxels).
    Nearest,
}

crate::choice!(Magnification, "magnification", {
    Linear => "linear",
    Nearest => "nearest",
});

impl Texture {
    /// Bilinear sample with repeat wrapping at `uv`, the CPU twin of a linear, repeating
    /// sampler on the base mip level (texel centres at half-integers).
    pub fn sample_bilinear(&self, uv: Vec2) -> Vec4 {
        self.sample_bilinear_wrapped(uv, [Wrap::Repeat; 2])
    }

    /// [`Texture::sample_bilinear`] with `wrap` along u and along v: the twin of a linear
    /// sampler with those address modes.
    pub fn sample_bilinear_wrapped(&self, uv: Vec2, wrap: [Wrap; 2]) -> Vec4 {
        let (w, h) = (self.width as f32, self.height as f32);
        let (x, y) = (uv.x * w - 0.5, self.image_v(uv) * h - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let at = |dx: f32, dy: f32| {
            let x = wrap_index((x0 + dx) as i64, self.width, wrap[0]);
            self.texel_value(x, wrap_index((y0 + dy) as i64, self.height, wrap[1]))
        };
        let top = at(0.0, 0.0).lerp(at(1.0, 0.0), fx);
        let bottom = at(0.0, 1.0).lerp(at(1.0, 1.0), fx);
        top.lerp(bottom, fy)
    }

    /// The texel under `uv` with `wrap` along u and v: the twin of a nearest-magnifying
    /// sampler on the base mip level.
    pub fn sample_nearest_wrapped(&self, uv: Vec2, wrap: [Wrap; 2]) -> Vec4 {
        let index = |t: f32, n: u32, w| wrap_index((t * n as f32).floor() as i64, n, w);
        let x = index(uv.x, self.width, wrap[0]);
        self.texel_value(x, index(self.image_v(uv), self.height, wrap[1]))
    }

    /// `uv`'s v as a fraction of the image's height from its top row.
    fn image_v(&self, uv: Vec2) -> f32 {
        match self.v_origin {
            VOrigin::Bottom => 1.0 - uv.y,
            VOrigin::Top => uv.y,
        }
    }
}

/// Texel `i` of a row or column of `n`, beyond the edges as `wrap` says.
fn wrap_index(i: i64, n: u32, wrap: Wrap) -> u32 {
    wrap.index(i, n as usize) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mirrored addressing reflects at each edge without repeating the edge texel twice in a
    /// row more than once: 0 1 2 3 | 3 2 1 0 | 0 1 ...
    #[test]
    fn wrap_index_reflects_repeats_and_clamps() {
        let row = |w: Wrap| (-5..9).map(|i| w.index(i, 4)).collect::<Vec<_>>();
        assert_eq!(
            row(Wrap::Mirror),
            [3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0]
        );
        assert_eq!(
            row(Wrap::Repeat),
            [3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0]
        );
        assert_eq!(row(Wrap::Clamp), [0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3]);
        for w in Wrap::ALL {
            assert!((-3..3).all(|i| w.index(i, 1) == 0), "{w}");
        }
    }

    /// A 2 × 1 red | blue map sampled just past its right edge: repeating blends towards the
    /// first texel, clamping and mirroring keep the last.
    #[test]
    fn bilinear_twin_follows_the_wrap_at_an_edge() {
        let t = Texture::from_rgba8(
            "rb",
            2,
            1,
            vec![255, 0, 0, 255, 0, 0, 255, 255],
            super::super::ColorSpace::Linear,
        )
        .unwrap();
        let uv = Vec2::new(1.0, 0.5);
        let red = |w: Wrap| t.sample_bilinear_wrapped(uv, [w; 2]).x;
        assert!((red(Wrap::Repeat) - 0.5).abs() < 1e-6);
        assert_eq!(red(Wrap::Clamp), 0.0);
        assert_eq!(red(Wrap::Mirror), 0.0);
        // A quarter texel beyond the left edge, mirrored, reads the first texel's reflection.
        let left = t.sample_bilinear_wrapped(Vec2::new(-0.125, 0.5), [Wrap::Mirror; 2]);
        assert!((left.x - 1.0).abs() < 1e-6, "{left}");
    }
}
