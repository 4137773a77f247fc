//! `kdrt trade`: what each builder costs and buys. For every scene and builder configuration:
//! build time, tree size, memory, SAH cost, the speed of primary, shadow and diffuse rays, and the
//! time of a frame that rebuilds the tree; plus the paper's Figures 1 and 5 on one scene. Writes
//! `trade.md` and SVG plots to a folder.

mod figures;
pub mod machine;
mod measure;
mod plots;
mod report;

use crate::configs::{NamedConfig, trade_configs};
use crate::workset::{Clock, FrameRays, LoadedScene, busy_machine_warning};
use clap::Args;
use figures::Sweep;
use kdrt::BuildConfig;
use kdrt_cli::workload::{DEFAULT_HEIGHT, DEFAULT_WIDTH, scene_dir};
use report::Report;
use std::path::{Path, PathBuf};

/// File name of the report in the output folder.
pub const REPORT_MD: &str = "trade.md";
/// Image size of `--quick` frames.
const QUICK_SIZE: (u32, u32) = (256, 192);
/// Image size of the figures' frames: small, since the shallowest trees test every triangle of
/// a large leaf for every ray.
const FIGURE_SIZE: (u32, u32) = (192, 144);
/// Image size of the figures' frames with `--quick`.
const QUICK_FIGURE_SIZE: (u32, u32) = (64, 48);
/// The scene the figures are drawn on, as in the paper's Image 1 (an interior).
const FIGURE_SCENE: &str = "sponza";

/// Options of `kdrt trade`.
#[derive(Args)]
pub struct TradeArgs {
    /// Folder of the scenes (every `*.obj` and `*.obj.gz` in it); the repository's test scenes
    /// by default.
    #[arg(long)]
    scenes: Option<PathBuf>,
    /// Measure only these scenes (names without extension, comma-separated), e.g.
    /// `--only cornell_box,sponza`.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Output folder for `trade.md` and the SVG plots (created if missing).
    #[arg(long, default_value = "trade")]
    out: PathBuf,
    /// Small frames, one pass: a check that everything runs, not a measurement.
    #[arg(long)]
    quick: bool,
    /// Trace passes per measurement; the fastest counts (default 3, 1 with --quick).
    #[arg(long)]
    passes: Option<usize>,
    /// How times are taken: `on-cpu` (wall time less the time the thread waited for a CPU; the
    /// default where Linux reports it) or `wall`.
    #[arg(long, value_enum)]
    clock: Option<Clock>,
    /// The scene of Figures 1 and 5 (when not among the measured scenes, the first one is used).
    #[arg(long, default_value = FIGURE_SCENE)]
    figure_scene: String,
    /// Also measure the default builder with the tt/tx of this calibration file (from
    /// `kdrt calibrate --store FILE`).
    #[arg(long)]
    calibration: Option<PathBuf>,
}

/// Measures, plots and writes the report.
pub fn run(args: &TradeArgs) -> Result<(), String> {
    let dir = args.scenes.clone().unwrap_or_else(scene_dir);
    let files = scene_files(&dir, &args.only)?;
    let (width, height) = if args.quick { QUICK_SIZE } else { (DEFAULT_WIDTH, DEFAULT_HEIGHT) };
    let figure_size = if args.quick { QUICK_FIGURE_SIZE } else { FIGURE_SIZE };
    let passes = args.passes.unwrap_or(if args.quick { 1 } else { 3 }).max(1);
    let clock = args.clock.unwrap_or_else(Clock::best);
    let configs = trade_configs(calibrated(args.calibration.as_deref())?);
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let mut notes = Vec::new();
    if let Some(warning) = busy_machine_warning() {
        eprintln!("{warning}");
        notes.push(format!("At the start of the run, {}.", warning.trim_start_matches("warning: ")));
    }
    let mut isa = String::new();

    let mut rows = Vec::new();
    let mut figure_scene = None;
    for (index, file) in files.iter().enumerate() {
        let scene = LoadedScene::load(file)?;
        let reference = scene.build(&BuildConfig::default())?;
        isa = reference.isa().name().to_string();
        let rays = FrameRays::new(&reference, &scene.view(width, height));
        eprintln!("trade      {}: {} triangles, {} rays a frame", scene.name, scene.mesh.triangle_count(), rays.len());
        for named in &configs {
            let row = measure::measure(clock, &scene, named, &rays, passes)?;
            eprintln!(
                "           {:<16} build {:>9.1} ms, frame {:>9.1} ms",
                row.config,
                row.build_seconds * 1e3,
                row.frame_seconds() * 1e3
            );
            rows.push(row);
        }
        if scene.name == args.figure_scene || (index == 0 && figure_scene.is_none()) {
            figure_scene = Some(scene);
        }
    }
    let scene = figure_scene.ok_or("no scene to draw the figures on")?;
    let (figure1, figure5) = draw_figures(clock, &scene, figure_size, passes, &args.out)?;
    plots::frame_time(&args.out.join(plots::FRAME_TIME_SVG), &rows)?;

    let report = Report {
        date: machine::today(),
        machine: machine::describe(),
        command: command_line(),
        width,
        height,
        passes,
        clock: clock.name().to_string(),
        isa,
        notes,
        configs: configs.iter().map(|c| (c.name.clone(), describe(&c.config))).collect(),
        rows,
        figure1: Ok(figure1),
        figure5,
    };
    let path = args.out.join(REPORT_MD);
    std::fs::write(&path, report::markdown(&report)).map_err(|e| format!("{}: {e}", path.display()))?;
    println!("wrote      {}", path.display());
    Ok(())
}

