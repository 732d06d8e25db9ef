//! The settings panel: every setting the command line has, applied on the next frame.

use egui::{ComboBox, Slider, Ui};
use glam::Vec3;
use relief_core::{LightKind, LightingModel, MAX_LIGHTS, MapSlot};

use crate::choices;
use crate::state::{Action, Target, ViewState, WipePreset};

/// Figures the panel shows but does not edit.
#[derive(Debug, Clone, Default)]
pub struct FrameInfo {
    pub adapter: String,
    pub present_mode: String,
    pub cpu_ms: f64,
    pub gpu_ms: Option<f64>,
    pub view: (u32, u32),
    /// Internal size the 3D view was last drawn at (smaller while moving: `dynres`).
    pub drawn: (u32, u32),
}

pub fn show(ui: &mut Ui, state: &mut ViewState, info: &FrameInfo) {
    // Always shown, so a panel taller than the window is seen to scroll rather than be cut.
    egui::ScrollArea::vertical()
        .auto_shrink([false, false])
        .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
        .show(ui, |ui| {
            ui.heading("relief");
            let gpu = match info.gpu_ms {
                Some(g) => format!(", 3D {g:.2} ms GPU"),
                None => String::new(),
            };
            ui.label(format!("frame {:.2} ms CPU{gpu}", info.cpu_ms));
            ui.label(format!(
                "view {}×{} drawn at {:.0}%, {}",
                info.view.0,
                info.view.1,
                100.0 * info.drawn.0 as f64 / info.view.0.max(1) as f64,
                info.present_mode
            ))
            .on_hover_text(&info.adapter);
            if !state.message.is_empty() {
                ui.colored_label(egui::Color32::LIGHT_YELLOW, &state.message);
            }
            ui.separator();
            view_section(ui, state, info);
            wipe_section(ui, state);
            lighting_section(ui, state);
            material_section(ui, state);
            normal_section(ui, state);
            parallax_section(ui, state);
            lights_section(ui, state);
            textures_section(ui, state);
            help_section(ui);
        });
}

fn view_section(ui: &mut Ui, state: &mut ViewState, info: &FrameInfo) {
    ui.horizontal(|ui| {
        let aspect = info.view.0.max(1) as f32 / info.view.1.max(1) as f32;
        if ui.button("Frame (F)").clicked() {
            state.apply(Action::Frame { aspect });
        }
        if ui.button("Reset (R)").clicked() {
            state.apply(Action::Reset);
        }
        if ui.button("Screenshot (P)").clicked() {
            state.apply(Action::Screenshot);
        }
    });
    ui.checkbox(&mut state.light_markers, "light markers (M)");
}

fn wipe_section(ui: &mut Ui, state: &mut ViewState) {
    egui::CollapsingHeader::new("Wipe compare")
        .default_open(state.wipe.is_some())
        .show(ui, |ui| {
            let mut on = state.wipe.is_some();
            if ui.checkbox(&mut on, "A | B split (C)").changed() {
                state.set_wipe(on);
            }
            ui.horizontal(|ui| {
                if ui.button("Phong | Blinn-Phong").clicked() {
                    state.wipe_preset(WipePreset::Lighting);
                }
                if ui.button("normal maps off | on").clicked() {
                    state.wipe_preset(WipePreset::NormalMapping);
                }
            });
            if state.wipe.is_some() {
                ui.horizontal(|ui| {
                    ui.label("panel edits");
                    ui.selectable_value(&mut state.editing, 0, "A (left)");
                    ui.selectable_value(&mut state.editing, 1, "B (right)");
                    if ui.button("B = A").clicked() {
                        state.copy_a_to_b();
                    }
                });
                if let Some(split) = &mut state.wipe {
                    ui.add(Slider::new(split, 0.0..=1.0).text("split"));
                }
            }
        });
}

