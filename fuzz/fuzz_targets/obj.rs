//! The OBJ and MTL loaders (`relief_core::load::load_model` on a `.obj`).
//!
//! Input: the OBJ text, then optionally `COMPANION` and the MTL library `model.mtl`. The
//! scratch folder also holds `tex.png` and `grey.png` for `map_*` lines to name.

#![no_main]

use libfuzzer_sys::fuzz_target;
use relief_core::load::load_model;

fuzz_target!(|data: &[u8]| {
    relief_fuzz::write_fixtures();
    let (obj, mtl) = relief_fuzz::split_at_marker(data, relief_fuzz::COMPANION);
    relief_fuzz::write_scratch("model.mtl", mtl);
    let path = relief_fuzz::write_scratch("model.obj", obj);
    if let Ok(loaded) = load_model(&path, &relief_fuzz::load_options()) {
        relief_fuzz::check_scene(&loaded.into_scene());
    }
});
