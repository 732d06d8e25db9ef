//! The 3D view inside the window: shows the offscreen images, turns pointer and keys into
//! [`Action`]s, and draws the wipe's split line.

use egui::{Color32, Key, PointerButton, Rect, Sense, Stroke, pos2};

use crate::lights::LightKey;
use crate::state::{Action, ViewState};

/// Radians of orbit per pixel dragged: a quarter degree, so a short drag does not swing round
/// behind a single-sided wall.
pub const ORBIT_PER_PIXEL: f32 = 0.25 * std::f32::consts::PI / 180.0;
/// Radians of orbit per arrow key press.
const ORBIT_PER_KEY: f32 = 5.0 * std::f32::consts::PI / 180.0;
/// How close to the split line, in points, a press grabs it.
const GRAB_HALF_WIDTH: f32 = 7.0;
/// Zoom factor per point of wheel scroll (a wheel notch is about 50 points).
const ZOOM_PER_SCROLL_POINT: f32 = 0.004;

/// Where the 3D view is this frame, in window pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ViewRect {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl ViewRect {
    pub fn aspect(&self) -> f32 {
        self.width.max(1) as f32 / self.height.max(1) as f32
    }
}

/// What a key does in the view (when no text field has the keyboard).
pub fn key_action(key: Key, aspect: f32) -> Option<Action> {
    let orbit = |yaw, pitch| Some(Action::Orbit { yaw, pitch });
    match key {
        Key::ArrowLeft => orbit(ORBIT_PER_KEY, 0.0),
        Key::ArrowRight => orbit(-ORBIT_PER_KEY, 0.0),
        Key::ArrowUp => orbit(0.0, ORBIT_PER_KEY),
        Key::ArrowDown => orbit(0.0, -ORBIT_PER_KEY),
        Key::Plus | Key::Equals => Some(Action::Zoom(0.9)),
        Key::Minus => Some(Action::Zoom(1.0 / 0.9)),
        Key::F => Some(Action::Frame { aspect }),
        Key::R => Some(Action::Reset),
        Key::W => Some(Action::MoveLight(LightKey::Forward)),
        Key::S => Some(Action::MoveLight(LightKey::Back)),
        Key::A => Some(Action::MoveLight(LightKey::Left)),
        Key::D => Some(Action::MoveLight(LightKey::Right)),
        Key::E => Some(Action::MoveLight(LightKey::Up)),
        Key::Q => Some(Action::MoveLight(LightKey::Down)),
        Key::L => Some(Action::ToggleLighting),
        Key::V => Some(Action::CycleDebug),
        Key::N => Some(Action::ToggleNormalMapping),
        Key::M => Some(Action::ToggleMarkers),
        Key::C => Some(Action::ToggleWipe),
        Key::H => Some(Action::TogglePanel),
        Key::G => Some(Action::ToggleGamma),
        Key::P | Key::F12 => Some(Action::Screenshot),
        Key::Escape => Some(Action::Quit),
        _ => None,
    }
}

/// The pointer between frames: drags are followed event by event, so a press and the motion
/// after it are told apart even when slow frames deliver them together.
#[derive(Debug, Default)]
pub struct Pointer {
    last: Option<egui::Pos2>,
    /// The button of a drag that began in the view.
    held: Option<PointerButton>,
    /// That drag began on the wipe's split line and moves it.
    on_split: bool,
}

