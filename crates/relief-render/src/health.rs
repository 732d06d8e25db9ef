//! GPU faults as errors: wgpu's default handler for errors outside an error scope panics, and a
//! lost device would fail every later call in its own way. [`DeviceHealth`] replaces the handler
//! with one that logs and records, watches for loss, and is asked before each frame.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, Weak};

use crate::context::RenderError;

/// What has gone wrong with one device since it was last asked.
#[derive(Debug, Default)]
pub struct DeviceHealth {
    lost: Mutex<Option<String>>,
    uncaptured: Mutex<Option<String>>,
}

/// Watched devices, by their hash (wgpu hashes a device by identity); entries die with the
/// device, whose callbacks hold the only strong references.
static WATCHED: Mutex<Option<HashMap<u64, Weak<DeviceHealth>>>> = Mutex::new(None);

fn key(device: &wgpu::Device) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    device.hash(&mut h);
    h.finish()
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl DeviceHealth {
    /// The health record of `device`, installing its error and device-lost handlers the first
    /// time (later calls share the record, so a context and its renderers see the same faults).
    pub fn watch(device: &wgpu::Device) -> Arc<Self> {
        let mut watched = lock(&WATCHED);
        let map = watched.get_or_insert_with(HashMap::new);
        map.retain(|_, w| w.strong_count() > 0);
        let k = key(device);
        if let Some(h) = map.get(&k).and_then(Weak::upgrade) {
            return h;
        }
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
        map.insert(k, Arc::downgrade(&health));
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
/// returned or the first error it raised (then [`DeviceHealth::check`]'s verdict).
pub fn scoped<T>(
    device: &wgpu::Device,
    health: &DeviceHealth,
    f: impl FnOnce() -> T,
) -> Result<T, RenderError> {
    health.check()?;
    let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let value = f();
    // Scopes pop innermost first.
    let oom = pollster::block_on(oom.pop());
    let validation = pollster::block_on(validation.pop());
    let internal = pollster::block_on(internal.pop());
    health.check()?;
    if let Some(e) = oom {
        return Err(RenderError::OutOfMemory(one_line(&e)));
    }
    if let Some(e) = validation.or(internal) {
        return Err(RenderError::Gpu(one_line(&e)));
    }
    Ok(value)
}
