//! `relief material`: from albedo photos, whole Blinn-Phong materials (height, normal,
//! ambient occlusion, cavity, specular, gloss, a scene-file material), one folder of maps per
//! photo or all in one, and a preview render.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use relief_core::bake::{BitDepth, Wrap};
use relief_core::material::NormalConvention;
use relief_core::photo::{PhotoOptions, from_photo, photo_bytes};
use relief_core::texture::{Texture, TextureRole};
use relief_render::Backend;

use super::Size;
use super::batch::{expand, stem};
use super::choice::choice;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Albedo photos (PNG, JPEG, TGA, EXR, HDR); folders stand for the images in them.
    #[arg(required = true, num_args = 1..)]
    pub inputs: Vec<PathBuf>,
    /// The folder to write STEM_albedo.png, STEM_height.png, STEM_normal.png, STEM_ao.png,
    /// STEM_cavity.png, STEM_specular.png, STEM_gloss.png and STEM.toml into (created if
    /// missing), or a folder pattern with {stem} (e.g. materials/{stem}) for one per photo.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Weight of the fine band (pores, grain, about a texel at 512 across). Raise it for
    /// crisper, noisier relief; 0 drops the photo's finest detail from the heights.
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    pub fine: f32,
    /// Weight of the medium band (detail of 1 to 4 texels at 512 across: chips, cracks).
    #[arg(long, default_value_t = 0.7, allow_negative_numbers = true)]
    pub medium: f32,
    /// Weight of the coarse band (shapes of 4 to 16 texels at 512 across: bricks, planks,
    /// stones). Slower variations are the photo's lighting and are always dropped.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub coarse: f32,
    /// Dark is high (for photos whose raised parts are darker, such as dark stones in pale
    /// mortar); by default bright is high.
    #[arg(long)]
    pub invert: bool,
    /// Spread of the heights: 1 maps ±2 standard deviations of the band sum onto black and
    /// white; more clips more texels to the extremes and flattens tops and bottoms.
    #[arg(long, default_value_t = 1.0)]
    pub contrast: f32,
    /// Relief depth as a fraction of the width, as `relief bake --depth`: the normal map's
    /// steepness, the occlusion's and cavity's depth, and the material's parallax height scale.
    #[arg(long, default_value_t = super::bake::DEFAULT_DEPTH)]
    pub depth: f32,
    /// Green channel of the normal map: opengl (green up) or directx (green down).
    #[arg(long, default_value = "opengl", value_parser = choice::<NormalConvention>())]
    pub convention: NormalConvention,
    /// Bits per channel of the normal map (the height map is always 16-bit, the others 8).
    #[arg(long, default_value = "8", value_parser = super::choice::bits())]
    pub bits: BitDepth,
    /// Whether the photo tiles (repeat: blurs, occlusion and normals wrap around its edges),
    /// is sampled mirrored (mirror: they see it reflected there) or not (clamp). --seamless
    /// makes it tile.
    #[arg(long, default_value = "repeat", value_parser = choice::<Wrap>())]
    pub wrap: Wrap,
    /// How far the occlusion looks for a horizon, as a fraction of the width: larger darkens
    /// wide hollows (mortar lines), smaller only tight crevices.
    #[arg(long, default_value_t = 0.02)]
    pub ao_radius: f32,
    /// How dark the occlusion gets, 0 (none) to 1.
    #[arg(long, default_value_t = 1.0)]
    pub ao_strength: f32,
    /// Scale of the cavity measure as a fraction of the width: the size of the dents and
    /// cracks the cavity map picks out.
    #[arg(long, default_value_t = 0.004)]
    pub cavity_radius: f32,
    /// Multiplies the cavity map: more makes shallower dents show.
    #[arg(long, default_value_t = 1.0)]
    pub cavity_gain: f32,
    /// Specular strength of an exposed mid-grey texel; the map is
    /// specular · (0.5 + luminance) · (1 − cavity).
    #[arg(long, default_value_t = 0.3)]
    pub specular: f32,
    /// Gloss of an exposed texel at mid height; the map is
    /// gloss · (0.75 + 0.5 · height) · (1 − cavity), and gloss g means shininess 2^(1 + 9g).
    #[arg(long, default_value_t = 0.4)]
    pub gloss: f32,
    /// Make the albedo (and so every map) tile by blending each edge with the opposite one
    /// over BORDER of the side (default 0.1); implies --wrap repeat.
    #[arg(long, value_name = "BORDER", num_args = 0..=1, default_missing_value = "0.1")]
    pub seamless: Option<f32>,
    /// Also render the material on a sphere, a cube and a plane with parallax occlusion to
    /// this PNG (as `relief preview` does); {stem} names one per photo.
    #[arg(long, value_name = "PNG")]
    pub preview: Option<PathBuf>,
    /// Size of the preview image.
    #[arg(long, default_value = "1024x768")]
    pub preview_size: Size,
    /// Also write a labelled sheet of every map and a preview (photo, height, normal, AO /
    /// cavity, specular, gloss, preview), PANEL texels a side each; {stem} names one per photo.
    #[arg(long, value_name = "PNG")]
    pub sheet: Option<PathBuf>,
    /// Side of each panel of the sheet, in pixels.
    #[arg(long, default_value_t = 180, value_parser = clap::value_parser!(u32).range(16..=1024))]
    pub sheet_panel: u32,
}