fn lighting_section(ui: &mut Ui, state: &mut ViewState) {
    egui::CollapsingHeader::new("Lighting and output")
        .default_open(true)
        .show(ui, |ui| {
            let s = &mut state.edited().scene.settings;
            ComboBox::from_label("lighting model (L)")
                .selected_text(match s.lighting_override {
                    None => "per material",
                    Some(m) => m.name(),
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut s.lighting_override, None, "per material");
                    for m in LightingModel::ALL {
                        ui.selectable_value(&mut s.lighting_override, Some(m), m.name());
                    }
                });
            choices::radio(ui, "output (G)", &mut s.output);
            ui.horizontal(|ui| {
                ui.label("MSAA");
                ui.radio_value(&mut s.msaa, 1, "1");
                ui.radio_value(&mut s.msaa, 4, "4");
            });
            choices::combo(ui, "debug view (V)", &mut s.debug);
            choices::combo(ui, "shadow filter", &mut s.shadow_filter);
        });
}

fn target_selector(ui: &mut Ui, state: &mut ViewState) {
    let names = state.object_names();
    let shown = match state.target {
        Target::All => "all objects".to_owned(),
        Target::Object(i) => names.get(i).cloned().unwrap_or_default(),
    };
    ComboBox::from_label("applies to")
        .selected_text(shown)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut state.target, Target::All, "all objects");
            for (i, n) in names.iter().enumerate() {
                ui.selectable_value(&mut state.target, Target::Object(i), n);
            }
        });
}

/// Shows `value` with `widget`; when it changes, writes it into every targeted material.
fn edit<T: Copy>(
    ui: &mut Ui,
    state: &mut ViewState,
    get: impl Fn(&relief_core::Material) -> T,
    set: impl Fn(&mut relief_core::Material, T),
    widget: impl FnOnce(&mut Ui, &mut T) -> egui::Response,
) {
    let Some(mut value) = state.shown_material().map(&get) else {
        return;
    };
    if widget(ui, &mut value).changed() {
        state.edit_materials(|m| set(m, value));
    }
}

fn material_section(ui: &mut Ui, state: &mut ViewState) {
    egui::CollapsingHeader::new("Material")
        .default_open(true)
        .show(ui, |ui| {
            target_selector(ui, state);
            edit(
                ui,
                state,
                |m| m.blinn_phong().shininess,
                |m, v| {
                    // A loaded material's own parameters give way to the edited ones.
                    m.make_blinn_phong();
                    m.shininess = v
                },
                |ui, v| {
                    ui.add(
                        Slider::new(v, 1.0..=512.0)
                            .logarithmic(true)
                            .text("shininess"),
                    )
                },
            );
            edit(
                ui,
                state,
                |m| m.blinn_phong().mean_specular(),
                |m, v| {
                    m.make_blinn_phong();
                    m.specular_strength = v
                },
                |ui, v| ui.add(Slider::new(v, 0.0..=2.0).text("specular")),
            );
            edit(
                ui,
                state,
                |m| m.ambient,
                |m, v| m.ambient = v,
                |ui, v| ui.add(Slider::new(v, 0.0..=1.0).text("ambient")),
            );
            edit(
                ui,
                state,
                |m| m.albedo.to_array(),
                |m, v| m.albedo = Vec3::from_array(v),
                |ui, v| {
                    ui.horizontal(|ui| {
                        ui.label("albedo");
                        ui.color_edit_button_rgb(v)
                    })
                    .inner
                },
            );
        });
}

