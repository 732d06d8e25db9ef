//! Loading models (glTF 2.0, Wavefront OBJ/MTL) and relief's TOML scene files.
//!
//! * [`load_model`] reads `.gltf`, `.glb` or `.obj` into a [`LoadedScene`]: objects with world
//!   transforms and materials, and the file's lights and camera where it has them.
//! * [`load_scene_file`] reads a `.toml` scene (see `examples/scenes/showcase.toml`) into a
//!   [`Scene`].
//! * [`open`] takes either and always gives a [`Scene`].
//! * [`glb_with_tangents`] writes a glTF model back as GLB with generated tangents.
//!
//! Every file is untrusted: paths inside it may not leave the folder of the file that was
//! opened (see [`LoadOptions::allow_outside_paths`]), images are decoded under size limits, and
//! no input makes a loader panic; each error names the file and, where there is one, the mesh,
//! primitive, node or line.
//!
//! UVs come out in relief's convention (`v` up, textures with `VOrigin::Bottom`), whatever the
//! file's convention. Every object whose material has a normal or height map gets tangents
//! (kept from the file or generated, per [`LoadOptions::tangents`]); other meshes may have
//! `tangents: None`. No object's transform has a negative determinant (mirrors are baked into
//! their meshes), so `B = w · cross(N, T)` holds in world space as it does in the file.

mod admit;
mod finite;
mod gltf;
mod gltf_animation;
mod gltf_ctx;
mod gltf_data;
mod gltf_document;
mod gltf_instancing;
mod gltf_material;
mod gltf_morph;
mod gltf_nodes;
mod gltf_skin;
mod gltf_write;
mod images;
mod mtl;
mod normals;
mod obj;
mod obj_check;
mod obj_material;
mod paths;
mod scene_ctx;
mod scene_file;
mod scene_material;
mod scene_object_material;
mod scene_pose;
mod scene_schema;

use std::path::Path;
use std::sync::Arc;

use glam::{Mat4, Vec3, Vec4};
use thiserror::Error;

use crate::camera::{Camera, Projection};
use crate::light::Light;
use crate::material::ParallaxMethod;
use crate::mesh::{Mesh, MeshError};
use crate::scene::{Object, Scene};
use crate::tangents::{TangentPolicy, ensure_tangents};

pub use gltf_write::{GlbWritten, glb_with_tangents};
pub use scene_file::load_scene_file;
pub use scene_material::MapSource;

/// Limits and permissions of a load.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadOptions {
    /// Let models and scenes name files outside the folder of the file opened (absolute paths,
    /// `..`). Off by default: a downloaded model must not read arbitrary files.
    pub allow_outside_paths: bool,
    /// Largest width or height of an image, in pixels.
    pub max_texture_dim: u32,
    /// Most bytes one image may take while it is decoded.
    pub max_texture_bytes: u64,
    /// Where a file has no normals, faces meeting at more than this angle keep a hard edge.
    pub crease_angle_deg: f32,
    /// Tangents of normal- or height-mapped meshes: the file's kept where it has them
    /// (MikkTSpace ones generated where not), or always regenerated.
    pub tangents: TangentPolicy,
    /// Pose glTF models at a moment of one of their animations instead of as their nodes
    /// stand.
    pub animation: Option<AnimationTime>,
}

/// A moment of a glTF animation to show a model at.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimationTime {
    /// The animation's name, or its index; `None` for the first.
    pub animation: Option<String>,
    /// Seconds from the animation's start; before its first key or after its last, each
    /// channel holds its first or last value.
    pub seconds: f32,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            allow_outside_paths: false,
            max_texture_dim: 16384,
            max_texture_bytes: 1 << 30,
            crease_angle_deg: 60.0,
            tangents: TangentPolicy::UseSupplied,
            animation: None,
        }
    }
}

