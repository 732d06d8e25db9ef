//! relief-render: draws a [`relief_core::Scene`] with wgpu.
//!
//! One entry point, [`Renderer::render`], draws into any texture view: the headless PNG path
//! ([`headless`]), the tests and the interactive viewer all go through it.

mod attachments;
pub mod codes;
mod context;
pub mod gpu;
pub mod headless;
pub mod health;
pub mod keys;
mod pipeline;
mod resources;
pub mod shaders;
pub mod shadow;
mod timing;
pub mod uniforms;

mod renderer;

pub use context::GpuContext;
pub use gpu::{Backend, RenderError};
pub use headless::{HeadlessTarget, render_to_image};
pub use health::DeviceHealth;
pub use renderer::{CacheCounts, Renderer};
pub use timing::FrameTimer;
/// The wgpu this crate was built against, so callers need not pin their own.
pub use wgpu;