/// Lays out the view over all of `ui`, paints the images `ids` (side A, side B) and applies
/// this frame's input to `state`. Returns the view's rectangle in pixels.
pub fn show(
    ui: &mut egui::Ui,
    state: &mut ViewState,
    pointer: &mut Pointer,
    ids: [egui::TextureId; 2],
) -> ViewRect {
    let ppp = ui.ctx().pixels_per_point();
    let rect = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(rect, Sense::hover());
    let px = ViewRect {
        x: (rect.left() * ppp).round().max(0.0) as u32,
        y: (rect.top() * ppp).round().max(0.0) as u32,
        width: (rect.width() * ppp).round().max(0.0) as u32,
        height: (rect.height() * ppp).round().max(0.0) as u32,
    };
    let mut actions = pointer_actions(ui, state, pointer, rect, px);
    if response.hovered() {
        let scroll: f32 = ui.input(|i| {
            i.events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::MouseWheel { unit, delta, .. } => Some(match unit {
                        egui::MouseWheelUnit::Point => delta.y,
                        egui::MouseWheelUnit::Line => delta.y * 50.0,
                        egui::MouseWheelUnit::Page => delta.y * rect.height(),
                    }),
                    _ => None,
                })
                .sum()
        });
        if scroll != 0.0 {
            actions.push(Action::Zoom((-scroll * ZOOM_PER_SCROLL_POINT).exp()));
        }
    }
    if !ui.ctx().egui_wants_keyboard_input() {
        let aspect = px.aspect();
        ui.input(|i| {
            for event in &i.events {
                if let egui::Event::Key {
                    key, pressed: true, ..
                } = event
                    && let Some(a) = key_action(*key, aspect)
                {
                    actions.push(a);
                }
            }
        });
    }
    for a in actions {
        log::trace!("input: {a:?}");
        state.apply(a);
    }

    if std::mem::take(&mut state.place_wipe) && state.wipe.is_some() {
        let aspect = rect.width() / rect.height().max(1.0);
        state.wipe = Some(crate::orbit::wipe_start(&state.sides[0].scene, aspect));
    }
    let painter = ui.painter_at(rect);
    let full = Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0));
    painter.image(ids[0], rect, full, Color32::WHITE);
    if let Some(split) = state.wipe {
        let (x, frac) = split_x(rect, px.width, split);
        let right = Rect::from_min_max(pos2(x, rect.top()), rect.max);
        painter.image(
            ids[1],
            right,
            Rect::from_min_max(pos2(frac, 0.0), pos2(1.0, 1.0)),
            Color32::WHITE,
        );
        painter.line_segment(
            [pos2(x, rect.top()), pos2(x, rect.bottom())],
            Stroke::new(2.0, Color32::from_white_alpha(220)),
        );
        let label = |at: egui::Pos2, align, text: String| {
            painter.text(
                at,
                align,
                text,
                egui::FontId::proportional(14.0),
                Color32::WHITE,
            );
        };
        label(
            pos2(x - 8.0, rect.top() + 8.0),
            egui::Align2::RIGHT_TOP,
            format!("A: {}", describe(&state.sides[0])),
        );
        label(
            pos2(x + 8.0, rect.top() + 8.0),
            egui::Align2::LEFT_TOP,
            format!("B: {}", describe(&state.sides[1])),
        );
    }
    px
}

/// Where the split line is drawn, in points, and as a fraction of the view: snapped to a whole
/// pixel so the screen shows the same columns as the screenshot.
fn split_x(rect: Rect, width_px: u32, split: f32) -> (f32, f32) {
    let frac = if width_px == 0 {
        split
    } else {
        crate::capture::split_column(split, width_px) as f32 / width_px as f32
    };
    (rect.left() + rect.width() * frac, frac)
}

