//! Mirrored UV islands with authored tangents (like Khronos' `NormalTangentMirrorTest`):
//! regeneration agrees with the authored frames, and a model written back with generated
//! tangents keeps them and everything else of the file.

use relief_core::load::{LoadOptions, glb_with_tangents, load_model};
use relief_core::tangents::{TangentMethod, TangentPolicy, compare_tangents, report_for};
use serde_json::json;

use crate::builders::{Gltf, Prim, glb_json, png};
use crate::tempdir;

fn as_supplied() -> LoadOptions {
    LoadOptions {
        tangents: TangentPolicy::AsSupplied,
        ..Default::default()
    }
}

fn mirror_model(prim: &Prim) -> Gltf {
    let mut g = Gltf::new();
    let p = prim.write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(json!({ "mesh": m, "name": "mirror" }), true);
    g
}

#[test]
fn stripped_tangents_regenerate_within_a_degree_with_every_handedness_kept() {
    let dir = tempdir();
    let path = mirror_model(&Prim::mirror_islands(16, 8, false)).write_glb(dir.path(), "mirror");
    let loaded = load_model(&path, &as_supplied()).unwrap();
    let mesh = &loaded.objects[0].mesh;
    assert!(mesh.tangents.is_some(), "the authored tangents load");
    // report_for regenerates from the mesh without its tangents, then compares.
    let summary = report_for(mesh, TangentMethod::MikkTSpace).unwrap();
    let s = summary.supplied_vs_regenerated.unwrap();
    assert!(s.median_deg < 1.0, "{s}");
    assert_eq!(s.handedness_agreement_percent(), 100.0, "{s}");
    assert_eq!(s.compared, mesh.vertex_count());
    let r = summary.report;
    assert_eq!((r.positive_w, r.negative_w), (17 * 9, 17 * 9), "{r}");
    assert_eq!(r.split_vertices, 0, "separate islands need no split");
    // The worst faces are listed, worst first, and are no worse than the maximum.
    assert_eq!(summary.worst_faces.len(), 5);
    assert!((summary.worst_faces[0].max_deg - s.max_deg).abs() < 1e-4);
    assert!(
        summary
            .worst_faces
            .windows(2)
            .all(|w| w[0].max_deg >= w[1].max_deg)
    );
}

#[test]
fn a_model_written_back_reloads_with_its_tangents_and_keeps_the_rest() {
    let dir = tempdir();
    // Welded seam and no tangents: generation splits the seam vertices, so every attribute
    // must follow the new vertex order.
    let mut prim = Prim::mirror_islands(8, 4, true);
    let authored = prim.tangents.take();
    prim.uv1 = prim.uv0.clone();
    let mut g = Gltf::new();
    std::fs::write(dir.path().join("n.png"), png(1, 1, &[128, 128, 255, 255])).unwrap();
    let image = g.image_uri("n.png");
    let texture = g.texture(image);
    prim.material = Some(g.material(json!({
        "name": "painted", "normalTexture": { "index": texture },
        "extensions": { "EXT_example_unknown": { "answer": 42 } }
    })));
    let p = prim.write(&mut g);
    let m = g.mesh(vec![p]);
    g.node(
        json!({ "mesh": m, "name": "mirror", "extras": { "kept": true } }),
        true,
    );
    g.extension_used("EXT_example_unknown");
    let path = g.write_gltf(dir.path(), "mirror", crate::builders::BufferMode::External);

    let written = glb_with_tangents(&path, &as_supplied(), TangentMethod::MikkTSpace).unwrap();
    assert_eq!(written.primitives_written, 1);
    assert_eq!(written.normals_generated, 0);
    assert!(written.warnings.is_empty(), "{:?}", written.warnings);
    let out = dir.path().join("out.glb");
    std::fs::write(&out, &written.bytes).unwrap();

    let json = glb_json(&written.bytes);
    assert_eq!(json["nodes"][0]["extras"]["kept"], json!(true));
    assert_eq!(json["materials"][0]["name"], json!("painted"));
    assert_eq!(
        json["materials"][0]["extensions"]["EXT_example_unknown"]["answer"],
        json!(42)
    );
    assert!(
        json["extensionsUsed"]
            .as_array()
            .unwrap()
            .contains(&json!("EXT_example_unknown"))
    );
    assert!(
        json["images"][0].get("uri").is_none(),
        "the image is embedded"
    );
    assert_eq!(json["images"][0]["mimeType"], json!("image/png"));
    let attrs = &json["meshes"][0]["primitives"][0]["attributes"];
    for a in ["POSITION", "NORMAL", "TEXCOORD_0", "TEXCOORD_1", "TANGENT"] {
        assert!(attrs.get(a).is_some(), "{a} missing: {attrs}");
    }

    // Reloaded, the tangents are the file's (none generated) and equal those generated in
    // memory corner by corner: positions, UVs and tangents all followed the split.
    let reloaded = load_model(&out, &as_supplied()).unwrap();
    let mesh = &reloaded.objects[0].mesh;
    assert!(mesh.tangents.is_some(), "tangents kept on reload");
    let original = load_model(&path, &as_supplied()).unwrap();
    let mut generated = (*original.objects[0].mesh).clone();
    let report =
        relief_core::tangents::generate_tangents(&mut generated, TangentMethod::MikkTSpace)
            .unwrap();
    assert_eq!(report.split_vertices, 5, "the welded seam column splits");
    assert_eq!(mesh.vertex_count(), generated.vertex_count());
    let s = compare_tangents(&generated, mesh).unwrap();
    assert!(s.max_deg < 1e-4 && s.handedness_mismatches == 0, "{s}");
    for (&i, &j) in generated.indices.iter().zip(&mesh.indices) {
        assert_eq!(generated.uvs[i as usize], mesh.uvs[j as usize]);
    }

    // Against the authored frames: still within a degree, every handedness agreeing, once the
    // authored tangents are laid out as the split mesh is (seam corners take their face's).
    let mut with_authored = prim.clone();
    with_authored.tangents = authored;
    with_authored.material = None;
    let welded_path = mirror_model(&with_authored).write_glb(dir.path(), "authored");
    let authored_mesh = &load_model(&welded_path, &as_supplied()).unwrap().objects[0].mesh;
    let mut stats = Vec::new();
    for (c, &j) in mesh.indices.iter().enumerate() {
        let a = authored_mesh.tangents.as_ref().unwrap()[authored_mesh.indices[c] as usize];
        let b = mesh.tangents.as_ref().unwrap()[j as usize];
        let face_right = generated.positions[generated.indices[c - c % 3] as usize].x
            + generated.positions[generated.indices[c - c % 3 + 1] as usize].x
            + generated.positions[generated.indices[c - c % 3 + 2] as usize].x
            > 0.0;
        // The welded authored seam vertex carries the left half's frame; the right half's
        // corners there are compared with the right half's frame.
        let a = if face_right && a.w < 0.0 {
            glam::Vec4::new(-a.x, a.y, -a.z, 1.0)
        } else {
            a
        };
        stats.push((a, b));
    }
    let s = relief_core::AngleStats::from_pairs(stats);
    assert!(s.median_deg < 1.0, "{s}");
    assert_eq!(s.handedness_mismatches, 0, "{s}");
}
