//! What the viewer shows and edits, apart from any window or GPU.
//!
//! Two sides, A and B, each a whole [`Scene`] with its own settings and materials; B is only
//! drawn in wipe-compare mode. Camera and lights belong to A and are shared: the wipe compares
//! settings, never viewpoints.

use std::sync::Arc;

use glam::Vec3;
use relief_core::{
    Camera, DebugView, LightingModel, MAX_LIGHTS, MapSlot, Material, Mesh, OutputEncoding, Scene,
};

use crate::lights::{self, LightKey};
use crate::orbit;

/// Which objects the material controls and dropped textures apply to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    All,
    Object(usize),
}

/// Ready-made comparisons for the wipe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WipePreset {
    /// Phong on the left, Blinn-Phong on the right.
    Lighting,
    /// Normal maps off on the left, on on the right.
    NormalMapping,
}

#[derive(Debug, Clone)]
pub struct Side {
    pub scene: Scene,
    /// Off strips normal maps from the rendered copy; the scene keeps them.
    pub normal_mapping: bool,
}

/// One input, already turned into what it means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    Orbit { yaw: f32, pitch: f32 },
    Pan { dx: f32, dy: f32, view_height: f32 },
    Zoom(f32),
    Frame { aspect: f32 },
    Reset,
    DragLight { dx: f32, dy: f32, view_height: f32 },
    MoveLight(LightKey),
    ToggleLighting,
    CycleDebug,
    ToggleNormalMapping,
    ToggleMarkers,
    ToggleWipe,
    TogglePanel,
    ToggleGamma,
    Screenshot,
    Quit,
}

#[derive(Debug)]
pub struct ViewState {
    pub sides: [Side; 2],
    /// Split position as a fraction of the view width while wipe compare is on.
    pub wipe: Option<f32>,
    /// The wipe was just turned on: the view puts its split over the first object.
    pub place_wipe: bool,
    b_ready: bool,
    /// The side the panel edits (always A while the wipe is off).
    pub editing: usize,
    pub target: Target,
    /// The light that Shift-drag and W A S D Q E move.
    pub main_light: usize,
    /// What a dropped image becomes.
    pub role: MapSlot,
    pub light_markers: bool,
    pub panel_visible: bool,
    pub screenshot_requested: bool,
    pub quit_requested: bool,
    /// The panel's status line: the last drop, screenshot or error.
    pub message: String,
    home: Camera,
    centre: Vec3,
    radius: f32,
    marker_mesh: Arc<Mesh>,
}

