//! Moving lights and showing where they are.

use std::sync::Arc;

use glam::{Mat4, Quat, Vec3};
use relief_core::{Camera, Light, LightKind, Material, Mesh, Object, primitives};

use crate::orbit;

/// A small sphere drawn at every light that has a position.
pub const MARKER_PREFIX: &str = "light marker";

/// The mesh every marker shares, so the renderer uploads it once.
pub fn marker_mesh() -> Arc<Mesh> {
    Arc::new(primitives::uv_sphere(1.0, 16, 8))
}

/// A marker object per positioned light, sized to `radius`.
///
/// Ambient 1 with the light's colour as albedo and no specular makes the sphere look emissive
/// without a shader of its own; the light sits inside, so it adds no diffuse to its own marker.
pub fn markers(lights: &[Light], mesh: &Arc<Mesh>, radius: f32) -> Vec<Object> {
    lights
        .iter()
        .enumerate()
        .filter_map(|(i, light)| {
            let position = light.position()?;
            let peak = light.color.max_element();
            let albedo = if peak > 1.0 {
                light.color / peak
            } else {
                light.color
            };
            Some(Object {
                name: format!("{MARKER_PREFIX} {i}"),
                mesh: mesh.clone(),
                transform: Mat4::from_translation(position) * Mat4::from_scale(Vec3::splat(radius)),
                material: Material {
                    albedo,
                    ambient: 1.0,
                    specular_strength: 0.0,
                    ..Material::default()
                },
            })
        })
        .collect()
}

/// Moves a positioned light by `delta` (world units), or turns a directional light as if its
/// source had been moved by `delta` on a sphere of radius `reach` around the scene.
pub fn translate(light: &mut Light, delta: Vec3, reach: f32) {
    match &mut light.kind {
        LightKind::Point { position, .. } => *position += delta,
        LightKind::Spot {
            position,
            direction,
            ..
        } => {
            // Keep the spot aimed at the same point, so dragging it does not lose its target.
            let aim = *position + *direction * reach;
            *position += delta;
            *direction = (aim - *position).normalize_or(*direction);
        }
        LightKind::Directional { direction } => {
            let source = -*direction * reach.max(1e-3) + delta;
            *direction = (-source).normalize_or(*direction);
        }
    }
}

/// World displacement for a Shift-drag of `(dx, dy)` pixels: in the plane facing the camera,
/// at the light's depth, so the marker follows the pointer.
pub fn drag_delta(camera: &Camera, light: &Light, dx: f32, dy: f32, view_height: f32) -> Vec3 {
    let at = light.position().unwrap_or(camera.target);
    let scale = orbit::world_per_pixel(camera, view_height, at);
    let (right, up) = orbit::basis(camera);
    (right * dx - up * dy) * scale
}

/// Which way each of W A S D Q E moves the light: along the camera's right and its forward
/// flattened onto the ground, and straight up and down.
pub fn key_direction(camera: &Camera, key: LightKey) -> Vec3 {
    let (right, _) = orbit::basis(camera);
    let up = camera.up.normalize_or(Vec3::Y);
    let ahead = (camera.forward() - up * camera.forward().dot(up)).normalize_or(-Vec3::Z);
    match key {
        LightKey::Forward => ahead,
        LightKey::Back => -ahead,
        LightKey::Left => -right,
        LightKey::Right => right,
        LightKey::Up => up,
        LightKey::Down => -up,
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LightKey {
    Forward,
    Back,
    Left,
    Right,
    Up,
    Down,
}

/// A new point light placed above and in front of the scene, in white.
pub fn new_point(camera: &Camera, centre: Vec3, radius: f32) -> Light {
    let (right, up) = orbit::basis(camera);
    let offset = Quat::from_axis_angle(up, 0.4) * (-camera.forward());
    let position = centre + (offset + up * 0.8 + right * 0.2).normalize() * radius * 1.2;
    Light::point(position, Vec3::splat(0.8))
}

#[cfg(test)]
mod tests {
    use super::*;
    use relief_core::{Projection, presets};

    #[test]
    fn markers_sit_at_positioned_lights_only_and_glow_in_their_colour() {
        let scene = presets::default_scene();
        let mesh = marker_mesh();
        let m = markers(&scene.lights, &mesh, 0.1);
        // The default scene has a point, a spot and a directional light.
        assert_eq!(m.len(), 2);
        let centre = m[0].transform.transform_point3(Vec3::ZERO);
        assert!(centre.abs_diff_eq(scene.lights[0].position().unwrap(), 1e-6));
        let c = scene.lights[0].color;
        assert!(m[0].material.albedo.abs_diff_eq(c / c.max_element(), 1e-6));
        assert_eq!(m[0].material.ambient, 1.0);
        assert_eq!(m[0].material.specular_strength, 0.0);
        assert!(Arc::ptr_eq(&m[0].mesh, &m[1].mesh));
        let edge = m[1].transform.transform_point3(Vec3::X);
        let spot = scene.lights[1].position().unwrap();
        assert!(((edge - spot).length() - 0.1).abs() < 1e-5);
    }

    #[test]
    fn a_moved_spot_keeps_its_aim() {
        let mut l = Light::spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 0.2, 0.3, Vec3::ONE);
        translate(&mut l, Vec3::new(4.0, 0.0, 0.0), 4.0);
        let LightKind::Spot {
            position,
            direction,
            ..
        } = l.kind
        else {
            panic!("kind changed");
        };
        assert_eq!(position, Vec3::new(4.0, 4.0, 0.0));
        assert!(direction.abs_diff_eq(Vec3::new(-1.0, -1.0, 0.0).normalize(), 1e-5));
    }

    #[test]
    fn a_directional_light_turns_towards_its_moved_source() {
        let mut l = Light::directional(Vec3::NEG_Y, Vec3::ONE);
        translate(&mut l, Vec3::new(1.0, 0.0, 0.0), 1.0);
        let LightKind::Directional { direction } = l.kind else {
            panic!("kind changed");
        };
        // Source moved from +Y to (1, 1, 0): light now travels along (−1, −1, 0).
        assert!(direction.abs_diff_eq(Vec3::new(-1.0, -1.0, 0.0).normalize(), 1e-5));
    }

    #[test]
    fn drag_follows_the_pointer_in_the_camera_plane() {
        let camera = Camera::look_at(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Projection::Perspective {
                fov_y: 90f32.to_radians(),
                near: 0.1,
                far: 50.0,
            },
        );
        let light = Light::point(Vec3::ZERO, Vec3::ONE);
        // 90° at depth 5: the 500 px high view spans 10 world units, 0.02 per pixel.
        let d = drag_delta(&camera, &light, 50.0, -50.0, 500.0);
        assert!(d.abs_diff_eq(Vec3::new(1.0, 1.0, 0.0), 1e-4), "{d}");
        let w = key_direction(&camera, LightKey::Forward);
        assert!(w.abs_diff_eq(Vec3::NEG_Z, 1e-6));
        assert!(key_direction(&camera, LightKey::Right).abs_diff_eq(Vec3::X, 1e-6));
    }
}
