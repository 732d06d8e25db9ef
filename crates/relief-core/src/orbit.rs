//! Camera views by angle: an [`Orbit`] places a camera on a sphere about its target, and
//! [`NamedView`] names the few views the figures and presets teach with.
//!
//! Convention (right-handed, Y up): azimuth is measured in the XZ plane from +Z towards +X,
//! elevation up from the XZ plane, both in degrees. So azimuth 0, elevation 0 looks from +Z
//! towards −Z, as LearnOpenGL's camera does, and `60,0,3.5` puts the camera at
//! (3.5·sin 60°, 0, 3.5·cos 60°) = (3.031, 0, 1.75).

use glam::{Vec2, Vec3};
use thiserror::Error;

use crate::camera::{Camera, Projection};

/// A view of the camera's target from a direction and, optionally, a distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Degrees in the XZ plane, from +Z towards +X.
    pub azimuth_deg: f32,
    /// Degrees up from the XZ plane; ±90 looks straight down or up.
    pub elevation_deg: f32,
    /// Distance from the target; `None` keeps the camera's own.
    pub distance: Option<f32>,
}

/// Why an `--orbit` value cannot be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OrbitError {
    /// Not two or three comma-separated numbers.
    #[error("invalid orbit '{0}': expected AZIMUTH,ELEVATION[,DISTANCE] in degrees, e.g. 60,0,3.5")]
    Malformed(String),
    /// An elevation outside [−90°, 90°].
    #[error("invalid orbit '{0}': elevation must be between -90 and 90 degrees")]
    Elevation(String),
    /// A distance that is not positive.
    #[error("invalid orbit '{0}': distance must be a positive number")]
    Distance(String),
}

impl std::str::FromStr for Orbit {
    type Err = OrbitError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<f32> = s
            .split(',')
            .map(|p| p.trim().parse::<f32>().ok().filter(|v| v.is_finite()))
            .collect::<Option<_>>()
            .ok_or_else(|| OrbitError::Malformed(s.to_owned()))?;
        let (azimuth_deg, elevation_deg, distance) = match parts[..] {
            [a, e] => (a, e, None),
            [a, e, d] => (a, e, Some(d)),
            _ => return Err(OrbitError::Malformed(s.to_owned())),
        };
        if !(-90.0..=90.0).contains(&elevation_deg) {
            return Err(OrbitError::Elevation(s.to_owned()));
        }
        if distance.is_some_and(|d| d <= 0.0) {
            return Err(OrbitError::Distance(s.to_owned()));
        }
        Ok(Self {
            azimuth_deg,
            elevation_deg,
            distance,
        })
    }
}

impl Orbit {
    /// A view from `azimuth_deg` and `elevation_deg` (degrees), keeping the camera's distance from
    /// its target.
    pub const fn new(azimuth_deg: f32, elevation_deg: f32) -> Self {
        Self {
            azimuth_deg,
            elevation_deg,
            distance: None,
        }
    }

    /// Unit vector from the target towards the camera.
    pub fn direction(&self) -> Vec3 {
        let (az, el) = (
            self.azimuth_deg.to_radians(),
            self.elevation_deg.to_radians(),
        );
        Vec3::new(el.cos() * az.sin(), el.sin(), el.cos() * az.cos())
    }

    /// The camera's up: the direction of increasing elevation, so a view straight down
    /// (elevation 90) still has a well-defined up (towards −Z at azimuth 0).
    pub fn up(&self) -> Vec3 {
        let (az, el) = (
            self.azimuth_deg.to_radians(),
            self.elevation_deg.to_radians(),
        );
        Vec3::new(-el.sin() * az.sin(), el.cos(), -el.sin() * az.cos())
    }

    /// `camera` moved onto this orbit about its own target, keeping its projection.
    pub fn apply(&self, camera: &Camera) -> Camera {
        let distance = self
            .distance
            .unwrap_or_else(|| camera.position.distance(camera.target))
            .max(1e-4);
        let mut out = *camera;
        out.position = camera.target + self.direction() * distance;
        out.up = self.up();
        let (Projection::Perspective { far, .. } | Projection::Orthographic { far, .. }) =
            &mut out.projection;
        *far = far.max(distance * 4.0);
        out
    }
}

