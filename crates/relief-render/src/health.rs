//! GPU faults as errors: wgpu's default handler for errors outside an error scope panics, and a
//! lost device would fail every later call in its own way. [`DeviceHealth`] replaces the handler
//! with one that logs and records, watches for loss, and is asked before each frame.

use std::sync::{Arc, Mutex};

use crate::gpu::RenderError;

/// What has gone wrong with one device since it was last asked.
#[derive(Debug, Default)]
pub struct DeviceHealth {
    lost: Mutex<Option<String>>,
    uncaptured: Mutex<Option<String>>,
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl DeviceHealth {
    /// Installs `device`'s error and device-lost handlers, recording into a new record. They
    /// replace any installed before: from now on this record sees the device's faults.
    pub fn watch(device: &wgpu::Device) -> Arc<Self> {
        let health = Arc::new(Self::default());
        let on_error = health.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let text = one_line(&e);
            log::error!("GPU error outside a frame: {text}");
            lock(&on_error.uncaptured).get_or_insert(text);
        }));
        let on_lost = health.clone();
        device.set_device_lost_callback(move |reason, message| {
            let text = match reason {
                wgpu::DeviceLostReason::Destroyed => format!("destroyed ({message})"),
                wgpu::DeviceLostReason::Unknown => message,
            };
            log::error!("GPU device lost: {text}");
            lock(&on_lost.lost).get_or_insert(text);
        });
        health
    }

    /// Whether the device is gone, and why.
    pub fn lost(&self) -> Option<String> {
        lock(&self.lost).clone()
    }

    /// Fails once the device is lost (and on every call after), or once for the first error
    /// raised outside any error scope since the last call.
    pub fn check(&self) -> Result<(), RenderError> {
        if let Some(why) = self.lost() {
            return Err(RenderError::DeviceLost(why));
        }
        match lock(&self.uncaptured).take() {
            Some(e) => Err(RenderError::Gpu(e)),
            None => Ok(()),
        }
    }
}

/// wgpu's messages span lines ("Caused by:" and an indented chain); errors here are one line.
pub fn one_line(e: &wgpu::Error) -> String {
    let text = match e {
        wgpu::Error::OutOfMemory { .. } => "out of memory".to_owned(),
        other => other.to_string(),
    };
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && *l != "Caused by:")
        .map(|l| l.trim_end_matches(':'))
        .collect::<Vec<_>>()
        .join(": ")
}

/// Runs `f` inside out-of-memory, validation and internal error scopes, and returns what it
/// returned or the first error it raised (after `health`'s verdict, where there is one).
pub fn scoped<T>(
    device: &wgpu::Device,
    health: Option<&DeviceHealth>,
    f: impl FnOnce() -> T,
) -> Result<T, RenderError> {
    if let Some(h) = health {
        h.check()?;
    }
    let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let value = f();
    // Scopes pop innermost first.
    let oom = pollster::block_on(oom.pop());
    let validation = pollster::block_on(validation.pop());
    let internal = pollster::block_on(internal.pop());
    if let Some(h) = health {
        h.check()?;
    }
    if let Some(e) = oom {
        return Err(RenderError::OutOfMemory(one_line(&e)));
    }
    if let Some(e) = validation.or(internal) {
        return Err(RenderError::Gpu(one_line(&e)));
    }
    Ok(value)
}
