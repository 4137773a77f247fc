//! `kdrt`: the command-line tool over the kdrt library.
//!
//! - `kdrt render` is the reference paper's renderer (materials, mip-mapped textures, point
//!   lights and spotlights, shadows, reflections, several rays a pixel, all cores): the
//!   embedded Cornell box, a shared scene or any OBJ, to a PNG, with the paper's figures.
//! - `kdrt calibrate --scene FILE` fits the paper's `Tr = Nt * tt + Nx * tx` over many trees
//!   (needs the cargo feature `counters`).
//! - `kdrt profile` prints, per scene and ray kind, Mrays/s, CPU cycles per ray and (with the
//!   cargo feature `counters`) the traversal steps `Nt` and triangle tests `Nx` per ray.
//! - `kdrt animate` moves a mesh for N frames, rebuilding and tracing every frame in kdrt and
//!   in Embree 3 (loaded at run time), and prints build and trace times and frames per second.
//! - `kdrt trade` measures every builder configuration on the test scenes and writes a Markdown
//!   report with plots.

mod animate;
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
    /// Render a scene (the embedded Cornell box, a shared scene or an OBJ with its MTL) to a PNG,
    /// printing the paper's figures: rays of each kind and ray segments per second.
    Render(render::RenderArgs),
    /// Measure tt and tx, the costs of a traversal step and a triangle test (needs the
    /// `counters` feature).
    Calibrate(calibrate::CalibrateArgs),
    /// Print Mrays/s, cycles per ray and (with the `counters` feature) traversal steps and
    /// triangle tests per ray for each scene and ray kind, as a Markdown table.
    Profile(profile::ProfileArgs),
    /// Move a mesh for N frames, rebuilding and tracing every frame in kdrt and in Embree, and
    /// print build ms, trace ms and frames per second of both.
    Animate(animate::AnimateArgs),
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
        Command::Animate(args) => animate::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("kdrt: {message}");
            ExitCode::FAILURE
        }
    }
}
