//! The winit application: window lifecycle, the frame loop, screenshots and the report.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use relief_core::Scene;
use relief_render::RenderError;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use crate::capture::{self, Summary};
use crate::dynres::{self, DynamicResolution, Plan};
use crate::gpu::{Presented, WindowGpu};
use crate::panel::{self, FrameInfo};
use crate::state::{Action, ViewState};
use crate::view::{self, ViewRect};
use crate::{ViewerError, ViewerEvent, ViewerOptions, ViewerReport, dropped};

/// Frames drawn before `--frames` starts measuring: pipeline creation and uploads.
const WARMUP_FRAMES: u32 = 5;
/// Behind the panel and wherever no view is drawn.
const CLEAR: [f64; 3] = [0.06, 0.06, 0.07];

pub fn run(scene: Scene, options: ViewerOptions) -> Result<ViewerReport, ViewerError> {
    scene.validate().map_err(RenderError::from)?;
    let event_loop = EventLoop::new().map_err(|e| ViewerError::Window(os_reason(&e)))?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let mut app = App::new(scene, options);
    event_loop
        .run_app(&mut app)
        .map_err(|e| ViewerError::Window(os_reason(&e)))?;
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    Ok(app.report())
}

struct Running {
    window: Arc<Window>,
    gpu: WindowGpu,
    egui: egui_winit::State,
}

struct App {
    state: ViewState,
    options: ViewerOptions,
    running: Option<Running>,
    error: Option<ViewerError>,
    /// Frames drawn so far, warm-up included.
    frames: u32,
    last_start: Option<Instant>,
    frame_ms: Vec<f64>,
    gpu_ms: Vec<f64>,
    screenshots: Vec<PathBuf>,
    view: ViewRect,
    pointer: view::Pointer,
    info: FrameInfo,
    ready_sent: bool,
    minimised: bool,
    repaint_at: Option<Instant>,
    dynres: DynamicResolution,
    /// What the last frame drew, for the scale of the next.
    last_plan: Option<Plan>,
    /// Internal scale of each measured frame.
    scales: Vec<f64>,
    /// When the scripted orbit last moved the camera.
    last_orbit: Option<Instant>,
    refined_ms: Option<f64>,
}

impl App {
    fn new(scene: Scene, options: ViewerOptions) -> Self {
        let mut state = ViewState::new(scene);
        state.light_markers = options.light_markers;
        state.panel_visible = options.panel;
        if let Some(p) = options.wipe {
            state.wipe_preset(p);
        }
        Self {
            state,
            running: None,
            error: None,
            frames: 0,
            last_start: None,
            frame_ms: Vec::new(),
            gpu_ms: Vec::new(),
            screenshots: Vec::new(),
            view: ViewRect::default(),
            pointer: view::Pointer::default(),
            info: FrameInfo::default(),
            ready_sent: false,
            minimised: false,
            repaint_at: None,
            dynres: DynamicResolution::new(options.dynamic_resolution),
            last_plan: None,
            scales: Vec::new(),
            last_orbit: None,
            refined_ms: None,
            options,
        }
    }

    /// Internal scale of the frame drawn last.
    fn last_plan_scale(&self) -> Option<f64> {
        self.last_plan.map(|p| p.scale as f64)
    }

    fn benchmarking(&self) -> bool {
        self.options.frames.is_some()
    }

    fn report(&self) -> ViewerReport {
        ViewerReport {
            adapter: self.info.adapter.clone(),
            present_mode: self.info.present_mode.clone(),
            frames: self.frame_ms.len() as u32,
            view_size: (self.view.width, self.view.height),
            frame_ms: Summary::of(&self.frame_ms),
            gpu_ms: Summary::of(&self.gpu_ms),
            screenshots: self.screenshots.clone(),
            mean_scale: (!self.scales.is_empty())
                .then(|| self.scales.iter().sum::<f64>() / self.scales.len() as f64),
            refined_ms: self.refined_ms,
        }
    }

