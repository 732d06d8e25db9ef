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

/// A quad whose material samples `tex` as base colour on TEXCOORD_0 and as `slot` (a glTF
/// material key) with `reference`'s extra fields, its second set `uv1`.
fn two_mappings(
    name: &str,
    slot: &str,
    reference: serde_json::Value,
    uv1: Option<Vec<[f32; 2]>>,
) -> relief_core::load::LoadedScene {
    let dir = tempdir();
    let mut g = Gltf::new();
    g.extension_used("KHR_texture_transform");
    let img = g.image_in_buffer(&grey(128));
    let tex = g.texture(img);
    let mut second = json!({ "index": tex });
    second
        .as_object_mut()
        .unwrap()
        .extend(reference.as_object().unwrap().clone());
    let mut material = json!({
        "pbrMetallicRoughness": { "baseColorTexture": { "index": tex } },
        "emissiveFactor": [1.0, 1.0, 1.0],
    });
    material[slot] = second;
    let mat = g.material(material);
    let prim = Prim {
        material: Some(mat),
        uv1,
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    load(&g.write_glb(dir.path(), name))
}

#[test]
fn a_map_on_uvs_the_others_do_not_use_is_left_out_with_a_warning() {
    // TEXCOORD_1 absent, then present with other UVs: the occlusion map would be read through
    // TEXCOORD_0, at other texels than its own UVs name.
    let other = vec![[0.2, 0.1]; 4];
    for (name, uv1) in [("missing", None), ("different", Some(other))] {
        let scene = two_mappings(name, "occlusionTexture", json!({ "texCoord": 1 }), uv1);
        let all = scene.warnings.join("\n");
        assert!(
            all.contains(
                "its material's occlusion texture reads TEXCOORD_1, its other textures \
                 TEXCOORD_0; the occlusion texture is not drawn"
            ),
            "{name}: {all}"
        );
        let material = &scene.objects[0].material;
        assert!(material.occlusion_map.is_none(), "{name}");
        assert!(
            material.albedo_map.is_some(),
            "{name}: the base colour stays"
        );
    }
}

#[test]
fn a_second_set_that_repeats_the_first_reads_the_same_texels() {
    let uv0 = Prim::quad().uv0;
    let scene = two_mappings("same", "occlusionTexture", json!({ "texCoord": 1 }), uv0);
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    assert!(scene.objects[0].material.occlusion_map.is_some());
}

#[test]
fn a_map_with_its_own_texture_transform_is_left_out_and_emits_nothing() {
    let transform = json!({ "extensions": { "KHR_texture_transform": { "scale": [4.0, 4.0] } } });
    let scene = two_mappings("tt", "emissiveTexture", transform, None);
    let all = scene.warnings.join("\n");
    assert!(
        all.contains(
            "its emissive texture's KHR_texture_transform differs from its base colour \
             texture's; the emissive texture is not drawn"
        ),
        "{all}"
    );
    let material = &scene.objects[0].material;
    assert!(material.emissive_map.is_none());
    // The factor scales the texture: alone it would light the whole quad white.
    assert_eq!(material.emissive, Vec3::ZERO);
    assert!(material.albedo_map.is_some());
}

#[test]
fn the_base_colour_keeps_its_mapping_over_the_normal_map() {
    let other = vec![[0.2, 0.1]; 4];
    let scene = two_mappings(
        "normal",
        "normalTexture",
        json!({ "texCoord": 1 }),
        Some(other),
    );
    let material = &scene.objects[0].material;
    assert!(material.normal_map.is_none());
    assert!(material.albedo_map.is_some());
    // The mesh carries the base colour's UVs (TEXCOORD_0, v flipped).
    let uvs = &scene.objects[0].mesh.uvs;
    assert_eq!(uvs[2], glam::Vec2::new(1.0, 1.0));
}

#[test]
fn a_primitive_without_uvs_draws_none_of_its_maps() {
    let dir = tempdir();
    let mut g = Gltf::new();
    let img = g.image_in_buffer(&grey(64));
    let tex = g.texture(img);
    let mat = g.material(json!({
        "occlusionTexture": { "index": tex },
        "emissiveTexture": { "index": tex },
        "emissiveFactor": [1.0, 0.5, 0.25],
    }));
    let prim = Prim {
        material: Some(mat),
        uv0: None,
        ..Prim::quad()
    }
    .write(&mut g);
    let m = g.mesh(vec![prim]);
    g.node(json!({ "mesh": m }), true);
    let scene = load(&g.write_glb(dir.path(), "nouv"));
    let all = scene.warnings.join("\n");
    assert!(
        all.contains("no TEXCOORD_0 for its material's textures"),
        "{all}"
    );
    let material = &scene.objects[0].material;
    assert!(material.maps().iter().all(Option::is_none));
    assert_eq!(material.emissive, Vec3::ZERO);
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