impl Orbit {
    /// The orbit `camera` sits on about its target, its distance included: applying it puts
    /// the camera back where it is.
    pub fn of(camera: &Camera) -> Self {
        let d = camera.position - camera.target;
        let distance = d.length().max(1e-6);
        Self {
            azimuth_deg: d.x.atan2(d.z).to_degrees(),
            elevation_deg: (d.y / distance).clamp(-1.0, 1.0).asin().to_degrees(),
            distance: Some(distance),
        }
    }
}

/// `count` views of `camera`'s target along a short orbit: the camera itself, then turned
/// `step_deg` of azimuth further each time, distance and elevation kept. What a camera sees
/// while it moves slowly, for measuring how much a render flickers from frame to frame.
pub fn sweep(camera: &Camera, count: usize, step_deg: f32) -> Vec<Camera> {
    let start = Orbit::of(camera);
    (0..count)
        .map(|i| {
            Orbit {
                azimuth_deg: start.azimuth_deg + i as f32 * step_deg,
                ..start
            }
            .apply(camera)
        })
        .collect()
}

/// A named direction to look from, each one [`Orbit`] (the table in [`NamedView::orbit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NamedView {
    /// Head-on, along −Z: where parallax methods look alike.
    Front,
    /// 40° to the side: parallax plain to see, every method stable.
    Oblique,
    /// 72° to the side: where the parallax methods part ways.
    Grazing,
    /// Straight down.
    Top,
}

crate::choice!(NamedView, "view", {
    Front => "front",
    Oblique => "oblique",
    Grazing => "grazing",
    Top => "top",
});

impl NamedView {
    /// The orbit each name stands for (distance kept).
    pub const fn orbit(self) -> Orbit {
        match self {
            Self::Front => Orbit::new(0.0, 0.0),
            Self::Oblique => Orbit::new(40.0, 0.0),
            Self::Grazing => Orbit::new(72.0, 0.0),
            Self::Top => Orbit::new(0.0, 90.0),
        }
    }
}

