//! Built-in scenes: relief's default scene, teaching scenes, and exact reproductions of
//! LearnOpenGL's Advanced Lighting scenes (parameters from its public code).

use std::f32::consts::FRAC_PI_6;
use std::sync::Arc;

use glam::{Mat4, UVec2, Vec3, Vec4};
use thiserror::Error;

mod learnopengl;
mod teaching;
pub use learnopengl::{learnopengl_floor, learnopengl_normal, learnopengl_parallax};
pub use teaching::{
    SILHOUETTE_SPHERE_DEPTH, convention_panel, silhouette_sphere, specular_aa_floor, tbn_sphere,
};

use crate::camera::{Camera, Projection};
use crate::light::{Attenuation, Light};
use crate::material::{
    EdgeMode, HeightKind, HeightMap, LightingModel, Material, NormalMap, Parallax, ParallaxMethod,
};
use crate::primitives;
use crate::procedural::{self, ProceduralKind};
use crate::scene::{Object, Scene};
use crate::texture::TextureError;

/// Why a preset cannot be built.
#[derive(Debug, Error)]
pub enum PresetError {
    /// No preset has this name.
    #[error("unknown preset '{name}'; known presets: {}", NAMES.join(", "))]
    Unknown {
        /// The name asked for.
        name: String,
    },
    /// A texture the preset uses could not be loaded.
    #[error(
        "preset '{preset}' needs {path} (set RELIEF_SHARED to the folder holding assets/learnopengl/)"
    )]
    Asset {
        /// The preset's name.
        preset: String,
        /// The texture, as shown in messages.
        path: String,
        /// Why it could not be loaded.
        source: Box<TextureError>,
    },
}

/// A built-in scene's name and what it is for, one line: `relief render --help` lists them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PresetInfo {
    /// The name `--preset` takes.
    pub name: &'static str,
    /// What the scene shows.
    pub summary: &'static str,
}

/// Every preset, in the order `relief render --help` lists them.
pub const PRESETS: &[PresetInfo] = &[
    PresetInfo {
        name: "default",
        summary: "riveted sphere, brick cube, cobblestone floor under three lights (gamma, MSAA 4)",
    },
    PresetInfo {
        name: "phong-cutoff",
        summary: "floor at a grazing light, low shininess: where Phong's highlight is cut off",
    },
    PresetInfo {
        name: "parallax-wall",
        summary: "procedural brick wall seen at 40°, parallax occlusion",
    },
    PresetInfo {
        name: "learnopengl-blinn",
        summary: "LearnOpenGL 5.1: wood floor, light at the origin, Blinn-Phong, no gamma",
    },
    PresetInfo {
        name: "learnopengl-phong",
        summary: "LearnOpenGL 5.1 with Phong",
    },
    PresetInfo {
        name: "learnopengl-normal",
        summary: "LearnOpenGL 5.4: brick wall, tangent-space lighting, light marker quad",
    },
    PresetInfo {
        name: "learnopengl-parallax",
        summary: "LearnOpenGL 5.5: bricks2 and its depth map, offset limiting",
    },
    PresetInfo {
        name: "learnopengl-steep",
        summary: "LearnOpenGL 5.5: steep parallax mapping, 8-32 layers",
    },
    PresetInfo {
        name: "learnopengl-pom",
        summary: "LearnOpenGL 5.5: parallax occlusion mapping, 8-32 layers",
    },
];

/// Every preset name, in the order of [`PRESETS`].
pub const NAMES: &[&str] = &{
    let mut names = [""; PRESETS.len()];
    let mut i = 0;
    while i < PRESETS.len() {
        names[i] = PRESETS[i].name;
        i += 1;
    }
    names
};

/// The preset called `name` (one of [`NAMES`]); the LearnOpenGL ones read their textures
/// from `RELIEF_SHARED`.
///
/// ```
/// let scene = relief_core::presets::by_name("phong-cutoff")?;
/// assert_eq!(scene.objects[0].material.lighting, relief_core::LightingModel::Phong);
/// assert!(relief_core::presets::by_name("nope").is_err());
/// # Ok::<(), relief_core::presets::PresetError>(())
/// ```
pub fn by_name(name: &str) -> Result<Scene, PresetError> {
    match name {
        "default" => Ok(default_scene()),
        // Phong is what the scene is for; `--lighting blinn-phong` shows the contrast.
        "phong-cutoff" => Ok(phong_cutoff(LightingModel::Phong)),
        "parallax-wall" => Ok(parallax_wall(ParallaxMethod::Occlusion, WallView::Oblique)),
        "learnopengl-blinn" => learnopengl_floor(LightingModel::BlinnPhong),
        "learnopengl-phong" => learnopengl_floor(LightingModel::Phong),
        "learnopengl-normal" => learnopengl_normal(),
        "learnopengl-parallax" => learnopengl_parallax(ParallaxMethod::OffsetLimited),
        "learnopengl-steep" => learnopengl_parallax(ParallaxMethod::Steep),
        "learnopengl-pom" => learnopengl_parallax(ParallaxMethod::Occlusion),
        _ => Err(PresetError::Unknown {
            name: name.to_owned(),
        }),
    }
}

