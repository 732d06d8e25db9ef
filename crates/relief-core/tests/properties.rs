//! Properties that must hold for every input, checked on generated ones: tangent frames of any
//! mesh (degenerate ones included), baked normals of any height field, and displaced UVs of
//! every parallax method for any view from above the surface.

use glam::{Vec2, Vec3};
use proptest::prelude::*;
use relief_core::bake::{BakeOptions, HeightField, Kernel, Wrap, height_to_normal};
use relief_core::material::{NormalConvention, ParallaxMethod};
use relief_core::mesh::Mesh;
use relief_core::shading::parallax::{
    ParallaxParams, SHADOW_SHARPNESS, layer_count, parallax_shadow, parallax_uv,
};
use relief_core::tangents::{TangentMethod, generate_tangents};

/// 64 cases keep the suite fast; `PROPTEST_CASES=10000` runs a deeper search.
fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Coordinates from a few scales, with exact repeats likely: collapsed edges and faces,
/// identical UVs and zero normals are what breaks tangent generators.
fn coord() -> impl Strategy<Value = f32> {
    prop_oneof![
        3 => -1.0f32..1.0,
        1 => Just(0.0f32),
        1 => Just(1.0f32),
        1 => -1e4f32..1e4,
        1 => -1e-4f32..1e-4,
    ]
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (coord(), coord(), coord()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn vec2() -> impl Strategy<Value = Vec2> {
    (coord(), coord()).prop_map(|(x, y)| Vec2::new(x, y))
}

/// A valid mesh of 1 to 40 vertices and 1 to 40 triangles over them, anything else arbitrary.
fn mesh() -> impl Strategy<Value = Mesh> {
    (1usize..40).prop_flat_map(|n| {
        (
            prop::collection::vec(vec3(), n),
            prop::collection::vec(vec3(), n),
            prop::collection::vec(vec2(), n),
            prop::collection::vec(0..n as u32, 3..=120),
        )
            .prop_map(|(positions, normals, uvs, mut indices)| {
                indices.truncate(indices.len() / 3 * 3);
                Mesh {
                    positions,
                    normals,
                    uvs,
                    tangents: None,
                    colors: None,
                    indices,
                }
            })
    })
}

proptest! {
    #![proptest_config(config())]

    /// Finite, unit (1e-5), perpendicular to the unit normal (1e-5; +Z for a zero normal) and
    /// w exactly ±1, for both generators and any valid mesh.
    #[test]
    fn tangents_are_unit_orthogonal_and_signed(mesh in mesh(), per_triangle in any::<bool>()) {
        let method = if per_triangle { TangentMethod::PerTriangle } else { TangentMethod::MikkTSpace };
        let mut m = mesh;
        let corners: Vec<_> = m.indices.iter().map(|&i| (m.positions[i as usize], m.uvs[i as usize])).collect();
        generate_tangents(&mut m, method).unwrap();
        prop_assert_eq!(m.validate(), Ok(()));
        let tangents = m.tangents.as_ref().unwrap();
        prop_assert_eq!(tangents.len(), m.vertex_count());
        for (i, (t, n)) in tangents.iter().zip(&m.normals).enumerate() {
            let n = n.try_normalize().unwrap_or(Vec3::Z);
            prop_assert!(t.is_finite(), "tangent {} = {}", i, t);
            prop_assert!((t.truncate().length() - 1.0).abs() < 1e-5, "tangent {} = {} not unit", i, t);
            prop_assert!(t.truncate().dot(n).abs() < 1e-5, "tangent {} = {} not ⟂ {}", i, t, n);
            prop_assert!(t.w == 1.0 || t.w == -1.0, "tangent {} w = {}", i, t.w);
        }
        // Splitting seams may add vertices but never moves a face corner.
        let after: Vec<_> = m.indices.iter().map(|&i| (m.positions[i as usize], m.uvs[i as usize])).collect();
        prop_assert_eq!(corners, after);
    }
}

/// Heights as files and computations give them: mostly in [0, 1], sometimes anything at all,
/// NaN and infinities included.
fn height_value() -> impl Strategy<Value = f32> {
    prop_oneof![
        6 => 0.0f32..=1.0,
        1 => Just(0.0f32),
        1 => prop::num::f32::ANY,
    ]
}

fn height_field() -> impl Strategy<Value = HeightField> {
    (1u32..24, 1u32..24).prop_flat_map(|(w, h)| {
        prop::collection::vec(height_value(), (w * h) as usize)
            .prop_map(move |data| HeightField::new(w, h, data).unwrap())
    })
}

fn bake_options() -> impl Strategy<Value = BakeOptions> {
    (
        prop_oneof![4 => -50.0f32..50.0, 1 => prop::num::f32::ANY],
        prop_oneof![
            Just(Kernel::Central),
            Just(Kernel::Sobel),
            Just(Kernel::Scharr)
        ],
        prop_oneof![Just(Wrap::Repeat), Just(Wrap::Clamp), Just(Wrap::Mirror)],
        prop_oneof![
            Just(NormalConvention::OpenGl),
            Just(NormalConvention::DirectX)
        ],
        any::<bool>(),
    )
        .prop_map(|(strength, kernel, wrap, convention, invert)| BakeOptions {
            strength,
            kernel,
            wrap,
            convention,
            invert,
        })
}

proptest! {
    #![proptest_config(config())]

    /// Every baked normal is unit length (1e-5) and points out of the surface (z > 0), whatever
    /// the heights and options.
    #[test]
    fn baked_normals_are_unit(field in height_field(), opts in bake_options()) {
        let n = height_to_normal(&field, &opts);
        prop_assert_eq!((n.width, n.height), (field.width, field.height));
        for y in 0..n.height {
            for x in 0..n.width {
                let v = n.get(x, y);
                prop_assert!(v.is_finite(), "({}, {}) = {}", x, y, v);
                prop_assert!((v.length() - 1.0).abs() < 1e-5, "({}, {}) = {} has length {}", x, y, v, v.length());
                prop_assert!(v.z > 0.0, "({}, {}) = {}", x, y, v);
            }
        }
    }
}

fn parallax_params() -> impl Strategy<Value = ParallaxParams> {
    (
        proptest::sample::select(ParallaxMethod::ALL.to_vec()),
        -1.0f32..1.0,
        -0.2f32..0.2,
        0.0f32..300.0,
        0.0f32..300.0,
        0u32..64,
    )
        .prop_map(
            |(method, height_scale, height_bias, min_layers, max_layers, refine_steps)| {
                ParallaxParams {
                    method,
                    height_scale,
                    height_bias,
                    min_layers,
                    max_layers,
                    refine_steps,
                }
            },
        )
}

/// A unit view vector with V.z > 0, down to grazing angles of a millionth.
fn view() -> impl Strategy<Value = Vec3> {
    (
        -1.0f32..1.0,
        -1.0f32..1.0,
        prop_oneof![0.0f32..1.0, 1e-7f32..1e-3, Just(f32::MIN_POSITIVE)],
    )
        .prop_filter_map("V.z must stay positive", |(x, y, z)| {
            Vec3::new(x, y, z).try_normalize().filter(|v| v.z > 0.0)
        })
}

proptest! {
    #![proptest_config(config())]

    /// The displaced UV and the hit depth are finite for every method, view from above and
    /// depth field (a random periodic table, values a little outside [0, 1] as float maps
    /// allow).
    #[test]
    fn displaced_uvs_are_finite(
        uv in (-4.0f32..4.0, -4.0f32..4.0),
        v in view(),
        p in parallax_params(),
        table in prop::collection::vec(-0.5f32..1.5, 16..64),
    ) {
        let n = table.len();
        let depth_at = |uv: Vec2| {
            let i = ((uv.x * 7.0).floor() as i64 + (uv.y * 13.0).floor() as i64 * 7)
                .rem_euclid(n as i64) as usize;
            table[i]
        };
        let r = parallax_uv(Vec2::new(uv.0, uv.1), v, &p, depth_at);
        prop_assert!(r.uv.is_finite() && r.depth.is_finite() && r.steps.is_finite(), "{:?}", r);
    }
}

/// The self-shadow march as it was before it stopped early: every step to the top, or to full
/// shadow.
fn shadow_every_step(
    uv: Vec2,
    depth: f32,
    l: Vec3,
    p: &ParallaxParams,
    depth_at: impl Fn(Vec2) -> f32,
) -> f32 {
    if l.z <= 0.0 {
        return 0.0;
    }
    if depth <= 1e-4 {
        return 1.0;
    }
    let steps = (layer_count(p, l.z) * depth).ceil().max(1.0);
    let layer_depth = depth / steps;
    let delta = l.truncate() / l.z * p.height_scale * layer_depth;
    let weight = SHADOW_SHARPNESS / steps;
    let (mut cur_uv, mut r) = (uv + delta, steps - 1.0);
    let mut worst = 0.0f32;
    while !(r <= 0.0 || worst >= 1.0) {
        let d = depth_at(cur_uv).max(0.0);
        let cur_layer = r * layer_depth;
        if d < cur_layer {
            worst = worst.max((cur_layer - d) * r * weight);
        }
        cur_uv += delta;
        r -= 1.0;
    }
    1.0 - worst.clamp(0.0, 1.0)
}

proptest! {
    // Cheap cases, and a bound that is wrong only somewhere along some rays: many of them.
    #![proptest_config(ProptestConfig { cases: config().cases.max(4096), ..config() })]

    /// The self-shadow march stops as soon as no later step could darken the point more, and
    /// that changes no answer by a bit: random depth fields (a little outside [0, 1], as float
    /// maps allow), start depths, layer counts and light directions down to grazing.
    #[test]
    fn self_shadows_stop_early_without_changing_the_answer(
        uv in (-4.0f32..4.0, -4.0f32..4.0),
        l in view(),
        depth in 0.0f32..1.0,
        layers in (1.0f32..64.0, 1.0f32..64.0),
        scale in 0.0f32..0.3,
        table in prop::collection::vec(-0.2f32..1.2, 16..64),
    ) {
        let n = table.len();
        // Bilinear between the table's entries, so rays see slopes as well as steps.
        let depth_at = |uv: Vec2| {
            let (x, y) = (uv.x * 9.0, uv.y * 5.0);
            let at = |i: f32, j: f32| {
                let (i, j) = (i.rem_euclid(9.0) as usize, j.rem_euclid(7.0) as usize);
                table[(i + j * 9) % n]
            };
            let (fx, fy) = (x - x.floor(), y - y.floor());
            let (x0, y0) = (x.floor(), y.floor());
            let top = at(x0, y0) * (1.0 - fx) + at(x0 + 1.0, y0) * fx;
            let bottom = at(x0, y0 + 1.0) * (1.0 - fx) + at(x0 + 1.0, y0 + 1.0) * fx;
            top * (1.0 - fy) + bottom * fy
        };
        let p = ParallaxParams {
            method: ParallaxMethod::Occlusion,
            height_scale: scale,
            height_bias: 0.0,
            min_layers: layers.0.min(layers.1),
            max_layers: layers.0.max(layers.1),
            refine_steps: 0,
        };
        let uv = Vec2::new(uv.0, uv.1);
        let fast = parallax_shadow(uv, depth, l, &p, depth_at);
        let plain = shadow_every_step(uv, depth, l, &p, depth_at);
        prop_assert_eq!(fast.to_bits(), plain.to_bits(), "{} against {}", fast, plain);
    }
}
