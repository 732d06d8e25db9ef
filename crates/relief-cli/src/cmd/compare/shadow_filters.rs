//! The `--shadow-filters` figure: one contact shadow under every [`ShadowFilter`].

use glam::{Mat4, Vec3};
use relief_core::{Camera, Light, Material, Object, Projection, Scene, ShadowFilter, primitives};

/// A post and a block standing on a plain floor under a low directional light: where they
/// touch the floor their shadows start hard, and the post's grows softer towards its tip
/// under `pcss`. Coarse 512² maps, so each filter's footprint shows.
fn contact_scene() -> Scene {
    let mut scene = Scene::new(Camera::look_at(
        Vec3::new(0.5, 2.4, 2.9),
        Vec3::new(0.5, 0.0, 0.0),
        Projection::Perspective {
            fov_y: 45f32.to_radians(),
            near: 0.1,
            far: 20.0,
        },
    ));
    let plain = Material {
        albedo: Vec3::splat(0.8),
        ambient: 0.12,
        specular_strength: 0.0,
        ..Material::default()
    };
    scene.objects.push(Object::new(
        "floor",
        primitives::plane(4.0, 1.0),
        Mat4::IDENTITY,
        plain.clone(),
    ));
    scene.objects.push(Object::new(
        "post",
        primitives::cube(1.0),
        Mat4::from_translation(Vec3::new(-0.3, 0.8, 0.0))
            * Mat4::from_scale(Vec3::new(0.1, 1.6, 0.1)),
        plain.clone(),
    ));
    scene.objects.push(Object::new(
        "block",
        primitives::cube(0.4),
        Mat4::from_translation(Vec3::new(-0.1, 0.2, 0.75)),
        plain,
    ));
    let mut sun = Light::directional(Vec3::new(1.0, -0.9, -0.35), Vec3::splat(1.1)).with_shadows();
    sun.shadow.size = 0.08;
    scene.lights = vec![sun];
    scene.settings.shadow_map_size = 512;
    scene
}

/// One panel per filter, named as `--shadow-filter` names it.
pub fn panels() -> Vec<(String, Scene)> {
    ShadowFilter::ALL
        .iter()
        .map(|f| {
            let mut s = contact_scene();
            s.settings.shadow_filter = *f;
            (f.name().to_owned(), s)
        })
        .collect()
}