impl Args {
    fn options(&self) -> Result<PhotoOptions> {
        let o = PhotoOptions {
            fine: self.fine,
            medium: self.medium,
            coarse: self.coarse,
            invert: self.invert,
            contrast: self.contrast,
            depth: self.depth,
            convention: self.convention,
            bits: self.bits,
            wrap: if self.seamless.is_some() {
                Wrap::Repeat
            } else {
                self.wrap
            },
            ao_radius: self.ao_radius,
            ao_strength: self.ao_strength,
            cavity_radius: self.cavity_radius,
            cavity_gain: self.cavity_gain,
            specular: self.specular,
            gloss: self.gloss,
            seamless: self.seamless,
        };
        o.check()?;
        Ok(o)
    }
}

/// One photo's work: where its maps and its preview go.
struct Job {
    input: PathBuf,
    dir: PathBuf,
    stem: String,
    preview: Option<PathBuf>,
    sheet: Option<PathBuf>,
}

/// The folder `output` names for `input`, refusing a file or a file-like name.
fn folder(output: &Path, input: &Path) -> Result<PathBuf> {
    let text = output.to_string_lossy();
    let dir = PathBuf::from(text.replace("{stem}", &stem(input)));
    let looks_like_file = dir.extension().and_then(|e| e.to_str()).is_some_and(|e| {
        ["png", "jpg", "jpeg", "tga", "exr", "hdr", "toml"]
            .iter()
            .any(|x| x.eq_ignore_ascii_case(e))
    });
    if dir.exists() && !dir.is_dir() {
        bail!("cannot write into {}: it is not a directory", dir.display());
    }
    if looks_like_file && !dir.is_dir() {
        bail!(
            "-o {} looks like a file name, but relief material writes a folder of maps: give a folder (e.g. out/) or a pattern with {{stem}} (e.g. materials/{{stem}})",
            dir.display()
        );
    }
    Ok(dir)
}

fn plan(args: &Args) -> Result<(Vec<Job>, bool)> {
    let (inputs, batch) = expand(&args.inputs)?;
    for (flag, p) in [("--preview", &args.preview), ("--sheet", &args.sheet)] {
        if let Some(p) = p
            && batch
            && !p.to_string_lossy().contains("{stem}")
        {
            bail!(
                "with several photos, {flag} needs {{stem}} (e.g. previews/{{stem}}.png), not the one file {}",
                p.display()
            );
        }
    }
    let mut jobs: Vec<Job> = Vec::with_capacity(inputs.len());
    let mut seen = std::collections::HashMap::new();
    for input in inputs {
        let dir = folder(&args.output, &input)?;
        let stem = stem(&input);
        if let Some(other) = seen.insert((dir.clone(), stem.clone()), input.clone()) {
            bail!(
                "{} and {} would both be written to {}; use -o with {{stem}} or rename one",
                other.display(),
                input.display(),
                dir.join(format!("{stem}_*.png")).display()
            );
        }
        let named = |p: &Option<PathBuf>| {
            p.as_ref()
                .map(|p| PathBuf::from(p.to_string_lossy().replace("{stem}", &stem)))
        };
        jobs.push(Job {
            input,
            dir,
            preview: named(&args.preview),
            sheet: named(&args.sheet),
            stem,
        });
    }
    Ok((jobs, batch))
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    let options = args.options()?;
    let (jobs, batch) = plan(&args)?;
    super::batch::run(
        &jobs,
        |j| j.input.display().to_string(),
        "made materials from",
        batch,
        |job| {
            make(job, &options, &args, backend)
                .with_context(|| format!("relief material {}", job.input.display()))
        },
    )
}

