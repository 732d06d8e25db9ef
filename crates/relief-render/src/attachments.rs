//! Depth and multisample buffers matching a render target.

use crate::pipeline::DEPTH_FORMAT;

#[derive(Debug)]
pub(crate) struct Attachments {
    size: (u32, u32),
    format: wgpu::TextureFormat,
    samples: u32,
    pub depth: wgpu::TextureView,
    pub msaa: Option<wgpu::TextureView>,
}

/// The attachments of the last two targets drawn, most recent first: a viewer drawing both
/// sides of a wipe (which may differ in format or samples) reuses both instead of rebuilding
/// them every frame.
#[derive(Debug, Default)]
pub(crate) struct AttachmentCache(Vec<Attachments>);

impl AttachmentCache {
    /// Makes the attachments of a target of `size`, `format` and `samples` the current ones,
    /// creating them unless they are cached.
    pub fn ensure(
        &mut self,
        device: &wgpu::Device,
        size: (u32, u32),
        format: wgpu::TextureFormat,
        samples: u32,
    ) {
        let same = |a: &Attachments| a.size == size && a.format == format && a.samples == samples;
        if let Some(i) = self.0.iter().position(same) {
            self.0[..=i].rotate_right(1);
            return;
        }
        let make = |label, format, samples| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let made = Attachments {
            size,
            format,
            samples,
            depth: make("depth", DEPTH_FORMAT, samples),
            msaa: (samples > 1).then(|| make("msaa colour", format, samples)),
        };
        self.0.insert(0, made);
        self.0.truncate(2);
    }

    /// The attachments [`Self::ensure`] last asked for.
    pub fn current(&self) -> &Attachments {
        self.0.first().expect("ensure is called before every draw")
    }
}
