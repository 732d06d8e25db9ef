//! A texture set shown the way an artist checks one: the same material on a sphere (every
//! normal direction), a cube (flat faces, edges, each face's own tangent frame) and a floor
//! plane (tiling, grazing angles), under a three-light rig, with parallax occlusion when the set
//! has a height map. `relief preview` and `relief view --albedo/--normal/--height` show it.

use std::f32::consts::FRAC_PI_6;
use std::sync::Arc;

use glam::{Mat4, Vec3, Vec4};

use crate::bake::{BakeOptions, BitDepth, HeightField, height_to_normal};
use crate::budget::{self, BudgetError};
use crate::camera::{Camera, Projection};
use crate::light::{Attenuation, Light};
use crate::material::{HeightKind, HeightMap, Material, NormalMap, Parallax, ParallaxMethod};
use crate::primitives;
use crate::scene::{Object, Scene};
use crate::texture::Texture;

/// The maps of one texture set; any may be missing.
#[derive(Debug, Clone, Default)]
pub struct PreviewMaps {
    /// sRGB colour.
    pub albedo: Option<Arc<Texture>>,
    /// Tangent-space normals, OpenGL convention (green = +v).
    pub normal: Option<Arc<Texture>>,
    /// Heights, white = high.
    pub height: Option<Arc<Texture>>,
}

/// Depth of the relief a height map gives, in UV units: what scene materials default to.
pub const PREVIEW_HEIGHT_SCALE: f32 = 0.05;

impl PreviewMaps {
    /// The same maps, with a normal map baked from the heights when there are heights and no
    /// normals (`None` when there is nothing to bake). Parallax only moves where the other
    /// maps are read: with no normal map a white material shows nothing of its relief, and a
    /// height map previewed alone would render as a flat white scene.
    pub fn normals_from_heights(&self) -> Result<Option<Arc<Texture>>, BudgetError> {
        match (&self.height, &self.normal) {
            (Some(height), None) => normals_from_heights(&HeightMap {
                texture: Arc::clone(height),
                kind: HeightKind::Height,
                channel: Default::default(),
                scale: PREVIEW_HEIGHT_SCALE,
                bias: 0.0,
            })
            .map(Some),
            _ => Ok(None),
        }
    }
}

/// The normal map of the surface `map` displaces (its heights or depths, from its channel,
/// [`HeightMap::scale`] deep), as `relief bake` computes it: what lights a relief given no
/// normal map of its own. Charged to the run's budget: the bake's planes while it runs, the
/// map after.
pub fn normals_from_heights(map: &HeightMap) -> Result<Arc<Texture>, BudgetError> {
    let height = &map.texture;
    let texels = u64::from(height.width) * u64::from(height.height);
    let what = || {
        format!(
            "normals baked from the {}×{} height map",
            height.width, height.height
        )
    };
    // A height plane and three normal planes of f32 while baking; RGBA8 afterwards.
    let _working = budget::run().reserve(texels * 16, what)?;
    budget::run().charge(texels * 4, what)?;
    let field = HeightField::from_texture(height, map.kind, map.channel);
    let normals = height_to_normal(
        &field,
        &BakeOptions {
            strength: map.scale * height.width as f32,
            ..BakeOptions::default()
        },
    );
    let name = format!("{} (normals baked from heights)", height.name);
    Ok(Arc::new(normals.to_texture(name, BitDepth::Eight)))
}

/// The material the maps make: white albedo under the map, moderate highlights, parallax
/// occlusion when there are heights. A height map shows only through the maps parallax moves:
/// without normals, pass in those [`PreviewMaps::normals_from_heights`] bakes.
pub fn preview_material(maps: &PreviewMaps) -> Material {
    Material {
        albedo: Vec3::ONE,
        albedo_map: maps.albedo.clone(),
        specular_strength: 0.35,
        shininess: 32.0,
        normal_map: maps.normal.clone().map(NormalMap::new),
        height_map: maps.height.clone().map(|texture| HeightMap {
            texture,
            kind: HeightKind::Height,
            channel: Default::default(),
            scale: PREVIEW_HEIGHT_SCALE,
            bias: 0.0,
        }),
        parallax: Parallax {
            method: if maps.height.is_some() {
                ParallaxMethod::FOR_SUPPLIED_HEIGHT
            } else {
                ParallaxMethod::None
            },
            ..Parallax::default()
        },
        ..Material::default()
    }
}

