//! `kdrt`: the command-line tool over the kdrt library.
//!
//! - `kdrt render` renders the embedded Cornell box (or `--scene FILE.obj`) with a point light
//!   and shadow rays to a PNG, printing build time and rays per second.

mod render;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "kdrt", version, about = "kd-tree ray tracing: render and measure")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene with a point light and shadow rays to a PNG.
    Render(render::RenderArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("kdrt: {message}");
            ExitCode::FAILURE
        }
    }
}