/// A generated material with all three maps: albedo, the normals baked from its heights, and
/// the heights themselves at the depth the normals were baked for.
pub fn procedural_material(
    kind: ProceduralKind,
    size: u32,
    seed: u64,
    method: ParallaxMethod,
) -> Material {
    let m = procedural::generate(kind, size, seed);
    Material {
        albedo: Vec3::ONE,
        albedo_map: Some(Arc::new(m.albedo)),
        normal_map: Some(NormalMap::new(Arc::new(m.normal))),
        height_map: Some(HeightMap {
            texture: Arc::new(m.height),
            kind: HeightKind::Height,
            channel: Default::default(),
            scale: kind.depth(),
            bias: 0.0,
        }),
        parallax: Parallax {
            method,
            ..Parallax::default()
        },
        ..Material::default()
    }
}

/// relief's built-in scene: a riveted sphere, a brick cube with parallax occlusion and a
/// cobblestone floor, under a warm key light, a spot and a cool fill, chosen so that diffuse
/// falloff, highlights, normal maps, parallax and the spot's cone all show. Every light casts
/// shadows, so the sphere and the cube stand on the floor.
pub fn default_scene() -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, 2.4, 5.6),
        Vec3::new(0.0, 0.55, 0.0),
        Projection::Perspective {
            fov_y: 40f32.to_radians(),
            near: 0.1,
            far: 50.0,
        },
    ));
    let floor = Material {
        shininess: 24.0,
        specular_strength: 0.25,
        ..procedural_material(
            ProceduralKind::Cobblestones,
            512,
            7,
            ParallaxMethod::Occlusion,
        )
    };
    scene.objects.push(Object::new(
        "floor",
        primitives::plane(12.0, 4.0),
        Mat4::IDENTITY,
        floor,
    ));
    let sphere = Material {
        shininess: 96.0,
        specular_strength: 0.9,
        albedo: Vec3::new(0.95, 0.9, 0.85),
        ..procedural_material(ProceduralKind::Rivets, 512, 3, ParallaxMethod::None)
    };
    scene.objects.push(Object::new(
        "sphere",
        primitives::uv_sphere(0.85, 96, 48),
        Mat4::from_translation(Vec3::new(-1.25, 0.85, 0.0)),
        Material {
            height_map: None,
            ..sphere
        },
    ));
    let cube = Material {
        shininess: 16.0,
        specular_strength: 0.2,
        ..procedural_material(ProceduralKind::Bricks, 512, 1, ParallaxMethod::Occlusion)
    };
    scene.objects.push(Object::new(
        "cube",
        primitives::cube(1.2),
        Mat4::from_translation(Vec3::new(1.35, 0.6, -0.2)) * Mat4::from_rotation_y(FRAC_PI_6),
        cube,
    ));
    let falloff = Attenuation {
        constant: 1.0,
        linear: 0.045,
        quadratic: 0.0075,
    };
    scene.lights = vec![
        Light::point(Vec3::new(2.8, 3.2, 2.6), Vec3::new(1.0, 0.86, 0.70) * 1.6)
            .with_attenuation(falloff)
            .with_shadows(),
        Light::spot(
            Vec3::new(-3.2, 3.8, 1.8),
            Vec3::new(3.2, -3.8, -1.8),
            12f32.to_radians(),
            20f32.to_radians(),
            Vec3::new(0.9, 0.95, 1.0) * 0.75,
        )
        .with_shadows(),
        Light::directional(Vec3::new(0.4, -1.0, -0.6), Vec3::new(0.22, 0.27, 0.38)).with_shadows(),
    ];
    scene.settings.clear_color = Vec4::new(0.015, 0.017, 0.022, 1.0);
    scene
}

