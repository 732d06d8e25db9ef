//! Scene files that name models (`relief_core::load::load_scene_file`): the scene's text and a
//! model of its own, beside the usual fixtures.
//!
//! Input: a selector byte (bits 0–1: the model is `model.obj`, `model.gltf` or `model.glb`),
//! the scene file's text, `COMPANION`, then the model's bytes. A second `COMPANION` splits off
//! the model's MTL library (`model.mtl`) or buffer (`model.bin`).

#![no_main]

use libfuzzer_sys::fuzz_target;
use relief_core::load::load_scene_file;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    relief_fuzz::write_fixtures();
    let (scene, files) = relief_fuzz::split_at_marker(rest, relief_fuzz::COMPANION);
    let (model, companion) = relief_fuzz::split_at_marker(files, relief_fuzz::COMPANION);
    let ext = ["obj", "gltf", "glb", "obj"][usize::from(selector & 3)];
    relief_fuzz::write_scratch(if ext == "obj" { "model.mtl" } else { "model.bin" }, companion);
    relief_fuzz::write_scratch(&format!("model.{ext}"), model);
    let path = relief_fuzz::write_scratch("scene.toml", scene);
    if let Ok(scene) = load_scene_file(&path, &relief_fuzz::load_options()) {
        relief_fuzz::check_scene(&scene);
    }
});
