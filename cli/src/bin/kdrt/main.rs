//! `kdrt`: the command-line tool over the kdrt library.
//!
//! - `kdrt render` renders the embedded Cornell box (or `--scene FILE.obj`) with a point light
//!   and shadow rays to a PNG, printing build time and rays per second.
//! - `kdrt calibrate --scene FILE` fits the paper's `Tr = Nt * tt + Nx * tx` over many trees
//!   (needs the cargo feature `counters`).
//! - `kdrt profile` prints, per scene and ray kind, Mrays/s, CPU cycles per ray and (with the
//!   cargo feature `counters`) the traversal steps `Nt` and triangle tests `Nx` per ray.
//! - `kdrt trade` measures every builder configuration on the test scenes and writes a Markdown
//!   report with plots.

mod calibrate;
mod configs;
mod profile;
mod render;
mod trade;
mod workset;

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
    /// Measure tt and tx, the costs of a traversal step and a triangle test (needs the
    /// `counters` feature).
    Calibrate(calibrate::CalibrateArgs),
    /// Print Mrays/s, cycles per ray and (with the `counters` feature) traversal steps and
    /// triangle tests per ray for each scene and ray kind, as a Markdown table.
    Profile(profile::ProfileArgs),
    /// Measure build time, tree size and trace speed of every builder configuration, and write
    /// a Markdown report with plots.
    Trade(trade::TradeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::Profile(args) => profile::run(&args),
        Command::Trade(args) => trade::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("kdrt: {message}");
            ExitCode::FAILURE
        }
    }
}