    fn emit(&mut self, event: ViewerEvent) {
        if let Some(f) = &mut self.options.on_event {
            f(&event);
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: ViewerError) {
        log::error!("{e}");
        self.error = Some(e);
        event_loop.exit();
    }

    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        let (w, h) = self.options.window_size;
        let attributes = Window::default_attributes()
            .with_title(self.options.title.clone())
            .with_inner_size(PhysicalSize::new(w.max(1), h.max(1)));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| ViewerError::Window(os_reason(&e)))?,
        );
        let gpu = WindowGpu::new(
            event_loop,
            window.clone(),
            self.options.backend,
            !self.benchmarking(),
            self.benchmarking(),
        )?;
        self.info.adapter = gpu.ctx.describe();
        self.info.present_mode = format!("{:?}", gpu.present_mode());
        log::info!(
            "viewer on {}, {}",
            self.info.adapter,
            self.info.present_mode
        );
        let max_side = gpu.ctx.device.limits().max_texture_dimension_2d as usize;
        let egui = egui_winit::State::new(
            egui::Context::default(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(max_side),
        );
        window.request_redraw();
        self.running = Some(Running { window, gpu, egui });
        Ok(())
    }

    /// One frame: the UI pass (which applies this frame's input), the 3D views, egui on top.
    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        if self.minimised {
            return Ok(());
        }
        let started = Instant::now();
        if let (Some(prev), Some(plan)) = (self.last_start, self.last_plan) {
            self.dynres.measured(&plan, ms(started - prev));
        }
        // A scripted orbit ends once its frames are measured; the viewer then waits for the
        // full-quality frame before closing.
        let mut orbiting = None;
        if let Some(n) = self.options.frames {
            let measuring = (self.frame_ms.len() as u32) < n;
            if self.frames > WARMUP_FRAMES
                && measuring
                && let Some(prev) = self.last_start
            {
                self.frame_ms.push(ms(started - prev));
                if let Some(p) = self.last_plan_scale() {
                    self.scales.push(p);
                }
            }
            let measuring = (self.frame_ms.len() as u32) < n;
            orbiting = self.options.script_orbit.filter(|_| measuring);
            let settled = self.options.script_orbit.is_none() || self.refined_ms.is_some();
            if !measuring && settled {
                if self.options.screenshot.is_some() {
                    self.screenshot()?;
                }
                event_loop.exit();
                return Ok(());
            }
        }
        self.last_start = Some(started);
        let Some(run) = &mut self.running else {
            return Ok(());
        };

        if let Some(deg) = orbiting {
            self.state.apply(Action::Orbit {
                yaw: deg.to_radians(),
                pitch: 0.0,
            });
            self.last_orbit = Some(started);
        }

        let raw = run.egui.take_egui_input(&run.window);
        let ids = [run.gpu.texture_id(0), run.gpu.texture_id(1)];
        let ctx = run.egui.egui_ctx().clone();
        let state = &mut self.state;
        let info = &self.info;
        let pointer = &mut self.pointer;
        let mut rect = ViewRect::default();
        let out = ctx.run_ui(raw, |ui| {
            if state.panel_visible {
                egui::Panel::left("settings")
                    .default_size(320.0)
                    .show(ui, |ui| panel::show(ui, state, info));
            }
            egui::CentralPanel::no_frame().show(ui, |ui| {
                rect = view::show(ui, state, pointer, ids);
            });
        });
        run.egui
            .handle_platform_output(&run.window, out.platform_output.clone());
        self.view = rect;

        let size = (rect.width, rect.height);
        let mut gpu_total = Some(0.0);
        let mut plan = None;
        if size.0 > 0 && size.1 > 0 {
            let sides = if self.state.wipe.is_some() { 2 } else { 1 };
            let p = self
                .dynres
                .plan(&self.state.render_scene(0), size, Instant::now());
            plan = Some(p);
            self.info.drawn = p.size;
            for side in 0..sides {
                let scene = dynres::scene_for(self.state.render_scene(side), &p);
                match run.gpu.render_view(side, &scene, p.size, p.reduced) {
                    Ok(ms) => gpu_total = gpu_total.zip(ms).map(|(a, b)| a + b),
                    // A setting the device rejects should not close the window: say so.
                    Err(e) => {
                        gpu_total = None;
                        self.state.message = e.to_string();
                    }
                }
            }
        }
        let jobs = ctx.tessellate(out.shapes, out.pixels_per_point);
        let presented = run
            .gpu
            .paint(out.textures_delta, &jobs, out.pixels_per_point, CLEAR)?;

        let repaint = out
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map(|v| v.repaint_delay);
        let window = run.window.clone();
        if presented == Presented::Yes
            && self.refined_ms.is_none()
            && plan.is_some_and(|p| !p.reduced)
            && orbiting.is_none()
            && let Some(t) = self.last_orbit
        {
            self.refined_ms = Some(ms(t.elapsed()));
        }
        self.last_plan = plan;
        self.frames += 1;
        self.info.cpu_ms = ms(started.elapsed());
        self.info.gpu_ms = gpu_total.filter(|_| run.gpu.timing);
        self.info.view = size;
        if self.frames > WARMUP_FRAMES
            && let Some(g) = self.info.gpu_ms
        {
            self.gpu_ms.push(g);
        }

        if presented == Presented::Yes && !self.ready_sent {
            self.ready_sent = true;
            self.emit(ViewerEvent::Ready {
                adapter: self.info.adapter.clone(),
                window_id: native_window_id(&window),
                view: [rect.x, rect.y, rect.width, rect.height],
            });
        }
        if std::mem::take(&mut self.state.screenshot_requested) {
            self.screenshot()?;
        }
        if std::mem::take(&mut self.state.quit_requested) {
            event_loop.exit();
            return Ok(());
        }
        match repaint {
            _ if self.benchmarking() || presented == Presented::Skipped => window.request_redraw(),
            Some(d) if d.is_zero() => window.request_redraw(),
            Some(d) if d < Duration::from_secs(3600) => self.repaint_at = Some(Instant::now() + d),
            _ => {}
        }
        if let Some(at) = self.dynres.refine_at() {
            self.repaint_at = Some(self.repaint_at.map_or(at, |r| r.min(at)));
        }
        Ok(())
    }

    /// Writes the 3D view as `relief render` would draw it at the view's size; in wipe mode,
    /// A left of the split and B right of it, as on screen.
    fn screenshot(&mut self) -> Result<(), ViewerError> {
        let Some(run) = &mut self.running else {
            return Ok(());
        };
        let size = (self.view.width, self.view.height);
        if size.0 == 0 || size.1 == 0 {
            self.state.message = "screenshot: the view is empty".into();
            return Ok(());
        }
        let a = run.gpu.screenshot(&self.state.render_scene(0), size)?;
        let image = match self.state.wipe {
            Some(split) => {
                let b = run.gpu.screenshot(&self.state.render_scene(1), size)?;
                capture::compose_wipe(&a, &b, capture::split_column(split, size.0))
            }
            None => a,
        };
        let path = self
            .options
            .screenshot
            .clone()
            .unwrap_or_else(capture::next_free_path);
        capture::write_png_atomically(&image, &path).map_err(|e| ViewerError::Screenshot {
            path: path.clone(),
            reason: e.to_string(),
        })?;
        self.state.message = format!("wrote {} ({}×{})", path.display(), size.0, size.1);
        self.screenshots.push(path.clone());
        self.emit(ViewerEvent::Screenshot { path, size });
        Ok(())
    }
}