fn make(
    job: &Job,
    options: &PhotoOptions,
    args: &Args,
    backend: Option<Backend>,
) -> Result<String> {
    let photo = Texture::load_for(&job.input, TextureRole::Albedo)?;
    let _reservation = relief_core::budget::run()
        .reserve(photo_bytes(photo.width, photo.height), || {
            format!("a material from {}×{}", photo.width, photo.height)
        })?;
    for p in job.preview.iter().chain(&job.sheet) {
        crate::output::check_not_input(p)?;
    }
    let m = from_photo(&photo, options);
    let source = job
        .input
        .file_name()
        .map_or_else(|| "a photo".into(), |n| n.to_string_lossy().into_owned());
    // Made only now: a photo that cannot be read leaves no empty folder behind.
    std::fs::create_dir_all(&job.dir)
        .with_context(|| format!("cannot create {}", job.dir.display()))?;
    let paths = m.save(&job.dir, &job.stem, &source)?;
    let (specular, shininess) = m.scalars();
    let mut line = format!(
        "wrote {} maps and {} ({}×{}, depth {}, specular {specular:.2}, shininess {shininess:.0})",
        paths.len() - 1,
        paths.last().expect("the material file").display(),
        photo.width,
        photo.height,
        options.depth,
    );
    if let Some(p) = &job.preview {
        let image = preview(&paths, args.preview_size, backend)?;
        crate::output::write_atomically(p, &crate::output::encode_png(&image)?)?;
        line.push_str(&format!("\nwrote {}", p.display()));
    }
    if let Some(p) = &job.sheet {
        let image = sheet(&job.input, &paths, args.sheet_panel, backend)?;
        crate::output::write_atomically(p, &crate::output::encode_png(&image)?)?;
        line.push_str(&format!("\nwrote {}", p.display()));
    }
    Ok(line)
}

/// Every map and a preview side by side, labelled: the figure of the README.
fn sheet(
    photo: &Path,
    paths: &[PathBuf],
    panel: u32,
    backend: Option<Backend>,
) -> Result<image::RgbaImage> {
    use super::compare::layout::{Panel, compose};
    use image::imageops::{FilterType, resize};
    let load = |p: &Path| -> Result<image::RgbaImage> {
        let img = image::open(p).with_context(|| format!("cannot read {}", p.display()))?;
        Ok(resize(
            &img.into_rgba8(),
            panel,
            panel,
            FilterType::Triangle,
        ))
    };
    // The preview is rendered at twice the panel's size and filtered down: smoother edges.
    let render = preview(
        paths,
        Size {
            width: panel * 2,
            height: panel * 2,
        },
        backend,
    )?;
    let mut panels = vec![Panel::new("photo", load(photo)?)];
    for (label, i) in [
        ("height", 1),
        ("normal", 2),
        ("AO", 3),
        ("cavity", 4),
        ("specular", 5),
        ("gloss", 6),
    ] {
        panels.push(Panel::new(label, load(&paths[i])?));
    }
    panels.push(Panel::new(
        "preview",
        resize(&render, panel, panel, FilterType::Triangle),
    ));
    Ok(compose(&panels, 4).0)
}

/// Renders the written material, as its scene file loads it, on `relief preview`'s sphere,
/// cube and plane.
fn preview(paths: &[PathBuf], size: Size, backend: Option<Backend>) -> Result<image::RgbaImage> {
    use relief_core::preview::{PreviewMaps, preview_scene};
    let toml = paths.last().expect("the material file");
    let loaded = relief_core::load::open(toml, &Default::default())?;
    let material = loaded
        .objects
        .first()
        .map(|o| o.material.clone())
        .context("the material file has no object")?;
    let maps = PreviewMaps {
        albedo: material.albedo_map.clone(),
        normal: material.normal_map.as_ref().map(|n| Arc::clone(&n.texture)),
        height: material.height_map.as_ref().map(|h| Arc::clone(&h.texture)),
    };
    let mut scene = preview_scene(&maps);
    for o in &mut scene.objects {
        o.material = material.clone();
    }
    super::render::render_image(&scene, size, backend)
}

#[cfg(test)]
mod tests {
    use relief_core::photo::output_paths;

    use super::*;

    #[test]
    fn the_files_are_named_after_the_photo() {
        let p = output_paths(Path::new("out"), "wall");
        assert_eq!(p[0], Path::new("out/wall_albedo.png"));
        assert_eq!(p[7], Path::new("out/wall.toml"));
    }
}
