//! One renderer, 1000 frames, 50 different scenes: every scene brings new meshes and textures
//! (new `Arc`s, so the renderer's caches fill and must be pruned), other lights and materials.
//! What selects a pipeline (preset, parallax methods, light count, MSAA, TBN, debug view,
//! which lights cast shadows and the shadow filter)
//! cycles every 5 scenes (100 frames), so that by frame 200 every pipeline is built and the
//! allocator has seen every transition twice: later growth can only be a leak. The driver must
//! hold as many objects (buffers, textures, views, bind groups, ...) and bytes after the last
//! scene as after the tenth, no pipeline may be built after frame 200, the caches hold only
//! what the last scene uses, and resident memory (each scene's lowest sample, summed over a
//! cycle) may not grow by 5% or more from frames 101–200 to frames 901–1000.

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

/// Resident memory of this process in bytes, after the allocator has handed back its free
/// pages.
///
/// Without the trim, glibc keeps freed memory or not depending on the order of earlier frees
/// (its mmap and trim thresholds rise with the largest block freed), so on llvmpipe the
/// resident size of one build settled at 131 or at 148 MiB from run to run, and switched
/// between the two within a run: a 13% step that is no leak. What a leak holds cannot be
/// trimmed.
fn rss_bytes() -> u64 {
    trim_allocator();
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .expect("resident pages");
    pages * 4096
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[allow(unsafe_code)]
fn trim_allocator() {
    // SAFETY: `malloc_trim` only returns free memory to the system; it touches no live
    // allocation and is safe to call from any thread at any time.
    unsafe {
        libc::malloc_trim(0);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn trim_allocator() {}

/// The objects the driver holds now, by kind, and the bytes of its buffers and textures
/// (wgpu's own counts).
fn live_objects(device: &wgpu::Device) -> Vec<(&'static str, isize)> {
    let c = device.get_internal_counters().hal;
    vec![
        ("buffers", c.buffers.read()),
        ("textures", c.textures.read()),
        ("texture views", c.texture_views.read()),
        ("bind groups", c.bind_groups.read()),
        ("samplers", c.samplers.read()),
        ("render pipelines", c.render_pipelines.read()),
        ("shader modules", c.shader_modules.read()),
        ("query sets", c.query_sets.read()),
        ("buffer bytes", c.buffer_memory.read()),
        ("texture bytes", c.texture_memory.read()),
    ]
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
    let mut samples = Vec::with_capacity(SCENES * FRAMES_PER_SCENE);
    let mut pipelines_at_200 = 0;
    let mut objects = Vec::with_capacity(SCENES);
    for i in 0..SCENES {
        let scene = scene(i);
        let target = HeadlessTarget::new(&ctx.device, SIZE, SIZE, scene.settings.output).unwrap();
        for _ in 0..FRAMES_PER_SCENE {
            renderer.render(&scene, &target.view).unwrap();
            frame += 1;
            samples.push(rss_bytes());
            if frame == 200 {
                pipelines_at_200 = renderer.cached().pipelines;
            }
        }
        // Read back, so the GPU is done with the frames and what they dropped is gone.
        let image = target.read(&ctx.device, &ctx.queue).unwrap();
        objects.push(live_objects(&ctx.device));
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
    // The exact test: the driver holds as many objects and bytes after the last scene as
    // after the last of the second cycle, which drew the same variants.
    let (second, last) = (&objects[2 * PIPELINE_PERIOD - 1], &objects[SCENES - 1]);
    assert!(
        second.iter().any(|&(_, n)| n > 0),
        "wgpu counts no objects at all: {second:?}"
    );
    for ((what, then), (_, now)) in second.iter().zip(last) {
        // A kind whose count goes negative is one the backend counts only when it is
        // destroyed (wgpu-hal's Vulkan textures, whose bytes and views still count).
        if *then < 0 || *now < 0 {
            eprintln!("{what}: not counted on creation by this backend; left out");
            continue;
        }
        assert_eq!(
            now,
            then,
            "{what}: {then} after scene {} but {now} after scene {}",
            2 * PIPELINE_PERIOD - 1,
            SCENES - 1
        );
    }
    // Then resident memory, for what lives outside the driver's objects (lavapipe once kept
    // 25–80 KB a frame of shader variants; a leak of 25 KB a frame fails here by 16%). It
    // steps with the variant drawn (on llvmpipe one of the five holds 20 MiB more) and spikes
    // within a scene, so a median or a peak over a window moves by 5–9% from run to run of
    // one build. Each scene's lowest sample, trimmed, is steady to a MiB or two: compare their
    // sums over the second cycle of variants (frames 101–200) and the last (901–1000), which
    // draw the same variants.
    let floors: Vec<u64> = samples
        .chunks(FRAMES_PER_SCENE)
        .map(|scene| *scene.iter().min().unwrap())
        .collect();
    let early: u64 = floors[PIPELINE_PERIOD..2 * PIPELINE_PERIOD].iter().sum();
    let late: u64 = floors[SCENES - PIPELINE_PERIOD..].iter().sum();
    let growth = late as f64 / early as f64 - 1.0;
    let mib = |b: u64| b as f64 / 1048576.0;
    eprintln!(
        "resident memory on {}: {:.1} MiB over scenes 5–9 (each scene's lowest), {:.1} MiB over scenes 45–49 ({:+.2}%)",
        ctx.describe(),
        mib(early),
        mib(late),
        growth * 100.0,
    );
    assert!(
        growth < 0.05,
        "memory grew by {:.1}%; each scene's lowest, in MiB: {:?}",
        growth * 100.0,
        floors.iter().map(|&b| b >> 20).collect::<Vec<_>>()
    );
}
