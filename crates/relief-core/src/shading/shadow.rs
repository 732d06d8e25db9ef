//! Shadow maps: how each light sees the scene ([`ShadowPlan`], used by the renderer to fill
//! its uniforms, so both sides use one projection), and the CPU twins of the shadow test in
//! `relief-render/src/shaders/shadow.wgsl`: the lookup point with its biases, the projection
//! into a layer and the rule that combines a shadow map with the height field's
//! self-shadowing. The filters are in [`super::shadow_filter`].
//!
//! A directional light gets one orthographic view fitted to the scene's bounds, a spot one
//! perspective view covering its outer cone, a point light six 90° views (the faces of a cube,
//! stored as six layers of the same array, so no cube-map sampling conventions are involved).

use glam::camera::rh::proj::directx::{orthographic, perspective};
use glam::camera::rh::view::look_to_mat4;
use glam::{Mat4, Vec3};

use crate::light::{Light, LightKind, MAX_LIGHTS, ShadowSettings};
use crate::scene::Scene;

/// Views of a point light: the faces +X, −X, +Y, −Y, +Z, −Z.
pub const POINT_FACES: usize = 6;

/// The most layers a frame can need: every light a point light.
pub const MAX_SHADOW_VIEWS: usize = POINT_FACES * MAX_LIGHTS;

/// `cos θ` below this is treated as this when the slope bias takes `tan θ`, so a surface seen
/// edge-on by the light gets a bounded bias (tan ≈ 10) instead of an infinite one.
pub const MIN_BIAS_COS: f32 = 0.1;

/// Texels of margin each view has at least beyond what it must cover, so a filter (5×5 taps
/// of 2×2 texels, a 3-texel Poisson disk) never reads past a view's edge where the next face
/// takes over; wider filters get their reach ([`view_margin`]).
pub const VIEW_MARGIN_TEXELS: f32 = 4.0;

/// The margin of every view for a filter reaching `reach` texels from its centre.
pub fn view_margin(reach: f32) -> f32 {
    VIEW_MARGIN_TEXELS.max(reach + 1.0)
}

/// How one light's shadow is stored and looked up.
#[derive(Debug, Clone, PartialEq)]
pub struct LightShadow {
    /// Its first layer in the frame's shadow map array.
    pub first_layer: u32,
    /// One view-projection per layer (world → clip, depth in [0, 1]).
    pub views: Vec<Mat4>,
    /// World size of a texel: absolute for a directional light, at unit distance for spots
    /// and point lights.
    pub texel: f32,
    /// The light's bias and offsets, and whether it casts at all.
    pub settings: ShadowSettings,
}

/// Every light's shadow for one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ShadowPlan {
    /// One entry per light slot (at most [`MAX_LIGHTS`]); `None` for a light without shadows.
    pub lights: Vec<Option<LightShadow>>,
    /// Layers the lights take in all.
    pub layers: u32,
    /// Side of a layer in texels.
    pub size: u32,
}

/// Bit `i` set: light slot `i` casts shadows. A scene with nothing in it casts none.
pub fn shadow_casters(scene: &Scene) -> u32 {
    let bits = scene
        .lights
        .iter()
        .take(MAX_LIGHTS)
        .enumerate()
        .filter(|(_, l)| l.shadow.enabled)
        .fold(0, |bits, (i, _)| bits | (1 << i));
    if bits != 0 && scene.bounds().is_none() {
        return 0;
    }
    bits
}

impl ShadowPlan {
    /// The views of every casting light in `scene`, fitted to its bounds.
    pub fn of(scene: &Scene) -> Self {
        let size = scene.settings.shadow_map_size;
        let casters = shadow_casters(scene);
        let mut layers = 0;
        let bounds = if casters == 0 { None } else { scene.bounds() };
        let lights = scene
            .lights
            .iter()
            .take(MAX_LIGHTS)
            .enumerate()
            .map(|(i, light)| {
                let bounds = bounds.filter(|_| casters & (1 << i) != 0)?;
                let margin = view_margin(scene.settings.shadow_filter.reach());
                let (views, texel) = light_views(light, bounds, size, margin);
                let first_layer = layers;
                layers += views.len() as u32;
                Some(LightShadow {
                    first_layer,
                    views,
                    texel,
                    settings: light.shadow,
                })
            })
            .collect();
        Self {
            lights,
            layers,
            size,
        }
    }

