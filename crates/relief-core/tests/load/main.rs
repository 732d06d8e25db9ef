//! Loader tests: every model and scene file is written into a temporary folder by the test.

mod bad_input;
mod builders;
mod gltf;
mod gltf_animation;
mod gltf_maps;
mod gltf_mirror;
mod gltf_morph;
mod gltf_skin;
mod gltf_tangents;
mod models_in_scenes;
mod obj;
mod scene;
mod scene_paths;
mod vertex_colors;

use std::path::Path;

use relief_core::load::{LoadError, LoadOptions, LoadedScene, load_model};

pub fn load(path: &Path) -> LoadedScene {
    load_model(path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

pub fn load_err(path: &Path) -> LoadError {
    match load_model(path, &LoadOptions::default()) {
        Ok(_) => panic!("{} loaded but should not", path.display()),
        Err(e) => e,
    }
}

/// The message and its causes, as the binary prints them.
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text = format!("{text}: {c}");
        cause = c.source();
    }
    text
}

pub fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}
