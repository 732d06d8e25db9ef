//! Draws egui's tessellated shapes with wgpu.
//!
//! egui-wgpu's renderer would do, but its fragment shader keeps a texel-exact filtering path
//! behind a uniform flag, and Mesa's software rasterisers run both sides of that branch for
//! every pixel: an empty 1280×720 window took longer to paint than the 3D view inside it, and
//! held the viewer far below interactive rates. This painter is egui-wgpu's drawing model
//! (premultiplied sRGB-encoded colours, one texture per mesh, clip rectangles as scissors) with
//! a two-instruction fragment shader; a test checks its pixels against egui-wgpu's.

mod textures;

use egui::epaint::{ClippedPrimitive, Primitive, TextureId, Vertex};
use relief_render::wgpu;

use textures::Textures;

/// Size of the target in pixels and how many pixels make a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Screen {
    /// Width and height in pixels.
    pub size: [u32; 2],
    /// egui's scale: pixels per point.
    pub pixels_per_point: f32,
}

impl Screen {
    fn points(&self) -> [f32; 2] {
        self.size.map(|s| s as f32 / self.pixels_per_point)
    }

    /// A clip rectangle in pixels, clamped to the target (egui-wgpu's rounding).
    fn scissor(&self, clip: egui::Rect) -> Option<[u32; 4]> {
        let ppp = self.pixels_per_point;
        let [w, h] = self.size;
        let x0 = ((clip.min.x * ppp).round().max(0.0) as u32).min(w);
        let y0 = ((clip.min.y * ppp).round().max(0.0) as u32).min(h);
        let x1 = ((clip.max.x * ppp).round().max(0.0) as u32).clamp(x0, w);
        let y1 = ((clip.max.y * ppp).round().max(0.0) as u32).clamp(y0, h);
        (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
    }
}

/// One mesh's draw, into the frame's shared vertex and index buffers.
#[derive(Debug)]
struct Draw {
    scissor: [u32; 4],
    texture: TextureId,
    indices: std::ops::Range<u32>,
    base_vertex: i32,
}

/// A vertex or index buffer that grows to the largest frame seen.
#[derive(Debug)]
struct Growing {
    buffer: wgpu::Buffer,
    usage: wgpu::BufferUsages,
}

impl Growing {
    fn new(device: &wgpu::Device, usage: wgpu::BufferUsages) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Self {
            buffer: buffer(device, usage, 1 << 16),
            usage,
        }
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        if bytes.len() as u64 > self.buffer.size() {
            let size = (bytes.len() as u64).next_power_of_two();
            self.buffer = buffer(device, self.usage, size);
        }
        // Writes must be a multiple of 4 bytes; every egui vertex and index already is.
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
    }
}

fn buffer(device: &wgpu::Device, usage: wgpu::BufferUsages, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("egui shapes"),
        size,
        usage,
        mapped_at_creation: false,
    })
}

/// egui's painter for one target format.
#[derive(Debug)]
pub struct Painter {
    pipeline: wgpu::RenderPipeline,
    screen: wgpu::Buffer,
    screen_group: wgpu::BindGroup,
    textures: Textures,
    vertices: Growing,
    indices: Growing,
    draws: Vec<Draw>,
    // The frame's shapes gathered for upload, kept so a frame allocates nothing.
    vertex_data: Vec<Vertex>,
    index_data: Vec<u32>,
    warned_callback: bool,
}

