//! `relief`: render, compare, bench and inspect surface-detail lighting from the command line.

// clap's help text is these doc comments, and their brackets are usage syntax
// (AZIMUTH,ELEVATION[,DISTANCE]), not links.
#![allow(rustdoc::broken_intra_doc_links)]

#[cfg(test)]
mod choices_test;
mod cmd;
mod output;

use std::io::Write;

use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(
    name = "relief",
    version,
    about = "Lighting of surface detail: Blinn-Phong, normal and parallax mapping",
    after_help = EXIT_CODES
)]
struct Cli {
    /// Graphics backend (overrides WGPU_BACKEND).
    #[arg(long, global = true, value_parser = cmd::choice::choice::<relief_core::Backend>())]
    backend: Option<relief_core::Backend>,
    /// Most memory the run may hold (decoded images, meshes, generated maps, working sets),
    /// e.g. 4G or 512M; checked before anything is loaded. Default: RELIEF_MAX_MEMORY, else 4G.
    #[arg(long, global = true, value_name = "SIZE", value_parser = parse_memory)]
    max_memory: Option<u64>,
    /// How hard Mesa's software rasterisers (llvmpipe, lavapipe) optimise the shaders they
    /// compile at the first draw: quick skips LLVM's optimisation passes, about half the
    /// compile for frames about 1.3× slower. Default: quick for the commands that draw each
    /// pipeline once (render, preview, compare, material), full for bench and view. Other
    /// drivers ignore it, and a GALLIVM_PERF already set wins.
    #[arg(long, global = true, value_parser = cmd::choice::choice::<relief_core::ShaderCompile>())]
    compile: Option<relief_core::ShaderCompile>,
    /// No status lines ("wrote ...") and no progress bars; errors are still printed, and so is
    /// the data asked for (reports, --json, -o -).
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Option<Command>,
}

/// What scripts can rely on, shown under `relief --help`.
const EXIT_CODES: &str = "\
Exit status:
  0    success
  1    error (one line on stderr starting with `error:`), or `relief diff` over a limit
  2    usage error: unknown option, malformed value
  130  interrupted by SIGINT (Ctrl-C); unfinished outputs are removed
  143  terminated by SIGTERM; unfinished outputs are removed";

#[derive(Debug, Subcommand)]
enum Command {
    /// Render a preset or scene to a PNG (the default scene when given nothing).
    Render(cmd::render::Args),
    /// Render comparison figures (Phong | Blinn-Phong, ...) into one labelled PNG.
    Compare(cmd::compare::Args),
    /// Time offscreen frames of a preset.
    Bench(cmd::bench::Args),
    /// Print the graphics adapter relief would use.
    Info,
    /// Bake a height map into a normal map, or a normal map back into heights.
    Bake(cmd::bake::Args),
    /// Diagnose a normal or height map: convention, encoding, normalisation, range.
    Doctor(cmd::doctor::Args),
    /// Repair a normal or height map: flip green, renormalise, two/three channels, stretch heights.
    Fix(cmd::fix::Args),
    /// Show a texture set (albedo, normal, height map) on a sphere, a cube and a plane, to a PNG.
    Preview(cmd::preview::Args),
    /// Generate a seamless material (albedo, height, normal) from a seed.
    Procedural(cmd::procedural::Args),
    /// Make a whole material from albedo photos: height, normal, ambient occlusion, cavity,
    /// specular and gloss maps, and a scene-file material referencing them.
    Material(cmd::material::Args),
    /// Generate tangents for a primitive or an OBJ model and report on them.
    Tangents(cmd::tangents::Args),
    /// Compare an image with a reference: mean and max FLIP, channel differences, a heat map;
    /// exit 1 when over --max-flip or --max-channel (golden-image checks).
    Diff(cmd::diff::Args),
    /// Open a window on a preset: orbit camera, light editing, settings panel, wipe compare.
    View(cmd::view::Args),
}

