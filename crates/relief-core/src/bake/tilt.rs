//! How steep a baked normal map is: the angle between each normal and the flat `(0, 0, 1)`,
//! summarised as a mean and a 95th percentile. Artists judge a bake by these two figures
//! (a shipped rock map averages around 10–15°), not by a strength in height units per texel.

use super::NormalField;

/// Histogram bins per degree: percentiles are exact to 0.05°.
const BINS_PER_DEGREE: usize = 20;
const BINS: usize = 90 * BINS_PER_DEGREE + 1;

/// Tilt angles seen so far, binned; add bands of encoded texels as a bake writes them.
#[derive(Debug, Clone)]
pub struct TiltHistogram {
    bins: Vec<u64>,
    sum: f64,
    count: u64,
}

/// Mean and 95th percentile of the tilt, in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltStats {
    /// Mean angle from flat.
    pub mean_deg: f32,
    /// 95th percentile of the angle from flat.
    pub p95_deg: f32,
}

impl std::fmt::Display for TiltStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "tilt mean {:.1}°, 95th percentile {:.1}°",
            self.mean_deg, self.p95_deg
        )
    }
}

impl Default for TiltHistogram {
    fn default() -> Self {
        Self {
            bins: vec![0; BINS],
            sum: 0.0,
            count: 0,
        }
    }
}

impl TiltHistogram {
    /// Adds one normal (any length; a zero vector counts as flat).
    #[inline]
    pub fn add(&mut self, x: f32, y: f32, z: f32) {
        let deg = (x.hypot(y)).atan2(z).to_degrees();
        let deg = if deg.is_finite() {
            deg.clamp(0.0, 90.0)
        } else {
            0.0
        };
        self.bins[(deg * BINS_PER_DEGREE as f32).round() as usize] += 1;
        self.sum += deg as f64;
        self.count += 1;
    }

    /// Adds interleaved RGB texels stored as `n · 0.5 + 0.5` on a scale of `max`.
    pub fn add_encoded<T: Copy + Into<f32>>(&mut self, rgb: &[T], max: f32) {
        for p in rgb.chunks_exact(3) {
            let d = |v: T| v.into() / max * 2.0 - 1.0;
            self.add(d(p[0]), d(p[1]), d(p[2]));
        }
    }

    /// Adds every vector of a normal field.
    pub fn add_field(&mut self, n: &NormalField) {
        for i in 0..n.x.len() {
            self.add(n.x[i], n.y[i], n.z[i]);
        }
    }

    /// `None` before any normal was added.
    pub fn stats(&self) -> Option<TiltStats> {
        if self.count == 0 {
            return None;
        }
        let target = (self.count as f64 * 0.95).ceil() as u64;
        let mut seen = 0;
        let mut p95 = 90.0;
        for (i, &b) in self.bins.iter().enumerate() {
            seen += b;
            if seen >= target {
                p95 = i as f32 / BINS_PER_DEGREE as f32;
                break;
            }
        }
        Some(TiltStats {
            mean_deg: (self.sum / self.count as f64) as f32,
            p95_deg: p95,
        })
    }
}

/// The tilt statistics of a whole normal field.
pub fn tilt_stats(n: &NormalField) -> Option<TiltStats> {
    let mut h = TiltHistogram::default();
    h.add_field(n);
    h.stats()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_tilts_by_its_slope() {
        let mut h = TiltHistogram::default();
        // Slope 1 everywhere: 45°.
        for _ in 0..100 {
            h.add(-1.0, 0.0, 1.0);
        }
        let s = h.stats().unwrap();
        assert!((s.mean_deg - 45.0).abs() < 1e-3, "{s:?}");
        assert!((s.p95_deg - 45.0).abs() < 0.05, "{s:?}");
    }

    #[test]
    fn the_95th_percentile_sees_the_steep_few() {
        let mut h = TiltHistogram::default();
        for i in 0..100 {
            if i < 90 {
                h.add(0.0, 0.0, 1.0);
            } else {
                h.add(0.0, 1.0, 0.0);
            }
        }
        let s = h.stats().unwrap();
        assert!((s.mean_deg - 9.0).abs() < 1e-3, "{s:?}");
        assert_eq!(s.p95_deg, 90.0);
        // Encoded flat texels (128, 128, 255) are within half a degree of flat.
        let mut e = TiltHistogram::default();
        e.add_encoded(&[128u8, 128, 255], 255.0);
        assert!(e.stats().unwrap().mean_deg < 0.5);
    }
}
