//! Several inputs at once: folders expanded to the images in them, one output per input named
//! by a pattern, the files worked on in parallel under one progress bar, and a summary.
//!
//! A run with one file behaves as it always did (its error is the run's one `error:` line).
//! With several, each failure is one `failed:` line on stderr, the others are still written,
//! and the run ends with a summary and, if anything failed, a non-zero exit.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Result, bail};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

/// Extensions of the images a folder given as input contributes.
const IMAGE_EXTENSIONS: [&str; 6] = ["png", "jpg", "jpeg", "tga", "exr", "hdr"];

/// The inputs as files: each folder replaced by the images directly inside it, sorted by name.
/// Returns them and whether this is a batch (several inputs, or a folder).
pub fn expand(inputs: &[PathBuf]) -> Result<(Vec<PathBuf>, bool)> {
    let mut files = Vec::new();
    let mut batch = inputs.len() > 1;
    for input in inputs {
        // A path named like an image is a file, even when it is not (an error for the reader).
        if input.is_dir() && !is_image(input) {
            batch = true;
            let mut found: Vec<PathBuf> = std::fs::read_dir(input)
                .map_err(|e| anyhow::anyhow!("cannot list {}: {e}", input.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && is_image(p))
                .collect();
            found.sort();
            if found.is_empty() {
                bail!(
                    "{} holds no images ({})",
                    input.display(),
                    IMAGE_EXTENSIONS.map(|e| format!(".{e}")).join(", ")
                );
            }
            files.extend(found);
        } else {
            files.push(input.clone());
        }
    }
    Ok((files, batch))
}

fn is_image(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| IMAGE_EXTENSIONS.iter().any(|x| x.eq_ignore_ascii_case(e)))
}

/// The file stem of `input`, for `{stem}`.
pub fn stem(input: &Path) -> String {
    input
        .file_stem()
        .map_or_else(|| "out".to_owned(), |s| s.to_string_lossy().into_owned())
}

/// Where the output of `input` goes. `output` is a pattern when it holds `{stem}`; a folder
/// when it exists as one, ends with `/`, or this is a batch, and then `default` (a pattern,
/// such as `{stem}_normal.png`) names the file inside it; otherwise the file itself.
pub fn output_for(output: &Path, input: &Path, batch: bool, default: &str) -> Result<PathBuf> {
    let text = output.to_string_lossy();
    if text.contains("{stem}") {
        return Ok(PathBuf::from(text.replace("{stem}", &stem(input))));
    }
    let folder = output.is_dir() || text.ends_with('/');
    if folder || batch {
        if batch && !folder && output.extension().is_some() {
            bail!(
                "with several inputs, -o must be a folder or a pattern with {{stem}} (e.g. out/{default}), not the file {}",
                output.display()
            );
        }
        return Ok(output.join(default.replace("{stem}", &stem(input))));
    }
    Ok(output.to_path_buf())
}

/// Pairs every input with its output, refusing two inputs that would write the same file.
pub fn plan(
    inputs: &[PathBuf],
    output: &Path,
    batch: bool,
    default: &str,
) -> Result<Vec<(PathBuf, PathBuf)>> {
    if batch && relief_core::files::is_stdout(output) {
        bail!("with several inputs, -o cannot be standard output");
    }
    let mut jobs = Vec::with_capacity(inputs.len());
    let mut seen = std::collections::HashMap::new();
    for input in inputs {
        let out = output_for(output, input, batch, default)?;
        if let Some(other) = seen.insert(out.clone(), input.clone()) {
            bail!(
                "{} and {} would both be written to {}; use a pattern with {{stem}} or rename one",
                other.display(),
                input.display(),
                out.display()
            );
        }
        jobs.push((input.clone(), out));
    }
    // A single named file goes where it says, and a missing folder is the user's to make.
    let text = output.to_string_lossy();
    let plain = !batch && !text.contains("{stem}") && !text.ends_with('/') && !output.is_dir();
    for (_, out) in jobs.iter().filter(|_| !plain) {
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty())
            && !relief_core::files::is_stdout(out)
        {
            std::fs::create_dir_all(dir)
                .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", dir.display()))?;
        }
    }
    Ok(jobs)
}

/// Runs `work` on every item, in parallel when there are several; `work` returns the status
/// line of a success. A batch ends with a summary line. `verb` and `noun` make the summary ("baked 9 of 10 maps").
pub fn run<T: Sync>(
    items: &[T],
    name: impl Fn(&T) -> String + Sync,
    verb: &str,
    batch: bool,
    work: impl Fn(&T) -> Result<String> + Sync,
) -> Result<()> {
    if !batch && items.len() == 1 {
        let line = work(&items[0])?;
        if !line.is_empty() {
            crate::output::status!("{line}");
        }
        return Ok(());
    }
    let bar = ProgressBar::new(items.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{bar:20}] {pos}/{len} files ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let done = AtomicUsize::new(0);
    let results: Vec<Result<String>> = items
        .par_iter()
        .map(|item| {
            let r = work(item);
            done.fetch_add(1, Ordering::Relaxed);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let mut failed = Vec::new();
    for (item, r) in items.iter().zip(results) {
        match r {
            Ok(line) if line.is_empty() => {}
            Ok(line) => crate::output::status!("{line}"),
            Err(e) => {
                let line = relief_core::text::one_line(&format!("{e:#}"));
                eprintln!("failed: {line}");
                failed.push(name(item));
            }
        }
    }
    let total = items.len();
    let ok = total - failed.len();
    // Without `batch` (one document of results, such as the doctor's JSON) nothing is added.
    if batch {
        crate::output::status!("{verb} {ok} of {total} files");
    }
    if !failed.is_empty() {
        bail!(
            "{} of {total} files failed: {}",
            failed.len(),
            failed.join(", ")
        );
    }
    Ok(())
}
