//! relief-viewer: an interactive window onto a [`Scene`].
//!
//! The caller builds the scene (a preset, a loaded model, a scene file) and hands it to
//! [`run`]; the viewer draws it with the same [`relief_render::Renderer::render`] as the
//! headless path, with an orbit camera, light editing, a settings panel and a wipe compare of
//! two settings sets.

mod app;
mod capture;
pub mod choices;
mod dropped;
mod dynres;
mod gpu;
mod lights;
mod orbit;
pub mod paint;
mod panel;
mod state;
mod view;

use std::path::PathBuf;

use relief_core::Scene;
use relief_render::{Backend, RenderError};
use thiserror::Error;

pub use capture::Summary;
pub use orbit::wipe_start;
pub use state::WipePreset;

#[derive(Debug, Error)]
pub enum ViewerError {
    #[error("cannot open a window: {0}")]
    Window(String),
    #[error("cannot draw into the window: {0}")]
    Surface(String),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("cannot write screenshot {path}: {reason}")]
    Screenshot { path: PathBuf, reason: String },
}

/// Something the viewer tells its caller while it runs.
#[derive(Debug, Clone, PartialEq)]
pub enum ViewerEvent {
    /// The first frame is on screen. `window_id` is the native window (the X11 window id),
    /// `view` the 3D view's rectangle in window pixels: x, y, width, height.
    Ready {
        adapter: String,
        window_id: Option<u64>,
        view: [u32; 4],
    },
    /// A PNG of the 3D view was written.
    Screenshot { path: PathBuf, size: (u32, u32) },
}

/// Receives each [`ViewerEvent`] as it happens.
pub type EventSink = Box<dyn FnMut(&ViewerEvent)>;

/// How the window behaves; the scene itself is passed to [`run`] separately.
pub struct ViewerOptions {
    /// Overrides `WGPU_BACKEND`.
    pub backend: Option<Backend>,
    pub title: String,
    /// Inner size of the window in physical pixels.
    pub window_size: (u32, u32),
    /// Draw this many frames without waiting for input, with vsync off, then close.
    pub frames: Option<u32>,
    /// Where the screenshot key writes (replacing the file each time); with `frames`, a
    /// screenshot is also taken after the last frame. Unset: `relief-view-N.png`.
    pub screenshot: Option<PathBuf>,
    pub light_markers: bool,
    pub panel: bool,
    /// Start in wipe-compare mode with this comparison.
    pub wipe: Option<WipePreset>,
    /// Called with each [`ViewerEvent`].
    pub on_event: Option<EventSink>,
    /// With `frames`: orbit the camera by this many degrees every frame, as a steady drag
    /// would, then stop and wait for the full-quality frame (to measure frames while moving).
    pub script_orbit: Option<f32>,
    /// While the camera or a light moves, draw the 3D view smaller and without MSAA.
    pub dynamic_resolution: bool,
}

impl Default for ViewerOptions {
    fn default() -> Self {
        Self {
            backend: None,
            title: "relief".to_owned(),
            window_size: (1280, 800),
            frames: None,
            screenshot: None,
            light_markers: true,
            panel: true,
            wipe: None,
            on_event: None,
            script_orbit: None,
            dynamic_resolution: true,
        }
    }
}

impl std::fmt::Debug for ViewerOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ViewerOptions")
            .field("backend", &self.backend)
            .field("title", &self.title)
            .field("window_size", &self.window_size)
            .field("frames", &self.frames)
            .field("screenshot", &self.screenshot)
            .field("light_markers", &self.light_markers)
            .field("panel", &self.panel)
            .field("wipe", &self.wipe)
            .field("on_event", &self.on_event.is_some())
            .field("script_orbit", &self.script_orbit)
            .field("dynamic_resolution", &self.dynamic_resolution)
            .finish()
    }
}

/// What a viewer session did, for `--report`.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewerReport {
    pub adapter: String,
    /// The present mode the surface ended up with.
    pub present_mode: String,
    pub frames: u32,
    /// Size of the 3D view in the last frame.
    pub view_size: (u32, u32),
    /// Wall time from one frame's start to the next: everything, presentation included.
    pub frame_ms: Option<Summary>,
    /// GPU time of the 3D passes, where the adapter has timestamps.
    pub gpu_ms: Option<Summary>,
    pub screenshots: Vec<PathBuf>,
    /// Mean internal scale of the measured frames' 3D view (1 at full resolution).
    pub mean_scale: Option<f64>,
    /// With a scripted orbit: from the last orbit step to the end of the first full-quality
    /// frame after it.
    pub refined_ms: Option<f64>,
}

/// Opens a window on `scene` and returns when it is closed (or after `options.frames`).
pub fn run(scene: Scene, options: ViewerOptions) -> Result<ViewerReport, ViewerError> {
    app::run(scene, options)
}
