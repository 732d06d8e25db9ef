//! `relief render`: one scene to one PNG.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use relief_render::{Backend, render_to_image};

use super::{SceneArgs, Size, check_size, open_renderer, scene_inputs};
use crate::output::{check_not_input, write_png};

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Image size; defaults to the scene's own (1024x768 for the default scene).
    #[arg(long)]
    pub size: Option<Size>,
    /// Where to write the PNG.
    #[arg(short, long, default_value = "relief.png")]
    pub output: PathBuf,
}

impl Default for Args {
    fn default() -> Self {
        Self {
            scene: SceneArgs {
                preset: "default".into(),
                ..SceneArgs::default()
            },
            size: None,
            output: PathBuf::from("relief.png"),
        }
    }
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    let started = Instant::now();
    let scene = args.scene.scene()?;
    check_not_input(&args.output, &scene_inputs(&scene))?;
    let size = args.size.unwrap_or(Size {
        width: scene.settings.size.x,
        height: scene.settings.size.y,
    });
    let (ctx, mut renderer) = open_renderer(backend)?;
    check_size(&ctx, size)?;
    let image = render_to_image(&mut renderer, &scene, size.width, size.height)?;
    write_png(&image, &args.output)?;
    println!(
        "wrote {} ({size}, {}, {:.0} ms)",
        args.output.display(),
        ctx.describe(),
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}