/// winit's OS errors lead with the source location inside winit; people need the reason.
fn os_reason(e: &impl std::fmt::Display) -> String {
    let s = e.to_string();
    match s.strip_prefix("os error at ") {
        Some(rest) => rest
            .split_once(": ")
            .map_or(s.clone(), |(_, r)| r.to_owned()),
        None => s,
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn native_window_id(window: &Window) -> Option<u64> {
    use winit::raw_window_handle::{HasWindowHandle, RawWindowHandle};
    match window.window_handle().ok()?.as_raw() {
        RawWindowHandle::Xlib(h) => Some(h.window),
        RawWindowHandle::Xcb(h) => Some(h.window.get() as u64),
        _ => None,
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_none()
            && let Err(e) = self.start(event_loop)
        {
            self.fail(event_loop, e);
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(run) = &mut self.running else {
            return;
        };
        let response = run.egui.on_window_event(&run.window, &event);
        if response.repaint {
            run.window.request_redraw();
        }
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                // A minimised window reports zero size: draw nothing until it comes back.
                self.minimised = size.width == 0 || size.height == 0;
                if !self.minimised {
                    run.gpu.resize(size.width, size.height);
                    run.window.request_redraw();
                }
            }
            WindowEvent::Occluded(false) => run.window.request_redraw(),
            WindowEvent::DroppedFile(path) => {
                self.state.message = dropped::handle(&mut self.state, &path);
                run.window.request_redraw();
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        match self.repaint_at {
            Some(at) if at <= Instant::now() => {
                self.repaint_at = None;
                if let Some(run) = &self.running {
                    run.window.request_redraw();
                }
                event_loop.set_control_flow(ControlFlow::Wait);
            }
            Some(at) => event_loop.set_control_flow(ControlFlow::WaitUntil(at)),
            None => event_loop.set_control_flow(ControlFlow::Wait),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn os_errors_lose_their_source_location() {
        let e = "os error at src/platform_impl/linux/mod.rs:765: neither WAYLAND_DISPLAY nor DISPLAY is set.";
        assert_eq!(os_reason(&e), "neither WAYLAND_DISPLAY nor DISPLAY is set.");
        assert_eq!(
            os_reason(&"event loop already ran"),
            "event loop already ran"
        );
    }
}
