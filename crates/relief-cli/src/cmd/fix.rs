//! `relief fix`: repairs what the doctor finds, for one file or a batch.

use std::path::PathBuf;

use anyhow::Context;
use relief_core::fix::{FixOp, fix_file};

use super::choice::choice;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The repair: flip-green (OpenGL ↔ DirectX), renormalise, two-channel, three-channel,
    /// stretch-height (heights to [0, 1], with the height scale to use printed).
    #[arg(value_parser = choice::<FixOp>())]
    pub op: FixOp,
    /// Maps to repair; folders stand for the images in them.
    #[arg(required = true, num_args = 1..)]
    pub inputs: Vec<PathBuf>,
    /// Output: a file (PNG, TGA or EXR by its extension), a folder, or a pattern with {stem}
    /// (default name in a folder: {stem}_fixed.png). Never an input.
    #[arg(short, long)]
    pub output: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let (inputs, batch) = super::batch::expand(&args.inputs)?;
    let jobs = super::batch::plan(&inputs, &args.output, batch, "{stem}_fixed.png")?;
    if !batch {
        relief_core::files::claim_stdout(&jobs[0].1);
    }
    super::batch::run(
        &jobs,
        |(i, _)| i.display().to_string(),
        "fixed",
        batch,
        |(input, output)| {
            let r = fix_file(args.op, input, output)
                .with_context(|| format!("relief fix {} {}", args.op, input.display()))?;
            let texels = r.width as u64 * r.height as u64;
            let mut line = format!(
                "wrote {} ({}×{}, {} {}: {} of {texels} texels changed)",
                output.display(),
                r.width,
                r.height,
                args.op,
                input.display(),
                r.changed
            );
            if let Some((lo, hi)) = r.range {
                line.push_str(&format!(
                    "; heights {lo:.4}–{hi:.4} stretched to 0–1: multiply the height scale by {:.4}",
                    hi - lo
                ));
            }
            Ok(line)
        },
    )
}