/// Why a file could not be loaded. Each message is one line naming the file; a `source` is
/// not repeated in it (error chains print it after the message).
#[derive(Debug, Error)]
pub enum LoadError {
    /// A file could not be read.
    #[error("cannot read {path}")]
    Io {
        /// The file, as shown in messages.
        path: String,
        /// The I/O failure.
        source: std::io::Error,
    },
    /// The file's extension names no format this loader reads.
    #[error("{path}: unknown file type (expected {expected})")]
    UnknownFormat {
        /// The file, as shown in messages.
        path: String,
        /// The extensions that are read, for the message.
        expected: &'static str,
    },
    /// A file refers to a path outside the asset folder, which is refused unless allowed explicitly
    /// so a scene cannot read arbitrary files.
    #[error(
        "{file}: {reference} is outside the asset folder {root} (use --allow-outside-paths to load it)"
    )]
    OutsideAssetFolder {
        /// The file holding the reference.
        file: String,
        /// The path as the file writes it.
        reference: String,
        /// The asset folder references must stay inside.
        root: String,
    },
    /// A file refers to a texture, buffer or material file that does not exist.
    #[error("{file}: missing {what} {reference} (looked for {path})")]
    Missing {
        /// The file holding the reference.
        file: String,
        /// What kind of file was referred to, for the message.
        what: &'static str,
        /// The path as the file writes it.
        reference: String,
        /// Where it was looked for, after resolving against the referring file.
        path: String,
    },
    /// The file is not well-formed in its own format (bad JSON, a malformed OBJ line).
    #[error("{file}: {message}")]
    Format {
        /// The file at fault.
        file: String,
        /// What the parser found wrong.
        message: String,
    },
    /// The file is well-formed but one element of it is unusable (a bad index, a value out of
    /// range).
    #[error("{file}: {element}: {message}")]
    Invalid {
        /// The file at fault.
        file: String,
        /// The element, as the file names or numbers it.
        element: String,
        /// What is wrong with it.
        message: String,
    },
    /// A mesh the file describes fails relief's mesh checks.
    #[error("{file}: {element}")]
    Mesh {
        /// The file at fault.
        file: String,
        /// The mesh or primitive, as the file names or numbers it.
        element: String,
        /// The failed check.
        source: MeshError,
    },
    /// An image the file refers to or embeds cannot be used as a texture.
    #[error("{file}: image {image}: {message}")]
    Image {
        /// The file at fault.
        file: String,
        /// The image, by its URI or index.
        image: String,
        /// Why it cannot be used.
        message: String,
    },
    /// The file uses a feature relief does not read yet; refused rather than rendered wrongly.
    #[error("{file}: not supported yet: {what}")]
    Unsupported {
        /// The file at fault.
        file: String,
        /// The feature.
        what: String,
    },
}

/// What a model file holds, in world space.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadedScene {
    /// Every mesh primitive, with its world transform and material.
    pub objects: Vec<Object>,
    /// The name the file gives each object's material, index for index with `objects` (glTF:
    /// the material's name or `material N`, `default` where a primitive has none; OBJ: the MTL
    /// name, `default` without one). Scene files override models' materials by these names.
    pub material_names: Vec<String>,
    /// The file's punctual lights, in world space.
    pub lights: Vec<Light>,
    /// The file's camera, if it defines one.
    pub camera: Option<Camera>,
    /// Everything that was ignored or approximated, one line each (also logged).
    pub warnings: Vec<String>,
}

impl LoadedScene {
    /// A scene showing everything loaded: the file's camera or one framing the objects, and
    /// the file's lights or, when it has none, a light from behind the camera.
    pub fn into_scene(self) -> Scene {
        let mut scene = Scene::new(Camera::learnopengl());
        scene.objects = self.objects;
        scene.camera = self.camera.unwrap_or_else(|| framing_camera(&scene));
        scene.lights = self.lights;
        if scene.lights.is_empty() {
            let cam = &scene.camera;
            let over_shoulder = cam.position + (cam.up - cam.forward()) * cam_distance(cam) * 0.5;
            log::warn!("the model has no lights: adding a point light behind the camera");
            scene.lights.push(Light::point(over_shoulder, Vec3::ONE));
        }
        scene
    }
}

fn cam_distance(cam: &Camera) -> f32 {
    (cam.target - cam.position).length().max(1e-3)
}

