//! What every user of the GPU shares, below rendering: errors, the backend mapping, target
//! formats, waiting and readback. Headless rendering, benchmarks and the viewer all go
//! through these, so each rule (GL's poll timeouts, the sRGB target of gamma-correct output)
//! lives in one place. Nothing here imports the rest of the crate.

mod backend;
mod error;
mod format;
mod readback;

pub(crate) use backend::backend_names;
pub use backend::{instance_backends, wgpu_backends};
pub use error::RenderError;
pub use format::{surface_format, target_format};
pub use readback::{map_and_read, wait};
pub use relief_core::Backend;
