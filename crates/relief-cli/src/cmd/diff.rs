//! `relief diff A.png B.png`: how far an image is from a reference, by FLIP and by channel,
//! with limits that make it a golden-image check for CI (exit 1 when over a limit).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use relief_core::image_diff::{ImageDiff, diff};
use serde_json::json;

use crate::output::{check_not_input, out, status, write_png};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The reference image (the golden one).
    pub reference: PathBuf,
    /// The image compared with it.
    pub test: PathBuf,
    /// Largest mean FLIP error accepted (0 = identical, 1 = maximal); over it, exit status 1.
    #[arg(long, value_name = "X", value_parser = parse_flip)]
    pub max_flip: Option<f32>,
    /// Largest difference of any channel of any pixel accepted, 0 to 255; over it, exit 1.
    #[arg(long, value_name = "N", value_parser = parse_channel)]
    pub max_channel: Option<u8>,
    /// Write the FLIP error map as a heat map PNG (black: no visible difference).
    #[arg(short, long, value_name = "DIFF.png")]
    pub output: Option<PathBuf>,
    /// Print the result as JSON on standard output.
    #[arg(long)]
    pub json: bool,
}

fn parse_flip(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!(
            "invalid FLIP limit '{s}': expected a number from 0 to 1"
        )),
    }
}

fn parse_channel(s: &str) -> Result<u8, String> {
    s.parse::<u8>()
        .map_err(|_| format!("invalid channel limit '{s}': expected a whole number from 0 to 255"))
}

/// An image read for comparison, as 8-bit RGBA.
fn load(path: &Path) -> Result<image::RgbaImage> {
    let (img, _) = relief_core::texture::decode_file(path)?;
    Ok(img.into_rgba8())
}

pub fn run(args: Args) -> Result<()> {
    if let Some(out) = &args.output {
        if relief_core::files::is_stdout(out) && args.json {
            bail!(
                "-o {}: the JSON report already goes to standard output",
                out.display()
            );
        }
        relief_core::files::claim_stdout(out);
    }
    let reference = load(&args.reference)?;
    let test = load(&args.test)?;
    if let Some(out) = &args.output {
        check_not_input(out)?;
    }
    let d = diff(&reference, &test).with_context(|| {
        format!(
            "cannot compare {} with {}",
            args.reference.display(),
            args.test.display()
        )
    })?;
    if let Some(out) = &args.output {
        write_png(&d.heat_map(), out)?;
    }
    let over = over_limits(&args, &d);
    if args.json {
        out!(
            "{}",
            serde_json::to_string_pretty(&report(&args, &d, &over))?
        );
    } else {
        out!(
            "{} vs {} ({}x{}): mean FLIP {:.4}, max FLIP {:.4}; max channel difference {}/255; \
             {} of {} pixels differ ({:.2}%)",
            args.reference.display(),
            args.test.display(),
            d.size.0,
            d.size.1,
            d.mean_flip,
            d.max_flip,
            d.max_channel,
            d.differing_pixels,
            d.pixels,
            d.differing_percent()
        );
    }
    if let Some(out) = &args.output {
        status!("wrote {}", out.display());
    }
    if !over.is_empty() {
        bail!("over the limit: {}", over.join("; "));
    }
    Ok(())
}

/// One phrase per limit the difference exceeds.
fn over_limits(args: &Args, d: &ImageDiff) -> Vec<String> {
    let mut over = Vec::new();
    if let Some(limit) = args.max_flip
        && d.mean_flip > limit
    {
        over.push(format!("mean FLIP {:.4} > --max-flip {limit}", d.mean_flip));
    }
    if let Some(limit) = args.max_channel
        && d.max_channel > limit
    {
        over.push(format!(
            "max channel difference {} > --max-channel {limit}",
            d.max_channel
        ));
    }
    over
}

fn report(args: &Args, d: &ImageDiff, over: &[String]) -> serde_json::Value {
    json!({
        "reference": args.reference.display().to_string(),
        "test": args.test.display().to_string(),
        "width": d.size.0,
        "height": d.size.1,
        "mean_flip": d.mean_flip,
        "max_flip": d.max_flip,
        "max_channel_difference": d.max_channel,
        "differing_pixels": d.differing_pixels,
        "pixels": d.pixels,
        "differing_percent": d.differing_percent(),
        "limits": { "max_flip": args.max_flip, "max_channel": args.max_channel },
        "pass": over.is_empty(),
        "over": over,
        "heat_map": args.output.as_ref().map(|p| p.display().to_string()),
    })
}
