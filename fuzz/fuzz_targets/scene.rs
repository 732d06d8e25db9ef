//! The TOML scene-file loader (`relief_core::load::load_scene_file`).
//!
//! Input: the scene file's text. The scratch folder holds `tex.png`, `grey.png`, `quad.obj`
//! and `quad.glb` for it to name.

#![no_main]

use libfuzzer_sys::fuzz_target;
use relief_core::load::load_scene_file;

fuzz_target!(|data: &[u8]| {
    relief_fuzz::write_fixtures();
    let path = relief_fuzz::write_scratch("scene.toml", data);
    if let Ok(scene) = load_scene_file(&path, &relief_fuzz::load_options()) {
        relief_fuzz::check_scene(&scene);
    }
});
