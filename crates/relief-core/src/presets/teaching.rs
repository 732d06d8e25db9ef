//! Scenes of `relief compare`'s teaching figures: what the two TBN strategies do differently,
//! and what a normal map read with the wrong green channel looks like.

use glam::{Mat4, UVec2, Vec3};

use crate::camera::{Camera, Projection};
use crate::light::Light;
use crate::material::{Material, NormalConvention, ParallaxMethod};
use crate::primitives;
use crate::procedural::ProceduralKind;
use crate::scene::{Object, Scene, TbnStrategy};

use super::procedural_material;

/// A low-poly sphere with a brick normal map under a close point light, shaded with
/// `strategy`. Coarse on purpose: the tangent strategy interpolates tangent-space light and
/// view vectors between vertices far apart, where the world strategy builds the frame at every
/// fragment, so the two part visibly (on a fine mesh or a flat wall they agree).
pub fn tbn_sphere(strategy: TbnStrategy) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, 0.4, 3.0),
        Vec3::ZERO,
        Projection::Perspective {
            fov_y: 42f32.to_radians(),
            near: 0.1,
            far: 20.0,
        },
    ));
    let material = Material {
        shininess: 48.0,
        specular_strength: 0.7,
        ambient: 0.04,
        height_map: None,
        ..procedural_material(ProceduralKind::Bricks, 256, 1, ParallaxMethod::None)
    };
    scene.objects.push(Object::new(
        "sphere",
        primitives::uv_sphere(1.0, 10, 6),
        Mat4::from_rotation_y(0.3),
        material,
    ));
    scene.lights = vec![Light::point(Vec3::new(0.9, 1.0, 1.4), Vec3::splat(1.3))];
    scene.settings.tbn = strategy;
    scene.settings.size = UVec2::new(480, 360);
    scene
}

/// A riveted panel seen head-on, lit from the upper left, its (OpenGL) normal map read as
/// `read_as`: read right the rivets are lit on their upper-left side, as the light is; read
/// with the green channel flipped they are lit from below, and look like dents.
pub fn convention_panel(read_as: NormalConvention) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, 0.0, 0.7),
        Vec3::ZERO,
        Projection::Perspective {
            fov_y: 45f32.to_radians(),
            near: 0.1,
            far: 20.0,
        },
    ));
    let mut material = Material {
        shininess: 32.0,
        specular_strength: 0.5,
        ambient: 0.05,
        height_map: None,
        ..procedural_material(ProceduralKind::Rivets, 512, 3, ParallaxMethod::None)
    };
    if let Some(n) = &mut material.normal_map {
        n.convention = read_as;
        n.strength = 1.5;
    }
    scene.objects.push(Object::new(
        "panel",
        primitives::quad(2.0, 2.0),
        Mat4::IDENTITY,
        material,
    ));
    scene.lights = vec![Light::point(Vec3::new(-0.9, 0.9, 0.3), Vec3::splat(1.4))];
    scene.settings.size = UVec2::new(480, 360);
    scene
}
