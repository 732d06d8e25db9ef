//! The teaching figures' panels: TBN strategies, normal-map conventions, debug views.

use image::{Rgba, RgbaImage};
use relief_core::material::NormalConvention;
use relief_core::{Choice, DebugView, Scene, TbnStrategy, presets};

use super::layout::{Legend, Panel};

/// How much `--tbn`'s difference panel amplifies |world − tangent|.
pub const TBN_GAIN: u8 = 8;

/// What each strategy does per vertex and per fragment, as its panel says.
fn tbn_label(s: TbnStrategy) -> &'static str {
    match s {
        TbnStrategy::World => {
            "world: per vertex T, B, N to world space; per fragment TBN × map normal, lit in world"
        }
        TbnStrategy::Tangent => {
            "tangent: per vertex light, view and position into tangent space (TBN transposed); \
             per fragment lit with the map normal as read"
        }
    }
}

pub fn tbn_scenes() -> Vec<(String, Scene)> {
    TbnStrategy::ALL
        .into_iter()
        .map(|s| (tbn_label(s).to_owned(), presets::tbn_sphere(s)))
        .collect()
}

/// Appends `|a − b| × TBN_GAIN` of the first two panels as a third.
pub fn with_difference(panels: &mut Vec<Panel>) {
    let (a, b) = (&panels[0].image, &panels[1].image);
    let mut max = 0u8;
    let diff = RgbaImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let mut out = [0, 0, 0, 255];
        for ((o, a), b) in out.iter_mut().zip(p.0).zip(q.0).take(3) {
            let d = a.abs_diff(b);
            max = max.max(d);
            *o = d.saturating_mul(TBN_GAIN);
        }
        Rgba(out)
    });
    panels.push(Panel::new(
        format!(
            "|world - tangent| × {TBN_GAIN} (max {max}/255): where interpolated per-vertex vectors \
             depart from per-fragment frames"
        ),
        diff,
    ));
}

pub fn convention_scenes() -> Vec<(String, Scene)> {
    vec![
        (
            "read right (OpenGL map as OpenGL): lit from the upper left, as the light is".into(),
            presets::convention_panel(NormalConvention::OpenGl),
        ),
        (
            "green flipped (read as DirectX): lit from the lower left, against the light".into(),
            presets::convention_panel(NormalConvention::DirectX),
        ),
    ]
}

/// Every debug view of the default scene, in `DebugView::ALL`'s order.
pub fn debug_scenes() -> Vec<(String, Scene)> {
    DebugView::ALL
        .into_iter()
        .filter(|d| *d != DebugView::None)
        .map(|d| {
            let mut scene = presets::default_scene();
            scene.settings.debug = d;
            (d.name().to_owned(), scene)
        })
        .collect()
}

/// The shader's `parallax-layers` ramp (mesh.wgsl): dark blue, cyan, yellow, dark red.
fn layers_ramp(t: f32) -> [u8; 3] {
    let c = |k: f32| ((1.5 - (4.0 * t - k).abs()).clamp(0.0, 1.0) * 255.0).round() as u8;
    [c(3.0), c(2.0), c(1.0)]
}

/// Black (a clean frame) to the brightest error the view shows.
fn tbn_ramp(t: f32) -> [u8; 3] {
    let v = (t * 255.0).round() as u8;
    [v, v / 2, v / 4]
}

/// Legends under the views whose colours need one.
pub fn add_legends(panels: &mut [Panel]) {
    let default_layers = relief_core::material::Parallax::default().max_layers;
    for p in panels {
        p.legend = match DebugView::parse_name(&p.label) {
            Ok(DebugView::Tbn) => Some(Legend {
                ramp: tbn_ramp,
                low: "black: a clean frame".into(),
                high: "red |T·N|, green 1-|T|, blue 1-|N|, ×4".into(),
            }),
            Ok(DebugView::ParallaxLayers) => Some(Legend {
                ramp: layers_ramp,
                low: "0 ray-march steps".into(),
                high: format!("{default_layers} (max layers)"),
            }),
            _ => None,
        };
    }
}