/// Mesa's Vulkan driver complains on every start when XDG_RUNTIME_DIR is unset (common in
/// containers and CI); give it a private folder instead.
#[allow(unsafe_code)]
fn ensure_runtime_dir() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return;
    }
    use std::os::unix::fs::{DirBuilderExt, PermissionsExt};
    let dir = std::env::temp_dir().join("relief-runtime");
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    let private = std::fs::metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.permissions().mode() & 0o777 == 0o700);
    if private {
        // SAFETY: called first thing in main, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}

impl Command {
    /// Commands that draw each pipeline once spend most of a software rasteriser's run
    /// compiling; those that draw many frames win back an optimised shader's time every frame.
    fn default_compile(command: Option<&Self>) -> relief_core::ShaderCompile {
        use relief_core::ShaderCompile::{Full, Quick};
        match command {
            None
            | Some(Self::Render(_) | Self::Compare(_) | Self::Preview(_) | Self::Material(_)) => {
                Quick
            }
            Some(_) => Full,
        }
    }
}

/// The environment variable Mesa's JIT reads its performance switches from, once, when the
/// driver loads.
const GALLIVM_PERF: &str = "GALLIVM_PERF";

/// What `compile` asks of the environment: the value for [`GALLIVM_PERF`], if any. A value
/// the user set already is theirs and stays.
fn compile_setting(
    compile: relief_core::ShaderCompile,
    already: Option<&std::ffi::OsStr>,
) -> Option<&'static str> {
    match (compile, already) {
        (_, Some(_)) | (relief_core::ShaderCompile::Full, None) => None,
        (relief_core::ShaderCompile::Quick, None) => Some("nopt"),
    }
}

/// Applies `compile` before any driver is loaded.
#[allow(unsafe_code)]
fn apply_compile(compile: relief_core::ShaderCompile) {
    if let Some(value) = compile_setting(compile, std::env::var_os(GALLIVM_PERF).as_deref()) {
        // SAFETY: called in main before any thread but the main one exists.
        unsafe { std::env::set_var(GALLIVM_PERF, value) };
    }
}

/// On SIGINT, SIGTERM or SIGHUP: delete every output still being written, say so, and exit
/// with 128 + the signal's number (130 for SIGINT, 143 for SIGTERM), as a shell would report.
/// Outputs already renamed into place are complete and stay.
fn install_signal_handler() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = match signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
        Ok(s) => s,
        Err(e) => {
            log::warn!("cannot install signal handlers: {e}");
            return;
        }
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            let removed = relief_core::files::abandon_in_flight();
            let name = signal_hook::low_level::signal_name(signal).unwrap_or("a signal");
            let what = match removed {
                0 => String::new(),
                1 => "; removed 1 unfinished output".to_owned(),
                n => format!("; removed {n} unfinished outputs"),
            };
            let _ = writeln!(std::io::stderr(), "error: interrupted by {name}{what}");
            // _exit: the GPU driver's threads may be mid-call, and exit handlers could wait
            // on them.
            signal_hook::low_level::exit(128 + signal);
        }
    });
}

fn parse_memory(s: &str) -> Result<u64, String> {
    relief_core::budget::parse_size(s).map_err(|e| e.to_string())
}

/// The run's memory budget: `--max-memory`, else `RELIEF_MAX_MEMORY`, else the default.
fn memory_limit(flag: Option<u64>) -> anyhow::Result<u64> {
    use relief_core::budget::{DEFAULT_LIMIT, ENV_VAR, parse_size};
    if let Some(limit) = flag {
        return Ok(limit);
    }
    match std::env::var(ENV_VAR) {
        Ok(v) => parse_size(&v).map_err(|e| anyhow::anyhow!("{ENV_VAR}: {e}")),
        Err(std::env::VarError::NotPresent) => Ok(DEFAULT_LIMIT),
        Err(std::env::VarError::NotUnicode(_)) => {
            anyhow::bail!("{ENV_VAR} is not valid UTF-8")
        }
    }
}

