//! A depth-offset parallax caster puts its relief, not its polygon, into the shadow map.
//!
//! A 1×1 square floats over a floor under a directional light, as in `shadows.rs`, but it is
//! a parallax material with a sunken relief (a depth map, clamped edges, `depth_offset`). The
//! light's ray through a floor point enters the square's polygon at `q1`; the CPU twin of the
//! march (`relief_core::shading::parallax::parallax_uv`, the ray towards the light as its view
//! vector) says where it hits the relief, and a hit whose UV leaves the square is discarded,
//! so light passes there. The GPU must agree with that prediction everywhere but within
//! [`BAND_TEXELS`] shadow-map texels of either outline, and where the relief's prediction
//! differs from the flat polygon's the same caster without `depth_offset` must still shadow.
//! And the relief itself, lit from the side, must be no darker with its light's shadow map
//! than without it.

mod common;

use std::sync::Arc;

use glam::{Mat4, UVec2, Vec2, Vec3};
use relief_core::material::{EdgeMode, HeightKind, HeightMap, Parallax, ParallaxMethod};
use relief_core::shading::parallax::{ParallaxParams, parallax_uv};
use relief_core::shading::shadow::ShadowPlan;
use relief_core::shading::{diffuse_term, light_vector};
use relief_core::texture::{ColorSpace, Texture};
use relief_core::{Light, Material, Object, OutputEncoding, Scene, primitives};
use relief_render::render_to_image;

const SIZE: u32 = 192;
const HALF: f32 = 2.0;
const MAP: u32 = 256;
const BAND_TEXELS: f32 = 3.0;
const HEIGHT: f32 = 0.6;
const CENTRE: Vec2 = Vec2::new(-0.1, 0.1);
/// The relief's depth as stored (128/255) and its scale: the hit lies 0.25 below the polygon.
const DEPTH_TEXEL: u8 = 128;
const SCALE: f32 = 0.5;

fn white() -> Material {
    common::matte_white()
}

fn relief(depth_offset: bool) -> Material {
    let t = DEPTH_TEXEL;
    Material {
        height_map: Some(HeightMap {
            texture: Arc::new(Texture::solid("depth", [t, t, t, 255], ColorSpace::Linear)),
            kind: HeightKind::Depth,
            channel: Default::default(),
            scale: SCALE,
            bias: 0.0,
        }),
        parallax: Parallax {
            method: ParallaxMethod::Occlusion,
            edge: EdgeMode::Clamp,
            depth_offset,
            ..Parallax::default()
        },
        ..white()
    }
}

fn scene(light: Light, depth_offset: bool) -> Scene {
    let mut scene = common::floor_from_above(HALF, white());
    scene.objects.push(Object::new(
        "relief",
        primitives::quad(1.0, 1.0),
        Mat4::from_translation(CENTRE.extend(HEIGHT)),
        relief(depth_offset),
    ));
    scene.lights = vec![light.with_shadows()];
    scene.settings.msaa = 1;
    scene.settings.output = OutputEncoding::Linear;
    scene.settings.size = UVec2::splat(SIZE);
    scene.settings.shadow_map_size = MAP;
    scene
}

/// Signed distance from `q` to the square in its plane (negative inside).
fn square_distance(q: Vec2) -> f32 {
    let d = (q - CENTRE).abs() - Vec2::splat(0.5);
    d.max(Vec2::ZERO).length() + d.x.max(d.y).min(0.0)
}

