//! What a generated material is made from beyond its kind and seed: the size (any `W × H`),
//! the pattern's own parameters, and how the normals are written.
//!
//! Every default reproduces the material as it was generated before these parameters existed,
//! bit for bit: the default scene and the reference images are made from them.

use super::ProceduralKind;
use crate::bake::BitDepth;
use crate::material::NormalConvention;

/// The parameters of a pattern. Lengths are in UV units (a fraction of the texture's side);
/// counts are per texture, so every value keeps the texture seamless. Each field applies to
/// the kinds its documentation names; [`PatternParams::check`] refuses the others.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatternParams {
    /// Bricks: courses of bricks from top to bottom (10). Rivets: panels per side (2).
    /// Tiles: tiles per side (4). Cobblestones: stones per side (7).
    pub count: u32,
    /// Bricks: bricks per course (4); with `count` this sets the brick's size and shape.
    pub per_row: u32,
    /// Width of the joint between elements: bricks' mortar (0.0055), tiles' grout (0.004),
    /// the gap between cobblestones (0.006), rivets' panel seams (0.005).
    pub joint: f32,
    /// Width of the rounded edge from joint to top: bricks 0.010, tiles 0.008.
    pub bevel: f32,
    /// Multiplies the amplitude of the surface noise (grain, wobbly edges, mottling): 0 gives
    /// smooth tops, 2 twice as rough. Default 1.
    pub roughness: f32,
    /// Rivets: rivets along each side of a panel (8), which sets their spacing.
    pub rivets: u32,
}

impl PatternParams {
    /// The parameters `kind` is generated with unless told otherwise.
    pub fn defaults(kind: ProceduralKind) -> Self {
        let (count, joint, bevel) = match kind {
            ProceduralKind::Bricks => (10, 0.0055, 0.010),
            ProceduralKind::Tiles => (4, 0.004, 0.008),
            ProceduralKind::Cobblestones => (7, 0.006, 0.0),
            ProceduralKind::Rivets => (2, 0.005, 0.0),
        };
        Self {
            count,
            per_row: 4,
            joint,
            bevel,
            roughness: 1.0,
            rivets: 8,
        }
    }

    /// Which parameters `kind` reads, by their command-line names.
    pub fn names(kind: ProceduralKind) -> &'static [&'static str] {
        match kind {
            ProceduralKind::Bricks => &["count", "per-row", "joint", "bevel", "roughness"],
            ProceduralKind::Tiles => &["count", "joint", "bevel", "roughness"],
            ProceduralKind::Cobblestones => &["count", "joint", "roughness"],
            ProceduralKind::Rivets => &["count", "joint", "roughness", "rivets"],
        }
    }

    /// Refuses values that would give no pattern: counts of zero (or over 1024), joints and
    /// bevels outside `[0, 0.25)`, roughness outside `[0, 10]`.
    pub fn check(&self) -> Result<(), ParamError> {
        let count = |name: &'static str, v: u32| {
            if (1..=1024).contains(&v) {
                Ok(())
            } else {
                Err(ParamError {
                    name,
                    value: v.to_string(),
                    range: "1 to 1024",
                })
            }
        };
        let length = |name: &'static str, v: f32| {
            if (0.0..0.25).contains(&v) {
                Ok(())
            } else {
                Err(ParamError {
                    name,
                    value: v.to_string(),
                    range: "0 to 0.25 (a fraction of the texture's side)",
                })
            }
        };
        count("count", self.count)?;
        count("per-row", self.per_row)?;
        count("rivets", self.rivets)?;
        length("joint", self.joint)?;
        length("bevel", self.bevel)?;
        if !(0.0..=10.0).contains(&self.roughness) {
            return Err(ParamError {
                name: "roughness",
                value: self.roughness.to_string(),
                range: "0 to 10",
            });
        }
        Ok(())
    }
}

/// A pattern parameter out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--{name} {value} must be within {range}")]
pub struct ParamError {
    /// The parameter's command-line name.
    pub name: &'static str,
    /// The value given.
    pub value: String,
    /// What it may be.
    pub range: &'static str,
}

/// Everything one generated material depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recipe {
    /// The pattern.
    pub kind: ProceduralKind,
    /// Width in texels (at least 1).
    pub width: u32,
    /// Height in texels (at least 1).
    pub height: u32,
    /// Same seed, same textures.
    pub seed: u64,
    /// The pattern's parameters.
    pub params: PatternParams,
    /// Which way the normal map's green channel points.
    pub convention: NormalConvention,
    /// Bits per channel of the normal map (the height map is always 16-bit).
    pub bits: BitDepth,
}

impl Recipe {
    /// `kind` at `size × size` from `seed`, with the default parameters, 8-bit OpenGL normals:
    /// what [`super::generate`] makes.
    pub fn new(kind: ProceduralKind, size: u32, seed: u64) -> Self {
        Self {
            kind,
            width: size.max(1),
            height: size.max(1),
            seed,
            params: PatternParams::defaults(kind),
            convention: NormalConvention::OpenGl,
            bits: BitDepth::Eight,
        }
    }

    /// The same recipe at `width × height`.
    pub fn sized(self, width: u32, height: u32) -> Self {
        Self {
            width: width.max(1),
            height: height.max(1),
            ..self
        }
    }
}