impl Painter {
    /// A painter drawing into `format`: sRGB targets get decoded colours (the target encodes),
    /// others egui's encoded ones as they are.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("egui"),
            source: wgpu::ShaderSource::Wgsl(include_str!("paint.wgsl").into()),
        });
        let screen_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("egui screen"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        // vec2 padded to 16 bytes, the smallest uniform every backend takes.
        let screen = buffer(
            device,
            wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            16,
        );
        let screen_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("egui screen"),
            layout: &screen_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: screen.as_entire_binding(),
            }],
        });
        let textures = Textures::new(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("egui"),
            bind_group_layouts: &[Some(&screen_layout), Some(textures.layout())],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("egui"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    // pos, uv, and Color32's bytes read as normalised RGBA.
                    attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Unorm8x4],
                })],
                compilation_options: Default::default(),
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(if format.is_srgb() {
                    "fs_linear"
                } else {
                    "fs_encoded"
                }),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: Some(wgpu::BlendState {
                        // Premultiplied alpha, as egui's colours are.
                        color: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::One,
                            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                            operation: wgpu::BlendOperation::Add,
                        },
                        alpha: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
                            dst_factor: wgpu::BlendFactor::One,
                            operation: wgpu::BlendOperation::Add,
                        },
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                compilation_options: Default::default(),
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            pipeline,
            screen,
            screen_group,
            textures,
            vertices: Growing::new(device, wgpu::BufferUsages::VERTEX),
            indices: Growing::new(device, wgpu::BufferUsages::INDEX),
            draws: Vec::new(),
            vertex_data: Vec::new(),
            index_data: Vec::new(),
            warned_callback: false,
        }
    }

    /// Applies (and takes) egui's new and changed textures; call before [`Self::prepare`].
    pub fn set_textures(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        delta: &mut egui::TexturesDelta,
    ) {
        for (id, deltas) in delta.set.drain() {
            for d in &deltas {
                self.textures.set(device, queue, id, d);
            }
        }
    }

    /// Frees (and takes) the textures egui is done with; call after the frame is submitted.
    pub fn free_textures(&mut self, delta: &mut egui::TexturesDelta) {
        for id in delta.free.drain() {
            self.textures.free(id);
        }
    }

    /// Registers a texture the caller owns (RGBA8 UNORM, encoded colours) for egui images.
    pub fn register_native(
        &mut self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        filter: wgpu::FilterMode,
    ) -> TextureId {
        self.textures.register_native(device, view, filter)
    }

    /// Points a registered native texture at another view.
    pub fn replace_native(
        &mut self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        filter: wgpu::FilterMode,
        id: TextureId,
    ) {
        self.textures.replace_native(device, view, filter, id);
    }

    /// Uploads this frame's shapes: every mesh into one vertex and one index buffer.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        jobs: &[ClippedPrimitive],
        screen: Screen,
    ) {
        let points = screen.points();
        queue.write_buffer(
            &self.screen,
            0,
            bytemuck::cast_slice(&[points[0], points[1], 0.0, 0.0]),
        );
        self.draws.clear();
        let (vertices, indices) = (&mut self.vertex_data, &mut self.index_data);
        vertices.clear();
        indices.clear();
        for job in jobs {
            let mesh = match &job.primitive {
                Primitive::Mesh(mesh) => mesh,
                Primitive::Callback(_) => {
                    if !std::mem::replace(&mut self.warned_callback, true) {
                        log::warn!("egui paint callbacks are not drawn by the viewer's painter");
                    }
                    continue;
                }
            };
            let Some(scissor) = screen.scissor(job.clip_rect) else {
                continue;
            };
            if mesh.indices.is_empty() {
                continue;
            }
            let first = indices.len() as u32;
            self.draws.push(Draw {
                scissor,
                texture: mesh.texture_id,
                indices: first..first + mesh.indices.len() as u32,
                base_vertex: vertices.len() as i32,
            });
            vertices.extend_from_slice(&mesh.vertices);
            indices.extend_from_slice(&mesh.indices);
        }
        self.vertices
            .write(device, queue, bytemuck::cast_slice(vertices));
        self.indices
            .write(device, queue, bytemuck::cast_slice(indices));
    }

    /// Draws what [`Self::prepare`] uploaded into `pass`, which covers the whole target.
    pub fn render(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.screen_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.buffer.slice(..));
        pass.set_index_buffer(self.indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
        for d in &self.draws {
            let Some(group) = self.textures.group(d.texture) else {
                log::warn!("egui drew with texture {:?}, which it never set", d.texture);
                continue;
            };
            let [x, y, w, h] = d.scissor;
            pass.set_scissor_rect(x, y, w, h);
            pass.set_bind_group(1, group, &[]);
            pass.draw_indexed(d.indices.clone(), d.base_vertex, 0..1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scissors_round_and_clamp_like_egui_wgpu() {
        let screen = Screen {
            size: [100, 50],
            pixels_per_point: 1.5,
        };
        let r = |x0, y0, x1, y1| egui::Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, y1));
        assert_eq!(
            screen.scissor(r(1.0, 2.0, 10.0, 20.0)),
            Some([2, 3, 13, 27])
        );
        assert_eq!(
            screen.scissor(r(-5.0, -5.0, 1000.0, 1000.0)),
            Some([0, 0, 100, 50])
        );
        assert_eq!(
            screen.scissor(r(80.0, 0.0, 90.0, 10.0)),
            None,
            "off the target"
        );
        assert_eq!(screen.scissor(r(5.0, 5.0, 5.0, 9.0)), None, "empty");
        assert_eq!(screen.points(), [100.0 / 1.5, 50.0 / 1.5]);
    }

    #[test]
    fn egui_vertices_have_the_layout_the_pipeline_reads() {
        // pos (2 × f32) at 0, uv at 8, Color32 bytes at 16.
        assert_eq!(std::mem::size_of::<Vertex>(), 20);
        let v = Vertex {
            pos: egui::pos2(1.0, 2.0),
            uv: egui::pos2(3.0, 4.0),
            color: egui::Color32::from_rgba_premultiplied(5, 6, 7, 8),
        };
        let bytes: &[u8] = bytemuck::bytes_of(&v);
        assert_eq!(&bytes[0..4], &1.0f32.to_ne_bytes());
        assert_eq!(&bytes[12..16], &4.0f32.to_ne_bytes());
        assert_eq!(&bytes[16..20], &[5, 6, 7, 8]);
    }
}