/// A 45° camera in front of (+Z) and a little above the scene, far enough to see all of it.
pub(crate) fn framing_camera(scene: &Scene) -> Camera {
    let Some((lo, hi)) = scene.bounds() else {
        return Camera::learnopengl();
    };
    let centre = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-3);
    let fov_y = 45f32.to_radians();
    let distance = radius / (fov_y * 0.5).sin();
    let position = centre + Vec3::new(0.0, 0.35, 1.0).normalize() * distance;
    Camera::look_at(
        position,
        centre,
        Projection::Perspective {
            fov_y,
            near: (distance - radius).max(distance * 1e-3),
            far: distance + radius * 2.0,
        },
    )
}

/// Reads a `.gltf`, `.glb` or `.obj` model.
pub fn load_model(path: &Path, opts: &LoadOptions) -> Result<LoadedScene, LoadError> {
    let root = paths::AssetRoot::for_file(path, opts.allow_outside_paths)?;
    load_model_in(path, &root, opts)
}

/// Reads a scene file or a model, whichever `path` names.
///
/// ```
/// use relief_core::load::{LoadOptions, open};
///
/// let dir = std::env::temp_dir().join(format!("relief-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// let path = dir.join("ball.toml");
/// std::fs::write(&path, "[[lights]]\nkind = \"point\"\nposition = [1.0, 2.0, 3.0]\n\n\
///                        [[objects]]\nprimitive = \"sphere\"\n")?;
/// let scene = open(&path, &LoadOptions::default())?;
/// assert_eq!((scene.objects.len(), scene.lights.len()), (1, 1));
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn open(path: &Path, opts: &LoadOptions) -> Result<Scene, LoadError> {
    let scene = match extension(path).as_deref() {
        Some("toml") => load_scene_file(path, opts)?,
        Some("gltf" | "glb" | "obj") => load_model(path, opts)?.into_scene(),
        _ => {
            return Err(LoadError::UnknownFormat {
                path: path.display().to_string(),
                expected: ".gltf, .glb, .obj or .toml",
            });
        }
    };
    // A blank image that exits 0 would pass for a render. (A model with only lights or a
    // camera may still be part of a scene file, next to objects that draw.)
    if !scene.objects.iter().any(|o| o.mesh.has_area()) {
        return Err(LoadError::Format {
            file: path.display().to_string(),
            message: "no triangles to draw (points, lines, triangles of no area and nodes of \
                      zero scale are not drawn)"
                .to_owned(),
        });
    }
    Ok(scene)
}

fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

pub(crate) fn load_model_in(
    path: &Path,
    root: &paths::AssetRoot,
    opts: &LoadOptions,
) -> Result<LoadedScene, LoadError> {
    let mut scene = match extension(path).as_deref() {
        Some("gltf") | Some("glb") => self::gltf::load(path, root, opts),
        Some("obj") => obj::load(path, root, opts).map(|mut scene| {
            if opts.animation.is_some() {
                scene.warnings.push(format!(
                    "{}: OBJ has no animations; shown as it is",
                    path.display()
                ));
            }
            scene
        }),
        Some("toml") => Err(LoadError::UnknownFormat {
            path: path.display().to_string(),
            expected: ".gltf, .glb or .obj: a scene file cannot be a model",
        }),
        _ => Err(LoadError::UnknownFormat {
            path: path.display().to_string(),
            expected: ".gltf, .glb or .obj",
        }),
    }?;
    finite::check(&scene, &path.display().to_string())?;
    ensure_mapped_tangents(&mut scene.objects, opts.tangents, path)?;
    // A model file cannot choose a parallax method; its height maps get the default one.
    let mut logged = false;
    for o in &mut scene.objects {
        let m = &mut o.material;
        if m.height_map.is_some() && m.parallax.method == ParallaxMethod::None {
            m.parallax.method = ParallaxMethod::FOR_SUPPLIED_HEIGHT;
            if !logged {
                log_supplied_height(&path.display().to_string());
                logged = true;
            }
        }
    }
    Ok(scene)
}

