//! GPU copies of meshes and textures, uploaded once and reused while the CPU data lives.
//!
//! Entries are keyed by the address of the `Arc` that holds the CPU data and keep a `Weak` to
//! it: an address reused by a new allocation is recognised because the old `Weak` is dead.

use std::collections::HashMap;
use std::sync::{Arc, Weak};

use bytemuck::{Pod, Zeroable};
use relief_core::budget::BudgetError;
use relief_core::texture::{ColorSpace, Texture, TextureRole};
use relief_core::{MapSlot, Mesh};

mod bounds;
mod cone;
mod levels;
mod texture;
use wgpu::util::DeviceExt;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
    pub tangent: [f32; 4],
}

impl Vertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 4] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4];

    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        wgpu::VertexBufferLayout {
            array_stride: size_of::<Self>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &Self::ATTRIBUTES,
        }
    }
}

/// Location of the per-vertex curvature (along T and B) in `vs_curved`, in a buffer of its
/// own so that only curved-silhouette draws upload and fetch it.
pub const CURVATURE_LOCATION: u32 = 4;
const CURVATURE_ATTRIBUTES: [wgpu::VertexAttribute; 1] =
    wgpu::vertex_attr_array![CURVATURE_LOCATION => Float32x2];

/// The second vertex buffer of a curved silhouette: [`relief_core::curvature::vertex_curvature`].
pub fn curvature_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<[f32; 2]>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &CURVATURE_ATTRIBUTES,
    }
}

/// Location of the per-vertex colour in `vs_colored`, in a buffer of its own so that only
/// meshes with colours upload and fetch it.
pub const COLOR_LOCATION: u32 = 5;
const COLOR_ATTRIBUTES: [wgpu::VertexAttribute; 1] =
    wgpu::vertex_attr_array![COLOR_LOCATION => Float32x4];

/// The second vertex buffer of a mesh with vertex colours: [`Mesh::colors`].
pub fn color_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<glam::Vec4>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &COLOR_ATTRIBUTES,
    }
}

#[derive(Debug)]
pub struct GpuMesh {
    pub vertices: wgpu::Buffer,
    /// The mesh's vertex colours, if it has any.
    pub colors: Option<Arc<wgpu::Buffer>>,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
}

#[derive(Debug)]
pub struct GpuTexture {
    pub view: wgpu::TextureView,
    /// A height map's maximum mipmap, for the accelerated march.
    pub bounds: Option<wgpu::TextureView>,
}

struct Cached<T, G> {
    source: Weak<T>,
    gpu: G,
}

/// A texture's address, the role it is sampled in, and the one channel uploaded (heights), if
/// not all four.
type TextureKey = (usize, TextureRole, Option<usize>);

/// A height map's address, the channel its cone map is built from, and whether that channel
/// holds depth.
type ConeKey = (usize, usize, bool);

/// Uploads and caches the GPU side of scene data.
pub struct Resources {
    meshes: HashMap<usize, Cached<Mesh, Arc<GpuMesh>>>,
    /// Per-vertex curvature, estimated and uploaded the first time a curved silhouette draws
    /// the mesh.
    curvatures: HashMap<usize, Cached<Mesh, Arc<wgpu::Buffer>>>,
    /// Keyed by role too: the same image filtered as colour and as normals gives other mips.
    textures: HashMap<TextureKey, Cached<Texture, Arc<GpuTexture>>>,
    /// Cone maps, built and uploaded the first time a cone-stepped material draws the height
    /// map: by address, channel and whether the channel holds depth.
    cones: HashMap<ConeKey, Cached<Texture, Arc<GpuTexture>>>,
    /// 1×1 stand-ins bound where a material has no map, one per slot
    /// ([`MapSlot::fallback_texel`]).
    fallbacks: [Arc<GpuTexture>; MapSlot::COUNT],
    fallback_bounds: wgpu::TextureView,
}

impl std::fmt::Debug for Resources {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Resources")
            .field("meshes", &self.meshes.len())
            .field("textures", &self.textures.len())
            .finish()
    }
}