/// The preview scene: sphere left, cube right, both on a floor tiled twice, seen from the
/// front and a little above; a warm key light above right, a cool fill from the left and a
/// rim light from behind.
pub fn preview_scene(maps: &PreviewMaps) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, 2.2, 5.0),
        Vec3::new(0.0, 0.5, 0.0),
        Projection::Perspective {
            fov_y: 40f32.to_radians(),
            near: 0.1,
            far: 50.0,
        },
    ));
    let material = preview_material(maps);
    scene.objects.push(Object::new(
        "plane",
        primitives::plane(6.0, 2.0),
        Mat4::IDENTITY,
        material.clone(),
    ));
    scene.objects.push(Object::new(
        "sphere",
        primitives::uv_sphere(0.8, 96, 48),
        Mat4::from_translation(Vec3::new(-1.1, 0.8, 0.0)),
        material.clone(),
    ));
    scene.objects.push(Object::new(
        "cube",
        primitives::cube(1.2),
        Mat4::from_translation(Vec3::new(1.2, 0.6, 0.0)) * Mat4::from_rotation_y(FRAC_PI_6),
        material,
    ));
    let falloff = Attenuation {
        constant: 1.0,
        linear: 0.045,
        quadratic: 0.0075,
    };
    scene.lights = vec![
        // Key: warm, above and to the right of the camera.
        Light::point(Vec3::new(2.6, 3.4, 3.0), Vec3::new(1.0, 0.9, 0.78) * 1.5)
            .with_attenuation(falloff),
        // Fill: cool, low, from the left.
        Light::directional(Vec3::new(0.8, -0.4, -0.5), Vec3::new(0.25, 0.3, 0.4)),
        // Rim: from behind, outlining the silhouettes.
        Light::directional(Vec3::new(0.2, -0.6, 1.0), Vec3::splat(0.35)),
    ];
    scene.settings.clear_color = Vec4::new(0.015, 0.017, 0.022, 1.0);
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::ColorSpace;

    fn tex(name: &str) -> Arc<Texture> {
        Arc::new(Texture::solid(
            name,
            [128, 128, 255, 255],
            ColorSpace::Linear,
        ))
    }

    #[test]
    fn three_objects_share_the_maps_and_heights_turn_parallax_on() {
        let flat = PreviewMaps {
            albedo: Some(tex("a")),
            normal: Some(tex("n")),
            height: None,
        };
        let s = preview_scene(&flat);
        let names: Vec<&str> = s.objects.iter().map(|o| o.name.as_str()).collect();
        assert_eq!(names, ["plane", "sphere", "cube"]);
        assert_eq!(s.lights.len(), 3);
        assert!(s.objects.iter().all(|o| {
            o.material.parallax.method == ParallaxMethod::None
                && o.material.normal_map.as_ref().unwrap().texture.name == "n"
        }));
        let deep = PreviewMaps {
            height: Some(tex("h")),
            ..flat
        };
        let s = preview_scene(&deep);
        assert!(
            s.objects
                .iter()
                .all(|o| o.material.parallax.method == ParallaxMethod::Occlusion
                    && o.material.height_map.is_some())
        );
        s.validate().unwrap();
    }

    /// A height map previewed alone is lit through the normals of its relief: a ramp rising to
    /// the right tilts them left, as `relief bake` would, and given normals are kept.
    #[test]
    fn heights_alone_get_the_normals_of_their_relief() {
        use crate::texture::Texels;
        let (w, h) = (16u32, 4u32);
        // h = x / 16, quantised: a steady ramp in +u (each row the same).
        let texels: Vec<u8> = (0..w * h)
            .flat_map(|i| {
                let v = ((i % w) * 16) as u8;
                [v, v, v, 255]
            })
            .collect();
        let ramp = Arc::new(
            Texture::from_texels("ramp", w, h, Texels::Rgba8(texels), ColorSpace::Linear).unwrap(),
        );
        let maps = PreviewMaps {
            height: Some(Arc::clone(&ramp)),
            ..PreviewMaps::default()
        };
        let normals = maps.normals_from_heights().unwrap().expect("baked");
        let field = HeightField::from_texture(&ramp, HeightKind::Height, Default::default());
        let expected = height_to_normal(
            &field,
            &BakeOptions {
                strength: PREVIEW_HEIGHT_SCALE * w as f32,
                ..BakeOptions::default()
            },
        )
        .to_texture("expected", BitDepth::Eight);
        assert_eq!(normals.texels, expected.texels);
        // Away from the wrapped edge the slope is 16/255 a texel: n.x = −s·slope, normalised.
        let s = PREVIEW_HEIGHT_SCALE * w as f32 * 16.0 / 255.0;
        let nx = -s / (1.0 + s * s).sqrt();
        let stored = normals.texel_value(5, 1);
        assert!(
            (stored[0] * 2.0 - 1.0 - nx).abs() < 1.0 / 127.0,
            "{stored:?} vs {nx}"
        );
        assert!((stored[1] - 0.5).abs() < 1.0 / 255.0 + 1e-6, "{stored:?}");
        assert_eq!(normals.color_space, ColorSpace::Linear);

        let given = PreviewMaps {
            normal: Some(tex("n")),
            ..maps.clone()
        };
        assert!(given.normals_from_heights().unwrap().is_none());
        assert!(
            PreviewMaps::default()
                .normals_from_heights()
                .unwrap()
                .is_none()
        );
    }
}
