//! glTF occlusion and emission: loaded into the occlusion and emissive map slots.

use glam::Vec3;
use relief_core::MapSlot;
use relief_core::texture::ColorSpace;
use serde_json::json;

use crate::builders::{Gltf, Prim, png};
use crate::{load, tempdir};

fn grey(v: u8) -> Vec<u8> {
    png(1, 1, &[v, v, v, 255])
}

#[test]
fn occlusion_and_emission_are_loaded_with_their_factors() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let ao = g.image_in_buffer(&grey(64));
    let glow = g.image_in_buffer(&grey(200));
    let ao_tex = g.texture(ao);
    let glow_tex = g.texture(glow);
    g.extension_used("KHR_materials_emissive_strength");
    let mat = g.material(json!({
        "occlusionTexture": { "index": ao_tex, "strength": 0.75 },
        "emissiveTexture": { "index": glow_tex },
        "emissiveFactor": [1.0, 0.5, 0.25],
        "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 4.0 } }
    }));
    let prim = Prim {
        material: Some(mat),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_glb(dir.path(), "maps"));
    let material = &scene.objects[0].material;
    assert_eq!(material.emissive, Vec3::new(4.0, 2.0, 1.0));
    let occlusion = material.occlusion_map.as_ref().expect("occlusion map");
    assert_eq!(occlusion.strength, 0.75);
    assert_eq!(occlusion.texture.color_space, ColorSpace::Linear);
    let emissive = material.emissive_map.as_ref().expect("emissive map");
    assert_eq!(emissive.color_space, ColorSpace::Srgb);
    // Occlusion is read from R alone.
    let slot = material.map(MapSlot::Occlusion).unwrap();
    assert_eq!(slot.channel, Some(0));
    let all = scene.warnings.join("\n");
    assert!(
        !all.contains("occlusion") && !all.contains("emissi"),
        "{all}"
    );
}

#[test]
fn occlusion_on_another_uv_set_is_warned_about() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&grey(128));
    let tex = g.texture(img);
    let mat = g.material(json!({
        "pbrMetallicRoughness": { "baseColorTexture": { "index": tex } },
        "occlusionTexture": { "index": tex, "texCoord": 1 }
    }));
    let prim = Prim {
        material: Some(mat),
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_glb(dir.path(), "uvsets"));
    let all = scene.warnings.join("\n");
    assert!(
        all.contains("base colour and occlusion textures use different UV sets"),
        "{all}"
    );
    assert!(scene.objects[0].material.occlusion_map.is_some());
}

#[test]
fn mask_materials_are_cut_outs_and_blended_ones_see_through() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let mut prims = Vec::new();
    for material in [
        json!({ "alphaMode": "MASK", "alphaCutoff": 0.3,
                "pbrMetallicRoughness": { "baseColorFactor": [1.0, 1.0, 1.0, 0.8] } }),
        json!({ "alphaMode": "MASK" }),
        json!({ "alphaMode": "BLEND" }),
        json!({}),
    ] {
        let m = g.material(material);
        prims.push(
            Prim {
                material: Some(m),
                ..Prim::quad()
            }
            .write(&mut g),
        );
    }
    let mesh = g.mesh(prims);
    g.node(json!({ "mesh": mesh }), true);
    let scene = load(&g.write_glb(dir.path(), "alpha"));
    let m: Vec<_> = scene.objects.iter().map(|o| &o.material).collect();
    assert_eq!((m[0].alpha_cutoff, m[0].alpha), (Some(0.3), 0.8));
    assert_eq!(m[1].alpha_cutoff, Some(0.5), "glTF's default cutoff");
    assert_eq!((m[2].alpha_cutoff, m[3].alpha_cutoff), (None, None));
    let blended: Vec<bool> = m.iter().map(|m| m.alpha_blend).collect();
    assert_eq!(blended, [false, false, true, false]);
    let all = scene.warnings.join("\n");
    assert!(!all.contains("alpha"), "{all}");
}