/// Turns this frame's pointer events, in order, into orbit, pan and light drags, and moves
/// the wipe's split line when a press lands on it. egui's own drag tracking is not used: it
/// decides from where the pointer is at the end of a frame, and with slow frames a press, the
/// motion after it and the release all arrive in one.
fn pointer_actions(
    ui: &egui::Ui,
    state: &mut ViewState,
    pointer: &mut Pointer,
    rect: Rect,
    px: ViewRect,
) -> Vec<Action> {
    let ppp = ui.ctx().pixels_per_point();
    let view_layer = ui.layer_id();
    let split_line = state.wipe.map(|s| split_x(rect, px.width, s).0);
    let on_line = |p: egui::Pos2| {
        split_line.is_some_and(|x| rect.contains(p) && (p.x - x).abs() <= GRAB_HALF_WIDTH)
    };
    let to_split = |p: egui::Pos2| ((p.x - rect.left()) / rect.width().max(1.0)).clamp(0.0, 1.0);
    // A press counts only where the view is the topmost layer, not under a popup or menu.
    let in_view = |p: egui::Pos2| rect.contains(p) && ui.ctx().layer_id_at(p) == Some(view_layer);
    let view_height = px.height as f32;
    let mut actions = Vec::new();
    let mut hovering_line = false;
    let events = ui.input(|i| i.events.clone());
    let shift = ui.input(|i| i.modifiers.shift);
    for event in events {
        match event {
            egui::Event::PointerButton {
                pos,
                button,
                pressed: true,
                ..
            } if pointer.held.is_none() && in_view(pos) => {
                pointer.held = Some(button);
                pointer.on_split = button == PointerButton::Primary && on_line(pos);
                pointer.last = Some(pos);
            }
            egui::Event::PointerButton {
                button,
                pressed: false,
                ..
            } if pointer.held == Some(button) => {
                pointer.held = None;
                pointer.on_split = false;
            }
            egui::Event::PointerMoved(pos) => {
                hovering_line = on_line(pos);
                if let (Some(last), Some(button)) = (pointer.last, pointer.held) {
                    let (dx, dy) = ((pos.x - last.x) * ppp, (pos.y - last.y) * ppp);
                    if pointer.on_split {
                        state.wipe = Some(to_split(pos));
                    } else {
                        actions.push(match (button, shift) {
                            (PointerButton::Primary, true) => Action::DragLight {
                                dx,
                                dy,
                                view_height,
                            },
                            (PointerButton::Primary, false) => Action::Orbit {
                                yaw: -dx * ORBIT_PER_PIXEL,
                                pitch: dy * ORBIT_PER_PIXEL,
                            },
                            _ => Action::Pan {
                                dx,
                                dy,
                                view_height,
                            },
                        });
                    }
                }
                pointer.last = Some(pos);
            }
            egui::Event::PointerGone => pointer.last = None,
            _ => {}
        }
    }
    if pointer.on_split || hovering_line {
        ui.ctx().set_cursor_icon(egui::CursorIcon::ResizeHorizontal);
    }
    actions
}

/// A few words on what a side shows, for the wipe's labels.
fn describe(side: &crate::state::Side) -> String {
    let mut parts = vec![ViewState::effective_lighting(side).label().to_owned()];
    if !side.normal_mapping {
        parts.push("no normal maps".into());
    }
    let s = &side.scene.settings;
    if s.debug != relief_core::DebugView::None {
        parts.push(format!("{:?}", s.debug));
    }
    if s.output == relief_core::OutputEncoding::Linear {
        parts.push("no gamma".into());
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_map_to_their_actions() {
        assert_eq!(key_action(Key::F, 2.0), Some(Action::Frame { aspect: 2.0 }));
        assert_eq!(key_action(Key::P, 1.0), Some(Action::Screenshot));
        assert_eq!(key_action(Key::F12, 1.0), Some(Action::Screenshot));
        assert_eq!(key_action(Key::Plus, 1.0), key_action(Key::Equals, 1.0));
        let Some(Action::Zoom(z_in)) = key_action(Key::Plus, 1.0) else {
            panic!("+ zooms");
        };
        let Some(Action::Zoom(z_out)) = key_action(Key::Minus, 1.0) else {
            panic!("- zooms");
        };
        assert!(z_in < 1.0 && (z_in * z_out - 1.0).abs() < 1e-6);
        assert_eq!(
            key_action(Key::E, 1.0),
            Some(Action::MoveLight(LightKey::Up))
        );
        assert_eq!(key_action(Key::Z, 1.0), None);
    }
}
