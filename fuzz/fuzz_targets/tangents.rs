//! What `relief tangents` does with a model: `load::load_model` with tangents as supplied,
//! `tangents::report_for` on every mesh, and for glTF `load::glb_with_tangents`, whose output
//! must load again with tangents on every primitive it wrote.
//!
//! Input: a selector byte (bits 0–1: `.obj`, `.gltf`, `.glb`; bit 2: per-triangle instead of
//! MikkTSpace), the model, then optionally `COMPANION` and its MTL library `model.mtl` or
//! buffer `model.bin`.

#![no_main]

use libfuzzer_sys::fuzz_target;
use relief_core::load::{LoadOptions, glb_with_tangents, load_model};
use relief_core::tangents::{TangentMethod, TangentPolicy, report_for};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    relief_fuzz::write_fixtures();
    let (model, companion) = relief_fuzz::split_at_marker(rest, relief_fuzz::COMPANION);
    let ext = ["obj", "gltf", "glb", "gltf"][usize::from(selector & 3)];
    relief_fuzz::write_scratch(if ext == "obj" { "model.mtl" } else { "model.bin" }, companion);
    let path = relief_fuzz::write_scratch(&format!("model.{ext}"), model);
    let method = if selector & 4 == 0 {
        TangentMethod::MikkTSpace
    } else {
        TangentMethod::PerTriangle
    };
    let opts = LoadOptions {
        tangents: TangentPolicy::AsSupplied,
        ..relief_fuzz::load_options()
    };
    let Ok(loaded) = load_model(&path, &opts) else {
        return;
    };
    for o in &loaded.objects {
        if let Ok(summary) = report_for(&o.mesh, method) {
            let r = summary.report;
            assert_eq!(r.positive_w + r.negative_w, r.vertices, "{r}");
            assert_eq!(r.triangles, o.mesh.triangle_count());
            if let Some(s) = summary.supplied_vs_regenerated {
                let ok = |x: f32| (0.0..=180.0).contains(&x);
                assert!(ok(s.median_deg) && ok(s.p99_deg) && ok(s.max_deg), "{s}");
            }
        }
    }
    if ext == "obj" {
        return;
    }
    if let Ok(written) = glb_with_tangents(&path, &opts, method) {
        let out = relief_fuzz::write_scratch("written.glb", &written.bytes);
        let again = load_model(&out, &opts)
            .unwrap_or_else(|e| panic!("the written GLB does not load: {e}"));
        if written.warnings.is_empty() && written.primitives_written == again.objects.len() {
            for o in &again.objects {
                assert!(o.mesh.tangents.is_some(), "{} lost its tangents", o.name);
            }
        }
    }
});
