//! Light sources. The GPU twin is `relief_render::uniforms::LightUniform`.

use glam::Vec3;

/// The shader's fixed light array length.
pub const MAX_LIGHTS: usize = 8;

/// Distance falloff `1 / (constant + linear·d + quadratic·d²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attenuation {
    /// The constant term; 1 with the others 0 means no falloff.
    pub constant: f32,
    /// The term proportional to distance.
    pub linear: f32,
    /// The term proportional to distance squared.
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

/// Where a light is and which way it shines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// Light from one point in all directions.
    Point {
        /// Where the light is, in world space.
        position: Vec3,
        /// Falloff with distance.
        attenuation: Attenuation,
    },
    /// `direction` is where the light travels (from the light towards the scene).
    Directional {
        /// Unit direction the light travels in, world space.
        direction: Vec3,
    },
    /// A point light restricted to a cone; full intensity inside `inner`, none outside `outer`
    /// (half-angles, radians), smooth in between.
    Spot {
        /// Where the light is, in world space.
        position: Vec3,
        /// Unit axis of the cone, the way the light travels.
        direction: Vec3,
        /// Half-angle of the fully lit core, radians.
        inner: f32,
        /// Half-angle beyond which nothing is lit, radians.
        outer: f32,
        /// Falloff with distance.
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
    /// Whether the light renders a shadow map and its receivers look it up.
    pub enabled: bool,
    /// Constant depth offset towards the light, in shadow-map texels.
    pub bias: f32,
    /// Offset per unit of `tan θ` and of the filter's reach, in texels: grazing light needs more.
    pub slope_bias: f32,
    /// Offset along the geometric normal, in texels, applied before the lookup.
    pub normal_offset: f32,
    /// The light's radius in world units (a directional light's: the tangent of its angular
    /// radius), from which the `pcss` filter widens penumbrae; other filters ignore it.
    pub size: f32,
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
        size: 0.1,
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

/// One light: its kind and placement, and its colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// Where the light is and which way it shines.
    pub kind: LightKind,
    /// Linear RGB colour, already multiplied by intensity.
    pub color: Vec3,
    /// Off unless asked for (a scene file's `shadows = true`, `--shadows on`, a preset).
    pub shadow: ShadowSettings,
}

impl Light {
    /// A point light at `position` with no falloff.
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

    /// A directional light travelling along `direction` (normalised here).
    pub fn directional(direction: Vec3, color: Vec3) -> Self {
        Self {
            kind: LightKind::Directional {
                direction: direction.normalize(),
            },
            color,
            shadow: ShadowSettings::DEFAULT,
        }
    }

    /// A spot light at `position` along `direction` (normalised here), cone half-angles `inner` and
    /// `outer` in radians, with no falloff.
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

    /// The same light with falloff `a`; directional lights have none and are returned unchanged.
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
