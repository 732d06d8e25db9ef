//! relief-render: draws a [`relief_core::Scene`] with wgpu.
//!
//! One entry point, [`Renderer::render`], draws into any texture view: the headless PNG path
//! ([`headless`]), the tests and the interactive viewer all go through it.
//!
//! ```
//! use relief_render::{GpuContext, Renderer, render_to_image};
//!
//! let ctx = GpuContext::headless(None)?; // `None`: WGPU_BACKEND decides, else wgpu does
//! let mut renderer = Renderer::for_context(&ctx);
//! let scene = relief_core::presets::by_name("phong-cutoff")?;
//! let image = render_to_image(&mut renderer, &scene, 64, 48)?;
//! assert_eq!(image.dimensions(), (64, 48));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The uniform structs, shader sources, pipeline keys and shader constants are internal: they
//! are the GPU twins of [`relief_core`]'s domain types, checked against the WGSL by tests.

#![warn(missing_docs)]

mod attachments;
mod codes;
mod context;
pub mod gpu;
pub mod headless;
pub mod health;
mod keys;
mod pipeline;
mod resources;
mod samplers;
mod shaders;
mod shadow;
mod sorted;
mod timing;
mod uniforms;

mod renderer;

pub use context::GpuContext;
pub use gpu::{Backend, RenderError};
pub use headless::{HeadlessTarget, render_supersampled, render_to_image};
pub use health::DeviceHealth;
/// The vector and image crates of the API, as relief-core re-exports them.
pub use relief_core::{glam, image};
pub use renderer::{CacheCounts, Renderer};
pub use timing::FrameTimer;
/// The wgpu this crate was built against, so callers need not pin their own.
pub use wgpu;
