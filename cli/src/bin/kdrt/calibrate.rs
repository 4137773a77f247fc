//! `kdrt calibrate`: the paper's equation (2). Builds many different trees of one scene, traces
//! the same rays through each while counting traversal steps `Nt` and triangle tests `Nx`, and
//! fits `Tr = Nt * tt + Nx * tx` by least squares (section 3.2 of the reference paper).
//!
//! Needs the cargo feature `counters`:
//! `cargo run --release --features counters -- calibrate --scene tests/scenes/sponza.obj.gz`.
//! Time and counts come from the same pass, so the counters' own cost (a thread-local add per
//! node and per leaf) is part of the measured `tt` and `tx`.

mod fit;

use crate::configs::{NamedConfig, calibration_configs};
use crate::workset::{
    Clock, FrameRays, LoadedScene, TimingArgs, busy_machine_warning, cpu_ghz, parse_isa, time_closest,
};
use clap::Args;
use fit::{Experiment, Fit};
use kdrt::BuildConfig;
use kdrt::kdtree::counters;
use std::path::{Path, PathBuf};

/// The paper's figures for its Image 1 (54k triangles): tt and tx in CPU cycles.
const PAPER_TT_CYCLES: f64 = 70.91;
/// See [`PAPER_TT_CYCLES`].
const PAPER_TX_CYCLES: f64 = 49.33;
/// The paper's fit error over its 150 experiments.
const PAPER_ERROR: f64 = 0.02;
/// The paper's number of experiments.
const PAPER_EXPERIMENTS: usize = 150;
/// Nanoseconds per second.
const NS: f64 = 1e9;

/// Options of `kdrt calibrate`.
#[derive(Args)]
pub struct CalibrateArgs {
    /// The OBJ scene (`.obj` or `.obj.gz`) to build the trees of.
    #[arg(long)]
    scene: PathBuf,
    /// How many different trees to build (at least 2; the family is cut to this length).
    #[arg(long, default_value_t = 60)]
    trees: usize,
    /// Image width of the primary rays (the standard view of the scene).
    #[arg(long, default_value_t = 512)]
    width: u32,
    /// Image height of the primary rays.
    #[arg(long, default_value_t = 384)]
    height: u32,
    #[command(flatten)]
    timing: TimingArgs,
    /// Write the measured tt/tx to this file, for `kdrt_cli::calibration::build_config(FILE)` and
    /// `kdrt trade --calibration FILE`.
    #[arg(long)]
    store: Option<PathBuf>,
}

/// Runs the calibration and prints (and optionally stores) the result.
pub fn run(args: &CalibrateArgs) -> Result<(), String> {
    if !counters::ENABLED {
        return Err("calibrate needs the traversal counters: rebuild with the `counters` feature, e.g. \
             `cargo run --release --features counters -- calibrate --scene FILE`"
            .into());
    }
    if args.trees < 2 || args.width == 0 || args.height == 0 {
        return Err("--trees must be at least 2 and --width, --height positive".into());
    }
    let mut scene = LoadedScene::load(&args.scene)?;
    scene.isa = args.timing.isa.as_deref().map(parse_isa).transpose()?;
    let reference = scene.build(&BuildConfig::default())?;
    if let Some(warning) = busy_machine_warning() {
        eprintln!("{warning}");
    }
    let rays = FrameRays::new(&reference, &scene.view(args.width, args.height));
    let configs = calibration_configs(reference.stats().triangles, args.trees);
    println!(
        "calibrate  {}: {} triangles, {} trees, {} primary + {} diffuse rays, fastest of {} passes, one thread, {} leaf test",
        scene.name,
        reference.stats().triangles,
        configs.len(),
        rays.primary.len(),
        rays.diffuse.len(),
        args.timing.passes.max(1),
        reference.isa().name()
    );
    let clock = args.timing.clock.unwrap_or_else(Clock::best);
    let mut experiments = Vec::with_capacity(configs.len());
    for named in &configs {
        experiments.push(measure(clock, &scene, named, &rays, args.timing.passes)?);
    }
    let fit = fit::fit(&experiments.iter().map(|(_, e)| *e).collect::<Vec<_>>())?;
    print_experiments(&experiments, &fit);
    let ghz = cpu_ghz(args.timing.ghz)?;
    print_fit(&fit, ghz, experiments.len());
    println!("Tr timed on the {} clock", clock.name());
    if let Some(path) = &args.store {
        if !(fit.ratio().is_finite() && fit.ratio() > 0.0 && fit.tt > 0.0) {
            return Err(format!(
                "not storing tt/tx = {:.4}: not usable as a cost ratio (a noisy machine, or too few or too \
                 similar trees; try --passes 5 or more --trees)",
                fit.ratio()
            ));
        }
        store(path, &fit, &scene.name, experiments.len())?;
        println!("stored     tt/tx = {:.4} in {}", fit.ratio(), path.display());
    }
    Ok(())
}

