//! Where relief finds the LearnOpenGL test textures its presets reproduce.
//!
//! They are not redistributed with relief (CC BY-NC). `RELIEF_SHARED` names the folder that holds
//! `assets/learnopengl/`; without it relief looks in `../shared` beside its source tree.

use std::path::PathBuf;

/// The folder that holds `assets/learnopengl/` and `reference/`.
pub fn shared_dir() -> PathBuf {
    match std::env::var_os("RELIEF_SHARED") {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared"),
    }
}

/// The LearnOpenGL textures (`wood.png`, `brickwall*.jpg`, `bricks2*.jpg`).
pub fn learnopengl_dir() -> PathBuf {
    shared_dir().join("assets").join("learnopengl")
}
