//! The doctor's whole verdict on a file: what it looks like, what it was examined as, and the
//! findings.

use std::path::Path;

use super::{Finding, Looks, MapKind, classify, diagnose_height_map, diagnose_normal_map};
use crate::texture::{Texture, TextureError, TextureRole};

/// What [`examine_file`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Examination {
    /// What the texels look like.
    pub looks: Looks,
    /// What the map was checked as: the role asked for, else what it looks like (none for a
    /// colour photo, which is neither).
    pub kind: Option<MapKind>,
    /// The verdicts, one per check made.
    pub findings: Vec<Finding>,
}

impl Examination {
    /// How many findings ask for action.
    pub fn warnings(&self) -> usize {
        self.findings.iter().filter(|f| f.is_problem()).count()
    }
}

/// Loads `path` as linear data, classifies it, and diagnoses it as `role` or as what it looks
/// like. A colour photo is one warning unless a role is given.
pub fn examine_file(path: &Path, role: Option<MapKind>) -> Result<Examination, TextureError> {
    let texture = Texture::load_for(path, TextureRole::Data)?;
    Ok(examine(&texture, role))
}

/// Classifies `texture` and diagnoses it as `role` or as what it looks like; [`examine_file`] for a
/// file.
pub fn examine(texture: &Texture, role: Option<MapKind>) -> Examination {
    let looks = classify(texture);
    let kind = role.or(match looks {
        Looks::HeightMap => Some(MapKind::Height),
        Looks::NormalMap => Some(MapKind::Normal),
        Looks::ColourPhoto => None,
    });
    let mut findings = Vec::new();
    if looks == Looks::ColourPhoto {
        findings.push(Finding::ColourPhoto);
    }
    match kind {
        Some(MapKind::Normal) => findings.extend(diagnose_normal_map(texture)),
        Some(MapKind::Height) => findings.extend(diagnose_height_map(texture)),
        None => {
            let (_, non_finite) = super::finite(texture);
            if non_finite > 0 {
                findings.push(Finding::NonFinite { count: non_finite });
            }
        }
    }
    Examination {
        looks,
        kind,
        findings,
    }
}