#[test]
fn a_depth_offset_caster_shadows_with_its_relief() {
    let light = Light::directional(Vec3::new(1.2, -0.8, -1.0), Vec3::ONE);
    let (_ctx, mut renderer) = common::gpu();
    let with = scene(light, true);
    let relief_image = render_to_image(&mut renderer, &with, SIZE, SIZE).unwrap();
    let flat_image = render_to_image(&mut renderer, &scene(light, false), SIZE, SIZE).unwrap();
    let texel = ShadowPlan::of(&with).lights[0].as_ref().unwrap().texel;
    let material = &with.objects[1].material;
    let params = ParallaxParams::of(material);
    let depth = |_uv: Vec2| DEPTH_TEXEL as f32 / 255.0;
    let (mut mismatches, mut differ, mut flat_shadows_there, mut relief_shadow) = (0, 0, 0, 0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let p = Vec2::new(
                ((x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0) * HALF,
                (1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0) * HALF,
            )
            .extend(0.0);
            if square_distance(p.truncate()) < 2.0 * HALF / SIZE as f32 {
                continue;
            }
            let (l, _) = light_vector(&light, p);
            let lit = diffuse_term(Vec3::Z, l);
            // Where the ray towards the light enters the polygon, and its UV there (the quad's
            // frame is the world's: T = +X, B = +Y, N = +Z).
            let q1 = p + l * (HEIGHT / l.z);
            let uv = q1.truncate() - CENTRE + Vec2::splat(0.5);
            let hit = parallax_uv(uv, l, &params, depth);
            // The hit in world units below the polygon, as the shader places it.
            let q2 = q1 - l * (hit.depth * SCALE / l.z);
            let on_polygon = square_distance(q1.truncate()) < 0.0;
            let inside = hit.uv.cmpge(Vec2::ZERO).all() && hit.uv.cmple(Vec2::ONE).all();
            let predicted = on_polygon && inside;
            let flat = on_polygon;
            let band = square_distance(q1.truncate())
                .abs()
                .min(square_distance(q2.truncate()).abs())
                / texel;
            if band <= BAND_TEXELS {
                continue;
            }
            let shadowed =
                |img: &image::RgbaImage| (img.get_pixel(x, y)[0] as f32) < 0.5 * lit * 255.0;
            relief_shadow += predicted as usize;
            if shadowed(&relief_image) != predicted {
                mismatches += 1;
            }
            if flat != predicted {
                differ += 1;
                flat_shadows_there += shadowed(&flat_image) as usize;
            }
        }
    }
    eprintln!(
        "{relief_shadow} pixels in the relief's shadow, {differ} where the flat polygon's \
         differs ({flat_shadows_there} of them shadowed without depth offset), {mismatches} \
         mismatches"
    );
    assert!(relief_shadow > 500, "the relief must cast a shadow");
    assert!(
        differ > 300,
        "the displaced outline must differ from the polygon's"
    );
    assert_eq!(
        mismatches, 0,
        "pixels disagree with the relief's predicted shadow"
    );
    assert_eq!(
        flat_shadows_there, differ,
        "without depth offset the polygon casts the flat shadow there"
    );
}

/// The relief casts into the map at its hit and looks the map up at its hit: lit from the
/// side with nothing above it, its own entry must not darken it (no acne, no second
/// darkening on top of its self-shadowing, which is on here too).
#[test]
fn a_relief_is_not_darkened_by_its_own_entry_in_the_map() {
    let light = Light::directional(Vec3::new(1.2, -0.8, -1.0), Vec3::ONE);
    let (_ctx, mut renderer) = common::gpu();
    let mut mapped = scene(light, true);
    mapped.objects[1].material.parallax.shadows = true;
    let mut unmapped = mapped.clone();
    unmapped.lights[0].shadow.enabled = false;
    let a = render_to_image(&mut renderer, &mapped, SIZE, SIZE).unwrap();
    let b = render_to_image(&mut renderer, &unmapped, SIZE, SIZE).unwrap();
    let (mut inside, mut darker) = (0, 0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let p = Vec2::new(
                ((x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0) * HALF,
                (1.0 - (y as f32 + 0.5) / SIZE as f32 * 2.0) * HALF,
            );
            // Away from the clamped edges, where the march may leave the texture.
            if square_distance(p) > -0.1 {
                continue;
            }
            inside += 1;
            let (m, u) = (a.get_pixel(x, y)[0], b.get_pixel(x, y)[0]);
            assert!(u > 40, "the relief must be lit at ({x}, {y}): {u}");
            darker += usize::from(m + 2 < u);
        }
    }
    assert!(inside > 1000, "{inside} pixels of relief checked");
    assert_eq!(
        darker, 0,
        "{darker} of {inside} relief pixels darkened by the relief's own shadow-map entry"
    );
}