    /// Bit `i` set where light slot `i` has a shadow map.
    pub fn casters(&self) -> u32 {
        self.lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.is_some())
            .fold(0, |bits, (i, _)| bits | (1 << i))
    }
}

/// An up vector that is not parallel to `dir`.
fn up_for(dir: Vec3) -> Vec3 {
    if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y }
}

/// The views of `light` over a scene within `bounds`, with `margin` texels to spare at their
/// edges ([`view_margin`]), and the world size of one texel.
pub fn light_views(
    light: &Light,
    bounds: (Vec3, Vec3),
    size: u32,
    margin: f32,
) -> (Vec<Mat4>, f32) {
    let (lo, hi) = bounds;
    let corners: Vec<Vec3> = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
        .collect();
    let size = size.max(1) as f32;
    let margin = 1.0 + margin * 2.0 / size;
    // Near and far planes of a light at `p`: everything in the bounds lies between them.
    let depth_range = |p: Vec3| {
        let far = corners.iter().map(|c| c.distance(p)).fold(0.0, f32::max) * 1.01 + 1e-3;
        let nearest = p.clamp(lo, hi).distance(p);
        (((nearest * 0.9).max(far * 1e-3)).max(1e-4), far)
    };
    match light.kind {
        LightKind::Directional { direction } => {
            let dir = direction.normalize_or(Vec3::NEG_Y);
            let centre = (lo + hi) * 0.5;
            let radius = ((hi - lo).length() * 0.5).max(1e-3);
            let view = look_to_mat4(centre - dir * 2.0 * radius, dir, up_for(dir));
            let (mut a, mut b) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
            for c in &corners {
                let v = view.transform_point3(*c);
                a = a.min(v);
                b = b.max(v);
            }
            // The margin keeps the filter's taps inside the view at the scene's edge.
            let pad = (b - a).truncate().max_element() * (margin - 1.0) * 0.5 + 1e-4;
            let (a, b) = (a - Vec3::splat(pad), b + Vec3::splat(pad));
            let proj = orthographic(a.x, b.x, a.y, b.y, -b.z, -a.z);
            let texel = (b.x - a.x).max(b.y - a.y) / size;
            (vec![proj * view], texel)
        }
        LightKind::Spot {
            position,
            direction,
            outer,
            ..
        } => {
            let dir = direction.normalize_or(Vec3::NEG_Y);
            let tan_half = outer.min(89f32.to_radians()).tan() * margin;
            let (near, far) = depth_range(position);
            let view = look_to_mat4(position, dir, up_for(dir));
            let proj = perspective(2.0 * tan_half.atan(), 1.0, near, far);
            (vec![proj * view], 2.0 * tan_half / size)
        }
        LightKind::Point { position, .. } => {
            let tan_half = margin;
            let (near, far) = depth_range(position);
            let proj = perspective(2.0 * tan_half.atan(), 1.0, near, far);
            let views = [
                Vec3::X,
                Vec3::NEG_X,
                Vec3::Y,
                Vec3::NEG_Y,
                Vec3::Z,
                Vec3::NEG_Z,
            ]
            .map(|d| proj * look_to_mat4(position, d, up_for(d)))
            .to_vec();
            (views, 2.0 * tan_half / size)
        }
    }
}

/// Which of a point light's six views sees direction `d` (from the light): its major axis.
pub fn cube_face(d: Vec3) -> u32 {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x > 0.0 { 0 } else { 1 }
    } else if a.y >= a.z {
        if d.y > 0.0 { 2 } else { 3 }
    } else if d.z > 0.0 {
        4
    } else {
        5
    }
}

/// World size of one shadow-map texel at `distance` from the light (infinite: directional).
pub fn shadow_texel_world(texel: f32, distance: f32) -> f32 {
    if distance.is_finite() {
        texel * distance
    } else {
        texel
    }
}

/// The point whose depth is compared: `p` moved `normal_offset` texels along the geometric
/// normal `n` and `bias + slope_bias · tan θ · reach` texels towards the light `l` (both
/// unit), where `reach` is how many texels the filter reaches from its centre
/// ([`crate::ShadowFilter::reach`]). The normal offset keeps a surface's own
/// texels from shadowing it where it turns from the light; the slope term covers the depth a
/// filter's footprint spans on a tilted surface, which grows with the footprint.
/// `offsets` are (bias, slope bias, normal offset).
pub fn shadow_lookup_point(
    p: Vec3,
    n: Vec3,
    l: Vec3,
    offsets: Vec3,
    texel_world: f32,
    reach: f32,
) -> Vec3 {
    let c = n.dot(l).clamp(MIN_BIAS_COS, 1.0);
    let tan = (1.0 - c * c).sqrt() / c;
    p + n * (offsets.z * texel_world) + l * ((offsets.x + offsets.y * tan * reach) * texel_world)
}

