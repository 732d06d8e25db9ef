//! The panel's widgets for named choices: each lists its enum's `ALL` under the names the
//! command line and scene files use, so a value added to an enum appears here by itself.

use egui::{ComboBox, Response, Ui};
use relief_core::material::{EdgeMode, NormalConvention, ParallaxMethod};
use relief_core::{
    Choice, DebugView, LightingModel, OutputEncoding, ShadowFilter, Silhouette, SpecularAa,
    TbnStrategy,
};

/// What the panel offers: each choice's subject and the values its widget lists, in order.
/// The widgets below are the only way the panel shows a choice, and each takes its values
/// from the same `ALL`.
pub fn offered() -> Vec<(&'static str, Vec<&'static str>)> {
    fn names<T: Choice>() -> (&'static str, Vec<&'static str>) {
        (T::WHAT, T::ALL.iter().map(|v| v.name()).collect())
    }
    vec![
        names::<LightingModel>(),
        names::<OutputEncoding>(),
        names::<DebugView>(),
        names::<NormalConvention>(),
        names::<TbnStrategy>(),
        names::<ParallaxMethod>(),
        names::<EdgeMode>(),
        names::<ShadowFilter>(),
        names::<SpecularAa>(),
        names::<Silhouette>(),
    ]
}

/// A drop-down over `T::ALL`; the response is marked changed when a new value was picked.
pub fn combo<T: Choice>(ui: &mut Ui, label: &str, value: &mut T) -> Response {
    let mut changed = false;
    let mut r = ComboBox::from_label(label)
        .selected_text(value.name())
        .show_ui(ui, |ui| {
            for &v in T::ALL {
                changed |= ui.selectable_value(value, v, v.name()).changed();
            }
        })
        .response;
    if changed {
        r.mark_changed();
    }
    r
}

/// A row of radio buttons over `T::ALL`; the response is marked changed when one was clicked.
pub fn radio<T: Choice>(ui: &mut Ui, label: &str, value: &mut T) -> Response {
    let mut changed = false;
    let mut r = ui
        .horizontal(|ui| {
            ui.label(label);
            for &v in T::ALL {
                changed |= ui.radio_value(value, v, v.name()).changed();
            }
        })
        .response;
    if changed {
        r.mark_changed();
    }
    r
}
