//! Scenes of `relief compare`'s teaching figures: what the two TBN strategies do differently,
//! what a normal map read with the wrong green channel looks like, and a normal-mapped floor
//! whose highlight aliases when minified, and a parallax sphere whose silhouette is the
//! mesh's or the relief's.

use glam::{Mat3, Mat4, UVec2, Vec2, Vec3};

use crate::camera::{Camera, Projection};
use crate::light::Light;
use crate::material::NormalMap;
use crate::material::{Material, NormalConvention, ParallaxMethod, Silhouette, SpecularAa};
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

/// A glossy cobblestone floor seen from 40° above, lit from the far side at the same
/// elevation so its highlight glances towards the eye, with `aa` specular anti-aliasing. Each
/// pixel covers several texels of the normal map: minified enough that the mip chain averages
/// many normals, little enough that a 4×4-supersampled render reads the map near its own
/// resolution and so shows the true sheen. Without anti-aliasing the
/// averaged normals keep the full exponent and the highlight breaks into glints that change
/// from frame to frame; with it the highlight spreads the way the texels' own highlights
/// average. No albedo map, so the highlight is all there is to see.
pub fn specular_aa_floor(aa: SpecularAa) -> Scene {
    let elevation = 40f32.to_radians();
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, elevation.sin(), elevation.cos()) * 3.0,
        Vec3::ZERO,
        Projection::Perspective {
            fov_y: 40f32.to_radians(),
            near: 0.05,
            far: 30.0,
        },
    ));
    let cobbles = crate::procedural::generate(ProceduralKind::Cobblestones, 256, 5);
    let material = Material {
        shininess: 16.0,
        specular_strength: 1.0,
        ambient: 0.05,
        normal_map: Some(NormalMap::new(std::sync::Arc::new(cobbles.normal))),
        specular_aa: aa,
        ..Material::colored(Vec3::new(0.12, 0.1, 0.09))
    };
    scene.objects.push(Object::new(
        "floor",
        primitives::plane(8.0, 24.0),
        Mat4::IDENTITY,
        material,
    ));
    // Opposite the camera at its elevation: the mirror direction reaches the eye at the centre.
    scene.lights = vec![Light::directional(
        Vec3::new(0.0, -elevation.sin(), elevation.cos()),
        Vec3::new(1.0, 0.95, 0.85),
    )];
    scene.settings.size = UVec2::new(480, 360);
    scene
}

/// Height scale of [`silhouette_sphere`]'s cobblestones in UV units: with the texture repeated
/// 4 × 2 times the sphere's UV unit is π/2 world units at the equator, so the relief is about
/// 0.079 deep on a unit sphere.
pub const SILHOUETTE_SPHERE_DEPTH: f32 = 0.05;

/// A cobblestone sphere with parallax occlusion, a little above eye level and lit from the
/// upper left, with `silhouette`: flat keeps the smooth outline of the mesh, curved clips it
/// to the stones, the mortar between them cutting notches into the outline.
pub fn silhouette_sphere(silhouette: Silhouette) -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.0, 0.35, 3.1),
        Vec3::ZERO,
        Projection::Perspective {
            fov_y: 42f32.to_radians(),
            near: 0.1,
            far: 20.0,
        },
    ));
    let mut material = Material {
        shininess: 24.0,
        specular_strength: 0.3,
        ambient: 0.08,
        // Square texels at the equator: the circumference 2π over 4 repeats, the half meridian
        // π over 2.
        uv_transform: Mat3::from_scale(Vec2::new(4.0, 2.0)),
        ..procedural_material(
            ProceduralKind::Cobblestones,
            512,
            1,
            ParallaxMethod::Occlusion,
        )
    };
    if let Some(h) = &mut material.height_map {
        h.scale = SILHOUETTE_SPHERE_DEPTH;
    }
    material.parallax.silhouette = silhouette;
    scene.objects.push(Object::new(
        "sphere",
        primitives::uv_sphere(1.0, 96, 48),
        Mat4::from_rotation_y(0.4),
        material,
    ));
    scene.lights = vec![Light::point(Vec3::new(-2.0, 2.0, 3.0), Vec3::splat(1.2))];
    scene.settings.clear_color = glam::Vec4::new(0.18, 0.2, 0.24, 1.0);
    scene.settings.size = UVec2::new(480, 360);
    scene
}
