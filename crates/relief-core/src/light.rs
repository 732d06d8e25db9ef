//! Light sources. The GPU twin is `relief_render::uniforms::LightUniform`.

use glam::Vec3;

/// The shader's fixed light array length.
pub const MAX_LIGHTS: usize = 8;

/// Distance falloff `1 / (constant + linear·d + quadratic·d²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attenuation {
    pub constant: f32,
    pub linear: f32,
    pub quadratic: f32,
}

impl Attenuation {
    /// No falloff, as in LearnOpenGL's Advanced Lighting scenes.
    pub const NONE: Self = Self {
        constant: 1.0,
        linear: 0.0,
        quadratic: 0.0,
    };
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    Point {
        position: Vec3,
        attenuation: Attenuation,
    },
    /// `direction` is where the light travels (from the light towards the scene).
    Directional { direction: Vec3 },
    /// A point light restricted to a cone; full intensity inside `inner`, none outside `outer`
    /// (half-angles, radians), smooth in between.
    Spot {
        position: Vec3,
        direction: Vec3,
        inner: f32,
        outer: f32,
        attenuation: Attenuation,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    /// Linear RGB colour, already multiplied by intensity.
    pub color: Vec3,
}

impl Light {
    pub fn point(position: Vec3, color: Vec3) -> Self {
        Self {
            kind: LightKind::Point {
                position,
                attenuation: Attenuation::NONE,
            },
            color,
        }
    }

    pub fn directional(direction: Vec3, color: Vec3) -> Self {
        Self {
            kind: LightKind::Directional {
                direction: direction.normalize(),
            },
            color,
        }
    }

    pub fn spot(position: Vec3, direction: Vec3, inner: f32, outer: f32, color: Vec3) -> Self {
        Self {
            kind: LightKind::Spot {
                position,
                direction: direction.normalize(),
                inner,
                outer,
                attenuation: Attenuation::NONE,
            },
            color,
        }
    }

    pub fn with_attenuation(mut self, a: Attenuation) -> Self {
        match &mut self.kind {
            LightKind::Point { attenuation, .. } | LightKind::Spot { attenuation, .. } => {
                *attenuation = a
            }
            LightKind::Directional { .. } => {}
        }
        self
    }

    /// Where the light sits, for lights that have a position.
    pub fn position(&self) -> Option<Vec3> {
        match self.kind {
            LightKind::Point { position, .. } | LightKind::Spot { position, .. } => Some(position),
            LightKind::Directional { .. } => None,
        }
    }
}
