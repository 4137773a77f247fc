//! Trace speed of the HIGH preset's tree against the LOW preset's, on the same rays in the same
//! run: the benchmark of the target "HIGH traces primary and diffuse rays at least 10% faster
//! than LOW on sponza and sibenik".
//!
//! For each scene (`sponza`, `sibenik`; `KDRT_BENCH_SCENES=bunny,dragon` picks others) the
//! benchmark commits the mesh with the LOW and the HIGH preset through the Rust API and makes
//! the rays `cargo bench --bench trace` traces: the primary rays of the standard view and one
//! diffuse ray from each primary hit (the hits of the default preset's tree, so both trees get
//! the very same rays). An untimed check pass panics unless both trees give the same outcome
//! on at least [`setup::MIN_AGREEMENT`] of the rays, and every timed pass must find as many hits as
//! the check pass did.
//!
//! First come criterion's groups (`<scene>/<kind>`, benchmarks `LOW` and `HIGH`), then the
//! summary, made for a machine shared with other work: [`ROUNDS`] rounds, each timing one full
//! pass of each tree on the on-CPU clock (the wall time less the time the thread waited for a
//! CPU), LOW first in even rounds and HIGH first in odd ones. A round gives the ratio of the
//! two speeds measured side by side; the summary reports the median ratio over the rounds,
//! the lowest and highest, and each tree's best pass in Mrays/s, as a Markdown table printed
//! and written to `target/criterion/kdrt-presets-summary.md`. A criterion filter that matches
//! nothing (`cargo bench --bench presets -- summary-only`) leaves only the summary.
//!
//! Run with `cargo bench --bench presets`.

mod setup;

