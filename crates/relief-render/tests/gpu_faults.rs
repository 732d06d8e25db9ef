//! GPU faults come back as errors, never as panics: validation errors inside a frame, errors
//! raised outside any frame (which wgpu's default handler would turn into a panic), targets and
//! textures beyond the device's limits, and a lost device.

mod common;

use std::sync::Arc;

use relief_core::presets;
use relief_core::texture::{ColorSpace, Texture};
use relief_render::{HeadlessTarget, RenderError, render_to_image};

#[test]
fn a_target_without_render_usage_is_a_gpu_error() {
    let (ctx, mut renderer) = common::gpu();
    let texture = ctx.device.create_texture(&wgpu_target(
        wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC,
    ));
    let view = texture.create_view(&Default::default());
    let scene = presets::phong_cutoff(relief_core::LightingModel::BlinnPhong);
    let e = renderer.render(&scene, &view).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, RenderError::Gpu(_)), "{e:?}");
    assert!(!text.contains('\n'), "one line: {text}");
    assert!(text.contains("RENDER_ATTACHMENT"), "{text}");
    // The renderer is still usable afterwards.
    render_to_image(&mut renderer, &scene, 8, 8).unwrap();
}

fn wgpu_target(usage: wgpu::TextureUsages) -> wgpu::TextureDescriptor<'static> {
    wgpu::TextureDescriptor {
        label: Some("bad target"),
        size: wgpu::Extent3d {
            width: 8,
            height: 8,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage,
        view_formats: &[],
    }
}

use relief_render::wgpu;

/// An error outside any error scope would panic in wgpu's default handler; relief records it
/// and the next frame reports it, once.
#[test]
fn an_error_outside_a_frame_is_reported_by_the_next_frame() {
    let (ctx, mut renderer) = common::gpu();
    let limit = ctx.device.limits().max_texture_dimension_2d;
    let mut desc = wgpu_target(wgpu::TextureUsages::TEXTURE_BINDING);
    desc.size.width = limit + 1;
    let _invalid = ctx.device.create_texture(&desc);
    let scene = presets::phong_cutoff(relief_core::LightingModel::Phong);
    let e = render_to_image(&mut renderer, &scene, 8, 8).unwrap_err();
    assert!(matches!(e, RenderError::Gpu(_)), "{e:?}");
    assert!(e.to_string().contains("bad target"), "{e}");
    render_to_image(&mut renderer, &scene, 8, 8).expect("reported once, then clear");
}

#[test]
fn targets_beyond_the_device_limit_are_refused() {
    let (ctx, _) = common::gpu();
    let limit = ctx.device.limits().max_texture_dimension_2d;
    let e = HeadlessTarget::new(&ctx.device, limit + 1, 4, relief_core::OutputEncoding::Srgb)
        .unwrap_err();
    assert!(
        matches!(e, RenderError::TargetTooLarge { limit: l, .. } if l == limit),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        format!(
            "render target {}×4 exceeds the device limit of {limit} pixels per side",
            limit + 1
        )
    );
}

/// A texture wider than the device allows is halved until it fits instead of failing the
/// upload (one texel tall, so the test stays small).
#[test]
fn a_texture_beyond_the_device_limit_is_downsampled_not_an_error() {
    let (ctx, mut renderer) = common::gpu();
    let width = ctx.device.limits().max_texture_dimension_2d * 2;
    let texels = vec![200u8; width as usize * 4];
    let wide = Texture::from_rgba8("wide", width, 1, texels, ColorSpace::Srgb).unwrap();
    let mut scene = presets::phong_cutoff(relief_core::LightingModel::BlinnPhong);
    scene.objects[0].material.albedo_map = Some(Arc::new(wide));
    renderer.upload(&scene).unwrap();
    render_to_image(&mut renderer, &scene, 8, 8).unwrap();
}

/// After the device is lost every frame fails with `DeviceLost`, and nothing panics.
#[test]
fn a_lost_device_fails_every_later_frame() {
    let (ctx, mut renderer) = common::gpu();
    let scene = presets::phong_cutoff(relief_core::LightingModel::BlinnPhong);
    let target = HeadlessTarget::new(&ctx.device, 8, 8, relief_core::OutputEncoding::Srgb).unwrap();
    renderer.render(&scene, &target.view).unwrap();
    ctx.device.destroy();
    // wgpu reports the loss once the queue has drained.
    let _ = ctx.device.poll(wgpu::PollType::wait_indefinitely());
    for _ in 0..2 {
        let e = renderer.render(&scene, &target.view).unwrap_err();
        assert!(matches!(e, RenderError::DeviceLost(_)), "{e:?}");
        assert!(
            e.to_string()
                .starts_with("the graphics device was lost: destroyed"),
            "{e}"
        );
    }
    assert!(target.read(&ctx.device, &ctx.queue).is_err());
    assert!(ctx.health.lost().is_some());
}
