//! Files dropped on the window: images become textures of the chosen role.

use std::path::Path;
use std::sync::Arc;

use relief_core::material::{Channel, HeightKind, NormalMap};
use relief_core::{ColorSpace, MapSlot, Texture};

use crate::state::{Target, ViewState};

/// Model formats that `relief view FILE` is meant to open; the window cannot load them itself.
const MODEL_EXTENSIONS: &[&str] = &["gltf", "glb", "obj", "toml"];

/// Handles one dropped file and returns the line the panel shows about it.
pub fn handle(state: &mut ViewState, path: &Path) -> String {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into(),
    );
    if MODEL_EXTENSIONS.contains(&ext.as_str()) {
        return format!("{name}: model loading: use `relief view FILE`");
    }
    // Colour maps are sRGB; normals, heights and occlusion are data and must not be decoded.
    let texture = match Texture::load(path, state.role.color_space()) {
        Ok(t) => Arc::new(t),
        Err(e) => return e.to_string(),
    };
    let role = state.role;
    let mut parallax_started = false;
    // Parallax moves only where the other maps are read: a relief dropped on a material with
    // no normal map is lit through normals baked from it, one bake per way of reading it
    // (kind, channel, depth): materials that read it alike, both sides of the wipe among them,
    // share one.
    type Reading = (HeightKind, Channel, u32);
    let mut baked: Vec<(Reading, Arc<Texture>)> = Vec::new();
    let mut refused = None;
    state.edit_materials_both(|m| {
        parallax_started |= m.set_map(role, texture.clone());
        let Some(height) = m.height_map.as_ref().filter(|_| role == MapSlot::Height) else {
            return;
        };
        if m.normal_map.is_some() {
            return;
        }
        let reading = (height.kind, height.channel, height.scale.to_bits());
        let normals = match baked.iter().find(|(r, _)| *r == reading) {
            Some((_, n)) => Arc::clone(n),
            None => match relief_core::preview::normals_from_heights(height) {
                Ok(n) => {
                    baked.push((reading, Arc::clone(&n)));
                    n
                }
                Err(e) => {
                    refused = Some(e);
                    return;
                }
            },
        };
        m.normal_map = Some(NormalMap::new(normals));
    });
    let on = match state.target {
        Target::All => "all objects".to_owned(),
        Target::Object(i) => state
            .object_names()
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("object {i}")),
    };
    let role_name = match role {
        MapSlot::Albedo => "albedo (sRGB)".to_owned(),
        slot => format!(
            "{slot} map ({})",
            match slot.color_space() {
                ColorSpace::Srgb => "sRGB",
                ColorSpace::Linear => "linear",
            }
        ),
    };
    let mut extra = if parallax_started {
        ", parallax occlusion on".to_owned()
    } else {
        String::new()
    };
    if let Some(e) = refused {
        extra += &format!("; no normals baked: {e}");
    } else if !baked.is_empty() {
        extra += ", lit through normals baked from it";
    }
    format!(
        "{name} ({}×{}): {role_name} on {on}{extra}",
        texture.width, texture.height
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use relief_core::presets;

    fn png(dir: &Path, name: &str) -> std::path::PathBuf {
        let path = dir.join(name);
        image::RgbaImage::from_pixel(4, 2, image::Rgba([200, 100, 50, 255]))
            .save(&path)
            .unwrap();
        path
    }

    #[test]
    fn images_become_textures_of_the_chosen_role_with_its_colour_space() {
        let dir = std::env::temp_dir().join(format!("relief-viewer-drop-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = png(&dir, "bricks.png");
        let scene = presets::default_scene();
        let floor_before = scene.objects[0].material.normal_map.clone();
        let mut state = ViewState::new(scene);
        state.target = Target::Object(2);
        state.role = MapSlot::Normal;
        let msg = handle(&mut state, &path);
        assert_eq!(msg, "bricks.png (4×2): normal map (linear) on cube");
        for side in &state.sides {
            let m = &side.scene.objects[2].material;
            let n = m.normal_map.as_ref().expect("normal map on both sides");
            assert_eq!(n.texture.color_space, ColorSpace::Linear);
            assert_eq!(
                side.scene.objects[0].material.normal_map, floor_before,
                "other objects keep their maps"
            );
        }
        state.role = MapSlot::Albedo;
        state.target = Target::All;
        handle(&mut state, &path);
        assert!(state.sides[0].scene.objects.iter().all(|o| {
            o.material
                .albedo_map
                .as_ref()
                .is_some_and(|t| t.color_space == ColorSpace::Srgb)
        }));
        state.role = MapSlot::Height;
        let msg = handle(&mut state, &path);
        assert!(msg.ends_with("parallax occlusion on"), "{msg}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A relief dropped on a material without normals is lit through normals baked from it,
    /// once for both sides of the wipe; a material with a normal map keeps its own.
    #[test]
    fn heights_dropped_without_normals_bring_their_own() {
        let dir = std::env::temp_dir().join(format!("relief-viewer-relief-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("ramp.png");
        image::GrayImage::from_fn(8, 8, |x, _| image::Luma([(x * 30) as u8]))
            .save(&path)
            .unwrap();
        let scene = presets::by_name("learnopengl-blinn").unwrap();
        assert!(scene.objects[0].material.normal_map.is_none());
        let mut state = ViewState::new(scene);
        state.target = Target::Object(0);
        state.role = MapSlot::Height;
        let msg = handle(&mut state, &path);
        assert!(msg.ends_with("lit through normals baked from it"), "{msg}");
        let normals: Vec<_> = state
            .sides
            .iter()
            .map(|side| {
                let m = &side.scene.objects[0].material;
                Arc::clone(&m.normal_map.as_ref().expect("baked normals").texture)
            })
            .collect();
        assert!(
            Arc::ptr_eq(&normals[0], &normals[1]),
            "one bake for both sides"
        );
        // The ramp rises along +u: its normals lean towards −u.
        assert!(
            normals[0].texel_value(3, 4).x < 0.49,
            "{:?}",
            normals[0].texel_value(3, 4)
        );

        let mut state = ViewState::new(presets::default_scene());
        state.role = MapSlot::Height;
        let before = state.sides[0].scene.objects[0].material.normal_map.clone();
        let msg = handle(&mut state, &path);
        assert!(!msg.contains("baked"), "{msg}");
        assert_eq!(state.sides[0].scene.objects[0].material.normal_map, before);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn models_get_a_pointer_to_the_command_line_and_bad_files_an_error() {
        let mut state = ViewState::new(presets::default_scene());
        let msg = handle(&mut state, Path::new("/nowhere/helmet.glb"));
        assert_eq!(msg, "helmet.glb: model loading: use `relief view FILE`");
        let msg = handle(&mut state, Path::new("/nowhere/missing.png"));
        assert!(
            msg.starts_with("cannot read texture /nowhere/missing.png"),
            "{msg}"
        );
        assert_eq!(state.sides[0].scene, presets::default_scene());
    }
}