impl Resources {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        // Uploaded as linear data: the texel is the value the shader reads.
        let fallbacks = MapSlot::ALL.map(|slot| {
            let name = format!("no {slot} map");
            let tex = Texture::solid(&name, slot.fallback_texel(), ColorSpace::Linear);
            Arc::new(texture::upload(
                device,
                queue,
                &tex,
                TextureRole::Data,
                None,
            ))
        });
        Self {
            meshes: HashMap::new(),
            curvatures: HashMap::new(),
            textures: HashMap::new(),
            cones: HashMap::new(),
            fallbacks,
            fallback_bounds: bounds::fallback(device, queue),
        }
    }

    /// What is bound in `slot` for a material without such a map.
    pub fn fallback(&self, slot: MapSlot) -> Arc<GpuTexture> {
        self.fallbacks[slot.index()].clone()
    }

    /// The bounds bound with `height` (the height slot's texture): its own, or bounds that
    /// skip nothing.
    pub fn bounds<'a>(&'a self, height: &'a GpuTexture) -> &'a wgpu::TextureView {
        height.bounds.as_ref().unwrap_or(&self.fallback_bounds)
    }

    pub fn mesh(&mut self, device: &wgpu::Device, mesh: &Arc<Mesh>) -> Arc<GpuMesh> {
        let key = Arc::as_ptr(mesh) as usize;
        if let Some(c) = self.meshes.get(&key)
            && c.source.upgrade().is_some_and(|m| Arc::ptr_eq(&m, mesh))
        {
            return c.gpu.clone();
        }
        let gpu = Arc::new(upload_mesh(device, mesh));
        self.meshes.insert(
            key,
            Cached {
                source: Arc::downgrade(mesh),
                gpu: gpu.clone(),
            },
        );
        gpu
    }

    /// The curvature buffer of `mesh` ([`curvature_layout`]).
    pub fn curvature(&mut self, device: &wgpu::Device, mesh: &Arc<Mesh>) -> Arc<wgpu::Buffer> {
        let key = Arc::as_ptr(mesh) as usize;
        if let Some(c) = self.curvatures.get(&key)
            && c.source.upgrade().is_some_and(|m| Arc::ptr_eq(&m, mesh))
        {
            return c.gpu.clone();
        }
        let k = relief_core::curvature::vertex_curvature(mesh);
        let gpu = Arc::new(
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("curvature"),
                contents: bytemuck::cast_slice(&k),
                usage: wgpu::BufferUsages::VERTEX,
            }),
        );
        self.curvatures.insert(
            key,
            Cached {
                source: Arc::downgrade(mesh),
                gpu: gpu.clone(),
            },
        );
        gpu
    }

    /// The GPU copy of `source`, if it is cached and its texture still the one cached.
    fn cached(&self, source: Source) -> Option<Arc<GpuTexture>> {
        let (found, tex) = match source {
            Source::Texture(key, tex) => (self.textures.get(&key), tex),
            Source::Cone(key, tex) => (self.cones.get(&key), tex),
        };
        (found)
            .filter(|c| c.source.upgrade().is_some_and(|t| Arc::ptr_eq(&t, tex)))
            .map(|c| c.gpu.clone())
    }

    fn insert(&mut self, source: Source, gpu: GpuTexture) -> Arc<GpuTexture> {
        let gpu = Arc::new(gpu);
        let cached = |tex| Cached {
            source: Arc::downgrade(tex),
            gpu: gpu.clone(),
        };
        match source {
            Source::Texture(key, tex) => self.textures.insert(key, cached(tex)),
            Source::Cone(key, tex) => self.cones.insert(key, cached(tex)),
        };
        gpu
    }

    /// Uploads every map of `materials` not on the GPU yet, several at once. Each map's mip
    /// chain, and a height map's bounds or cone map, is built on the CPU: one map after
    /// another would leave all cores but one idle while a scene's maps go up.
    pub fn upload_maps<'a>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        materials: impl IntoIterator<Item = &'a relief_core::Material>,
    ) -> Result<(), crate::RenderError> {
        let mut missing: Vec<Source> = Vec::new();
        for m in materials {
            for s in MapSlot::ALL.iter().filter_map(|&slot| Source::of(m, slot)) {
                if self.cached(s).is_none() && !missing.contains(&s) {
                    missing.push(s);
                }
            }
        }
        use rayon::prelude::*;
        // Error scopes belong to the thread that pushed them, so each upload checks its own.
        let built: Vec<GpuTexture> = (missing.par_iter())
            .map(|&s| crate::health::scoped(device, None, || s.build(device, queue)))
            .collect::<Result<_, _>>()?;
        for (s, gpu) in missing.into_iter().zip(built) {
            self.insert(s, gpu);
        }
        Ok(())
    }

    /// What is bound in `slot` for `m`: its map as uploaded for the slot's role (the cone map
    /// for a cone-stepped height map), or the slot's stand-in.
    pub fn material_map(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        m: &relief_core::Material,
        slot: MapSlot,
    ) -> Arc<GpuTexture> {
        let Some(s) = Source::of(m, slot) else {
            return self.fallback(slot);
        };
        match self.cached(s) {
            Some(gpu) => gpu,
            None => {
                let gpu = s.build(device, queue);
                self.insert(s, gpu)
            }
        }
    }

    /// Whether the cone maps `scene` still needs built fit the run's memory budget: each
    /// build's working set is many times its map ([`ConeMap::working_bytes`]), and a refusal
    /// before the build is one error line instead of a machine swapping.
    ///
    /// [`ConeMap::working_bytes`]: relief_core::texture::cone::ConeMap::working_bytes
    pub fn check_cone_budget(&self, scene: &relief_core::Scene) -> Result<(), BudgetError> {
        for o in &scene.objects {
            let Some(s @ Source::Cone(_, tex)) = Source::of(&o.material, MapSlot::Height) else {
                continue;
            };
            if self.cached(s).is_some() {
                continue;
            }
            let bytes = relief_core::texture::cone::ConeMap::working_bytes(tex.width, tex.height);
            relief_core::budget::run().check(bytes, || {
                format!(
                    "the cone map of {} ({}×{}) for `{}`",
                    tex.name, tex.width, tex.height, o.name
                )
            })?;
        }
        Ok(())
    }

    /// Cached meshes and textures (cone maps among them).
    pub fn counts(&self) -> (usize, usize) {
        (self.meshes.len(), self.textures.len() + self.cones.len())
    }

    /// Drops GPU copies whose CPU data is gone, so long sessions do not grow without bound.
    pub fn prune(&mut self) {
        self.meshes.retain(|_, c| c.source.strong_count() > 0);
        self.curvatures.retain(|_, c| c.source.strong_count() > 0);
        self.textures.retain(|_, c| c.source.strong_count() > 0);
        self.cones.retain(|_, c| c.source.strong_count() > 0);
    }
}

