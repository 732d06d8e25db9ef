//! Dynamic resolution: while the camera or a light moves, the 3D view is drawn at a reduced
//! internal resolution without MSAA and stretched to the view, so that a software rasteriser
//! keeps up with the hand; once nothing has moved for [`REFINE_AFTER`], one frame at full size
//! and full quality replaces it.
//!
//! The scale follows the measured cost of the reduced frames: a frame's time is roughly fixed
//! cost plus pixels, so the scale is moved by the square root of the ratio between the frame
//! time aimed for and the last one measured, within [`MIN_SCALE`]..1.

use std::time::{Duration, Instant};

use glam::Vec3;
use relief_core::{LightKind, Scene};

/// How long the view must stay still before it is drawn at full quality again. The full frame
/// itself then takes one more frame time (about 150 ms at 930×800 on lavapipe), so full
/// quality is back within half a second of the last input.
pub const REFINE_AFTER: Duration = Duration::from_millis(200);
/// The reduced frames aim for this time, for about 15 frames a second with the panel's cost.
pub const TARGET_MS: f64 = 45.0;
/// Never fewer than a quarter of the pixels along each axis.
pub const MIN_SCALE: f32 = 0.25;
/// The first moving frame's scale, before any has been measured.
const START_SCALE: f32 = 0.5;

/// Where everything that moves in the view is: the camera and the lights.
#[derive(Debug, Clone, PartialEq)]
struct Pose {
    camera: [Vec3; 3],
    lights: Vec<Vec3>,
}

impl Pose {
    fn of(scene: &Scene) -> Self {
        let c = &scene.camera;
        Self {
            camera: [c.position, c.target, c.up],
            lights: scene
                .lights
                .iter()
                .map(|l| match l.kind {
                    LightKind::Point { position, .. } | LightKind::Spot { position, .. } => {
                        position
                    }
                    LightKind::Directional { direction } => direction,
                })
                .collect(),
        }
    }
}

/// What to draw this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// Internal size of the 3D view.
    pub size: (u32, u32),
    /// `size` over the view's size (1 at full quality).
    pub scale: f32,
    /// Drawn reduced: MSAA off, stretched to the view.
    pub reduced: bool,
}

#[derive(Debug)]
pub struct DynamicResolution {
    enabled: bool,
    pose: Option<Pose>,
    last_motion: Option<Instant>,
    scale: f32,
    /// The view is showing a reduced frame that still has to be refined.
    pending: bool,
}

impl DynamicResolution {
    pub fn new(enabled: bool) -> Self {
        Self {
            enabled,
            pose: None,
            last_motion: None,
            scale: START_SCALE,
            pending: false,
        }
    }

    /// Looks at this frame's scene and decides the size to draw the `view`-sized 3D view at.
    pub fn plan(&mut self, scene: &Scene, view: (u32, u32), now: Instant) -> Plan {
        let pose = Pose::of(scene);
        let moved = self.pose.as_ref().is_some_and(|p| *p != pose);
        self.pose = Some(pose);
        if moved {
            self.last_motion = Some(now);
        }
        let still = self
            .last_motion
            .is_none_or(|t| now.duration_since(t) >= REFINE_AFTER);
        if !self.enabled || still {
            self.pending = false;
            return Plan {
                size: view,
                scale: 1.0,
                reduced: false,
            };
        }
        self.pending = true;
        let size = (
            ((view.0 as f32 * self.scale).round() as u32).max(1),
            ((view.1 as f32 * self.scale).round() as u32).max(1),
        );
        Plan {
            size,
            scale: self.scale,
            reduced: true,
        }
    }

    /// Records how long a reduced frame took, for the next one's scale.
    pub fn measured(&mut self, plan: &Plan, frame_ms: f64) {
        if plan.reduced && frame_ms > 0.0 {
            let next = plan.scale * (TARGET_MS / frame_ms).sqrt() as f32;
            // Halfway there: one slow frame (a shader compiled, a texture uploaded) should not
            // throw the scale to its limit.
            let damped = 0.5 * (plan.scale + next);
            self.scale = damped.clamp(MIN_SCALE, 1.0);
        }
    }

    /// When the view must be drawn again to be refined, if a reduced frame is showing.
    pub fn refine_at(&self) -> Option<Instant> {
        self.last_motion
            .filter(|_| self.pending)
            .map(|t| t + REFINE_AFTER)
    }
}

/// `scene` as drawn for `plan`: MSAA off while reduced.
pub fn scene_for(mut scene: Scene, plan: &Plan) -> Scene {
    if plan.reduced {
        scene.settings.msaa = 1;
    }
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use relief_core::presets;

    #[test]
    fn motion_reduces_and_stillness_refines_in_time() {
        let mut scene = presets::default_scene();
        let mut d = DynamicResolution::new(true);
        let t0 = Instant::now();
        let view = (930, 800);
        assert!(!d.plan(&scene, view, t0).reduced, "the first frame is full");
        scene.camera.position += Vec3::X * 0.1;
        let p = d.plan(&scene, view, t0 + Duration::from_millis(10));
        assert!(p.reduced && p.size.0 < view.0 && p.size.1 < view.1, "{p:?}");
        assert_eq!(
            d.refine_at(),
            Some(t0 + Duration::from_millis(10) + REFINE_AFTER)
        );
        // A slow reduced frame lowers the scale, within its limits.
        d.measured(&p, 4.0 * TARGET_MS);
        let slower = d.plan(&scene, view, t0 + Duration::from_millis(20));
        assert!(slower.reduced && slower.scale < p.scale && slower.scale >= MIN_SCALE);
        // Still for REFINE_AFTER: full size again, and nothing left to refine.
        let later = t0 + Duration::from_millis(10) + REFINE_AFTER;
        let full = d.plan(&scene, view, later);
        assert_eq!((full.size, full.reduced), (view, false));
        assert_eq!(d.refine_at(), None);
        assert_eq!(scene_for(scene.clone(), &p).settings.msaa, 1);
        assert_eq!(
            scene_for(scene.clone(), &full).settings.msaa,
            scene.settings.msaa
        );
    }

    #[test]
    fn a_moving_light_counts_and_disabled_never_reduces() {
        let mut scene = presets::default_scene();
        let t0 = Instant::now();
        let mut on = DynamicResolution::new(true);
        let mut off = DynamicResolution::new(false);
        on.plan(&scene, (100, 100), t0);
        off.plan(&scene, (100, 100), t0);
        if let LightKind::Point { position, .. } = &mut scene.lights[0].kind {
            let moved: &mut Vec3 = position;
            *moved += Vec3::Y;
        } else {
            panic!("the default scene's first light is a point light");
        }
        assert!(on.plan(&scene, (100, 100), t0).reduced);
        assert!(!off.plan(&scene, (100, 100), t0).reduced);
    }
}