impl ViewState {
    pub fn new(scene: Scene) -> Self {
        let (centre, radius) = match scene.bounds() {
            Some((lo, hi)) => ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-3)),
            None => (scene.camera.target, 1.0),
        };
        let home = scene.camera;
        let side = Side {
            scene,
            normal_mapping: true,
        };
        Self {
            sides: [side.clone(), side],
            wipe: None,
            place_wipe: false,
            b_ready: false,
            editing: 0,
            target: Target::All,
            main_light: 0,
            role: MapSlot::Albedo,
            light_markers: true,
            panel_visible: true,
            screenshot_requested: false,
            quit_requested: false,
            message: String::new(),
            home,
            centre,
            radius,
            marker_mesh: lights::marker_mesh(),
        }
    }

    pub fn camera(&self) -> &Camera {
        &self.sides[0].scene.camera
    }

    pub fn camera_mut(&mut self) -> &mut Camera {
        &mut self.sides[0].scene.camera
    }

    pub fn lights_mut(&mut self) -> &mut Vec<relief_core::Light> {
        &mut self.sides[0].scene.lights
    }

    fn camera_distance(&self) -> f32 {
        let c = self.camera();
        (c.position - c.target).length().max(1e-3)
    }

    /// The side the panel's controls change.
    pub fn edited(&mut self) -> &mut Side {
        let i = if self.wipe.is_some() { self.editing } else { 0 };
        &mut self.sides[i]
    }

    pub fn edited_ref(&self) -> &Side {
        let i = if self.wipe.is_some() { self.editing } else { 0 };
        &self.sides[i]
    }

    /// Names of the objects the target selector offers.
    pub fn object_names(&self) -> Vec<String> {
        self.sides[0]
            .scene
            .objects
            .iter()
            .map(|o| o.name.clone())
            .collect()
    }

    /// The material whose values the panel shows: the selected object's, or the first one's.
    pub fn shown_material(&self) -> Option<&Material> {
        let objects = &self.edited_ref().scene.objects;
        match self.target {
            Target::All => objects.first(),
            Target::Object(i) => objects.get(i),
        }
        .map(|o| &o.material)
    }

    /// Applies `edit` to every targeted material of the edited side.
    pub fn edit_materials(&mut self, mut edit: impl FnMut(&mut Material)) {
        let target = self.target;
        for (i, o) in self.edited().scene.objects.iter_mut().enumerate() {
            if target == Target::All || target == Target::Object(i) {
                edit(&mut o.material);
            }
        }
    }

    /// Applies `edit` to the targeted materials of both sides (dropped textures: the wipe
    /// compares settings, so both sides get the same content).
    pub fn edit_materials_both(&mut self, mut edit: impl FnMut(&mut Material)) {
        let target = self.target;
        for side in &mut self.sides {
            for (i, o) in side.scene.objects.iter_mut().enumerate() {
                if target == Target::All || target == Target::Object(i) {
                    edit(&mut o.material);
                }
            }
        }
    }

    /// The lighting model the edited side shows for its first object, after any override.
    pub fn effective_lighting(side: &Side) -> LightingModel {
        let own = side
            .scene
            .objects
            .first()
            .map_or(LightingModel::BlinnPhong, |o| o.material.lighting);
        side.scene.settings.lighting_override.unwrap_or(own)
    }

    /// The scene drawn for `side`: its settings and materials with A's camera and lights,
    /// normal maps removed when switched off, and a marker at every positioned light.
    pub fn render_scene(&self, side: usize) -> Scene {
        let s = &self.sides[side];
        let mut scene = s.scene.clone();
        if side != 0 {
            scene.camera = self.sides[0].scene.camera;
            scene.lights = self.sides[0].scene.lights.clone();
        }
        if !s.normal_mapping {
            for o in &mut scene.objects {
                o.material.normal_map = None;
            }
        }
        if self.light_markers {
            // Scaled with the viewing distance, so markers keep their size on screen.
            let size = self.camera_distance() * 0.015;
            scene
                .objects
                .extend(lights::markers(&scene.lights, &self.marker_mesh, size));
        }
        scene
    }

    pub fn set_wipe(&mut self, on: bool) {
        if on && !self.b_ready {
            let mut b = self.sides[0].clone();
            let flipped = match Self::effective_lighting(&b) {
                LightingModel::Phong => LightingModel::BlinnPhong,
                LightingModel::BlinnPhong => LightingModel::Phong,
            };
            b.scene.settings.lighting_override = Some(flipped);
            self.sides[1] = b;
            self.b_ready = true;
        }
        self.place_wipe = on && self.wipe.is_none();
        self.wipe = if on {
            Some(self.wipe.unwrap_or(0.5))
        } else {
            None
        };
        if !on {
            self.editing = 0;
        }
    }

    /// Makes B a copy of A's settings and materials.
    pub fn copy_a_to_b(&mut self) {
        self.sides[1] = self.sides[0].clone();
        self.b_ready = true;
    }

    pub fn wipe_preset(&mut self, preset: WipePreset) {
        self.copy_a_to_b();
        match preset {
            WipePreset::Lighting => {
                self.sides[0].scene.settings.lighting_override = Some(LightingModel::Phong);
                self.sides[1].scene.settings.lighting_override = Some(LightingModel::BlinnPhong);
            }
            WipePreset::NormalMapping => {
                self.sides[0].normal_mapping = false;
                self.sides[1].normal_mapping = true;
            }
        }
        self.set_wipe(true);
    }

    pub fn add_light(&mut self) -> bool {
        if self.sides[0].scene.lights.len() >= MAX_LIGHTS {
            self.message = format!("at most {MAX_LIGHTS} lights");
            return false;
        }
        let light = lights::new_point(self.camera(), self.centre, self.radius);
        self.lights_mut().push(light);
        self.main_light = self.sides[0].scene.lights.len() - 1;
        true
    }

    pub fn remove_light(&mut self, index: usize) {
        let lights = self.lights_mut();
        if index < lights.len() {
            lights.remove(index);
        }
        let n = self.sides[0].scene.lights.len();
        if self.main_light >= n {
            self.main_light = n.saturating_sub(1);
        }
    }

    pub fn apply(&mut self, action: Action) {
        let reach = self.radius * 2.0;
        match action {
            Action::Orbit { yaw, pitch } => orbit::orbit(self.camera_mut(), yaw, pitch),
            Action::Pan {
                dx,
                dy,
                view_height,
            } => orbit::pan(self.camera_mut(), dx, dy, view_height),
            Action::Zoom(f) => orbit::zoom(self.camera_mut(), f),
            Action::Frame { aspect } => {
                if let Some(b) = self.sides[0].scene.bounds() {
                    orbit::frame(self.camera_mut(), b, aspect);
                }
            }
            Action::Reset => *self.camera_mut() = self.home,
            Action::DragLight {
                dx,
                dy,
                view_height,
            } => {
                let camera = *self.camera();
                let i = self.main_light;
                if let Some(light) = self.sides[0].scene.lights.get_mut(i) {
                    let d = lights::drag_delta(&camera, light, dx, dy, view_height);
                    lights::translate(light, d, reach);
                }
            }
            Action::MoveLight(key) => {
                let step =
                    lights::key_direction(self.camera(), key) * self.camera_distance() * 0.03;
                let i = self.main_light;
                if let Some(light) = self.sides[0].scene.lights.get_mut(i) {
                    lights::translate(light, step, reach);
                }
            }
            Action::ToggleLighting => {
                let side = self.edited();
                let next = match Self::effective_lighting(side) {
                    LightingModel::Phong => LightingModel::BlinnPhong,
                    LightingModel::BlinnPhong => LightingModel::Phong,
                };
                side.scene.settings.lighting_override = Some(next);
            }
            Action::CycleDebug => {
                let debug = &mut self.edited().scene.settings.debug;
                let all = DebugView::ALL;
                let i = all.iter().position(|d| d == debug).unwrap_or(0);
                *debug = all[(i + 1) % all.len()];
            }
            Action::ToggleNormalMapping => {
                let side = self.edited();
                side.normal_mapping = !side.normal_mapping;
            }
            Action::ToggleMarkers => self.light_markers = !self.light_markers,
            Action::ToggleWipe => self.set_wipe(self.wipe.is_none()),
            Action::TogglePanel => self.panel_visible = !self.panel_visible,
            Action::ToggleGamma => {
                let output = &mut self.edited().scene.settings.output;
                *output = match output {
                    OutputEncoding::Srgb => OutputEncoding::Linear,
                    OutputEncoding::Linear => OutputEncoding::Srgb,
                };
            }
            Action::Screenshot => self.screenshot_requested = true,
            Action::Quit => self.quit_requested = true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use relief_core::presets;

    #[test]
    fn the_rendered_copy_adds_markers_and_leaves_the_scene_alone() {
        let state = ViewState::new(presets::default_scene());
        let scene = state.render_scene(0);
        assert_eq!(scene.objects.len(), 3 + 2);
        assert_eq!(state.sides[0].scene.objects.len(), 3);
        let mut off = ViewState::new(presets::default_scene());
        off.apply(Action::ToggleMarkers);
        assert_eq!(off.render_scene(0), presets::default_scene());
    }

    #[test]
    fn material_edits_reach_the_target_only() {
        let scene = presets::default_scene();
        let mut expected: Vec<f32> = scene.objects.iter().map(|o| o.material.shininess).collect();
        expected[1] = 7.0;
        let mut state = ViewState::new(scene);
        state.target = Target::Object(1);
        state.edit_materials(|m| m.shininess = 7.0);
        let s: Vec<f32> = state.sides[0]
            .scene
            .objects
            .iter()
            .map(|o| o.material.shininess)
            .collect();
        assert_eq!(s, expected);
        state.target = Target::All;
        state.edit_materials(|m| m.ambient = 0.5);
        assert!(
            state.sides[0]
                .scene
                .objects
                .iter()
                .all(|o| o.material.ambient == 0.5)
        );
    }

    #[test]
    fn wipe_starts_with_the_other_lighting_model_and_shares_camera_and_lights() {
        let mut state = ViewState::new(presets::phong_cutoff(LightingModel::BlinnPhong));
        state.apply(Action::ToggleWipe);
        assert_eq!(state.wipe, Some(0.5));
        assert_eq!(
            state.render_scene(1).settings.lighting_override,
            Some(LightingModel::Phong)
        );
        assert_eq!(state.render_scene(0).settings.lighting_override, None);
        state.apply(Action::Orbit {
            yaw: 0.3,
            pitch: 0.1,
        });
        state.apply(Action::MoveLight(LightKey::Up));
        let (a, b) = (state.render_scene(0), state.render_scene(1));
        assert_eq!(a.camera, b.camera);
        assert_eq!(a.lights, b.lights);
        assert_ne!(
            a.camera,
            presets::phong_cutoff(LightingModel::BlinnPhong).camera
        );
        // Editing B leaves A alone.
        state.editing = 1;
        state.apply(Action::CycleDebug);
        assert_eq!(state.sides[1].scene.settings.debug, DebugView::Normals);
        assert_eq!(state.sides[0].scene.settings.debug, DebugView::None);
        state.apply(Action::ToggleWipe);
        assert_eq!((state.wipe, state.editing), (None, 0));
    }

    #[test]
    fn lighting_toggle_flips_the_effective_model() {
        let mut state = ViewState::new(presets::phong_cutoff(LightingModel::BlinnPhong));
        state.apply(Action::ToggleLighting);
        assert_eq!(
            state.sides[0].scene.settings.lighting_override,
            Some(LightingModel::Phong)
        );
        state.apply(Action::ToggleLighting);
        assert_eq!(
            state.sides[0].scene.settings.lighting_override,
            Some(LightingModel::BlinnPhong)
        );
    }

    #[test]
    fn reset_restores_the_scene_camera_and_lights_are_capped() {
        let mut state = ViewState::new(presets::default_scene());
        state.apply(Action::Orbit {
            yaw: 1.0,
            pitch: 0.2,
        });
        state.apply(Action::Zoom(0.5));
        state.apply(Action::Reset);
        assert_eq!(*state.camera(), presets::default_scene().camera);
        while state.add_light() {}
        assert_eq!(state.sides[0].scene.lights.len(), MAX_LIGHTS);
        state.render_scene(0).validate().unwrap();
        state.remove_light(MAX_LIGHTS - 1);
        assert_eq!(state.main_light, MAX_LIGHTS - 2);
    }

    #[test]
    fn normal_mapping_off_strips_maps_from_the_copy_only() {
        let mut scene = presets::default_scene();
        let tex = Arc::new(relief_core::Texture::solid(
            "n",
            [128, 128, 255, 255],
            relief_core::ColorSpace::Linear,
        ));
        scene.objects[0].material.normal_map = Some(relief_core::material::NormalMap::new(tex));
        let mut state = ViewState::new(scene);
        state.wipe_preset(WipePreset::NormalMapping);
        assert!(
            state.render_scene(0).objects[0]
                .material
                .normal_map
                .is_none()
        );
        assert!(
            state.render_scene(1).objects[0]
                .material
                .normal_map
                .is_some()
        );
        assert!(
            state.sides[0].scene.objects[0]
                .material
                .normal_map
                .is_some()
        );
    }
}
