//! Orbit, pan, zoom and framing, applied to a [`Camera`] in place.
//!
//! The camera itself is the state: there is no separate yaw/pitch/distance to drift from it,
//! so until the user moves, the viewer shows exactly the scene's camera (and the same pixels
//! as `relief render`).

use glam::{Quat, Vec3};
use relief_core::{Camera, Projection};

/// Keeps the view direction this far (radians) from straight up or down: elevation stays
/// within ±85°, short of the pole where the orbit would flip over.
const POLE_MARGIN: f32 = 5.0 * std::f32::consts::PI / 180.0;

/// Turns the camera around its target: `yaw` about the up axis, `pitch` about the camera's
/// right axis (positive looks from higher up).
pub fn orbit(camera: &mut Camera, yaw: f32, pitch: f32) {
    let up = camera.up.normalize_or(Vec3::Y);
    let offset = camera.position - camera.target;
    let distance = offset.length();
    if distance <= f32::EPSILON {
        return;
    }
    let yawed = Quat::from_axis_angle(up, yaw) * offset;
    let right = up.cross(-yawed).normalize_or(Vec3::X);
    let from_up = yawed.angle_between(up);
    let target_angle = (from_up - pitch).clamp(POLE_MARGIN, std::f32::consts::PI - POLE_MARGIN);
    let pitched = Quat::from_axis_angle(right, from_up - target_angle) * yawed;
    camera.position = camera.target + pitched.normalize() * distance;
}

/// World units per pixel at the target's depth, for a view `view_height` pixels high.
pub fn world_per_pixel(camera: &Camera, view_height: f32, at: Vec3) -> f32 {
    let h = view_height.max(1.0);
    match camera.projection {
        Projection::Perspective { fov_y, .. } => {
            let depth = (at - camera.position).dot(camera.forward()).max(1e-4);
            2.0 * depth * (fov_y * 0.5).tan() / h
        }
        Projection::Orthographic { height, .. } => height / h,
    }
}

/// The camera's right and true up vectors (orthonormal with its forward).
pub fn basis(camera: &Camera) -> (Vec3, Vec3) {
    let f = camera.forward();
    let right = f.cross(camera.up).normalize_or(Vec3::X);
    (right, right.cross(f))
}

/// Slides camera and target so the scene follows a drag of `(dx, dy)` pixels (y down).
pub fn pan(camera: &mut Camera, dx: f32, dy: f32, view_height: f32) {
    let scale = world_per_pixel(camera, view_height, camera.target);
    let (right, up) = basis(camera);
    let shift = (-right * dx + up * dy) * scale;
    camera.position += shift;
    camera.target += shift;
}

/// Moves towards the target by `factor` (< 1 closer, > 1 farther); narrows an orthographic
/// view instead.
pub fn zoom(camera: &mut Camera, factor: f32) {
    let factor = factor.clamp(0.01, 100.0);
    match &mut camera.projection {
        Projection::Perspective { near, .. } => {
            let offset = camera.position - camera.target;
            // Never closer than the near plane, or the target itself would be clipped.
            let distance = (offset.length() * factor).max(*near * 2.0);
            camera.position = camera.target + offset.normalize_or(Vec3::Z) * distance;
        }
        Projection::Orthographic { height, .. } => *height = (*height * factor).max(1e-4),
    }
}

/// Points the camera at the centre of `bounds` from its current direction, at the distance
/// where the bounding sphere fits the narrower of the two fields of view.
pub fn frame(camera: &mut Camera, bounds: (Vec3, Vec3), aspect: f32) {
    let (lo, hi) = bounds;
    let centre = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-3);
    let dir = camera.forward();
    match &mut camera.projection {
        Projection::Perspective { fov_y, far, .. } => {
            let half_y = *fov_y * 0.5;
            let half_x = (half_y.tan() * aspect.max(1e-3)).atan();
            let distance = radius / half_y.min(half_x).sin() * 1.02;
            *far = far.max(distance + 2.0 * radius);
            camera.position = centre - dir * distance;
        }
        Projection::Orthographic { height, far, .. } => {
            *height = 2.0 * radius * (1.0f32).max(1.0 / aspect.max(1e-3)) * 1.02;
            let distance = 2.0 * radius;
            *far = far.max(distance + 2.0 * radius);
            camera.position = centre - dir * distance;
        }
    }
    camera.target = centre;
}