/// How the parallax wall is seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallView {
    /// 40° off the wall's normal: parallax is plain to see and every method stays stable.
    Oblique,
    /// 75° off the normal, where the methods part ways.
    Grazing,
}

/// A procedural brick wall lit from the side, for the course's figure (diffuse only | + normal
/// map | + normal map and displacement) and the method ladder.
pub fn parallax_wall(method: ParallaxMethod, view: WallView) -> Scene {
    // Closer and wider at the grazing angle, so the foreshortened wall still fills the view.
    let (angle, distance, fov): (f32, f32, f32) = match view {
        WallView::Oblique => (40f32.to_radians(), 2.6, 45f32.to_radians()),
        WallView::Grazing => (72f32.to_radians(), 1.35, 70f32.to_radians()),
    };
    let eye = Vec3::new(angle.sin(), 0.0, angle.cos()) * distance;
    let mut scene = Scene::new(Camera::look_at(
        eye,
        Vec3::new(-0.35, 0.0, 0.0),
        Projection::Perspective {
            fov_y: fov,
            near: 0.05,
            far: 20.0,
        },
    ));
    let material = Material {
        shininess: 24.0,
        specular_strength: 0.3,
        ambient: 0.08,
        parallax: Parallax {
            method,
            edge: EdgeMode::Repeat,
            min_layers: 8.0,
            max_layers: 48.0,
            ..Parallax::default()
        },
        ..procedural_material(ProceduralKind::Bricks, 512, 1, method)
    };
    scene.objects.push(Object::new(
        "wall",
        primitives::quad(2.0, 2.0),
        Mat4::IDENTITY,
        material,
    ));
    scene.lights = vec![Light::point(Vec3::new(-1.6, 0.9, 0.9), Vec3::splat(1.4))];
    scene.settings.size = UVec2::new(640, 480);
    scene
}

