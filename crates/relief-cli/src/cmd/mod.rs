//! One module per subcommand, plus the argument types they share.

pub mod bake;
pub mod batch;
pub mod bench;
pub mod choice;
pub mod compare;
pub mod diff;
pub mod doctor;
pub mod fix;
pub mod info;
pub mod material;
pub mod measure;
pub mod preview;
pub mod procedural;
pub mod render;
pub mod tangents;
pub mod view;
pub mod views;

use anyhow::{Context, Result, bail};
use choice::choice;
use relief_core::material::ParallaxMethod;
use relief_core::{
    DebugView, LightingModel, OutputEncoding, ShadowFilter, Silhouette, SpecularAa, TbnStrategy,
    Toggle,
};
use relief_render::{Backend, GpuContext, Renderer};

/// `WIDTHxHEIGHT`, each 1..=16384.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    pub width: u32,
    pub height: u32,
}

impl std::str::FromStr for Size {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || {
            format!(
                "invalid size '{s}': expected WIDTHxHEIGHT with each side 1 to 16384, e.g. 800x600"
            )
        };
        let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
        let parse = |v: &str| {
            v.trim()
                .parse::<u32>()
                .ok()
                .filter(|v| (1..=16384).contains(v))
        };
        match (parse(w), parse(h)) {
            (Some(width), Some(height)) => Ok(Self { width, height }),
            _ => Err(bad()),
        }
    }
}

impl std::fmt::Display for Size {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.width, self.height)
    }
}

/// Opens the GPU and a renderer on it.
pub fn open_renderer(backend: Option<Backend>) -> Result<(GpuContext, Renderer)> {
    let ctx = GpuContext::headless(backend)?;
    let renderer = Renderer::for_context(&ctx);
    Ok((ctx, renderer))
}

/// Fails unless `size` fits what the device can render.
pub fn check_size(ctx: &GpuContext, size: Size) -> Result<()> {
    let limit = ctx.device.limits().max_texture_dimension_2d;
    if size.width > limit || size.height > limit {
        bail!("size {size} exceeds this device's limit of {limit} pixels per side");
    }
    Ok(())
}

/// `--preset`'s long help: every preset with its one-line summary, from the preset table.
fn preset_help() -> String {
    let width = relief_core::presets::PRESETS
        .iter()
        .map(|p| p.name.len())
        .max()
        .unwrap_or(0);
    let mut help = "Built-in scene, used when no scene or model is given:".to_owned();
    for p in relief_core::presets::PRESETS {
        help.push_str(&format!("\n  {:width$}  {}", p.name, p.summary));
    }
    help
}

