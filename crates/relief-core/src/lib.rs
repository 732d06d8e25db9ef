//! relief-core: everything about lighting surface detail that needs no GPU.
//!
//! Meshes and primitives, cameras and lights, materials, scenes and presets, and the CPU
//! reference shading in [`shading`]: a twin of every WGSL function the renderer runs, used as
//! the test oracle for GPU output.

#![warn(missing_docs)]

pub mod assets;
pub mod bake;
pub mod budget;
pub mod camera;
pub mod choice;
pub mod color;
pub mod curvature;
pub mod doctor;
mod draw_order;
pub mod files;
pub mod fix;
pub mod image_diff;
pub mod light;
pub mod load;
pub mod maps;
pub mod material;
pub mod mesh;
pub mod orbit;
pub mod photo;
pub mod presets;
pub mod preview;
pub mod primitives;
pub mod procedural;
pub mod scene;
pub mod shading;
pub mod stats;
pub mod tangents;
pub mod text;
pub mod texture;

/// The vector and matrix types of relief's API, so callers use the very version it was built with.
pub use glam;
/// The image types relief reads and returns, so callers need not pin a matching version.
pub use image;

pub use camera::{Camera, Projection};
pub use choice::{Backend, Choice, ParseNameError, ShaderCompile, Toggle};
pub use light::{Attenuation, Light, LightKind, MAX_LIGHTS, ShadowSettings};
pub use maps::MapSlot;
pub use material::{LightingModel, Material, Silhouette, SpecularAa};
pub use mesh::{Mesh, MeshError};
pub use orbit::{NamedView, Orbit};
pub use scene::{
    DebugView, Object, OutputEncoding, RenderSettings, Scene, SceneError, ShadowFilter, TbnStrategy,
};
pub use tangents::{
    AngleStats, TangentError, TangentMethod, TangentPolicy, TangentReport, compare_tangents,
    ensure_tangents, generate_tangents,
};
pub use texture::{ColorSpace, Texels, Texture, TextureError, TextureRole};
