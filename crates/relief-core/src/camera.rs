//! A right-handed, Y-up camera with perspective or orthographic projection.

use glam::{Mat4, Vec3, Vec4};

/// How view space is projected. Depth maps to [0, 1] as wgpu expects; x and y are exactly
/// those of an OpenGL projection with the same parameters, so images line up pixel for pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// `fov_y` is the vertical field of view in radians.
    Perspective {
        /// Vertical field of view, radians.
        fov_y: f32,
        /// Distance to the near clipping plane.
        near: f32,
        /// Distance to the far clipping plane.
        far: f32,
    },
    /// `height` is the world-space height of the view volume; its width follows the aspect.
    Orthographic {
        /// World-space height of the view volume.
        height: f32,
        /// Distance to the near clipping plane.
        near: f32,
        /// Distance to the far clipping plane.
        far: f32,
    },
}

/// A viewpoint: where the camera is, what it looks at, which way is up, and how it projects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, world space.
    pub position: Vec3,
    /// The point looked at, world space.
    pub target: Vec3,
    /// World-space up, which fixes the roll.
    pub up: Vec3,
    /// How view space is projected.
    pub projection: Projection,
}

impl Camera {
    /// A camera at `position` looking at `target` with +Y up.
    pub fn look_at(position: Vec3, target: Vec3, projection: Projection) -> Self {
        Self {
            position,
            target,
            up: Vec3::Y,
            projection,
        }
    }

    /// LearnOpenGL's camera: at (0, 0, 3) looking at the origin, 45° vertical, near 0.1, far 100.
    pub fn learnopengl() -> Self {
        Self::look_at(
            Vec3::new(0.0, 0.0, 3.0),
            Vec3::ZERO,
            Projection::Perspective {
                fov_y: 45f32.to_radians(),
                near: 0.1,
                far: 100.0,
            },
        )
    }

    /// World → view matrix (right-handed, the camera looking down −Z).
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.position, self.target, self.up)
    }

    /// View → clip matrix for an image of width / height `aspect`, depth in [0, 1].
    pub fn projection(&self, aspect: f32) -> Mat4 {
        use glam::camera::rh::proj::directx;
        match self.projection {
            Projection::Perspective { fov_y, near, far } => {
                directx::perspective(fov_y, aspect, near, far)
            }
            Projection::Orthographic { height, near, far } => {
                let (hw, hh) = (height * aspect * 0.5, height * 0.5);
                directx::orthographic(-hw, hw, -hh, hh, near, far)
            }
        }
    }

    /// World → clip matrix: [`Camera::projection()`] × [`Camera::view()`].
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Unit vector from the camera towards what it looks at.
    pub fn forward(&self) -> Vec3 {
        (self.target - self.position).normalize_or(Vec3::NEG_Z)
    }

    /// The viewer as the shaders take it, the way a directional light is taken: the camera's
    /// position with w = 1, or for an orthographic camera, whose rays are all parallel, the
    /// direction towards the viewer with w = 0. [`towards_eye`] turns it into V.
    pub fn eye(&self) -> Vec4 {
        match self.projection {
            Projection::Perspective { .. } => self.position.extend(1.0),
            Projection::Orthographic { .. } => (-self.forward()).extend(0.0),
        }
    }

    /// Unit vector from `p` towards the viewer (V): the same everywhere for an orthographic
    /// camera.
    pub fn towards_eye(&self, p: Vec3) -> Vec3 {
        towards_eye(self.eye(), p)
    }
}

/// Unit vector from `p` towards an eye given as by [`Camera::eye`]: `eye.xyz − p · eye.w`,
/// normalised (zero where the eye is at `p`).
pub fn towards_eye(eye: Vec4, p: Vec3) -> Vec3 {
    (eye.truncate() - p * eye.w).normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre_and_up_is_up() {
        let cam = Camera::learnopengl();
        let vp = cam.view_projection(800.0 / 600.0);
        let c = vp * Vec4::new(0.0, 0.0, 0.0, 1.0);
        assert!((c.x / c.w).abs() < 1e-6 && (c.y / c.w).abs() < 1e-6);
        let z = c.z / c.w;
        assert!((0.0..=1.0).contains(&z), "depth {z} outside wgpu's [0,1]");
        let top = vp * Vec4::new(0.0, 0.5, 0.0, 1.0);
        assert!(top.y / top.w > 0.0, "+Y must be up on screen");
        let right = vp * Vec4::new(0.5, 0.0, 0.0, 1.0);
        assert!(right.x / right.w > 0.0, "+X must be right on screen");
    }

    #[test]
    fn perspective_matches_opengl_in_x_and_y() {
        // gluPerspective's x scale is f/aspect, y scale f, with f = 1/tan(fov/2).
        let cam = Camera::learnopengl();
        let p = cam.projection(2.0);
        let f = 1.0 / (22.5f32.to_radians()).tan();
        assert!((p.x_axis.x - f / 2.0).abs() < 1e-5);
        assert!((p.y_axis.y - f).abs() < 1e-5);
    }

    #[test]
    fn orthographic_maps_height_to_ndc() {
        let cam = Camera::look_at(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Projection::Orthographic {
                height: 4.0,
                near: 0.1,
                far: 10.0,
            },
        );
        let vp = cam.view_projection(1.0);
        let edge = vp * Vec4::new(2.0, 2.0, 0.0, 1.0);
        assert!((edge.x - 1.0).abs() < 1e-5 && (edge.y - 1.0).abs() < 1e-5);
    }
}
