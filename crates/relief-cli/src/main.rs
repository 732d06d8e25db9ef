//! `relief`: render, compare, bench and inspect surface-detail lighting from the command line.

mod cmd;
mod output;

use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(name = "relief", version, about = "Lighting of surface detail: Blinn-Phong, normal and parallax mapping")]
struct Cli {
    /// Graphics backend (overrides WGPU_BACKEND).
    #[arg(long, global = true, value_enum)]
    backend: Option<relief_render::Backend>,
    #[command(subcommand)]
    command: Option<Command>,
}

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
}

fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let result = match cli.command {
        None => cmd::render::run(cmd::render::Args::default(), cli.backend),
        Some(Command::Render(args)) => cmd::render::run(args, cli.backend),
        Some(Command::Compare(args)) => cmd::compare::run(args, cli.backend),
        Some(Command::Bench(args)) => cmd::bench::run(args, cli.backend),
        Some(Command::Info) => cmd::info::run(cli.backend),
    };
    if let Err(e) = result {
        // One line: the chain of causes joined, so scripts and people see the reason at once.
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
