//! Files dropped on the window: images become textures of the chosen role.

use std::path::Path;
use std::sync::Arc;

use relief_core::material::{HeightMap, NormalMap, ParallaxMethod};
use relief_core::{ColorSpace, Texture};

use crate::state::{Target, TextureRole, ViewState};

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
    // Albedo is colour (sRGB); normals and heights are data and must not be decoded.
    let space = match state.role {
        TextureRole::Albedo => ColorSpace::Srgb,
        TextureRole::Normal | TextureRole::Height => ColorSpace::Linear,
    };
    let texture = match Texture::load(path, space) {
        Ok(t) => Arc::new(t),
        Err(e) => return e.to_string(),
    };
    let role = state.role;
    let mut parallax_started = false;
    state.edit_materials_both(|m| match role {
        TextureRole::Albedo => m.albedo_map = Some(texture.clone()),
        TextureRole::Normal => {
            // Keep strength and convention when a map is replaced.
            let mut map = m
                .normal_map
                .take()
                .unwrap_or_else(|| NormalMap::new(texture.clone()));
            map.texture = texture.clone();
            m.normal_map = Some(map);
        }
        TextureRole::Height => {
            m.height_map = Some(match m.height_map.take() {
                Some(h) => HeightMap {
                    texture: texture.clone(),
                    ..h
                },
                None => HeightMap {
                    texture: texture.clone(),
                    kind: Default::default(),
                    channel: Default::default(),
                    scale: 0.05,
                    bias: 0.0,
                },
            });
            // A height map does nothing without a method; start with occlusion mapping.
            if m.parallax.method == ParallaxMethod::None {
                m.parallax.method = ParallaxMethod::Occlusion;
                parallax_started = true;
            }
        }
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
        TextureRole::Albedo => "albedo (sRGB)",
        TextureRole::Normal => "normal map (linear)",
        TextureRole::Height => "height map (linear)",
    };
    let extra = if parallax_started {
        ", parallax occlusion on"
    } else {
        ""
    };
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
        state.role = TextureRole::Normal;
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
        state.role = TextureRole::Albedo;
        state.target = Target::All;
        handle(&mut state, &path);
        assert!(state.sides[0].scene.objects.iter().all(|o| {
            o.material
                .albedo_map
                .as_ref()
                .is_some_and(|t| t.color_space == ColorSpace::Srgb)
        }));
        state.role = TextureRole::Height;
        let msg = handle(&mut state, &path);
        assert!(msg.ends_with("parallax occlusion on"), "{msg}");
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