use criterion::{Criterion, SamplingMode, Throughput};
use kdrt::{BuildConfig, BuildQuality, CommittedScene, Hit, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{self, DIFFUSE_SEED, RayKind, View};
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// Scenes benchmarked when `KDRT_BENCH_SCENES` is not set: those the target names.
const DEFAULT_SCENES: [&str; 2] = ["sponza", "sibenik"];
/// The two trees compared, the baseline first.
const PRESETS: [(&str, BuildQuality); 2] = [("LOW", BuildQuality::Low), ("HIGH", BuildQuality::High)];
/// Rounds of the summary; each times one pass of each tree.
const ROUNDS: usize = 15;
/// Criterion samples per benchmark (its minimum).
const SAMPLE_SIZE: usize = 10;
/// Criterion warm-up per benchmark.
const WARM_UP: Duration = Duration::from_millis(200);
/// Criterion measurement time per benchmark.
const MEASUREMENT: Duration = Duration::from_secs(3);
/// The summary file, under the target directory.
const SUMMARY_FILE: &str = "criterion/kdrt-presets-summary.md";

/// One scene committed with each preset, with its rays and what the check pass found.
struct SceneBench {
    name: String,
    triangles: usize,
    /// The trees of [`PRESETS`], in its order.
    trees: Vec<CommittedScene>,
    /// Primary and diffuse rays.
    runs: Vec<Run>,
}

/// The rays of one kind, with the hits each tree's check pass found (in [`PRESETS`]' order),
/// which every timed pass of that tree must find again.
struct Run {
    kind: RayKind,
    rays: Vec<Ray>,
    hits: Vec<usize>,
}

impl SceneBench {
    /// Loads scene `name`, commits it with each preset, makes its rays and checks that the
    /// trees agree on them (panics when they do not).
    fn prepare(name: &str) -> SceneBench {
        let mesh = workload::load_scene(name).unwrap_or_else(|e| panic!("cannot load scene {name}: {e}"));
        let trees: Vec<CommittedScene> =
            PRESETS.iter().map(|&(_, quality)| commit(&mesh, BuildConfig::preset(quality))).collect();
        let (primary, diffuse) = rays(name, &mesh);
        let runs = [(RayKind::Primary, primary), (RayKind::Diffuse, diffuse)]
            .into_iter()
            .map(|(kind, rays)| {
                let hits = check(name, kind, &trees, &rays);
                Run { kind, rays, hits }
            })
            .collect();
        SceneBench { name: name.to_string(), triangles: mesh.triangle_count(), trees, runs }
    }

    /// Criterion's groups for this scene: one per ray kind, a benchmark per preset.
    fn bench(&self, criterion: &mut Criterion) {
        for Run { kind, rays, .. } in &self.runs {
            let mut group = criterion.benchmark_group(format!("{}/{}", self.name, kind.name()));
            group.sample_size(SAMPLE_SIZE).warm_up_time(WARM_UP).measurement_time(MEASUREMENT);
            group.sampling_mode(SamplingMode::Flat).throughput(Throughput::Elements(rays.len() as u64));
            for ((preset, _), tree) in PRESETS.iter().zip(&self.trees) {
                group.bench_function(*preset, |b| b.iter(|| count_hits(tree, rays)));
            }
            group.finish();
        }
    }

    /// The summary's rows for this scene: [`ROUNDS`] interleaved rounds per ray kind.
    fn summary_rows(&self, table: &mut String) {
        for Run { kind, rays, hits } in &self.runs {
            let what = format!("{} {}", self.name, kind.name());
            let timed = |i: usize| setup::checked_pass_seconds(&what, hits[i], || count_hits(&self.trees[i], rays));
            let rounds = setup::alternating(ROUNDS, &mut [&mut || timed(0), &mut || timed(1)]);
            let best = [rounds.best_seconds(0), rounds.best_seconds(1)];
            // Speed of HIGH over speed of LOW.
            let ratios = rounds.ratios(1, 0);
            let mrays = |s: f64| rays.len() as f64 / s / 1e6;
            let percent = |r: f64| format!("{:+.1}%", 100.0 * (r - 1.0));
            writeln!(
                table,
                "| {} | {} | {} | {} | {:.2} | {:.2} | {} | {} | {} |",
                self.name,
                self.triangles,
                kind.name(),
                rays.len(),
                mrays(best[0]),
                mrays(best[1]),
                percent(setup::median(ratios.clone())),
                percent(ratios[0]),
                percent(ratios[ratios.len() - 1])
            )
            .expect("writing to a String");
        }
    }
}

/// `mesh` committed with `config` through the Rust API.
fn commit(mesh: &TriangleMesh, config: BuildConfig) -> CommittedScene {
    let mut scene = Scene::new();
    scene.attach(mesh.clone());
    scene.set_build_config(config).expect("a preset is a valid configuration");
    scene.commit().expect("kdrt builds the scene")
}

/// The primary rays of scene `name`'s standard view and a diffuse ray from each of their hits
/// in the default preset's tree.
fn rays(name: &str, mesh: &TriangleMesh) -> (Vec<Ray>, Vec<Ray>) {
    let view = View::for_scene(name, mesh);
    let primary = workload::primary_rays(&view);
    let default = commit(mesh, BuildConfig::preset(BuildQuality::Medium));
    let hits: Vec<Option<Hit>> = primary.iter().map(|ray| default.intersect(ray)).collect();
    let diffuse = workload::diffuse_rays(&primary, &hits, DIFFUSE_SEED);
    (primary, diffuse)
}

/// Traces `rays` once in every tree and panics unless each agrees with the first on at least
/// [`setup::MIN_AGREEMENT`] of them; returns each tree's hits.
fn check(name: &str, kind: RayKind, trees: &[CommittedScene], rays: &[Ray]) -> Vec<usize> {
    let outcomes: Vec<Vec<Option<f32>>> =
        trees.iter().map(|tree| rays.iter().map(|r| distance(tree, r)).collect()).collect();
    for (outcome, (preset, _)) in outcomes.iter().zip(PRESETS).skip(1) {
        let fraction = setup::agreement(&outcomes[0], outcome);
        eprintln!("{name} {}, {} rays: {preset} agrees with LOW on {:.4}%", kind.name(), rays.len(), 100.0 * fraction);
        assert!(fraction >= setup::MIN_AGREEMENT, "{name} {}: {preset} agrees with LOW on too few rays", kind.name());
    }
    outcomes.iter().map(|o| o.iter().filter(|t| t.is_some()).count()).collect()
}

/// The hit distance of `ray` in `tree`, `None` for a miss.
fn distance(tree: &CommittedScene, ray: &Ray) -> Option<f32> {
    tree.intersect(std::hint::black_box(ray)).map(|hit| hit.t)
}

/// One full pass over `rays`: the number that hit.
fn count_hits(tree: &CommittedScene, rays: &[Ray]) -> usize {
    rays.iter().filter(|r| distance(tree, r).is_some()).count()
}

fn main() {
    let start = Instant::now();
    let benches: Vec<SceneBench> =
        setup::scenes(&DEFAULT_SCENES).iter().map(|name| SceneBench::prepare(name)).collect();
    setup::criterion_groups(&benches, |criterion, bench| bench.bench(criterion));
    if !setup::measuring() {
        return;
    }
    let mut table = String::new();
    let _ = writeln!(table, "## HIGH against LOW: single-thread trace speed, same rays\n");
    let _ = writeln!(
        table,
        "Machine: {}. Date: {}. Command: `cargo bench --bench presets`. Rust API, one ray at a time; \
         {ROUNDS} rounds, each one pass of each tree on the on-CPU clock, in alternating order; \
         HIGH's gain is its speed over LOW's in the same round.\n",
        setup::machine(),
        setup::now()
    );
    let _ = writeln!(
        table,
        "| scene | triangles | kind | rays | LOW Mrays/s (best) | HIGH Mrays/s (best) | HIGH's gain, median | lowest | highest |"
    );
    let _ = writeln!(table, "|---|---:|---|---:|---:|---:|---:|---:|---:|");
    for bench in &benches {
        bench.summary_rows(&mut table);
    }
    println!("\n{table}");
    setup::write_summary(SUMMARY_FILE, &table);
    println!("Total time: {:.0} s", start.elapsed().as_secs_f64());
}
