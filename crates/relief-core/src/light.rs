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

/// Whether and how a light casts shadows through a shadow map. The offsets are in texels of
/// the light's shadow map at the shaded point, so one setting holds at any map size and
/// distance: a point is looked up `normal_offset` texels out along its geometric normal and
/// `bias + slope_bias · tan θ · reach` texels towards the light (θ between normal and light,
/// `reach` the filter's reach in texels: 1, 2 or 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowSettings {
    pub enabled: bool,
    pub bias: f32,
    pub slope_bias: f32,
    pub normal_offset: f32,
}

impl ShadowSettings {
    /// Enough for every filter on a plane lit at up to 85° from its normal without acne
    /// (tested), small enough that contact shadows stay attached. The slope term is per texel
    /// of the filter's reach, so a wider filter gets more.
    pub const DEFAULT: Self = Self {
        enabled: false,
        bias: 0.5,
        slope_bias: 0.75,
        normal_offset: 1.0,
    };

    /// The default offsets, casting.
    pub const ON: Self = Self {
        enabled: true,
        ..Self::DEFAULT
    };
}

impl Default for ShadowSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    /// Linear RGB colour, already multiplied by intensity.
    pub color: Vec3,
    /// Off unless asked for (a scene file's `shadows = true`, `--shadows on`, a preset).
    pub shadow: ShadowSettings,
}

impl Light {
    pub fn point(position: Vec3, color: Vec3) -> Self {
        Self {
            kind: LightKind::Point {
                position,
                attenuation: Attenuation::NONE,
            },
            color,
            shadow: ShadowSettings::DEFAULT,
        }
    }

    pub fn directional(direction: Vec3, color: Vec3) -> Self {
        Self {
            kind: LightKind::Directional {
                direction: direction.normalize(),
            },
            color,
            shadow: ShadowSettings::DEFAULT,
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
            shadow: ShadowSettings::DEFAULT,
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

    /// The same light, casting shadows with the default offsets.
    pub fn with_shadows(mut self) -> Self {
        self.shadow.enabled = true;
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