fn normal_section(ui: &mut Ui, state: &mut ViewState) {
    egui::CollapsingHeader::new("Normal mapping")
        .default_open(true)
        .show(ui, |ui| {
            ui.checkbox(&mut state.edited().normal_mapping, "on (N)");
            let has_map = state
                .shown_material()
                .is_some_and(|m| m.normal_map.is_some());
            if has_map {
                edit(
                    ui,
                    state,
                    |m| m.normal_map.as_ref().map_or(1.0, |n| n.strength),
                    |m, v| {
                        if let Some(n) = &mut m.normal_map {
                            n.strength = v;
                        }
                    },
                    |ui, v| ui.add(Slider::new(v, 0.0..=4.0).text("strength")),
                );
                edit(
                    ui,
                    state,
                    |m| {
                        m.normal_map
                            .as_ref()
                            .map_or_else(Default::default, |n| n.convention)
                    },
                    |m, v| {
                        if let Some(n) = &mut m.normal_map {
                            n.convention = v;
                        }
                    },
                    |ui, v| choices::radio(ui, "green", v),
                );
                edit(
                    ui,
                    state,
                    |m| m.specular_aa,
                    |m, v| m.specular_aa = v,
                    |ui, v| {
                        choices::radio(ui, "specular AA", v).on_hover_text(
                            "toksvig widens the highlight where the minified map's normals \
                             disagree, so distant surfaces do not sparkle",
                        )
                    },
                );
            } else {
                ui.weak("no normal map here: drop one with role \"normal\"");
            }
            let s = &mut state.edited().scene.settings;
            choices::radio(ui, "TBN", &mut s.tbn);
            ui.checkbox(&mut s.gram_schmidt, "Gram-Schmidt re-orthogonalisation");
        });
}

/// Whether any object of side A displaces its surface: the Parallax section then starts open.
pub fn shows_parallax(state: &ViewState) -> bool {
    use relief_core::material::ParallaxMethod;
    let objects = &state.sides[0].scene.objects;
    objects
        .iter()
        .any(|o| o.material.effective_parallax().method != ParallaxMethod::None)
}

fn parallax_section(ui: &mut Ui, state: &mut ViewState) {
    egui::CollapsingHeader::new("Parallax")
        .default_open(shows_parallax(state))
        .show(ui, |ui| {
            edit(
                ui,
                state,
                |m| m.parallax.method,
                |m, v| m.parallax.method = v,
                |ui, v| choices::combo(ui, "method", v),
            );
            if state
                .shown_material()
                .is_some_and(|m| m.height_map.is_some())
            {
                edit(
                    ui,
                    state,
                    |m| m.height_map.as_ref().map_or(0.0, |h| h.scale),
                    |m, v| {
                        if let Some(h) = &mut m.height_map {
                            h.scale = v;
                        }
                    },
                    |ui, v| ui.add(Slider::new(v, 0.0..=0.25).text("height scale")),
                );
            } else {
                ui.weak("no height map here: drop one with role \"height\"");
            }
            edit(
                ui,
                state,
                |m| (m.parallax.min_layers, m.parallax.max_layers),
                |m, (lo, hi)| {
                    m.parallax.min_layers = lo;
                    m.parallax.max_layers = hi.max(lo);
                },
                |ui, (lo, hi)| {
                    let a = ui.add(Slider::new(lo, 1.0..=64.0).text("min layers"));
                    let b = ui.add(Slider::new(hi, 1.0..=256.0).text("max layers"));
                    a | b
                },
            );
            edit(
                ui,
                state,
                |m| m.parallax.refine_steps,
                |m, v| m.parallax.refine_steps = v,
                |ui, v| ui.add(Slider::new(v, 0..=16).text("refine steps")),
            );
            edit(
                ui,
                state,
                |m| m.parallax.shadows,
                |m, v| m.parallax.shadows = v,
                |ui, v| ui.checkbox(v, "self-shadows"),
            );
            edit(
                ui,
                state,
                |m| m.parallax.edge,
                |m, v| m.parallax.edge = v,
                |ui, v| {
                    choices::radio(ui, "edges", v)
                        .on_hover_text("clamp discards fragments whose UV leaves [0,1]²")
                },
            );
            edit(
                ui,
                state,
                |m| m.parallax.depth_offset,
                |m, v| m.parallax.depth_offset = v,
                |ui, v| ui.checkbox(v, "write displaced depth"),
            );
            edit(
                ui,
                state,
                |m| m.parallax.silhouette,
                |m, v| m.parallax.silhouette = v,
                |ui, v| {
                    choices::radio(ui, "silhouette", v).on_hover_text(
                        "curved bends the march with the mesh and clips its outline to the relief",
                    )
                },
            );
        });
}

