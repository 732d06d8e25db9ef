//! `relief compare --silhouette`: a parallax-occlusion sphere with the mesh's flat silhouette
//! and with the curved one, labelled with the mean FLIP between the two.

use anyhow::Result;
use relief_core::image_diff::mean_flip;
use relief_core::{Scene, Silhouette, presets};
use relief_render::{Renderer, render_to_image};

use super::Size;
use super::layout::Panel;

/// The two panels (flat | curved) and the mean FLIP between them.
pub fn panels(
    renderer: &mut Renderer,
    size: Size,
    views: &super::ViewArgs,
) -> Result<(Vec<Panel>, f32)> {
    let scene = |s: Silhouette| -> Scene {
        let mut scene = presets::silhouette_sphere(s);
        views.apply(&mut scene.camera);
        scene
    };
    let images = Silhouette::ALL
        .iter()
        .map(|&s| render_to_image(renderer, &scene(s), size.width, size.height))
        .collect::<Result<Vec<_>, _>>()?;
    let flip = mean_flip(&images[0], &images[1]);
    let panels = Silhouette::ALL
        .iter()
        .zip(images)
        .map(|(&s, image)| {
            let label = match s {
                Silhouette::Flat => "silhouette flat: the mesh's outline".to_owned(),
                Silhouette::Curved => {
                    format!("silhouette curved: clipped to the relief (FLIP {flip:.3} vs flat)")
                }
            };
            Panel::new(label, image)
        })
        .collect();
    Ok((panels, flip))
}
