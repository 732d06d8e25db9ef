//! `relief compare --specular-aa`: the minified normal-mapped floor without and with Toksvig's
//! specular anti-aliasing, beside a supersampled render of it, each labelled with its mean FLIP
//! against that reference and with how much it flickers while the camera moves.

use anyhow::Result;
use relief_core::image_diff::mean_flip;
use relief_core::orbit::sweep;
use relief_core::{Scene, SpecularAa, presets};
use relief_render::{Renderer, render_supersampled, render_to_image};

use super::Size;
use super::layout::Panel;

/// Shading samples per pixel of the reference: 4 × 4.
pub const SUPERSAMPLE: u32 = 4;
/// Views of the flicker measurement, and the azimuth between two of them in degrees.
pub const ORBIT_VIEWS: usize = 8;
pub const ORBIT_STEP_DEG: f32 = 0.1;

/// What the figure measured.
#[derive(Debug, Clone)]
pub struct Measured {
    /// Mean FLIP against the supersampled reference: off, toksvig.
    pub flip: [f32; 2],
    /// Mean FLIP between consecutive views of the orbit: off, toksvig, reference.
    pub flicker: [f32; 3],
}

/// The floor with `aa`, rendered as `views` would show it.
fn floor(aa: SpecularAa, views: &super::ViewArgs) -> Scene {
    let mut scene = presets::specular_aa_floor(aa);
    views.apply(&mut scene.camera);
    scene
}

/// Mean FLIP between consecutive frames of a short orbit: 0 for a still image, and for a
/// moving one the change a viewer sees between frames. Sub-degree steps move the floor's
/// texture by a fraction of a pixel near the camera, so most of it is flicker.
pub fn flicker(renderer: &mut Renderer, scene: &Scene, size: Size, factor: u32) -> Result<f32> {
    let mut frames = Vec::new();
    for camera in sweep(&scene.camera, ORBIT_VIEWS, ORBIT_STEP_DEG) {
        let mut s = scene.clone();
        s.camera = camera;
        frames.push(render_supersampled(
            renderer,
            &s,
            size.width,
            size.height,
            factor,
        )?);
    }
    let sum: f32 = frames.windows(2).map(|w| mean_flip(&w[0], &w[1])).sum();
    Ok(sum / (frames.len() - 1) as f32)
}

/// The three panels (off | toksvig | reference) and the numbers in their labels.
pub fn panels(
    renderer: &mut Renderer,
    size: Size,
    views: &super::ViewArgs,
) -> Result<(Vec<Panel>, Measured)> {
    let off = floor(SpecularAa::Off, views);
    let on = floor(SpecularAa::Toksvig, views);
    let reference = render_supersampled(renderer, &off, size.width, size.height, SUPERSAMPLE)?;
    let images = [
        render_to_image(renderer, &off, size.width, size.height)?,
        render_to_image(renderer, &on, size.width, size.height)?,
    ];
    let flip = [
        mean_flip(&reference, &images[0]),
        mean_flip(&reference, &images[1]),
    ];
    let flicker = [
        flicker(renderer, &off, size, 1)?,
        flicker(renderer, &on, size, 1)?,
        flicker(renderer, &off, size, SUPERSAMPLE)?,
    ];
    let [a, b] = images;
    let panels = vec![
        Panel::new(
            format!(
                "specular AA off: FLIP {:.3} vs reference, {:.3} frame to frame",
                flip[0], flicker[0]
            ),
            a,
        ),
        Panel::new(
            format!(
                "toksvig: FLIP {:.3} vs reference, {:.3} frame to frame",
                flip[1], flicker[1]
            ),
            b,
        ),
        Panel::new(
            format!(
                "reference: {}x supersampled, off; {:.3} frame to frame",
                SUPERSAMPLE * SUPERSAMPLE,
                flicker[2]
            ),
            reference,
        ),
    ];
    Ok((panels, Measured { flip, flicker }))
}