/// Whether a broken pipe is among the causes of `e`, also inside the I/O errors that wrap
/// other errors (an encoder's error around the write that failed).
fn broken_pipe(e: &(dyn std::error::Error + 'static)) -> bool {
    let mut cause = Some(e);
    while let Some(c) = cause {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            if io.kind() == std::io::ErrorKind::BrokenPipe {
                return true;
            }
            if let Some(inner) = io.get_ref()
                && broken_pipe(inner)
            {
                return true;
            }
        }
        cause = c.source();
    }
    false
}

fn main() {
    ensure_runtime_dir();
    let cli = Cli::parse();
    apply_compile(
        cli.compile
            .unwrap_or_else(|| Command::default_compile(cli.command.as_ref())),
    );
    install_signal_handler();
    output::set_quiet(cli.quiet);
    // Quiet keeps errors only; RUST_LOG, when set, still decides. EGL logs an error for each
    // driver it probes before the one that works; that is noise.
    let level = if cli.quiet { "error" } else { "warn" };
    env_logger::Builder::from_env(
        env_logger::Env::default().default_filter_or(format!("{level},wgpu_hal::gles::egl=off")),
    )
    .init();
    let backend = cli.backend;
    match memory_limit(cli.max_memory) {
        Ok(limit) => relief_core::budget::run().set_limit(limit),
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::exit(1);
        }
    }
    let result = match cli.command {
        None => cmd::render::run(cmd::render::Args::default(), backend),
        Some(Command::Render(args)) => cmd::render::run(args, backend),
        Some(Command::Compare(args)) => cmd::compare::run(args, backend),
        Some(Command::Bench(args)) => cmd::bench::run(args, backend),
        Some(Command::Info) => cmd::info::run(backend),
        Some(Command::Bake(args)) => cmd::bake::run(args),
        Some(Command::Doctor(args)) => cmd::doctor::run(args),
        Some(Command::Fix(args)) => cmd::fix::run(args),
        Some(Command::Preview(args)) => cmd::preview::run(args, backend),
        Some(Command::Procedural(args)) => cmd::procedural::run(args),
        Some(Command::Material(args)) => cmd::material::run(args, backend),
        Some(Command::Tangents(args)) => cmd::tangents::run(args),
        Some(Command::Diff(args)) => cmd::diff::run(args),
        Some(Command::View(args)) => cmd::view::run(args, backend),
    };
    if let Err(e) = result {
        if relief_core::files::stdout_closed()
            || (relief_core::files::stdout_carries_data() && broken_pipe(e.as_ref()))
        {
            output::stdout_failed(&std::io::ErrorKind::BrokenPipe.into());
        }
        // One line: the chain of causes joined, so scripts and people see the reason at once;
        // text from files inside it cannot break the line or reach the terminal as escapes.
        let line = relief_core::text::one_line(&format!("{e:#}"));
        let _ = writeln!(std::io::stderr(), "error: {line}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod compile_tests {
    use super::*;
    use relief_core::ShaderCompile::{Full, Quick};

    fn parsed(args: &[&str]) -> Cli {
        Cli::try_parse_from(std::iter::once("relief").chain(args.iter().copied())).unwrap()
    }

    #[test]
    fn one_image_commands_compile_quick_and_frame_loops_full() {
        for (args, expected) in [
            (&[][..], Quick),
            (&["render"][..], Quick),
            (&["preview", "a.png"][..], Quick),
            (&["bench"][..], Full),
            (&["view"][..], Full),
        ] {
            let cli = parsed(args);
            assert_eq!(
                Command::default_compile(cli.command.as_ref()),
                expected,
                "{args:?}"
            );
        }
        assert_eq!(
            parsed(&["bench", "--compile", "quick"]).compile,
            Some(Quick)
        );
    }

    #[test]
    fn quick_asks_mesa_for_no_optimisation_unless_the_user_chose() {
        assert_eq!(compile_setting(Quick, None), Some("nopt"));
        assert_eq!(compile_setting(Full, None), None);
        let theirs = std::ffi::OsStr::new("no_brilinear");
        assert_eq!(compile_setting(Quick, Some(theirs)), None);
        assert_eq!(compile_setting(Quick, Some(std::ffi::OsStr::new(""))), None);
    }
}
