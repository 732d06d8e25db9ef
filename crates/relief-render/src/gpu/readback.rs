//! Waiting for the GPU, and reading buffers back from it.

use super::RenderError;

/// How long [`wait`] keeps polling through GL's timeouts before it gives up.
const WAIT_LIMIT_S: u64 = 600;

/// Blocks until the device has finished all submitted work.
///
/// GL gives up waiting after about two seconds with a timeout; a slow software frame can take
/// longer, so this keeps polling until the work completes or the device reports a real error.
pub fn wait(device: &wgpu::Device) -> Result<(), RenderError> {
    let started = std::time::Instant::now();
    loop {
        match device.poll(wgpu::PollType::wait_indefinitely()) {
            Ok(_) => return Ok(()),
            Err(wgpu::PollError::Timeout) if started.elapsed().as_secs() < WAIT_LIMIT_S => {}
            Err(e) => return Err(RenderError::Readback(e.to_string())),
        }
    }
}

/// Maps `buffer` for reading, waits for the GPU and returns a copy of its contents.
pub fn map_and_read(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, RenderError> {
    let failed = RenderError::Readback;
    let (tx, rx) = std::sync::mpsc::channel();
    let slice = buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    wait(device)?;
    rx.recv()
        .map_err(|e| failed(e.to_string()))?
        .map_err(|e| failed(e.to_string()))?;
    let data = slice
        .get_mapped_range()
        .map_err(|e| failed(e.to_string()))?
        .to_vec();
    buffer.unmap();
    Ok(data)
}
