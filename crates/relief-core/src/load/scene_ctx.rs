//! What every part of a scene file's loading shares: the file being read, its asset root and
//! decoded images, and the checks that turn a bad number into an error naming its element.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use super::images::FileImages;
use super::paths::AssetRoot;
use super::{LoadError, LoadOptions};
use crate::procedural::{ProceduralKind, ProceduralMaterial};

pub(crate) struct Ctx<'a> {
    pub path: &'a Path,
    pub file: String,
    pub root: AssetRoot,
    pub opts: &'a LoadOptions,
    pub images: FileImages,
    /// Generated materials by `(kind, size, seed)`.
    pub procedural: HashMap<(ProceduralKind, u32, u64), Arc<ProceduralMaterial>>,
}

impl Ctx<'_> {
    pub(crate) fn invalid(
        &self,
        element: impl Into<String>,
        message: impl Into<String>,
    ) -> LoadError {
        LoadError::Invalid {
            file: self.file.clone(),
            element: element.into(),
            message: message.into(),
        }
    }
}

pub(crate) fn finite<const N: usize>(
    ctx: &Ctx,
    element: &str,
    key: &str,
    v: [f32; N],
) -> Result<[f32; N], LoadError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(ctx.invalid(element, format!("{key} must be finite")))
    }
}

pub(crate) fn positive(ctx: &Ctx, element: &str, key: &str, v: f32) -> Result<f32, LoadError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ctx.invalid(element, format!("{key} must be a positive number, not {v}")))
    }
}
