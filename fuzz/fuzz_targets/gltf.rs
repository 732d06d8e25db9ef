//! The glTF loader (`relief_core::load::load_model` on `.gltf` and `.glb` files).
//!
//! Input: a selector byte (even: `.gltf`, odd: `.glb`), the file, then optionally `COMPANION`
//! and the external buffer `model.bin`. The scratch folder also holds `tex.png`.

#![no_main]

use libfuzzer_sys::fuzz_target;
use relief_core::load::load_model;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    relief_fuzz::write_fixtures();
    let (file, bin) = relief_fuzz::split_at_marker(rest, relief_fuzz::COMPANION);
    relief_fuzz::write_scratch("model.bin", bin);
    let name = if selector % 2 == 0 {
        "model.gltf"
    } else {
        "model.glb"
    };
    let path = relief_fuzz::write_scratch(name, file);
    if let Ok(loaded) = load_model(&path, &relief_fuzz::load_options()) {
        relief_fuzz::check_scene(&loaded.into_scene());
    }
});