/// Measures and draws Figure 1 and, when the library has a binned builder, Figure 5.
fn draw_figures(
    clock: Clock,
    scene: &LoadedScene,
    size: (u32, u32),
    passes: usize,
    out: &Path,
) -> Result<(Sweep, Result<Sweep, String>), String> {
    let rays = FrameRays::new(&scene.build(&BuildConfig::default())?, &scene.view(size.0, size.1));
    eprintln!("figure 1   {}: max_depth 1 to the automatic limit, {}x{}", scene.name, size.0, size.1);
    let figure1 = figures::figure1(clock, scene, &rays, size, passes)?;
    plots::figure1(&out.join(plots::FIGURE1_SVG), &figure1)?;
    let figure5 = figures::figure5(clock, scene, &rays, size, passes);
    match &figure5 {
        Ok(sweep) => plots::figure5(&out.join(plots::FIGURE5_SVG), sweep)?,
        Err(reason) => eprintln!("figure 5   not drawn: {reason}"),
    }
    Ok((figure1, figure5))
}

/// The OBJ files of `dir` (`.obj`, `.obj.gz`), sorted by size so the small scenes come first,
/// keeping only the names in `only` when it is not empty.
fn scene_files(dir: &Path, only: &[String]) -> Result<Vec<PathBuf>, String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut files: Vec<(u64, PathBuf)> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            let name = p.file_name().and_then(|f| f.to_str()).unwrap_or_default();
            name.ends_with(".obj") || name.ends_with(".obj.gz")
        })
        .filter(|p| only.is_empty() || only.contains(&crate::workset::scene_name(p)))
        .map(|p| (std::fs::metadata(&p).map_or(0, |m| m.len()), p))
        .collect();
    files.sort();
    if let Some(missing) = only.iter().find(|n| !files.iter().any(|(_, p)| &crate::workset::scene_name(p) == *n)) {
        return Err(format!("no scene `{missing}` in {}", dir.display()));
    }
    if files.is_empty() {
        return Err(format!("no .obj or .obj.gz scenes in {}", dir.display()));
    }
    Ok(files.into_iter().map(|(_, p)| p).collect())
}

/// The calibrated configuration, when a calibration file is given.
fn calibrated(path: Option<&Path>) -> Result<Vec<NamedConfig>, String> {
    let Some(path) = path else { return Ok(Vec::new()) };
    let config = kdrt_cli::calibration::build_config(path)?;
    Ok(vec![NamedConfig::new(format!("calibrated tt/tx={:.2}", config.traversal_over_intersection), config)])
}

/// A configuration as one line for the report.
fn describe(config: &BuildConfig) -> String {
    format!("{config:?}").trim_start_matches("BuildConfig ").to_string()
}

/// The command line as typed, for the report (the program's path shortened to `kdrt`).
fn command_line() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    std::iter::once("kdrt".to_string()).chain(args).collect::<Vec<_>>().join(" ")
}
