//! `relief preview`: a texture set on a sphere, a cube and a plane, to a PNG.

use std::path::PathBuf;

use anyhow::{Result, bail};
use relief_render::Backend;

use super::{SceneArgs, Size};

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The maps (--albedo, --normal, --height) and every rendering setting `render` takes.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Image size.
    #[arg(long, default_value = "1024x768")]
    pub size: Size,
    /// Where to write the PNG.
    #[arg(short, long, default_value = "relief-preview.png")]
    pub output: PathBuf,
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    if !args.scene.maps.any() {
        bail!("nothing to preview: give --albedo, --normal and/or --height image files");
    }
    super::render::run(
        super::render::Args {
            scene: args.scene,
            size: Some(args.size),
            output: args.output,
            timings: false,
            json: false,
        },
        backend,
    )
}
