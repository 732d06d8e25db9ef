//! A glTF with an occlusion and an emissive texture, loaded by `relief_core::load` and
//! rendered: the pixels must be the CPU reference's for what the loader read.

mod common;

use glam::{Vec2, Vec3, Vec4};
use relief_core::load::{LoadOptions, load_model};
use relief_core::shading::{Surface, occlusion_factor, shade_point, to_rgba8};
use relief_core::{Camera, LightingModel, OutputEncoding, Projection};
use relief_render::render_to_image;

const SIZE: u32 = 64;

fn png(path: &std::path::Path, w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) {
    image::RgbaImage::from_fn(w, h, |x, y| image::Rgba(f(x, y)))
        .save(path)
        .unwrap();
}

/// A 2×2 quad in z = 0 with glTF UVs, occlusion (R falls to the right, strength 0.9) and
/// emission (green × 2 from `KHR_materials_emissive_strength`, the texture bright at the top).
fn write_model(dir: &std::path::Path) -> std::path::PathBuf {
    png(&dir.join("ao.png"), 4, 4, |x, _| {
        [255 - 60 * x as u8, 9, 9, 255]
    });
    png(&dir.join("glow.png"), 4, 4, |_, y| {
        let v = 200 - 50 * y as u8;
        [v, v, v, 255]
    });
    let positions: [[f32; 3]; 4] = [[-1., -1., 0.], [1., -1., 0.], [1., 1., 0.], [-1., 1., 0.]];
    let normals = [[0.0f32, 0.0, 1.0]; 4];
    let uvs: [[f32; 2]; 4] = [[0., 1.], [1., 1.], [1., 0.], [0., 0.]];
    let indices: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin = Vec::new();
    bin.extend(positions.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(normals.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(uvs.iter().flatten().flat_map(|f| f.to_le_bytes()));
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.join("quad.bin"), &bin).unwrap();
    let gltf = r#"{
      "asset": {"version": "2.0"},
      "extensionsUsed": ["KHR_materials_emissive_strength"],
      "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
      "images": [{"uri": "ao.png"}, {"uri": "glow.png"}],
      "textures": [{"source": 0}, {"source": 1}],
      "materials": [{
        "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.4, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0},
        "occlusionTexture": {"index": 0, "strength": 0.9},
        "emissiveTexture": {"index": 1},
        "emissiveFactor": [0.0, 0.1, 0.0],
        "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2.0}}
      }],
      "buffers": [{"uri": "quad.bin", "byteLength": 140}],
      "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 48},
        {"buffer": 0, "byteOffset": 48, "byteLength": 48},
        {"buffer": 0, "byteOffset": 96, "byteLength": 32},
        {"buffer": 0, "byteOffset": 128, "byteLength": 12}
      ],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
        {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}
      ]
    }"#;
    let path = dir.join("quad.gltf");
    std::fs::write(&path, gltf).unwrap();
    path
}

#[test]
fn gltf_occlusion_and_emission_render_as_the_cpu_reference() {
    let dir = common::output_dir().join(format!("gltf-maps-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let loaded = load_model(&write_model(&dir), &LoadOptions::default()).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let mut scene = loaded.into_scene();
    scene.camera = Camera::look_at(
        Vec3::new(0.0, 0.0, 4.0),
        Vec3::ZERO,
        Projection::Orthographic {
            height: 2.0,
            near: 0.1,
            far: 10.0,
        },
    );
    // No lights and full ambient: what is left is occluded ambient light plus emission.
    scene.lights.clear();
    scene.objects[0].material.ambient = 1.0;
    scene.settings.msaa = 1;
    scene.settings.output = OutputEncoding::Srgb;
    let (_ctx, mut renderer) = common::gpu();
    let image = render_to_image(&mut renderer, &scene, SIZE, SIZE).unwrap();
    let m = &scene.objects[0].material;
    let ao = m.occlusion_map.as_ref().expect("occlusion loaded");
    let glow = m.emissive_map.as_ref().expect("emissive map loaded");
    assert_eq!(m.emissive, Vec3::new(0.0, 0.2, 0.0));
    // Sampled where the 4×4 maps are magnified 16×: their base level, away from the edges.
    let mut worst = 0;
    for y in 4..SIZE - 4 {
        for x in 4..SIZE - 4 {
            let ndc = Vec2::new(
                (x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0,
                1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0,
            );
            let uv = (ndc * 0.5 + 0.5).clamp(Vec2::splat(1.0 / 8.0), Vec2::splat(7.0 / 8.0));
            if uv != ndc * 0.5 + 0.5 {
                continue;
            }
            let s = Surface {
                position: ndc.extend(0.0),
                normal: Vec3::Z,
                albedo: m.albedo,
                ambient: m.ambient,
                specular: Vec3::splat(m.specular_strength),
                shininess: m.shininess,
                model: LightingModel::BlinnPhong,
            };
            let occlusion = occlusion_factor(ao.texture.sample_bilinear(uv).x, ao.strength);
            let emission = m.emissive * glow.sample_bilinear(uv).truncate();
            let c = shade_point(&s, &[], scene.camera.eye(), occlusion, emission);
            let expect = to_rgba8(Vec4::from((c, 1.0)), true);
            let px = image.get_pixel(x, y);
            for i in 0..3 {
                worst = worst.max((px[i] as i32 - expect[i] as i32).abs());
            }
        }
    }
    assert!(worst <= 2, "{worst}/255 from the CPU reference");
    // Occlusion falls to the right: the left is brighter in red; emission is green only.
    let (left, right) = (image.get_pixel(12, 32), image.get_pixel(52, 32));
    assert!(left[0] > right[0] + 30, "{left:?} vs {right:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
