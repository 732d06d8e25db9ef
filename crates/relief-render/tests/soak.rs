//! One renderer, 1000 frames, 50 different scenes: every scene brings new meshes and textures
//! (new `Arc`s, so the renderer's caches fill and must be pruned), other lights and materials.
//! What selects a pipeline (preset, parallax methods, light count, MSAA, TBN, debug view,
//! which lights cast shadows and the shadow filter)
//! cycles every 5 scenes (100 frames), so that by frame 200 every pipeline is built and the
//! allocator has seen every transition twice: later growth can only be a leak. Resident memory
//! may not grow by 5% or more from frames 101–200 to frames 901–1000, no pipeline may be built
//! after frame 200, and the caches hold only what the last scene uses.

mod common;

use std::sync::Arc;

use glam::Vec3;
use relief_core::material::ParallaxMethod;
use relief_core::presets;
use relief_core::procedural::ProceduralKind;
use relief_core::{
    DebugView, Light, LightingModel, Scene, ShadowFilter, ShadowSettings, TbnStrategy,
};
use relief_render::HeadlessTarget;

const SCENES: usize = 50;
const FRAMES_PER_SCENE: usize = 20;
const SIZE: u32 = 64;

/// Resident memory of this process in bytes.
fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .expect("resident pages");
    pages * 4096
}

const METHODS: &[ParallaxMethod] = &ParallaxMethod::ALL;

/// Scenes whose pipelines repeat: `i % PIPELINE_PERIOD` alone decides them.
const PIPELINE_PERIOD: usize = 5;

/// Scene `i`: a preset with every mesh copied into a new `Arc`, procedural maps generated for
/// it alone, its own lights, and the pipeline-selecting settings of variant `i % 5`.
fn scene(i: usize) -> Scene {
    let v = i % PIPELINE_PERIOD;
    let mut s = match v % 3 {
        0 => presets::default_scene(),
        1 => presets::phong_cutoff(if v.is_multiple_of(2) {
            LightingModel::Phong
        } else {
            LightingModel::BlinnPhong
        }),
        _ => presets::parallax_wall(METHODS[v % METHODS.len()], presets::WallView::Oblique),
    };
    let kind = ProceduralKind::ALL[i % ProceduralKind::ALL.len()];
    for (k, o) in s.objects.iter_mut().enumerate() {
        o.mesh = Arc::new((*o.mesh).clone());
        if (v + k).is_multiple_of(2) {
            let mut m = presets::procedural_material(
                kind,
                16 + 8 * (i % 4) as u32,
                (i * 7 + k) as u64,
                METHODS[(v + k) % METHODS.len()],
            );
            m.shininess = 4.0 + (i * 13 % 120) as f32;
            m.lighting = if k.is_multiple_of(2) {
                LightingModel::Phong
            } else {
                LightingModel::BlinnPhong
            };
            o.material = m;
        }
    }
    let n = 1 + v % 4;
    s.lights = (0..n)
        .map(|l| {
            let a = (i * 3 + l) as f32;
            let colour = Vec3::new(0.3 + 0.1 * (l as f32), 0.8, 1.0 - 0.1 * (l as f32));
            let light = match l % 3 {
                0 => Light::point(Vec3::new(a.sin() * 3.0, 2.0, a.cos() * 3.0), colour),
                1 => Light::directional(Vec3::new(-0.3, -1.0, -0.2 * a.cos()), colour),
                _ => Light::spot(
                    Vec3::new(0.0, 3.0, 2.0),
                    Vec3::new(0.0, -1.0, -0.5),
                    0.2,
                    0.35,
                    colour,
                ),
            };
            // Shadow maps in three of the five variants, so their layers come and go.
            Light {
                shadow: ShadowSettings {
                    enabled: (v + l) % 2 == 1,
                    ..light.shadow
                },
                ..light
            }
        })
        .collect();
    let st = &mut s.settings;
    st.shadow_map_size = 128;
    st.shadow_filter = ShadowFilter::ALL[v % ShadowFilter::ALL.len()];
    st.msaa = if v.is_multiple_of(5) { 4 } else { 1 };
    st.anisotropy = [1, 4, 16][v % 3];
    st.tbn = if v.is_multiple_of(2) {
        TbnStrategy::World
    } else {
        TbnStrategy::Tangent
    };
    if v == 4 {
        st.debug = DebugView::Normals;
    }
    s
}

#[test]
fn a_thousand_frames_over_fifty_scenes_do_not_grow_memory() {
    let (ctx, mut renderer) = common::gpu();
    let mut frame = 0;
    let mut samples = Vec::with_capacity(SCENES);
    let mut pipelines_at_200 = 0;
    for i in 0..SCENES {
        let scene = scene(i);
        let target = HeadlessTarget::new(&ctx.device, SIZE, SIZE, scene.settings.output).unwrap();
        for _ in 0..FRAMES_PER_SCENE {
            renderer.render(&scene, &target.view).unwrap();
            frame += 1;
            if frame == 200 {
                pipelines_at_200 = renderer.cached().pipelines;
            }
        }
        let image = target.read(&ctx.device, &ctx.queue).unwrap();
        samples.push(rss_bytes());
        let first = image.get_pixel(0, 0);
        assert!(
            image.pixels().any(|p| p != first),
            "scene {i} rendered one flat colour"
        );
    }
    assert_eq!(frame, 1000);
    // Only what the last scene uses may stay cached, plus the bind groups of the 1×1
    // stand-in textures (one per anisotropy level).
    let last = scene(SCENES - 1);
    let cached = renderer.cached();
    assert!(cached.meshes <= last.objects.len(), "{cached:?}");
    assert!(cached.textures <= 3 * last.objects.len(), "{cached:?}");
    assert!(cached.bind_groups <= last.objects.len() + 3, "{cached:?}");
    assert_eq!(
        cached.pipelines, pipelines_at_200,
        "pipelines were built after every variant had been drawn"
    );
    // Resident memory after each scene swings by ±10% with the allocator's mood; a leak grows
    // it steadily. So compare the peaks of the windows ending at frame 200 (the second cycle
    // of variants) and at frame 1000 (the last), which draw the same variants.
    let window = PIPELINE_PERIOD;
    let at_200 = *samples[window..2 * window].iter().max().unwrap();
    let at_1000 = *samples[SCENES - window..].iter().max().unwrap();
    let growth = at_1000 as f64 / at_200 as f64 - 1.0;
    eprintln!(
        "resident memory on {}: peak {:.1} MiB over frames 101–200, {:.1} MiB over frames 901–1000 ({:+.2}%)",
        ctx.describe(),
        at_200 as f64 / 1048576.0,
        at_1000 as f64 / 1048576.0,
        growth * 100.0
    );
    assert!(growth < 0.05, "memory grew by {:.1}%", growth * 100.0);
}
