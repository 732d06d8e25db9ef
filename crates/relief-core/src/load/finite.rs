//! The last check of every loaded model: each float that will reach the GPU is finite.
//!
//! Values arrive by many roads (material factors, `KHR_texture_transform`, light colours times
//! intensities, node matrices, MTL statements), and a JSON number such as `1e39` is finite in
//! the file but infinite as `f32`. Rather than trust each road, the finished objects, lights
//! and camera are checked once, so a bad value is an error naming its element, as in a TOML
//! scene, instead of a black or missing render.

use glam::Vec3;

use super::{LoadError, LoadedScene};
use crate::camera::Projection;
use crate::light::{Attenuation, Light, LightKind};
use crate::material::Material;

/// The first non-finite value of `scene`, as an error naming `file` and the element.
pub(crate) fn check(scene: &LoadedScene, file: &str) -> Result<(), LoadError> {
    let invalid = |element: String, what: &str| LoadError::Invalid {
        file: file.to_owned(),
        element,
        message: format!("{what} is not finite"),
    };
    for (i, o) in scene.objects.iter().enumerate() {
        let element = || format!("object {i} ({})", o.name);
        if !o.transform.is_finite() {
            return Err(invalid(element(), "transform"));
        }
        if let Some(what) = material_fault(&o.material) {
            return Err(invalid(element(), &format!("material {what}")));
        }
        // A negative colour has no meaning; a glTF factor or an MTL `Kd` can still carry one.
        if o.material.albedo.min_element() < 0.0 {
            return Err(LoadError::Invalid {
                file: file.to_owned(),
                element: element(),
                message: format!("material colour {} is negative", o.material.albedo),
            });
        }
    }
    for (i, l) in scene.lights.iter().enumerate() {
        if let Some(what) = light_fault(l) {
            return Err(invalid(format!("light {i}"), what));
        }
    }
    if let Some(c) = &scene.camera {
        let (a, b, c2) = match c.projection {
            Projection::Perspective { fov_y, near, far } => (fov_y, near, far),
            Projection::Orthographic { height, near, far } => (height, near, far),
        };
        let ok = [c.position, c.target, c.up].iter().all(|v| v.is_finite())
            && [a, b, c2].iter().all(|v| v.is_finite());
        if !ok {
            return Err(invalid("camera".to_owned(), "position or projection"));
        }
    }
    Ok(())
}

fn material_fault(m: &Material) -> Option<&'static str> {
    let normal = m.normal_map.as_ref();
    let height = m.height_map.as_ref();
    let p = &m.parallax;
    [
        ("colour", m.albedo.is_finite()),
        ("alpha", m.alpha.is_finite()),
        ("alpha cutoff", m.alpha_cutoff.is_none_or(f32::is_finite)),
        ("ambient", m.ambient.is_finite()),
        ("specular strength", m.specular_strength.is_finite()),
        ("shininess", m.shininess.is_finite()),
        ("texture transform", m.uv_transform.is_finite()),
        (
            "normal map strength",
            normal.is_none_or(|n| n.strength.is_finite()),
        ),
        (
            "height map scale or bias",
            height.is_none_or(|h| h.scale.is_finite() && h.bias.is_finite()),
        ),
        (
            "parallax layers",
            p.min_layers.is_finite() && p.max_layers.is_finite(),
        ),
    ]
    .into_iter()
    .find(|(_, ok)| !ok)
    .map(|(what, _)| what)
}

fn light_fault(l: &Light) -> Option<&'static str> {
    let att = |a: &Attenuation| {
        [a.constant, a.linear, a.quadratic]
            .iter()
            .all(|v| v.is_finite())
    };
    let vecs = |v: &[Vec3]| v.iter().all(|v| v.is_finite());
    if !l.color.is_finite() {
        return Some("colour times intensity");
    }
    let ok = match &l.kind {
        LightKind::Point {
            position,
            attenuation,
        } => vecs(&[*position]) && att(attenuation),
        LightKind::Directional { direction } => vecs(&[*direction]),
        LightKind::Spot {
            position,
            direction,
            inner,
            outer,
            attenuation,
        } => {
            vecs(&[*position, *direction])
                && inner.is_finite()
                && outer.is_finite()
                && att(attenuation)
        }
    };
    (!ok).then_some("position, direction, cone or attenuation")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Object;

    #[test]
    fn every_non_finite_value_is_named() {
        let mut scene = LoadedScene::default();
        let quad = crate::primitives::quad(1.0, 1.0);
        let mut m = Material::default();
        m.uv_transform.x_axis.x = f32::INFINITY;
        scene
            .objects
            .push(Object::new("wall", quad, glam::Mat4::IDENTITY, m));
        let e = check(&scene, "m.gltf").unwrap_err().to_string();
        assert_eq!(
            e,
            "m.gltf: object 0 (wall): material texture transform is not finite"
        );
        scene.objects[0].material = Material {
            albedo: Vec3::new(0.5, -0.1, 0.5),
            ..Material::default()
        };
        let e = check(&scene, "m.gltf").unwrap_err().to_string();
        assert_eq!(
            e,
            "m.gltf: object 0 (wall): material colour [0.5, -0.1, 0.5] is negative"
        );
        scene.objects.clear();
        scene
            .lights
            .push(Light::point(Vec3::ZERO, Vec3::splat(f32::INFINITY)));
        let e = check(&scene, "m.gltf").unwrap_err().to_string();
        assert_eq!(e, "m.gltf: light 0: colour times intensity is not finite");
        scene.lights[0] = Light::spot(Vec3::ZERO, Vec3::X, f32::NAN, 0.5, Vec3::ONE);
        assert!(check(&scene, "m.gltf").is_err());
        scene.lights[0] = Light::point(Vec3::ZERO, Vec3::ONE);
        assert!(check(&scene, "m.gltf").is_ok());
    }
}