/// Loads a preset by name, with the error naming the known ones.
pub fn preset(name: &str) -> Result<relief_core::Scene> {
    relief_core::presets::by_name(name).with_context(|| format!("cannot load preset '{name}'"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_parses_and_rejects_garbage() {
        assert_eq!(
            "800x600".parse::<Size>(),
            Ok(Size {
                width: 800,
                height: 600
            })
        );
        assert_eq!(
            "1920X1080".parse::<Size>(),
            Ok(Size {
                width: 1920,
                height: 1080
            })
        );
        for bad in ["800", "x600", "0x10", "800x-1", "axb", "99999x10", ""] {
            let e = bad.parse::<Size>().unwrap_err();
            assert!(e.starts_with(&format!("invalid size '{bad}'")), "{e}");
        }
    }
}

/// Settings that every rendering subcommand accepts; each overrides the scene's own.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SceneArgs {
    /// A scene file (.toml) or a model (.gltf, .glb, .obj) to render instead of a preset.
    #[arg(value_name = "SCENE_OR_MODEL", conflicts_with = "scene_file")]
    pub input: Option<std::path::PathBuf>,
    /// The same as the positional SCENE_OR_MODEL.
    #[arg(long = "scene", value_name = "FILE")]
    pub scene_file: Option<std::path::PathBuf>,
    /// Let a scene or model read files outside its own folder (absolute paths, `..`).
    #[arg(long)]
    pub allow_outside_paths: bool,
    /// Pose glTF models at this moment of an animation, in seconds from its start (the first
    /// animation, unless --animation names another); without it, as their nodes stand.
    #[arg(
        long,
        value_name = "SECONDS",
        value_parser = parse_seconds,
        allow_negative_numbers = true
    )]
    pub time: Option<f32>,
    /// The glTF animation to pose models by: its name or index (at --time, else at 0 s).
    #[arg(long, value_name = "NAME|INDEX")]
    pub animation: Option<String>,
    /// Built-in scene, used when no scene or model is given.
    #[arg(
        long,
        default_value = "default",
        conflicts_with_all = ["input", "scene_file"],
        long_help = preset_help()
    )]
    pub preset: String,
    #[command(flatten)]
    pub maps: MapArgs,
    #[command(flatten)]
    pub views: views::ViewArgs,
    /// Specular model for every material.
    #[arg(long, value_parser = choice::<LightingModel>())]
    pub lighting: Option<LightingModel>,
    /// Multisample anti-aliasing samples: 1 or 4.
    #[arg(long, value_parser = parse_msaa)]
    pub msaa: Option<u32>,
    /// Where normal mapping happens: per fragment in world space, or per vertex in tangent space.
    #[arg(long, value_parser = choice::<TbnStrategy>())]
    pub tbn: Option<TbnStrategy>,
    /// Turn off Gram-Schmidt re-orthogonalisation of the tangent frame.
    #[arg(long)]
    pub no_gram_schmidt: bool,
    /// Show one shading input in false colour instead of the lit image.
    #[arg(long, value_parser = choice::<DebugView>())]
    pub debug: Option<DebugView>,
    /// Output encoding: sRGB (gamma-correct) or linear (no gamma).
    #[arg(long, value_parser = choice::<OutputEncoding>())]
    pub encoding: Option<OutputEncoding>,
    /// Anisotropic filtering, 1 (off) to 16, where the device supports it.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=16))]
    pub anisotropy: Option<u16>,
    /// Parallax method for every material with a height map.
    #[arg(long, value_parser = choice::<ParallaxMethod>())]
    pub parallax: Option<ParallaxMethod>,
    /// Parallax self-shadowing on or off for every material with a height map.
    #[arg(long, value_name = "on|off", value_parser = choice::<Toggle>())]
    pub self_shadows: Option<Toggle>,
    /// Specular anti-aliasing for every normal-mapped material: off, or Toksvig's (the
    /// averaged normal's length in each mip level widens the highlight).
    #[arg(long, value_parser = choice::<SpecularAa>())]
    pub specular_aa: Option<SpecularAa>,
    /// Parallax silhouettes for every material with a layered march: flat (the mesh's
    /// outline) or curved (the march bends with the mesh's curvature and clips the outline
    /// to the relief; writes the relief's depth).
    #[arg(long, value_parser = choice::<Silhouette>())]
    pub silhouette: Option<Silhouette>,
    /// Shadow maps on or off for every light (objects shadowing each other; the height
    /// field's own shadows are --self-shadows).
    #[arg(long, value_name = "on|off", value_parser = choice::<Toggle>())]
    pub shadows: Option<Toggle>,
    /// How shadow maps are filtered.
    #[arg(long, value_parser = choice::<ShadowFilter>())]
    pub shadow_filter: Option<ShadowFilter>,
    /// Side of each shadow map layer in texels, 16 to 8192.
    #[arg(long, value_name = "TEXELS", value_parser = clap::value_parser!(u32).range(16..=8192))]
    pub shadow_map_size: Option<u32>,
}

/// A texture set to preview on a sphere, a cube and a plane, in place of a scene.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct MapArgs {
    /// Albedo map (sRGB) to preview.
    #[arg(long, value_name = "IMAGE", conflicts_with_all = ["input", "scene_file", "preset"])]
    pub albedo: Option<std::path::PathBuf>,
    /// Tangent-space normal map (OpenGL convention) to preview.
    #[arg(long, value_name = "IMAGE", conflicts_with_all = ["input", "scene_file", "preset"])]
    pub normal: Option<std::path::PathBuf>,
    /// Height map (white = high) to preview; turns parallax occlusion on.
    #[arg(long, value_name = "IMAGE", conflicts_with_all = ["input", "scene_file", "preset"])]
    pub height: Option<std::path::PathBuf>,
}

impl MapArgs {
    pub fn any(&self) -> bool {
        self.albedo.is_some() || self.normal.is_some() || self.height.is_some()
    }

    pub fn paths(&self) -> impl Iterator<Item = &std::path::Path> {
        [&self.albedo, &self.normal, &self.height]
            .into_iter()
            .flatten()
            .map(std::path::PathBuf::as_path)
    }

