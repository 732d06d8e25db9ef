//! The viewer's egui painter against egui-wgpu's renderer: the same tessellated frame (text,
//! widgets, translucent fills, a clipped scroll area and a native image) drawn by both into
//! the same kind of target must give the same pixels, into a plain UNORM target (the window's)
//! and an sRGB one.

use anyhow::Result;
use egui::epaint::ClippedPrimitive;
use relief_core::OutputEncoding;
use relief_render::{GpuContext, HeadlessTarget, wgpu};
use relief_viewer::paint::{Painter, Screen};

const SIZE: [u32; 2] = [360, 240];
const PPP: f32 = 1.25;

/// A 4×4 checker of encoded colours, as the viewer's 3D view arrives.
fn checker(ctx: &GpuContext) -> wgpu::TextureView {
    let texture = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("checker"),
        size: wgpu::Extent3d {
            width: 4,
            height: 4,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let pixels: Vec<u8> = (0..16u32)
        .flat_map(|i| {
            let on = (i % 4 + i / 4) % 2 == 0;
            if on {
                [230, 40, 20, 255]
            } else {
                [20, 90, 200, 255]
            }
        })
        .collect();
    ctx.queue.write_texture(
        texture.as_image_copy(),
        &pixels,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(16),
            rows_per_image: Some(4),
        },
        texture.size(),
    );
    texture.create_view(&Default::default())
}

/// Two frames of a small UI (the first builds the font atlas); the second's shapes and every
/// texture change since the start.
fn frame(image: egui::TextureId) -> (Vec<ClippedPrimitive>, egui::TexturesDelta) {
    let ctx = egui::Context::default();
    let input = || egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(SIZE[0] as f32 / PPP, SIZE[1] as f32 / PPP),
        )),
        ..Default::default()
    };
    ctx.set_pixels_per_point(PPP);
    let mut textures = egui::TexturesDelta::default();
    let mut shapes = Vec::new();
    for _ in 0..2 {
        let out = ctx.run_ui(input(), |ui| {
            egui::Panel::left("side").show(ui, |ui| {
                ui.heading("relief");
                let _ = ui.button("Render");
                let mut on = true;
                ui.checkbox(&mut on, "Shadows");
                egui::ScrollArea::vertical()
                    .max_height(60.0)
                    .show(ui, |ui| {
                        for i in 0..12 {
                            ui.label(format!("line {i} of a clipped list"));
                        }
                    });
            });
            egui::CentralPanel::default().show(ui, |ui| {
                let rect = ui.max_rect();
                ui.painter().image(
                    image,
                    rect.shrink(10.0),
                    egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                    egui::Color32::WHITE,
                );
                ui.painter().rect_filled(
                    egui::Rect::from_min_size(
                        rect.min + egui::vec2(20.0, 20.0),
                        egui::vec2(60.0, 40.0),
                    ),
                    4.0,
                    egui::Color32::from_rgba_unmultiplied(255, 255, 255, 96),
                );
            });
        });
        textures.append(out.textures_delta);
        shapes = ctx.tessellate(out.shapes, out.pixels_per_point);
    }
    (shapes, textures)
}

fn pass<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    target: &HeadlessTarget,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("egui"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: &target.view,
            resolve_target: None,
            depth_slice: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color {
                    r: 0.02,
                    g: 0.03,
                    b: 0.05,
                    a: 1.0,
                }),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

fn ours(ctx: &GpuContext, output: OutputEncoding) -> Result<image::RgbaImage> {
    let target = HeadlessTarget::new(&ctx.device, SIZE[0], SIZE[1], output)?;
    let mut painter = Painter::new(&ctx.device, target.texture.format());
    let id = painter.register_native(&ctx.device, &checker(ctx), wgpu::FilterMode::Nearest);
    let (jobs, mut textures) = frame(id);
    painter.set_textures(&ctx.device, &ctx.queue, &mut textures);
    painter.free_textures(&mut textures);
    let screen = Screen {
        size: SIZE,
        pixels_per_point: PPP,
    };
    painter.prepare(&ctx.device, &ctx.queue, &jobs, screen);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    painter.render(&mut pass(&mut encoder, &target));
    ctx.queue.submit([encoder.finish()]);
    Ok(target.read(&ctx.device, &ctx.queue)?)
}

fn egui_wgpu(ctx: &GpuContext, output: OutputEncoding) -> Result<image::RgbaImage> {
    let target = HeadlessTarget::new(&ctx.device, SIZE[0], SIZE[1], output)?;
    let mut renderer = egui_wgpu::Renderer::new(
        &ctx.device,
        target.texture.format(),
        egui_wgpu::RendererOptions {
            msaa_samples: 1,
            depth_stencil_format: None,
            dithering: false,
            predictable_texture_filtering: false,
        },
    );
    let id =
        renderer.register_native_texture(&ctx.device, &checker(ctx), wgpu::FilterMode::Nearest);
    let (jobs, mut textures) = frame(id);
    for (id, deltas) in textures.set.drain() {
        for d in &deltas {
            renderer.update_texture(&ctx.device, &ctx.queue, id, d);
        }
    }
    textures.free.clear();
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: SIZE,
        pixels_per_point: PPP,
    };
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let uploads = renderer.update_buffers(&ctx.device, &ctx.queue, &mut encoder, &jobs, &screen);
    {
        let mut pass = pass(&mut encoder, &target).forget_lifetime();
        renderer.render(&mut pass, &jobs, &screen);
    }
    ctx.queue
        .submit(uploads.into_iter().chain([encoder.finish()]));
    Ok(target.read(&ctx.device, &ctx.queue)?)
}

#[test]
fn the_painter_draws_what_egui_wgpu_draws() -> Result<()> {
    let ctx = GpuContext::headless(None)?;
    for output in [OutputEncoding::Linear, OutputEncoding::Srgb] {
        let a = ours(&ctx, output)?;
        let b = egui_wgpu(&ctx, output)?;
        let background = *b.get_pixel(SIZE[0] - 2, SIZE[1] - 2);
        let drawn = b.pixels().filter(|p| **p != background).count();
        assert!(
            drawn > (SIZE[0] * SIZE[1] / 4) as usize,
            "{output:?}: egui-wgpu drew only {drawn} pixels, the frame is not a real test"
        );
        let mut worst = 0u8;
        let mut differing = 0;
        for (p, q) in a.pixels().zip(b.pixels()) {
            let d = (0..4).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
            worst = worst.max(d);
            differing += usize::from(d > 0);
        }
        if worst > 1 {
            let out =
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/test-output");
            std::fs::create_dir_all(&out)?;
            a.save(out.join(format!("painter-{output:?}-actual.png")))?;
            b.save(out.join(format!("painter-{output:?}-egui-wgpu.png")))?;
        }
        assert!(
            worst <= 1,
            "{output:?}: {differing} pixels differ from egui-wgpu's, by up to {worst} levels"
        );
    }
    Ok(())
}