/// `camera` kept where it is but turned and zoomed so `points` cover its view: their
/// angular box is centred and the narrower of its two spans fills the frame (the wider one
/// is cut), the way a photographer frames a wall seen at a slant. Perspective only; an
/// orthographic camera, or points all behind the camera, come back unchanged.
pub fn fill_view(camera: &Camera, points: &[Vec3], aspect: f32) -> Camera {
    let Projection::Perspective { near, far, .. } = camera.projection else {
        return *camera;
    };
    let eye = camera.position;
    let reach = camera.target.distance(eye).max(1e-3);
    let mut out = *camera;
    let mut half = None;
    // Centring in tangent space is not exact after a turn; a few rounds converge.
    for _ in 0..8 {
        let f = out.forward();
        let right = f.cross(out.up).normalize_or(Vec3::X);
        let up = right.cross(f);
        let mut lo = Vec2::splat(f32::INFINITY);
        let mut hi = Vec2::splat(f32::NEG_INFINITY);
        for p in points {
            let d = *p - eye;
            let z = d.dot(f);
            if z <= near {
                continue;
            }
            let t = Vec2::new(d.dot(right), d.dot(up)) / z;
            lo = lo.min(t);
            hi = hi.max(t);
        }
        // No point in front of the camera.
        if lo.x > hi.x {
            return *camera;
        }
        let c = (lo + hi) * 0.5;
        out.target = eye + (f + right * c.x + up * c.y).normalize() * reach;
        half = Some((hi - lo) * 0.5);
    }
    let Some(half) = half else { return *camera };
    let tan_half_y = half.y.min(half.x / aspect.max(1e-3)).max(1e-3);
    let fov_y = (2.0 * tan_half_y.atan()).clamp(5f32.to_radians(), 150f32.to_radians());
    out.projection = Projection::Perspective { fov_y, near, far };
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn orbit_60_0_3_5_of_the_learnopengl_camera_is_at_3_031_0_1_75() {
        let orbit: Orbit = "60,0,3.5".parse().unwrap();
        let cam = orbit.apply(&Camera::learnopengl());
        assert!(
            cam.position.abs_diff_eq(Vec3::new(3.031, 0.0, 1.75), 1e-3),
            "{}",
            cam.position
        );
        assert_eq!(cam.target, Vec3::ZERO);
        assert!(cam.up.abs_diff_eq(Vec3::Y, 1e-6));
        // The target is in the middle of the picture.
        let c = cam.view_projection(4.0 / 3.0) * Vec4::new(0.0, 0.0, 0.0, 1.0);
        assert!((c.x / c.w).abs() < 1e-5 && (c.y / c.w).abs() < 1e-5);
    }

    #[test]
    fn distance_defaults_to_the_cameras_own() {
        let cam = Orbit::new(90.0, 0.0).apply(&Camera::learnopengl());
        assert!(cam.position.abs_diff_eq(Vec3::new(3.0, 0.0, 0.0), 1e-5));
    }

    #[test]
    fn straight_down_has_a_usable_up_and_plus_x_stays_right() {
        let cam = NamedView::Top.orbit().apply(&Camera::learnopengl());
        assert!(cam.position.abs_diff_eq(Vec3::new(0.0, 3.0, 0.0), 1e-5));
        assert!(cam.up.abs_diff_eq(Vec3::NEG_Z, 1e-5));
        let p = cam.view_projection(1.0) * Vec4::new(0.5, 0.0, 0.0, 1.0);
        assert!(p.x / p.w > 0.0 && p.x.is_finite());
    }

    #[test]
    fn named_views_are_their_orbits_and_bad_orbits_say_why() {
        assert_eq!(NamedView::Grazing.orbit(), "72,0".parse().unwrap());
        for (bad, why) in [
            ("60", "expected AZIMUTH,ELEVATION"),
            ("a,b", "expected AZIMUTH,ELEVATION"),
            ("1,2,3,4", "expected AZIMUTH,ELEVATION"),
            ("0,91", "elevation must be between"),
            ("0,0,-1", "distance must be a positive"),
            ("0,0,nan", "expected AZIMUTH,ELEVATION"),
        ] {
            let e = bad.parse::<Orbit>().unwrap_err().to_string();
            assert!(
                e.starts_with(&format!("invalid orbit '{bad}'")) && e.contains(why),
                "{e}"
            );
        }
    }

    #[test]
    fn fill_view_makes_a_slanted_wall_cover_the_frame() {
        let eye = Vec3::new(72f32.to_radians().sin(), 0.0, 72f32.to_radians().cos()) * 1.35;
        let cam = Camera::look_at(
            eye,
            Vec3::new(-0.35, 0.0, 0.0),
            Projection::Perspective {
                fov_y: 70f32.to_radians(),
                near: 0.05,
                far: 20.0,
            },
        );
        let wall: Vec<Vec3> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(x, y)| Vec3::new(x, y, 0.0))
            .collect();
        let aspect = 4.0 / 3.0;
        let filled = fill_view(&cam, &wall, aspect);
        assert_eq!(filled.position, cam.position);
        let vp = filled.view_projection(aspect);
        let xs: Vec<f32> = wall
            .iter()
            .map(|p| {
                let c = vp * p.extend(1.0);
                c.x / c.w
            })
            .collect();
        let (lo, hi) = xs
            .iter()
            .fold((9.0f32, -9.0f32), |(a, b), &x| (a.min(x), b.max(x)));
        // The wall's near and far edges reach the panel's two sides.
        assert!(
            (lo + 1.0).abs() < 1e-3 && (hi - 1.0).abs() < 1e-3,
            "{lo} {hi}"
        );
    }

    #[test]
    fn a_sweep_starts_at_the_camera_and_turns_by_its_step() {
        let camera = Camera::look_at(
            Vec3::new(1.0, 0.55, 2.0),
            Vec3::new(0.0, 0.0, -4.0),
            Projection::Perspective {
                fov_y: 0.8,
                near: 0.1,
                far: 60.0,
            },
        );
        let views = sweep(&camera, 3, 0.25);
        assert_eq!(views.len(), 3);
        assert!(views[0].position.abs_diff_eq(camera.position, 1e-5));
        for pair in views.windows(2) {
            let (a, b) = (
                pair[0].position - camera.target,
                pair[1].position - camera.target,
            );
            let turned = a.angle_between(b).to_degrees();
            assert!(
                (turned - 0.25 * (1.0 - 0.09f32.powi(2)).sqrt()).abs() < 0.01,
                "{turned}"
            );
            assert!((a.length() - b.length()).abs() < 1e-4);
        }
    }
}
