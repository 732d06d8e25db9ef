//! [`Renderer::render`]: the one place a scene becomes pixels.

use std::collections::HashMap;
use std::sync::Arc;

use relief_core::{MapSlot, OutputEncoding, Scene};

use crate::attachments::AttachmentCache;
use crate::codes::{DRAW_BINDING, OutputTransfer, SAMPLER_BINDING};
use crate::gpu::RenderError;
use crate::health::{DeviceHealth, scoped};
use crate::keys::FrameKey;
use crate::pipeline::{PipelineKey, Pipelines};
use crate::resources::{GpuTexture, Resources};
use crate::samplers::{SamplerKey, Samplers};
use crate::shadow::ShadowMaps;
use crate::timing::FrameTimer;
use crate::uniforms::{DrawUniform, FrameUniform};

/// The frame's part of every pipeline key of a draw into `format`.
fn frame_key(scene: &Scene, format: wgpu::TextureFormat) -> FrameKey {
    let transfer = Renderer::output_transfer(scene.settings.output, format);
    FrameKey::new(scene, transfer, format.is_srgb())
}

/// Addresses of the views of every map slot, and which sampler.
type DrawGroupKey = ([usize; MapSlot::COUNT], SamplerKey);

/// How many GPU copies and bind groups a [`Renderer`] holds (see [`Renderer::cached`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CacheCounts {
    /// Meshes uploaded whose CPU data is still alive.
    pub meshes: usize,
    /// Textures uploaded (with their mips) whose CPU data is still alive.
    pub textures: usize,
    /// Bind groups of those textures, one per combination of maps and anisotropy.
    pub bind_groups: usize,
    /// One per distinct pipeline key (`PipelineKey`) drawn: bounded by the combinations of
    /// settings used, never freed.
    pub pipelines: usize,
}

/// Draws scenes with one device. Caches pipelines, uploaded meshes and textures between frames.
#[derive(Debug)]
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipelines: Pipelines,
    resources: Resources,
    /// One sampler per anisotropy and wrapping asked for.
    samplers: Samplers,
    frame_buffer: wgpu::Buffer,
    frame_group: wgpu::BindGroup,
    draw_buffer: wgpu::Buffer,
    draw_stride: u64,
    draw_capacity: u64,
    /// Bind groups for the map slots' views and anisotropy; cleared when the draw buffer
    /// grows. The values hold the views too, so an address is never reused while its group
    /// lives.
    draw_groups: HashMap<DrawGroupKey, (wgpu::BindGroup, [Arc<GpuTexture>; MapSlot::COUNT])>,
    /// See-through objects' triangles, farthest first.
    sorted: crate::sorted::SortedIndices,
    attachments: AttachmentCache,
    shadows: ShadowMaps,
    timer: Option<FrameTimer>,
    health: Arc<DeviceHealth>,
}

