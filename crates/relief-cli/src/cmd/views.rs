//! `--orbit` and `--view`: where the camera looks from, for every command that renders.

use relief_core::{Camera, NamedView, Orbit};

use super::choice::choice;

/// `front (0,0), oblique (40,0), …`: the named views and the orbits they stand for.
fn view_help() -> String {
    let views: Vec<String> = NamedView::ALL
        .iter()
        .map(|v| {
            let o = v.orbit();
            format!("{} ({},{})", v.name(), o.azimuth_deg, o.elevation_deg)
        })
        .collect();
    format!(
        "A named view, as --orbit AZIMUTH,ELEVATION at the camera's distance: {}",
        views.join(", ")
    )
}

#[derive(Debug, Clone, Default, clap::Args)]
pub struct ViewArgs {
    /// Look at the camera's target from AZIMUTH,ELEVATION[,DISTANCE]: degrees, azimuth in the
    /// XZ plane from +Z towards +X, elevation up from the XZ plane; the distance defaults to
    /// the camera's own. `--orbit 60,0,3.5` of learnopengl-pom puts the camera at
    /// (3.031, 0, 1.75) looking at the origin.
    #[arg(
        long,
        value_name = "AZ,EL[,DIST]",
        allow_hyphen_values = true,
        conflicts_with = "view"
    )]
    pub orbit: Option<Orbit>,
    #[arg(long, value_parser = choice::<NamedView>(), help = view_help())]
    pub view: Option<NamedView>,
}

impl ViewArgs {
    /// The orbit asked for, by angles or by name.
    pub fn orbit(&self) -> Option<Orbit> {
        self.orbit.or_else(|| self.view.map(NamedView::orbit))
    }

    /// `camera` moved onto the orbit asked for, if any.
    pub fn apply(&self, camera: &mut Camera) {
        if let Some(o) = self.orbit() {
            *camera = o.apply(camera);
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;
    use glam::Vec3;

    use crate::{Cli, Command};

    fn scene_of(args: &[&str]) -> relief_core::Scene {
        let cli = Cli::try_parse_from(std::iter::once("relief").chain(args.iter().copied()))
            .unwrap_or_else(|e| panic!("{args:?}: {e}"));
        match cli.command {
            Some(Command::Render(a)) => a.scene.scene().expect("scene"),
            Some(Command::Bench(a)) => a.scene.scene().expect("scene"),
            Some(Command::View(a)) => a.scene.scene().expect("scene"),
            other => panic!("{other:?}"),
        }
    }

    /// The camera the command line builds, for each command that renders a scene.
    #[test]
    fn orbit_60_0_3_5_of_learnopengl_pom_looks_from_3_031_0_1_75_at_the_origin() {
        for sub in ["render", "bench", "view"] {
            let s = scene_of(&[sub, "--preset", "learnopengl-pom", "--orbit", "60,0,3.5"]);
            let cam = s.camera;
            assert!(
                cam.position.abs_diff_eq(Vec3::new(3.031, 0.0, 1.75), 1e-3),
                "{sub}: {}",
                cam.position
            );
            assert_eq!(cam.target, Vec3::ZERO, "{sub}");
        }
    }

    #[test]
    fn named_views_keep_the_distance_and_negative_angles_parse() {
        let s = scene_of(&["render", "--preset", "learnopengl-pom", "--view", "grazing"]);
        let d = 72f32.to_radians();
        assert!(
            s.camera
                .position
                .abs_diff_eq(Vec3::new(d.sin(), 0.0, d.cos()) * 3.0, 1e-4)
        );
        let s = scene_of(&["render", "--preset", "learnopengl-pom", "--orbit", "-90,30"]);
        assert!(s.camera.position.x < -2.5 && s.camera.position.y > 1.4);
        let both = ["relief", "render", "--orbit", "0,0", "--view", "top"];
        assert!(
            Cli::try_parse_from(both).is_err(),
            "--orbit and --view conflict"
        );
        let e = Cli::try_parse_from(["relief", "render", "--orbit", "0,95"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("elevation must be between -90 and 90 degrees"),
            "{e}"
        );
    }
}