/// Builds one tree and times its rays, counting steps and tests in the timed pass.
fn measure(
    clock: Clock,
    scene: &LoadedScene,
    named: &NamedConfig,
    rays: &FrameRays,
    passes: usize,
) -> Result<(String, Experiment), String> {
    let tree = scene.build(&named.config)?;
    let mut best: Option<Experiment> = None;
    for _ in 0..passes.max(1) {
        counters::take();
        let seconds = time_closest(clock, &tree, &rays.primary) + time_closest(clock, &tree, &rays.diffuse);
        let counts = counters::take();
        let pass = Experiment { seconds, steps: counts.traversal_steps as f64, tests: counts.triangle_tests as f64 };
        if best.is_none_or(|b| pass.seconds < b.seconds) {
            best = Some(pass);
        }
    }
    let nodes = tree.stats().nodes;
    Ok((format!("{} ({nodes} nodes)", named.name), best.expect("at least one pass")))
}

/// One line per tree: its counts, measured and modelled time.
fn print_experiments(experiments: &[(String, Experiment)], fit: &Fit) {
    println!("{:<40} {:>12} {:>12} {:>10} {:>10} {:>7}", "tree", "Nt", "Nx", "Tr ms", "model ms", "error");
    for (name, e) in experiments {
        let model = fit.predict(e.steps, e.tests);
        println!(
            "{name:<40} {:>12} {:>12} {:>10.2} {:>10.2} {:>6.1}%",
            e.steps,
            e.tests,
            e.seconds * 1e3,
            model * 1e3,
            (model - e.seconds) / e.seconds * 100.0
        );
    }
}

/// The fitted costs next to the paper's.
fn print_fit(fit: &Fit, ghz: f64, experiments: usize) {
    let paper_ratio = PAPER_TT_CYCLES / PAPER_TX_CYCLES;
    println!("                      {:>10} {:>10} {:>10}", "kdrt", "", "paper");
    println!(
        "tt                    {:>7.2} ns {:>7.2} cyc {:>7.2} cyc",
        fit.tt * NS,
        fit.tt * NS * ghz,
        PAPER_TT_CYCLES
    );
    println!(
        "tx                    {:>7.2} ns {:>7.2} cyc {:>7.2} cyc",
        fit.tx * NS,
        fit.tx * NS * ghz,
        PAPER_TX_CYCLES
    );
    println!("tt/tx                 {:>10.4} {:>10} {:>10.4}", fit.ratio(), "", paper_ratio);
    println!(
        "fit error (RMS rel.)  {:>9.1}% {:>10} {:>9.0}%   (max {:.1}%; {experiments} vs {PAPER_EXPERIMENTS} experiments)",
        fit.rms_relative_error * 100.0,
        "",
        PAPER_ERROR * 100.0,
        fit.max_relative_error * 100.0
    );
    println!("cycles at {ghz:.3} GHz; tt and tx include the counters' own cost");
}

/// Writes the calibration file `kdrt_cli::calibration::build_config` reads.
fn store(path: &Path, fit: &Fit, scene: &str, experiments: usize) -> Result<(), String> {
    let text = calibration_text(fit, scene, experiments);
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The calibration file: comments saying where it comes from, then the key.
fn calibration_text(fit: &Fit, scene: &str, experiments: usize) -> String {
    format!(
        "# kdrt calibrate on {scene}: {experiments} trees, tt {:.3} ns, tx {:.3} ns, RMS relative error {:.2}%\n\
         # read by kdrt_cli::calibration::build_config(path) and `kdrt trade --calibration FILE`\n\
         {} = {:.4}\n",
        fit.tt * NS,
        fit.tx * NS,
        fit.rms_relative_error * 100.0,
        kdrt_cli::calibration::CALIBRATION_KEY,
        fit.ratio()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stored_calibration_is_what_the_builders_read_back() {
        let fit = Fit { tt: 3.0e-9, tx: 2.0e-9, rms_relative_error: 0.01, max_relative_error: 0.03 };
        let path = kdrt_support::dirs::fresh_dir("calibration").join("calibration.txt");
        store(&path, &fit, "sponza", 60).unwrap();
        let config = kdrt_cli::calibration::build_config(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(config.traversal_over_intersection, 1.5);
        assert_eq!(config.empty_bonus, BuildConfig::default().empty_bonus);
    }
}