/// A grey floor lit at a grazing angle with low shininess, seen from the light's side: Phong's
/// highlight ends in a hard edge where the view-reflection angle passes 90°, Blinn-Phong's fades.
pub fn phong_cutoff(lighting: LightingModel) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, 1.0, 4.0),
        Vec3::new(0.0, 0.0, -1.0),
        Projection::Perspective {
            fov_y: 50f32.to_radians(),
            near: 0.1,
            far: 50.0,
        },
    ));
    scene.objects.push(Object::new(
        "floor",
        primitives::plane(20.0, 10.0),
        Mat4::IDENTITY,
        Material {
            ambient: 0.05,
            specular_strength: 0.6,
            shininess: 1.0,
            lighting,
            ..Material::colored(Vec3::new(0.25, 0.25, 0.25))
        },
    ));
    scene.lights = vec![Light::point(Vec3::new(0.0, 0.35, 0.0), Vec3::ONE)];
    scene.settings.size = UVec2::new(640, 480);
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{OutputEncoding, TbnStrategy};
    use crate::texture::{ColorSpace, VOrigin};

    #[test]
    fn every_builtin_preset_is_valid() {
        for name in ["default", "phong-cutoff"] {
            by_name(name).unwrap().validate().unwrap();
        }
    }

    #[test]
    fn phong_cutoff_is_lit_by_phong_whose_cut_off_it_shows() {
        let s = by_name("phong-cutoff").unwrap();
        assert!(
            s.objects
                .iter()
                .all(|o| o.material.lighting == LightingModel::Phong)
        );
    }

    #[test]
    fn unknown_preset_lists_the_known_ones() {
        let e = by_name("nope").unwrap_err().to_string();
        assert!(
            e.starts_with("unknown preset 'nope'; known presets: default, "),
            "{e}"
        );
    }

    #[test]
    fn every_listed_name_resolves_and_unknown_names_list_them_all() {
        for name in NAMES {
            by_name(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        let msg = by_name("nope").unwrap_err().to_string();
        assert!(msg.ends_with(&NAMES.join(", ")), "{msg}");
        assert!(msg.contains("learnopengl-pom"), "{msg}");
    }

    #[test]
    fn learnopengl_walls_match_the_parameter_sheet() {
        let s = learnopengl_normal().expect("LearnOpenGL textures (RELIEF_SHARED)");
        let wall = &s.objects[0];
        let corners = [
            (-1.0, 1.0, 0.0, 1.0),
            (-1.0, -1.0, 0.0, 0.0),
            (1.0, -1.0, 1.0, 0.0),
            (1.0, 1.0, 1.0, 1.0),
        ];
        for (x, y, u, v) in corners {
            let i = wall
                .mesh
                .positions
                .iter()
                .position(|p| p.abs_diff_eq(Vec3::new(x, y, 0.0), 1e-6))
                .expect("corner");
            assert_eq!((wall.mesh.uvs[i].x, wall.mesh.uvs[i].y), (u, v));
        }
        assert!(wall.mesh.normals.iter().all(|n| *n == Vec3::Z));
        assert!(
            wall.mesh
                .tangents
                .as_ref()
                .unwrap()
                .iter()
                .all(|t| *t == glam::Vec4::new(1.0, 0.0, 0.0, 1.0))
        );
        let m = &wall.material;
        assert_eq!(
            (m.ambient, m.specular_strength, m.shininess),
            (0.1, 0.2, 32.0)
        );
        assert!(m.normal_map.is_some() && m.height_map.is_none());
        let marker = &s.objects[1];
        assert_eq!(
            marker.transform,
            Mat4::from_translation(Vec3::new(0.5, 1.0, 0.3)) * Mat4::from_scale(Vec3::splat(0.1))
        );
        assert_eq!(
            s.lights,
            vec![Light::point(Vec3::new(0.5, 1.0, 0.3), Vec3::ONE)]
        );
        assert_eq!(
            (s.settings.tbn, s.settings.gram_schmidt),
            (TbnStrategy::Tangent, true)
        );
        assert_eq!(s.settings.output, OutputEncoding::Linear);

        for (method, name) in [
            (ParallaxMethod::OffsetLimited, "learnopengl-parallax"),
            (ParallaxMethod::Steep, "learnopengl-steep"),
            (ParallaxMethod::Occlusion, "learnopengl-pom"),
        ] {
            let s = by_name(name).unwrap();
            let m = &s.objects[0].material;
            let h = m.height_map.as_ref().unwrap();
            assert_eq!((h.kind, h.scale, h.bias), (HeightKind::Depth, 0.1, 0.0));
            assert!(h.texture.name.ends_with("bricks2_disp.jpg"));
            assert_eq!(m.parallax.method, method);
            assert_eq!(
                (
                    m.parallax.min_layers,
                    m.parallax.max_layers,
                    m.parallax.edge
                ),
                (8.0, 32.0, EdgeMode::Clamp)
            );
            assert_eq!(
                s.objects[1].material, *m,
                "the marker uses the same shader and textures"
            );
        }
    }

    #[test]
    fn learnopengl_floor_matches_the_parameter_sheet() {
        let s =
            learnopengl_floor(LightingModel::Phong).expect("LearnOpenGL textures (RELIEF_SHARED)");
        let floor = &s.objects[0];
        let world: Vec<Vec3> = floor
            .mesh
            .positions
            .iter()
            .map(|p| floor.transform.transform_point3(*p))
            .collect();
        // (10,−.5,10)→uv(10,0), (−10,−.5,10)→(0,0), (−10,−.5,−10)→(0,10), (10,−.5,−10)→(10,10)
        let expect = [
            (Vec3::new(10.0, -0.5, 10.0), (10.0, 0.0)),
            (Vec3::new(-10.0, -0.5, 10.0), (0.0, 0.0)),
            (Vec3::new(-10.0, -0.5, -10.0), (0.0, 10.0)),
            (Vec3::new(10.0, -0.5, -10.0), (10.0, 10.0)),
        ];
        for (p, (u, v)) in expect {
            let i = world
                .iter()
                .position(|w| w.abs_diff_eq(p, 1e-5))
                .expect("corner");
            assert_eq!((floor.mesh.uvs[i].x, floor.mesh.uvs[i].y), (u, v));
        }
        assert_eq!(floor.material.shininess, 8.0);
        assert_eq!(floor.material.ambient, 0.05);
        assert_eq!(floor.material.specular_strength, 0.3);
        let wood = floor.material.albedo_map.as_ref().unwrap();
        assert_eq!(
            (wood.color_space, wood.v_origin),
            (ColorSpace::Linear, VOrigin::Top)
        );
        assert_eq!(s.lights, vec![Light::point(Vec3::ZERO, Vec3::ONE)]);
        assert_eq!(s.settings.output, OutputEncoding::Linear);
        assert_eq!(
            (s.settings.msaa, s.settings.size),
            (1, UVec2::new(800, 600))
        );
        assert_eq!(s.camera, Camera::learnopengl());
        let b = learnopengl_floor(LightingModel::BlinnPhong).unwrap();
        assert_eq!(b.objects[0].material.shininess, 32.0);
    }
}
