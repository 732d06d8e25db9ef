//! `relief compare`: figures that put techniques side by side in one labelled PNG.

use std::path::PathBuf;

use anyhow::{Result, bail};
use relief_core::{LightingModel, presets};
use relief_render::{Backend, render_to_image};

use super::{Size, check_size, open_renderer};
use crate::output::{labelled_row, write_png};

#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Phong | Blinn-Phong on a floor lit at a grazing angle, where Phong's cut-off shows.
    #[arg(long)]
    pub lighting: bool,
    /// Size of each panel.
    #[arg(long, default_value = "480x360")]
    pub size: Size,
    #[arg(short, long, default_value = "compare.png")]
    pub output: PathBuf,
}

pub fn run(args: Args, backend: Option<Backend>) -> Result<()> {
    if !args.lighting {
        bail!("choose a comparison: --lighting");
    }
    let (ctx, mut renderer) = open_renderer(backend)?;
    check_size(&ctx, args.size)?;
    let mut panels = Vec::new();
    for model in [LightingModel::Phong, LightingModel::BlinnPhong] {
        let scene = presets::phong_cutoff(model);
        let img = render_to_image(&mut renderer, &scene, args.size.width, args.size.height)?;
        panels.push((model.name().to_owned(), img));
    }
    write_png(&labelled_row(&panels), &args.output)?;
    println!("wrote {}", args.output.display());
    Ok(())
}