/// Where the wipe's split starts, as a fraction of the view width: over the centre of the first
/// object that does not span the scene (a floor does), so the two sides differ at once.
pub fn wipe_start(scene: &relief_core::Scene, aspect: f32) -> f32 {
    let span = |lo: Vec3, hi: Vec3| (hi - lo).length();
    let whole = scene.bounds().map_or(0.0, |(lo, hi)| span(lo, hi));
    let centres: Vec<(Vec3, f32)> = scene
        .objects
        .iter()
        .filter_map(|o| {
            let (lo, hi) = o.mesh.bounds()?;
            let (lo, hi) = (
                o.transform.transform_point3(lo),
                o.transform.transform_point3(hi),
            );
            Some(((lo + hi) * 0.5, span(lo, hi)))
        })
        .collect();
    let pick = centres
        .iter()
        .find(|(_, s)| *s < 0.5 * whole)
        .or(centres.first());
    let Some(&(centre, _)) = pick else { return 0.5 };
    let clip = scene.camera.view_projection(aspect) * centre.extend(1.0);
    if clip.w <= 0.0 {
        return 0.5;
    }
    (0.5 + 0.5 * clip.x / clip.w).clamp(0.05, 0.95)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    fn camera() -> Camera {
        Camera::look_at(
            Vec3::new(0.0, 2.0, 6.0),
            Vec3::new(0.0, 0.5, 0.0),
            Projection::Perspective {
                fov_y: 45f32.to_radians(),
                near: 0.1,
                far: 50.0,
            },
        )
    }

    #[test]
    fn orbit_keeps_the_distance_and_turns_by_the_yaw() {
        let mut c = camera();
        let before = c.position - c.target;
        orbit(&mut c, 90f32.to_radians(), 0.0);
        let after = c.position - c.target;
        assert!((after.length() - before.length()).abs() < 1e-4);
        // A quarter turn about +Y takes +Z to +X.
        assert!(after.x > 5.9 && after.z.abs() < 1e-3, "{after}");
        assert!((after.y - before.y).abs() < 1e-4);
        assert_eq!(c.target, Vec3::new(0.0, 0.5, 0.0));
    }

    #[test]
    fn pitch_stops_short_of_the_pole() {
        let mut c = camera();
        orbit(&mut c, 0.0, 10.0);
        let dir = (c.position - c.target).normalize();
        let angle = dir.angle_between(Vec3::Y);
        assert!((angle - POLE_MARGIN).abs() < 1e-3, "angle {angle}");
        orbit(&mut c, 0.0, -0.5);
        let angle2 = (c.position - c.target).normalize().angle_between(Vec3::Y);
        assert!((angle2 - (POLE_MARGIN + 0.5)).abs() < 1e-3, "{angle2}");
    }

    #[test]
    fn a_drag_of_100_pixels_turns_25_degrees() {
        let mut c = camera();
        let before = (c.position - c.target).with_y(0.0);
        orbit(&mut c, 100.0 * crate::view::ORBIT_PER_PIXEL, 0.0);
        let after = (c.position - c.target).with_y(0.0);
        assert!((before.angle_between(after).to_degrees() - 25.0).abs() < 1e-3);
    }

    #[test]
    fn the_wipe_starts_over_the_default_scenes_sphere() {
        let scene = relief_core::presets::default_scene();
        let aspect = 960.0 / 800.0;
        let split = wipe_start(&scene, aspect);
        // The sphere, the first object smaller than the floor, at x = -1.25.
        let clip = scene.camera.view_projection(aspect) * Vec4::new(-1.25, 0.85, 0.0, 1.0);
        assert!(
            (split - (0.5 + 0.5 * clip.x / clip.w)).abs() < 1e-4,
            "{split}"
        );
        assert!(split < 0.4, "{split}");
    }

    #[test]
    fn pan_moves_the_target_with_the_drag() {
        let mut c = camera();
        let before = c.view_projection(1.0) * c.target.extend(1.0);
        pan(&mut c, 100.0, 0.0, 600.0);
        // The old target should now appear 100 px to the right of the centre.
        let old_target = Vec3::new(0.0, 0.5, 0.0);
        let clip = c.view_projection(1.0) * Vec4::from((old_target, 1.0));
        let ndc_x = clip.x / clip.w;
        assert!((before.x / before.w).abs() < 1e-5);
        assert!((ndc_x - 100.0 / 300.0).abs() < 1e-3, "ndc x {ndc_x}");
    }

    #[test]
    fn zoom_scales_the_distance_but_not_past_the_near_plane() {
        let mut c = camera();
        let d = (c.position - c.target).length();
        zoom(&mut c, 0.5);
        assert!(((c.position - c.target).length() - d * 0.5).abs() < 1e-4);
        zoom(&mut c, 1e-6);
        assert!((c.position - c.target).length() >= 0.2 - 1e-5);
    }

    #[test]
    fn framing_puts_every_corner_of_the_bounds_on_screen() {
        let mut c = camera();
        let bounds = (Vec3::new(-10.0, 0.0, -3.0), Vec3::new(4.0, 5.0, 2.0));
        for aspect in [0.5, 1.0, 16.0 / 9.0] {
            frame(&mut c, bounds, aspect);
            let vp = c.view_projection(aspect);
            for i in 0..8 {
                let pick = |bit, a: f32, b: f32| if i & bit == 0 { a } else { b };
                let p = Vec3::new(
                    pick(1, bounds.0.x, bounds.1.x),
                    pick(2, bounds.0.y, bounds.1.y),
                    pick(4, bounds.0.z, bounds.1.z),
                );
                let clip = vp * p.extend(1.0);
                let ndc = clip.truncate() / clip.w;
                assert!(
                    ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && (0.0..=1.0).contains(&ndc.z),
                    "corner {p} at {ndc} (aspect {aspect})"
                );
            }
        }
        assert_eq!(c.target, Vec3::new(-3.0, 2.5, -0.5));
    }
}
