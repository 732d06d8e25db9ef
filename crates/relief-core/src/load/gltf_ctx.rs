//! What the parts of one glTF load share: the document, its buffers and decoded images, the
//! textures, materials and meshes made so far, and how its elements are named in errors.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use glam::{Quat, Vec3};

use super::images::Decoded;
use super::paths::AssetRoot;
use super::{LoadError, LoadOptions, Warnings};
use crate::maps::MapSlot;
use crate::material::Material;
use crate::mesh::Mesh;
use crate::texture::{ColorSpace, Texture};

/// Shared state of one glTF load.
pub(crate) struct Ctx<'a> {
    pub path: &'a Path,
    pub file: String,
    pub root: &'a AssetRoot,
    pub opts: &'a LoadOptions,
    pub doc: &'a gltf::Document,
    pub buffers: Vec<Vec<u8>>,
    pub warnings: Warnings,
    pub images: HashMap<usize, Decoded>,
    pub textures: HashMap<(usize, ColorSpace), Arc<Texture>>,
    pub materials: HashMap<Option<usize>, GltfMaterial>,
    /// By mesh, primitive, whether mirrored, and the bits of the morph weights it is shown at.
    pub meshes: HashMap<MeshKey, Arc<Mesh>>,
    /// The animated nodes' poses at the chosen moment; empty without one.
    pub poses: Poses,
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

/// How an image is named in messages: its name, else its file, else its index.
pub(crate) fn image_name(image: &gltf::Image) -> String {
    match (image.name(), image.source()) {
        (Some(name), _) => format!("{} ({})", image.index(), crate::text::quoted(name)),
        (None, gltf::image::Source::Uri { uri, .. }) if !uri.starts_with("data:") => {
            format!("{} ({})", image.index(), crate::text::quoted(uri))
        }
        _ => image.index().to_string(),
    }
}

/// What an animation sets on one node; the rest stays as the file has it.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct NodePose {
    pub translation: Option<Vec3>,
    pub rotation: Option<Quat>,
    pub scale: Option<Vec3>,
    pub weights: Option<Vec<f32>>,
}

/// The animated nodes' poses, by node index.
pub(crate) type Poses = HashMap<usize, NodePose>;

/// What a built mesh depends on, so that nodes sharing a glTF mesh share its build.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) struct MeshKey {
    pub mesh: usize,
    pub primitive: usize,
    /// Built with the mirror of its node baked in.
    pub mirrored: bool,
    /// The morph weights' bits.
    pub shape: Vec<u32>,
    /// Posed by this skin.
    pub skin: Option<usize>,
}

/// A converted material with the UV set its textures read.
#[derive(Debug, Clone)]
pub(crate) struct GltfMaterial {
    pub material: Material,
    pub uv_set: u32,
    /// Its maps that read another UV set through the same transform: drawn only on a
    /// primitive whose two sets hold the same UVs.
    pub other_sets: Vec<OtherSet>,
}

/// A material's map on another UV set than its others.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OtherSet {
    pub slot: MapSlot,
    /// Its glTF name in messages ("occlusion").
    pub name: &'static str,
    pub set: u32,
}