fn upload_mesh(device: &wgpu::Device, mesh: &Mesh) -> GpuMesh {
    let vertices: Vec<Vertex> = (0..mesh.vertex_count())
        .map(|i| Vertex {
            position: mesh.positions[i].to_array(),
            normal: mesh.normals[i].to_array(),
            uv: mesh.uvs[i].to_array(),
            // Without tangents the normal map has no frame; any perpendicular keeps lighting
            // finite, and the loaders generate real tangents before this point.
            tangent: mesh
                .tangents
                .as_ref()
                .map_or_else(|| fallback_tangent(mesh.normals[i]), |t| t[i].to_array()),
        })
        .collect();
    let colors = mesh.colors.as_ref().map(|c| {
        Arc::new(
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("vertex colours"),
                // glam's Vec4 is four packed f32s, the layout `color_layout` reads.
                contents: bytemuck::cast_slice(c.as_slice()),
                usage: wgpu::BufferUsages::VERTEX,
            }),
        )
    });
    GpuMesh {
        colors,
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        index_count: mesh.indices.len() as u32,
    }
}

fn fallback_tangent(n: glam::Vec3) -> [f32; 4] {
    n.any_orthonormal_vector().extend(1.0).to_array()
}

/// The height map a cone-stepped material binds as a cone map: its texture, channel and
/// whether it holds depths.
fn cone_source(m: &relief_core::Material) -> Option<(&Arc<Texture>, usize, bool)> {
    let map = m.map(MapSlot::Height)?;
    let h = m.height_map.as_ref()?;
    let channel = map.channel?;
    (m.effective_parallax().method == relief_core::material::ParallaxMethod::Cone).then_some((
        map.texture,
        channel,
        h.kind == relief_core::material::HeightKind::Depth,
    ))
}

/// Where the GPU copy of a material's map comes from, and the cache it belongs in: the map
/// uploaded for its slot's role, or a cone-stepped height map's cone map.
#[derive(Debug, Clone, Copy)]
enum Source<'a> {
    Texture(TextureKey, &'a Arc<Texture>),
    Cone(ConeKey, &'a Arc<Texture>),
}

impl PartialEq for Source<'_> {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Self::Texture(a, _), Self::Texture(b, _)) => a == b,
            (Self::Cone(a, _), Self::Cone(b, _)) => a == b,
            _ => false,
        }
    }
}

impl<'a> Source<'a> {
    /// `m`'s map in `slot`, if it has one.
    fn of(m: &'a relief_core::Material, slot: MapSlot) -> Option<Self> {
        let map = m.map(slot)?;
        let address = Arc::as_ptr(map.texture) as usize;
        Some(match (slot, cone_source(m)) {
            (MapSlot::Height, Some((tex, channel, depth))) => {
                Self::Cone((address, channel, depth), tex)
            }
            _ => Self::Texture((address, slot.role(), map.channel), map.texture),
        })
    }

    fn build(self, device: &wgpu::Device, queue: &wgpu::Queue) -> GpuTexture {
        match self {
            Self::Texture((_, role, channel), tex) => {
                texture::upload(device, queue, tex, role, channel)
            }
            Self::Cone((_, channel, depth), tex) => {
                cone::upload_cones(device, queue, tex, channel, depth)
            }
        }
    }
}