/// Says that a supplied height map turned parallax on, and how to change that.
pub(crate) fn log_supplied_height(what: &str) {
    log::info!(
        "{what}: height map supplied, so parallax {} is on (choose another with --parallax \
         METHOD or a scene material's parallax.method; off with --parallax none)",
        format!("{:?}", ParallaxMethod::FOR_SUPPLIED_HEIGHT).to_lowercase()
    );
}

/// Gives every normal- or height-mapped object tangents, once per shared mesh, in parallel.
pub(crate) fn ensure_mapped_tangents(
    objects: &mut [Object],
    policy: TangentPolicy,
    path: &Path,
) -> Result<(), LoadError> {
    use rayon::prelude::*;
    if policy == TangentPolicy::AsSupplied {
        return Ok(());
    }
    let mapped = |o: &Object| o.material.normal_map.is_some() || o.material.height_map.is_some();
    let mut todo: Vec<(usize, Arc<Mesh>)> = Vec::new();
    for (i, o) in objects.iter().enumerate().filter(|(_, o)| mapped(o)) {
        let needed = o.mesh.tangents.is_none() || matches!(policy, TangentPolicy::Regenerate(_));
        if needed && !todo.iter().any(|(_, m)| Arc::ptr_eq(m, &o.mesh)) {
            todo.push((i, o.mesh.clone()));
        }
    }
    // (mesh before, mesh with tangents)
    type Replaced = (Arc<Mesh>, Arc<Mesh>);
    let done: Vec<Result<Replaced, LoadError>> = todo
        .par_iter()
        .map(|(i, old)| {
            let mut mesh = (**old).clone();
            ensure_tangents(&mut mesh, policy).map_err(|e| LoadError::Invalid {
                file: path.display().to_string(),
                element: format!("object {i} ({})", objects[*i].name),
                message: format!("tangents: {e}"),
            })?;
            Ok((old.clone(), Arc::new(mesh)))
        })
        .collect();
    for d in done {
        let (old, new) = d?;
        for o in objects.iter_mut().filter(|o| Arc::ptr_eq(&o.mesh, &old)) {
            o.mesh = new.clone();
        }
    }
    Ok(())
}

/// Reads a whole file, naming it in the error.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, LoadError> {
    crate::files::read_input(path).map_err(|source| LoadError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Warnings of one load: each logged once and kept for the caller.
#[derive(Debug, Default)]
pub(crate) struct Warnings {
    list: Vec<String>,
    seen: std::collections::HashSet<String>,
}

impl Warnings {
    pub(crate) fn push(&mut self, message: String) {
        let message = crate::text::one_line(&message);
        if self.seen.insert(message.clone()) {
            log::warn!("{message}");
            self.list.push(message);
        }
    }

    pub(crate) fn into_vec(self) -> Vec<String> {
        self.list
    }
}

/// Applies `x → −x` to a mesh. Paired with multiplying its transform by the same mirror, the
/// world is unchanged and the transform loses its negative determinant.
pub(crate) fn bake_mirror(mesh: &mut Mesh) {
    let flip = |v: &mut Vec3| v.x = -v.x;
    mesh.positions.iter_mut().for_each(flip);
    mesh.normals.iter_mut().for_each(flip);
    if let Some(t) = mesh.tangents.as_mut() {
        // Wanted: B' = S·B. But w'·cross(S·N, S·T) = −w'·S·cross(N, T) for the mirror S, so w' = −w.
        t.iter_mut()
            .for_each(|t| *t = Vec4::new(-t.x, t.y, t.z, -t.w));
    }
    // Mirroring turns counter-clockwise triangles clockwise.
    for tri in mesh.indices.chunks_exact_mut(3) {
        tri.swap(1, 2);
    }
}

/// Gives a mirrored object (negative determinant) an unmirrored transform and a mirrored mesh,
/// so that front faces stay counter-clockwise and `B = w · cross(N, T)` stays right in world
/// space, for renderers and tangent generators alike.
pub(crate) fn unmirror(object: &mut Object) {
    if object.transform.determinant() < 0.0 {
        bake_mirror(Arc::make_mut(&mut object.mesh));
        object.transform *= Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
    }
}