fn lights_section(ui: &mut Ui, state: &mut ViewState) {
    egui::CollapsingHeader::new("Lights")
        .default_open(true)
        .show(ui, |ui| {
            ui.weak("Shift-drag or W A S D Q E moves the main light");
            let mut remove = None;
            let count = state.sides[0].scene.lights.len();
            for i in 0..count {
                let main = state.main_light == i;
                let light = &mut state.lights_mut()[i];
                let kind = match light.kind {
                    LightKind::Point { .. } => "point",
                    LightKind::Spot { .. } => "spot",
                    LightKind::Directional { .. } => "directional",
                };
                let mut make_main = false;
                ui.horizontal(|ui| {
                    make_main = ui.radio(main, format!("{i}: {kind}")).clicked();
                    let mut c = light.color.to_array();
                    let peak = c.iter().copied().fold(0.0f32, f32::max).max(1e-6);
                    let mut unit = c.map(|x| x / peak);
                    let mut intensity = peak;
                    let a = ui.color_edit_button_rgb(&mut unit).changed();
                    let b = ui
                        .add(
                            egui::DragValue::new(&mut intensity)
                                .speed(0.02)
                                .range(0.0..=100.0),
                        )
                        .changed();
                    if a || b {
                        c = unit.map(|x| x * intensity);
                        light.color = Vec3::from_array(c);
                    }
                    ui.checkbox(&mut light.shadow.enabled, "shadows");
                    // The light's size widens pcss penumbrae only.
                    ui.add(
                        egui::DragValue::new(&mut light.shadow.size)
                            .speed(0.005)
                            .range(0.0..=2.0)
                            .prefix("size "),
                    );
                    if ui.small_button("remove").clicked() {
                        remove = Some(i);
                    }
                });
                if let LightKind::Point { position, .. } | LightKind::Spot { position, .. } =
                    &mut light.kind
                {
                    ui.horizontal(|ui| {
                        for (axis, v) in ["x", "y", "z"].iter().zip(position.as_mut()) {
                            ui.label(*axis);
                            ui.add(egui::DragValue::new(v).speed(0.02));
                        }
                    });
                }
                if make_main {
                    state.main_light = i;
                }
            }
            if let Some(i) = remove {
                state.remove_light(i);
            }
            let can_add = count < MAX_LIGHTS;
            if ui
                .add_enabled(can_add, egui::Button::new("add point light"))
                .clicked()
            {
                state.add_light();
            }
        });
}

fn textures_section(ui: &mut Ui, state: &mut ViewState) {
    egui::CollapsingHeader::new("Drop a file")
        .default_open(true)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label("image becomes");
                for slot in MapSlot::ALL {
                    ui.radio_value(&mut state.role, slot, slot.name());
                }
            });
            ui.weak("on the objects chosen under Material; model files: use `relief view FILE`");
        });
}

fn help_section(ui: &mut Ui) {
    egui::CollapsingHeader::new("Keys and mouse")
        .default_open(false)
        .show(ui, |ui| {
            for line in [
                "left-drag orbit, right/middle-drag pan, wheel zoom",
                "arrows orbit, + / - zoom, F frame, R reset",
                "Shift-drag or W A S D Q E: move the main light",
                "L lighting model, V debug view, N normal maps, G gamma",
                "C wipe compare, M light markers, H panel",
                "P or F12 screenshot, Esc quit",
            ] {
                ui.label(line);
            }
        });
}

#[cfg(test)]
mod tests {
    use relief_core::material::ParallaxMethod;
    use relief_core::presets::{self, WallView};

    use super::*;

    #[test]
    fn the_parallax_section_opens_where_a_surface_is_displaced() {
        let wall = presets::parallax_wall(ParallaxMethod::Occlusion, WallView::Oblique);
        assert!(shows_parallax(&ViewState::new(wall)));
        let floor = presets::phong_cutoff(relief_core::LightingModel::Phong);
        assert!(!shows_parallax(&ViewState::new(floor)));
        let flat = presets::parallax_wall(ParallaxMethod::None, WallView::Oblique);
        assert!(!shows_parallax(&ViewState::new(flat)));
    }
}