    /// The preview scene of these maps.
    pub fn scene(&self) -> Result<relief_core::Scene> {
        use relief_core::texture::{Texture, TextureRole};
        let load = |path: &Option<std::path::PathBuf>, role| -> Result<_> {
            path.as_deref()
                .map(|p| Texture::load_for(p, role).map(std::sync::Arc::new))
                .transpose()
                .map_err(anyhow::Error::from)
        };
        let mut maps = relief_core::preview::PreviewMaps {
            albedo: load(&self.albedo, TextureRole::Albedo)?,
            normal: load(&self.normal, TextureRole::Normal)?,
            height: load(&self.height, TextureRole::Height)?,
        };
        if let Some(normals) = maps.normals_from_heights()? {
            log::info!(
                "no normal map given: the relief is lit through normals baked from the height map"
            );
            maps.normal = Some(normals);
        }
        if maps.height.is_some() {
            log::info!(
                "height map given: parallax occlusion is on (another method with --parallax \
                 METHOD, off with --parallax none)"
            );
        }
        Ok(relief_core::preview::preview_scene(&maps))
    }
}

impl SceneArgs {
    /// The scene file, model, texture-set preview or preset, with every given override applied.
    pub fn scene(&self) -> Result<relief_core::Scene> {
        if (self.time.is_some() || self.animation.is_some())
            && (self.file().is_none() || self.maps.any())
        {
            bail!("--time and --animation pose glTF models: give a model or a scene file");
        }
        let mut scene = match self.file() {
            _ if self.maps.any() => self.maps.scene()?,
            Some(path) => {
                let animation = (self.time.is_some() || self.animation.is_some()).then(|| {
                    relief_core::load::AnimationTime {
                        animation: self.animation.clone(),
                        seconds: self.time.unwrap_or(0.0),
                    }
                });
                let opts = relief_core::load::LoadOptions {
                    allow_outside_paths: self.allow_outside_paths,
                    animation,
                    ..Default::default()
                };
                relief_core::load::open(path, &opts)?
            }
            None => preset(&self.preset)?,
        };
        self.apply(&mut scene);
        Ok(scene)
    }

    /// The scene or model file given, if any.
    pub fn file(&self) -> Option<&std::path::Path> {
        self.input.as_deref().or(self.scene_file.as_deref())
    }

    /// What is being rendered, for messages and titles: the file's name or the preset's.
    pub fn name(&self) -> String {
        if let Some(p) = self.maps.paths().next() {
            return format!("preview of {}", p.display());
        }
        match self.file() {
            Some(p) => p.file_name().map_or_else(
                || p.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
            None => self.preset.clone(),
        }
    }

    pub fn apply(&self, scene: &mut relief_core::Scene) {
        self.views.apply(&mut scene.camera);
        let s = &mut scene.settings;
        if let Some(l) = self.lighting {
            s.lighting_override = Some(l);
        }
        if let Some(m) = self.msaa {
            s.msaa = m;
        }
        if let Some(t) = self.tbn {
            s.tbn = t;
        }
        if self.no_gram_schmidt {
            s.gram_schmidt = false;
        }
        if let Some(d) = self.debug {
            s.debug = d;
        }
        if let Some(a) = self.anisotropy {
            s.anisotropy = a;
        }
        if let Some(f) = self.shadow_filter {
            s.shadow_filter = f;
        }
        if let Some(n) = self.shadow_map_size {
            s.shadow_map_size = n;
        }
        if let Some(on) = self.shadows {
            for l in &mut scene.lights {
                l.shadow.enabled = on.into();
            }
        }
        for o in &mut scene.objects {
            let p = &mut o.material.parallax;
            if let Some(m) = self.parallax {
                p.method = m;
            }
            if let Some(on) = self.self_shadows {
                p.shadows = on.into();
            }
            if let Some(s) = self.silhouette {
                p.silhouette = s;
            }
            if let Some(a) = self.specular_aa {
                o.material.specular_aa = a;
            }
        }
        if let Some(e) = self.encoding {
            scene.settings.output = e;
        }
    }
}

fn parse_seconds(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(t) if t.is_finite() => Ok(t),
        _ => Err(format!(
            "invalid time '{s}': expected a finite number of seconds"
        )),
    }
}

fn parse_msaa(s: &str) -> Result<u32, String> {
    match s {
        "1" => Ok(1),
        "4" => Ok(4),
        _ => Err(format!("invalid MSAA sample count '{s}': use 1 or 4")),
    }
}