impl Renderer {
    /// A renderer that installs the device's error and device-lost handlers for itself (see
    /// [`DeviceHealth::watch`]); [`Renderer::for_context`] shares the context's instead.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        Self::with_health(device, queue, DeviceHealth::watch(device))
    }

    /// A renderer on `ctx`'s device, reporting the faults its handlers record.
    pub fn for_context(ctx: &crate::GpuContext) -> Self {
        Self::with_health(&ctx.device, &ctx.queue, ctx.health.clone())
    }

    /// A renderer whose frames report the faults `health` records (it must watch `device`).
    pub fn with_health(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        health: Arc<DeviceHealth>,
    ) -> Self {
        let pipelines = Pipelines::new(device);
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &pipelines.frame_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        let align = device.limits().min_uniform_buffer_offset_alignment as u64;
        let draw_stride = (size_of::<DrawUniform>() as u64).div_ceil(align) * align;
        let shadows = ShadowMaps::new(device, &pipelines.shadow_pass_layout);
        let mut renderer = Self {
            shadows,
            device: device.clone(),
            queue: queue.clone(),
            resources: Resources::new(device, queue),
            pipelines,
            samplers: Samplers::default(),
            frame_buffer,
            frame_group,
            draw_buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("draw uniforms"),
                size: draw_stride,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            draw_stride,
            draw_capacity: 1,
            draw_groups: HashMap::new(),
            sorted: Default::default(),
            attachments: AttachmentCache::default(),
            timer: None,
            health,
        };
        renderer.ensure_draw_capacity(16);
        renderer
    }

    /// Turns GPU timestamps around the main pass on (where supported); see [`Self::last_gpu_ms`].
    pub fn enable_timing(&mut self) -> bool {
        if self.timer.is_none() {
            self.timer = FrameTimer::new(&self.device, &self.queue);
        }
        self.timer.is_some()
    }

    /// Turns the timestamps off again: reading them waits for the GPU once more per frame.
    pub fn disable_timing(&mut self) {
        self.timer = None;
    }

    /// GPU time of the last rendered frame's pass, waiting for it to finish.
    pub fn last_gpu_ms(&self) -> Option<Result<f64, RenderError>> {
        self.timer.as_ref().map(|t| t.read_ms(&self.device))
    }

    /// How a scene's output encoding is reached on a target of `format`.
    pub fn output_transfer(output: OutputEncoding, format: wgpu::TextureFormat) -> OutputTransfer {
        match (output, format.is_srgb()) {
            (OutputEncoding::Srgb, false) => OutputTransfer::EncodeSrgb,
            (OutputEncoding::Linear, true) => OutputTransfer::DecodeSrgb,
            _ => OutputTransfer::None,
        }
    }

    /// Draws `scene` into `target`, a view of a whole 2D texture with `RENDER_ATTACHMENT`
    /// usage. The view's texture decides size and format; MSAA is resolved into it.
    ///
    /// GPU faults are errors: validation and out-of-memory errors of the frame, errors raised
    /// outside any frame since the last one, and a lost device ([`RenderError::DeviceLost`],
    /// for this and every later frame).
    ///
    /// ```
    /// use relief_core::{LightingModel, presets};
    /// use relief_render::{GpuContext, HeadlessTarget, Renderer};
    ///
    /// let ctx = GpuContext::headless(None)?;
    /// let mut renderer = Renderer::for_context(&ctx);
    /// let scene = presets::phong_cutoff(LightingModel::Phong);
    /// let target = HeadlessTarget::new(&ctx.device, 64, 48, scene.settings.output)?;
    /// renderer.render(&scene, &target.view)?;
    /// let image = target.read(&ctx.device, &ctx.queue)?;
    /// assert_eq!(image.dimensions(), (64, 48));
    /// # Ok::<(), relief_render::RenderError>(())
    /// ```
    pub fn render(&mut self, scene: &Scene, target: &wgpu::TextureView) -> Result<(), RenderError> {
        scene.validate()?;
        let format = target.texture().format();
        if !matches!(
            format.remove_srgb_suffix(),
            wgpu::TextureFormat::Rgba8Unorm | wgpu::TextureFormat::Bgra8Unorm
        ) {
            return Err(RenderError::TargetFormat(format));
        }
        self.resources.check_cone_budget(scene)?;
        let (device, health) = (self.device.clone(), self.health.clone());
        scoped(&device, Some(&health), || self.draw(scene, target))
    }

    fn draw(&mut self, scene: &Scene, target: &wgpu::TextureView) {
        let texture = target.texture();
        let (width, height) = (texture.width(), texture.height());
        let format = texture.format();
        let transfer = Self::output_transfer(scene.settings.output, format);
        let frame = FrameUniform::new(scene, width as f32 / height.max(1) as f32);
        let frame_key = frame_key(scene, format);
        self.queue
            .write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&frame));
        self.attachments
            .ensure(&self.device, (width, height), format, scene.settings.msaa);

        self.ensure_draw_capacity(scene.objects.len() as u64);
        let mut draws = Vec::with_capacity(scene.objects.len());
        let mut staging = vec![0u8; (self.draw_stride * scene.objects.len() as u64) as usize];
        let casting = frame_key.shadow_maps != 0;
        for (i, object) in scene.objects.iter().enumerate() {
            let m = &object.material;
            let uniform = DrawUniform::new(object.transform, m);
            let at = i * self.draw_stride as usize;
            staging[at..at + size_of::<DrawUniform>()]
                .copy_from_slice(bytemuck::bytes_of(&uniform));
            let mesh = self.resources.mesh(&self.device, &object.mesh);
            let views = MapSlot::ALL.map(|slot| {
                self.resources
                    .material_map(&self.device, &self.queue, m, slot)
            });
            let sampler = Samplers::key(scene.settings.anisotropy, m);
            let group_key = self.draw_group(views, sampler);
            let key = PipelineKey::for_object(format, scene, frame_key, object);
            self.pipelines.get(&self.device, key);
            if casting {
                self.pipelines.prepare_shadow(&self.device, key.shader);
            }
            // The second vertex buffer, if the pipeline's vertex stage reads one.
            let second = if key.shader.material.silhouette == relief_core::Silhouette::Curved {
                Some(self.resources.curvature(&self.device, &object.mesh))
            } else if key.shader.material.vertex_colors {
                mesh.colors.clone()
            } else {
                None
            };
            draws.push((
                mesh,
                group_key,
                (i as u64 * self.draw_stride) as u32,
                key,
                second,
            ));
        }
        if !staging.is_empty() {
            self.queue.write_buffer(&self.draw_buffer, 0, &staging);
        }

        self.sorted.prepare(&self.device, &self.queue, scene);
        let plan = relief_core::shading::shadow::ShadowPlan::of(scene);
        self.shadows.prepare(
            &self.device,
            &self.queue,
            &self.pipelines.shadow_layout,
            &plan,
            &scene.lights,
        );

        let attachments = self.attachments.current();
        let c = scene.settings.clear_color.as_dvec4();
        // The clear colour is given in shading space; apply the same transfer the shader does.
        let clear = match transfer {
            OutputTransfer::EncodeSrgb => c
                .truncate()
                .map(|x| relief_core::shading::linear_to_srgb(x as f32) as f64)
                .extend(c.w),
            OutputTransfer::DecodeSrgb => c
                .truncate()
                .map(|x| relief_core::shading::srgb_to_linear(x as f32) as f64)
                .extend(c.w),
            OutputTransfer::None => c,
        };
        let (view, resolve) = match &attachments.msaa {
            Some(msaa) => (msaa, Some(target)),
            None => (target, None),
        };
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let casters = crate::shadow::Casters {
            draws: &staging,
            meshes: draws.iter().map(|d| d.0.clone()).collect(),
        };
        let pipelines = &self.pipelines;
        self.shadows.encode(&mut encoder, &plan, casters, |pass| {
            for (mesh, group_key, offset, key, second) in &draws {
                pass.set_pipeline(pipelines.shadow_pipeline(key.shader));
                pass.set_bind_group(1, &self.draw_groups[group_key].0, &[*offset]);
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                // A cut-out's shadow pass reads its vertex colours' opacity.
                let own = crate::pipeline::casts_its_own_shadow(key.shader);
                if let Some(colors) = second
                    .as_ref()
                    .filter(|_| own && key.shader.material.vertex_colors)
                {
                    pass.set_vertex_buffer(1, colors.slice(..));
                }
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, 0..1);
            }
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    resolve_target: resolve,
                    depth_slice: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: clear.x,
                            g: clear.y,
                            b: clear.z,
                            a: clear.w,
                        }),
                        store: if resolve.is_some() {
                            wgpu::StoreOp::Discard
                        } else {
                            wgpu::StoreOp::Store
                        },
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &attachments.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: self.timer.as_ref().map(|t| t.pass_writes()),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.frame_group, &[]);
            pass.set_bind_group(crate::codes::SHADOW_GROUP, self.shadows.group(), &[]);
            for i in scene.draw_order() {
                let (mesh, group_key, offset, key, second) = &draws[i];
                pass.set_pipeline(self.pipelines.get(&self.device, *key));
                pass.set_bind_group(1, &self.draw_groups[group_key].0, &[*offset]);
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                if let Some(k) = second {
                    pass.set_vertex_buffer(1, k.slice(..));
                }
                let indices = self.sorted.get(i).unwrap_or(&mesh.indices);
                pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, 0..1);
            }
        }
        if let Some(t) = &self.timer {
            t.resolve(&mut encoder);
        }
        self.queue.submit([encoder.finish()]);
        self.resources.prune();
        // A group whose views only it still holds belongs to textures the scene dropped.
        self.draw_groups
            .retain(|_, (_, views)| views.iter().all(|v| Arc::strong_count(v) > 1));
    }

    /// Builds every pipeline `scene` needs on a target of `format`, so the first frame does
    /// not pay for shader compilation (and timings can tell the two apart).
    pub fn prepare(
        &mut self,
        scene: &Scene,
        format: wgpu::TextureFormat,
    ) -> Result<(), RenderError> {
        scene.validate()?;
        let (device, health) = (self.device.clone(), self.health.clone());
        let frame = frame_key(scene, format);
        let keys: Vec<_> = (scene.objects.iter())
            .map(|o| PipelineKey::for_object(format, scene, frame, o))
            .collect();
        for (o, key) in scene.objects.iter().zip(&keys) {
            if o.mesh.colors.is_some() && !key.shader.material.vertex_colors {
                log::warn!(
                    "{}: a curved silhouette draws the mesh's vertex colours white",
                    o.name
                );
            }
            if o.material.marches_unaccelerated() {
                log::warn!(
                    "{}: {} needs repeating maps; their clamped or mirrored edges march as occlusion",
                    o.name,
                    o.material.parallax.method
                );
            }
        }
        scoped(&device, Some(&health), || {
            self.pipelines
                .build_all(&self.device, keys.iter().copied())?;
            if frame.shadow_maps != 0 {
                for key in &keys {
                    self.pipelines.prepare_shadow(&self.device, key.shader);
                }
            }
            Ok(())
        })?
    }

    /// Uploads every mesh and texture of `scene` that is not on the GPU yet.
    pub fn upload(&mut self, scene: &Scene) -> Result<(), RenderError> {
        scene.validate()?;
        self.resources.check_cone_budget(scene)?;
        let (device, health) = (self.device.clone(), self.health.clone());
        scoped(&device, Some(&health), || self.upload_all(scene))?
    }

    fn upload_all(&mut self, scene: &Scene) -> Result<(), RenderError> {
        for o in &scene.objects {
            self.resources.mesh(&self.device, &o.mesh);
        }
        let materials = scene.objects.iter().map(|o| &o.material);
        (self.resources).upload_maps(&self.device, &self.queue, materials)
    }

    fn draw_group(
        &mut self,
        views: [Arc<GpuTexture>; MapSlot::COUNT],
        sampler: SamplerKey,
    ) -> DrawGroupKey {
        let key = (views.each_ref().map(|v| Arc::as_ptr(v) as usize), sampler);
        if !self.draw_groups.contains_key(&key) {
            let sampler = self.samplers.get(&self.device, sampler).clone();
            let mut entries = vec![
                wgpu::BindGroupEntry {
                    binding: DRAW_BINDING,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &self.draw_buffer,
                        offset: 0,
                        size: wgpu::BufferSize::new(size_of::<DrawUniform>() as u64),
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: SAMPLER_BINDING,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ];
            entries.extend(MapSlot::ALL.iter().zip(&views).map(|(slot, view)| {
                wgpu::BindGroupEntry {
                    binding: slot.binding(),
                    resource: wgpu::BindingResource::TextureView(&view.view),
                }
            }));
            entries.push(wgpu::BindGroupEntry {
                binding: crate::codes::BOUNDS_BINDING,
                resource: wgpu::BindingResource::TextureView(
                    self.resources.bounds(&views[MapSlot::Height.index()]),
                ),
            });
            let group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("draw"),
                layout: &self.pipelines.draw_layout,
                entries: &entries,
            });
            self.draw_groups.insert(key, (group, views));
        }
        key
    }

    fn ensure_draw_capacity(&mut self, count: u64) {
        if count <= self.draw_capacity {
            return;
        }
        let capacity = count.next_power_of_two();
        self.draw_buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("draw uniforms"),
            size: capacity * self.draw_stride,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.draw_capacity = capacity;
        // Old groups point at the old buffer.
        self.draw_groups.clear();
    }

    /// What the caches hold after the last frame: GPU copies of meshes and textures whose CPU
    /// data still lives, and bind groups of those textures. Long sessions stay bounded by it.
    pub fn cached(&self) -> CacheCounts {
        let (meshes, textures) = self.resources.counts();
        CacheCounts {
            meshes,
            textures,
            bind_groups: self.draw_groups.len(),
            pipelines: self.pipelines.len(),
        }
    }

    /// The device this renderer draws with; targets for it must be made on it.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue frames are submitted to.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }
}