/// Where the ray from a parallax hit towards the light `l` leaves the polygon's plane (through
/// `surface`, normal `n`). Below the plane the height field's self-shadowing decides; above
/// it the shadow map, which holds the flat polygon: looked up at the hit itself, every hit
/// under the polygon would be in the polygon's own shadow. A surface turned (nearly) away
/// from the light is looked up where its polygon is: the exit would be far off, and such a
/// surface gets no diffuse light to shadow anyway.
pub fn shadow_receiver(hit: Vec3, surface: Vec3, n: Vec3, l: Vec3) -> Vec3 {
    let c = n.dot(l);
    if c > MIN_BIAS_COS {
        hit + l * ((surface - hit).dot(n) / c)
    } else {
        surface
    }
}

/// Position in a layer: texture coordinates (v down, as textures are stored) and depth.
pub fn shadow_project(view_proj: Mat4, p: Vec3) -> Vec3 {
    let clip = view_proj * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    Vec3::new(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, ndc.z)
}

/// A height field's self-shadowing and a shadow map both say how much of a light reaches the
/// point; the darker one wins. Their product would darken twice where the relief's own
/// shadow is also in the map (the displaced point is looked up, so it often is).
pub fn combine_shadows(self_shadow: f32, map: f32) -> f32 {
    self_shadow.min(map)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;
    use crate::material::Material;
    use crate::primitives;
    use crate::scene::Object;

    fn scene_with(lights: Vec<Light>) -> Scene {
        let mut s = Scene::new(Camera::learnopengl());
        s.objects.push(Object::new(
            "floor",
            primitives::plane(4.0, 1.0),
            Mat4::IDENTITY,
            Material::default(),
        ));
        s.lights = lights;
        s
    }

    #[test]
    fn every_corner_of_the_bounds_lies_inside_each_view() {
        let bounds = (Vec3::new(-2.0, -0.5, -2.0), Vec3::new(2.0, 1.5, 2.0));
        let lights = [
            Light::directional(Vec3::new(0.3, -1.0, 0.2), Vec3::ONE),
            Light::directional(Vec3::NEG_Y, Vec3::ONE),
            Light::spot(Vec3::new(0.0, 3.0, 0.0), Vec3::NEG_Y, 0.5, 0.8, Vec3::ONE),
        ];
        for light in lights {
            let (views, _) = light_views(&light, bounds, 512, VIEW_MARGIN_TEXELS);
            for i in 0..8 {
                let c = Vec3::new(
                    if i & 1 == 0 { -2.0 } else { 2.0 },
                    if i & 2 == 0 { -0.5 } else { 1.5 },
                    if i & 4 == 0 { -2.0 } else { 2.0 },
                );
                let p = shadow_project(views[0], c);
                let depth_ok = (0.0..=1.0).contains(&p.z);
                match light.kind {
                    LightKind::Directional { .. } => {
                        assert!(p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0, "{p}");
                        assert!(depth_ok, "{p}");
                    }
                    // A spot covers its cone, not the bounds; the depth range covers them.
                    _ => assert!(depth_ok, "{p}"),
                }
            }
        }
    }

    #[test]
    fn a_point_light_face_sees_every_direction_of_its_axis() {
        let light = Light::point(Vec3::new(0.5, 1.0, 0.0), Vec3::ONE);
        let bounds = (Vec3::splat(-3.0), Vec3::splat(3.0));
        let (views, texel) = light_views(&light, bounds, 256, VIEW_MARGIN_TEXELS);
        assert_eq!(views.len(), POINT_FACES);
        assert!((texel - 2.0 * (1.0 + 8.0 / 256.0) / 256.0).abs() < 1e-6);
        for d in [
            Vec3::new(1.0, 0.99, -0.99),
            Vec3::new(-0.2, -1.0, 0.9),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(0.7, 0.1, 0.71),
        ] {
            let p = Vec3::new(0.5, 1.0, 0.0) + d.normalize();
            let c = shadow_project(views[cube_face(d) as usize], p);
            assert!(c.x > 0.0 && c.x < 1.0 && c.y > 0.0 && c.y < 1.0, "{d}: {c}");
            assert!((0.0..1.0).contains(&c.z), "{d}: {c}");
        }
    }

    #[test]
    fn projection_puts_the_top_of_the_view_at_v_zero() {
        let light = Light::directional(Vec3::NEG_Y, Vec3::ONE);
        let (views, _) = light_views(&light, (Vec3::splat(-1.0), Vec3::splat(1.0)), 64, 4.0);
        // Looking down −Y with +Z up (up_for), +Z is the top of the image.
        let top = shadow_project(views[0], Vec3::new(0.0, 0.0, 0.9));
        let bottom = shadow_project(views[0], Vec3::new(0.0, 0.0, -0.9));
        assert!(top.y < 0.5 && bottom.y > 0.5, "{top} {bottom}");
        let high = shadow_project(views[0], Vec3::new(0.0, 0.9, 0.0));
        let low = shadow_project(views[0], Vec3::new(0.0, -0.9, 0.0));
        assert!(high.z < low.z, "nearer the light is smaller depth");
    }

    #[test]
    fn biases_grow_with_the_slope_and_stay_bounded() {
        let n = Vec3::Y;
        let o = Vec3::new(0.5, 1.5, 1.0);
        let head_on = shadow_lookup_point(Vec3::ZERO, n, Vec3::Y, o, 0.01, 2.0);
        assert!((head_on - Vec3::new(0.0, 0.01 + 0.005, 0.0)).length() < 1e-6);
        let l = Vec3::new(1.0, 1.0, 0.0).normalize();
        let at45 = shadow_lookup_point(Vec3::ZERO, n, l, o, 0.01, 2.0);
        let expect = n * 0.01 + l * (0.5 + 1.5 * 2.0) * 0.01;
        assert!((at45 - expect).length() < 1e-6);
        let wider = shadow_lookup_point(Vec3::ZERO, n, l, o, 0.01, 3.0);
        assert!(wider.dot(l) > at45.dot(l), "a wider filter needs more bias");
        let grazing = shadow_lookup_point(Vec3::ZERO, n, Vec3::X, o, 0.01, 3.0);
        assert!(grazing.is_finite() && grazing.length() < 0.5);
        assert_eq!(shadow_texel_world(0.01, 3.0), 0.03);
        assert_eq!(shadow_texel_world(0.01, f32::INFINITY), 0.01);
    }

    #[test]
    fn the_plan_gives_each_caster_its_layers_in_slot_order() {
        let mut s = scene_with(vec![
            Light::point(Vec3::Y * 2.0, Vec3::ONE).with_shadows(),
            Light::directional(Vec3::NEG_Y, Vec3::ONE),
            Light::spot(Vec3::Y * 2.0, Vec3::NEG_Y, 0.3, 0.5, Vec3::ONE).with_shadows(),
        ]);
        let plan = ShadowPlan::of(&s);
        assert_eq!(plan.casters(), 0b101);
        assert_eq!(shadow_casters(&s), 0b101);
        assert_eq!(plan.layers, 7);
        let first: Vec<_> = plan
            .lights
            .iter()
            .map(|l| l.as_ref().map(|l| l.first_layer))
            .collect();
        assert_eq!(first, [Some(0), None, Some(6)]);
        s.objects.clear();
        assert_eq!(shadow_casters(&s), 0, "nothing to cast or receive");
        assert_eq!(ShadowPlan::of(&s).layers, 0);
    }

    #[test]
    fn a_parallax_hit_is_looked_up_where_its_light_ray_leaves_the_surface() {
        let l = Vec3::new(1.0, 1.0, 0.0).normalize();
        let hit = Vec3::new(0.0, -0.2, 0.0);
        let q = shadow_receiver(hit, Vec3::new(0.3, 0.0, 0.4), Vec3::Y, l);
        assert!(q.y.abs() < 1e-6 && (q.x - 0.2).abs() < 1e-6, "{q}");
        let flat = Vec3::new(0.5, 0.0, 0.5);
        assert_eq!(shadow_receiver(flat, flat, Vec3::Y, l), flat);
        let away = shadow_receiver(hit, flat, Vec3::Y, -l);
        assert_eq!(away, flat, "turned away: the polygon's point");
    }

    #[test]
    fn the_darker_shadow_wins() {
        assert_eq!(combine_shadows(0.3, 0.8), 0.3);
        assert_eq!(combine_shadows(1.0, 0.0), 0.0);
        assert_eq!(combine_shadows(1.0, 1.0), 1.0);
    }
}
