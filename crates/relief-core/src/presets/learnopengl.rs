//! LearnOpenGL's Advanced Lighting scenes, parameter for parameter (from its public code), on
//! its own textures.

use std::sync::Arc;

use glam::{Mat4, UVec2, Vec3, Vec4};

use crate::assets;
use crate::camera::Camera;
use crate::light::Light;
use crate::material::{
    EdgeMode, HeightKind, HeightMap, LightingModel, Material, NormalMap, Parallax, ParallaxMethod,
    SpecularAa,
};
use crate::primitives;
use crate::scene::{Object, OutputEncoding, RenderSettings, Scene, TbnStrategy};
use crate::texture::{ColorSpace, Texture, VOrigin};

use super::PresetError;

fn learnopengl_texture(
    preset: &str,
    file: &str,
    space: ColorSpace,
) -> Result<Arc<Texture>, PresetError> {
    let path = assets::learnopengl_dir().join(file);
    Texture::load(&path, space)
        .map(|t| Arc::new(t.with_v_origin(VOrigin::Top)))
        .map_err(|source| PresetError::Asset {
            preset: preset.to_owned(),
            path: path.display().to_string(),
            source: Box::new(source),
        })
}

/// Settings common to every LearnOpenGL scene: no gamma, no MSAA, grey clear, 800×600.
fn learnopengl_settings() -> RenderSettings {
    RenderSettings {
        clear_color: Vec4::new(0.1, 0.1, 0.1, 1.0),
        output: OutputEncoding::Linear,
        msaa: 1,
        size: UVec2::new(800, 600),
        ..RenderSettings::default()
    }
}

/// LearnOpenGL 5.1 "Advanced Lighting": a wood floor at y = −0.5 lit by a point at the origin.
pub fn learnopengl_floor(lighting: LightingModel) -> Result<Scene, PresetError> {
    let preset = match lighting {
        LightingModel::BlinnPhong => "learnopengl-blinn",
        LightingModel::Phong => "learnopengl-phong",
    };
    let wood = learnopengl_texture(preset, "wood.png", ColorSpace::Linear)?;
    let mut scene = Scene::new(Camera::learnopengl());
    scene.objects.push(Object::new(
        "floor",
        primitives::plane(20.0, 10.0),
        Mat4::from_translation(Vec3::new(0.0, -0.5, 0.0)),
        Material {
            albedo: Vec3::ONE,
            albedo_map: Some(wood),
            ambient: 0.05,
            specular_strength: 0.3,
            shininess: match lighting {
                LightingModel::Phong => 8.0,
                LightingModel::BlinnPhong => 32.0,
            },
            lighting,
            ..Material::default()
        },
    ));
    scene.lights = vec![Light::point(Vec3::ZERO, Vec3::ONE)];
    scene.settings = learnopengl_settings();
    Ok(scene)
}

/// LearnOpenGL's light position in the normal and parallax mapping chapters.
const LEARNOPENGL_WALL_LIGHT: Vec3 = Vec3::new(0.5, 1.0, 0.3);

/// The wall quad and the tutorial's light marker: the same quad at the light, scaled by 0.1,
/// drawn with the same shader and textures.
fn learnopengl_wall(material: Material) -> Scene {
    let mut scene = Scene::new(Camera::learnopengl());
    scene.objects.push(Object::new(
        "wall",
        primitives::quad(2.0, 2.0),
        Mat4::IDENTITY,
        material.clone(),
    ));
    scene.objects.push(Object::new(
        "light marker",
        primitives::quad(2.0, 2.0),
        Mat4::from_translation(LEARNOPENGL_WALL_LIGHT) * Mat4::from_scale(Vec3::splat(0.1)),
        material,
    ));
    scene.lights = vec![Light::point(LEARNOPENGL_WALL_LIGHT, Vec3::ONE)];
    scene.settings = RenderSettings {
        tbn: TbnStrategy::Tangent,
        gram_schmidt: true,
        ..learnopengl_settings()
    };
    scene
}

fn wall_material(albedo: Arc<Texture>, normal: Arc<Texture>) -> Material {
    Material {
        albedo: Vec3::ONE,
        albedo_map: Some(albedo),
        ambient: 0.1,
        specular_strength: 0.2,
        shininess: 32.0,
        lighting: LightingModel::BlinnPhong,
        normal_map: Some(NormalMap::new(normal)),
        // The tutorial has no specular anti-aliasing: these presets reproduce its images (and
        // its cost) as they are. `--specular-aa toksvig` turns it on.
        specular_aa: SpecularAa::Off,
        ..Material::default()
    }
}

/// LearnOpenGL 5.4 "Normal Mapping": the brick wall lit in tangent space.
pub fn learnopengl_normal() -> Result<Scene, PresetError> {
    let p = "learnopengl-normal";
    let albedo = learnopengl_texture(p, "brickwall.jpg", ColorSpace::Linear)?;
    let normal = learnopengl_texture(p, "brickwall_normal.jpg", ColorSpace::Linear)?;
    Ok(learnopengl_wall(wall_material(albedo, normal)))
}

/// LearnOpenGL 5.5 "Parallax Mapping": bricks2 with its depth map, heightScale 0.1, 8–32
/// layers, fragments whose displaced UV leaves `[0, 1]²` discarded. The tutorial's basic
/// parallax shader omits the division by V.z, so `learnopengl-parallax` is offset limiting.
pub fn learnopengl_parallax(method: ParallaxMethod) -> Result<Scene, PresetError> {
    let p = match method {
        ParallaxMethod::Steep => "learnopengl-steep",
        ParallaxMethod::Occlusion => "learnopengl-pom",
        _ => "learnopengl-parallax",
    };
    let albedo = learnopengl_texture(p, "bricks2.jpg", ColorSpace::Linear)?;
    let normal = learnopengl_texture(p, "bricks2_normal.jpg", ColorSpace::Linear)?;
    let depth = learnopengl_texture(p, "bricks2_disp.jpg", ColorSpace::Linear)?;
    let material = Material {
        height_map: Some(HeightMap {
            texture: depth,
            kind: HeightKind::Depth,
            channel: Default::default(),
            scale: 0.1,
            bias: 0.0,
        }),
        parallax: Parallax {
            method,
            min_layers: 8.0,
            max_layers: 32.0,
            edge: EdgeMode::Clamp,
            ..Parallax::default()
        },
        ..wall_material(albedo, normal)
    };
    Ok(learnopengl_wall(material))
}
