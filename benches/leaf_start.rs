//! Secondary rays that start in the leaf of their origin: shadow and diffuse rays from the
//! primary hits of each scene's standard view, traced from the root (`occluded`, `intersect`)
//! and from the leaf holding their primary hit (`occluded_from_leaf`, `intersect_from_leaf`,
//! walking the tree's ropes), on the same rays in the same run.
//!
//! Each secondary ray is given the leaf its primary query found its hit in
//! (`CommittedScene::intersect_with_leaf`, at no extra descent); a ray whose origin, moved off
//! the surface, lies outside that leaf's cell is traced from the root by the from-leaf queries
//! themselves, and so are the rays whose walk meets a step rounding leaves in doubt: the
//! figures include both. What reporting the leaf costs the primary query is measured too. An
//! untimed pass checks that both ways give every ray the same answer.
//!
//! [`ROUNDS`] rounds, each one pass of each way on the on-CPU clock, in alternating order; the
//! summary (the median gain over the rounds, the lowest and highest, each way's best pass) is
//! printed and written to `target/criterion/kdrt-leaf-start-summary.md`. Criterion's groups
//! come first; `cargo bench --bench leaf_start -- summary-only` leaves only the summary.

mod setup;

use criterion::{Criterion, SamplingMode, Throughput};
use kdrt::{CommittedScene, Ray, Scene};
use kdrt_cli::workload::{self, DIFFUSE_SEED, View};
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// Scenes benchmarked when `KDRT_BENCH_SCENES` is not set.
const DEFAULT_SCENES: [&str; 4] = ["sponza", "sibenik", "bunny", "dragon"];
/// Rounds of the summary.
const ROUNDS: usize = 11;
/// Criterion samples per benchmark (its minimum), warm-up and measurement time.
const SAMPLE_SIZE: usize = 10;
const WARM_UP: Duration = Duration::from_millis(300);
const MEASUREMENT: Duration = Duration::from_secs(1);
/// The summary file, under the target directory.
const SUMMARY_FILE: &str = "criterion/kdrt-leaf-start-summary.md";

/// The two kinds of secondary rays.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Shadow,
    Diffuse,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Shadow => "shadow",
            Kind::Diffuse => "diffuse",
        }
    }
}

/// One kind of secondary rays of one scene, each with the leaf of the hit it leaves.
struct Run {
    kind: Kind,
    rays: Vec<(Ray, u32)>,
    /// Rays that hit (or are blocked), for the timed passes' check.
    hits: usize,
    /// The share of the rays whose origin lies in the leaf they are given.
    in_leaf: f64,
}

struct SceneBench {
    name: String,
    triangles: usize,
    scene: CommittedScene,
    runs: Vec<Run>,
    /// The primary rays' speed with `intersect_with_leaf` over their speed with `intersect`
    /// (median of the rounds): what reporting the leaf costs the primary query.
    reporting_ratio: f64,
    /// Seconds the ropes took to make, on first use.
    ropes_seconds: f64,
}

/// The answer of `ray` in `kind`'s query, from the root or from `leaf`: the hit distance, or 0
/// for a blocked shadow ray.
fn answer(scene: &CommittedScene, kind: Kind, (ray, leaf): (&Ray, Option<u32>)) -> Option<f32> {
    let ray = std::hint::black_box(ray);
    match (kind, leaf) {
        (Kind::Shadow, None) => scene.occluded(ray).then_some(0.0),
        (Kind::Shadow, Some(leaf)) => scene.occluded_from_leaf(ray, leaf).then_some(0.0),
        (Kind::Diffuse, None) => scene.intersect(ray).map(|h| h.t),
        (Kind::Diffuse, Some(leaf)) => scene.intersect_from_leaf(ray, leaf).map(|h| h.t),
    }
}

/// One pass over `run`'s rays, from the root or from their leaves: how many hit.
fn pass(scene: &CommittedScene, run: &Run, from_leaf: bool) -> usize {
    run.rays.iter().filter(|(ray, leaf)| answer(scene, run.kind, (ray, from_leaf.then_some(*leaf))).is_some()).count()
}

/// The secondary rays of `kind` from the primary hits, each with the leaf the primary query
/// found its hit in (`CommittedScene::intersect_with_leaf`; `u32::MAX`, no leaf, where it gives
/// none, so that both ways trace the very same rays).
fn secondary(scene: &CommittedScene, view: &View, kind: Kind) -> Vec<(Ray, u32)> {
    let primary = workload::primary_rays(view);
    let mut rays = Vec::new();
    for (i, ray) in primary.iter().enumerate() {
        let Some((hit, leaf)) = scene.intersect_with_leaf(ray) else { continue };
        let (one, hits) = (std::slice::from_ref(ray), [Some(hit)]);
        let made = match kind {
            Kind::Shadow => workload::shadow_rays(one, &hits, view.light),
            Kind::Diffuse => workload::diffuse_rays(one, &hits, DIFFUSE_SEED + i as u64),
        };
        rays.extend(made.into_iter().map(|r| (r, leaf.unwrap_or(u32::MAX))));
    }
    rays
}

impl SceneBench {
    fn prepare(name: &str) -> SceneBench {
        let mesh = workload::load_scene(name).expect("the shared scene loads");
        let view = View::for_scene(name, &mesh);
        let mut scene = Scene::new();
        scene.attach(mesh.clone());
        let scene = scene.commit().expect("kdrt builds the scene");
        let primary = workload::primary_rays(&view);
        let start = Instant::now();
        // The ropes are made on the first query that needs them.
        if let Some((hit, Some(leaf))) = primary.iter().find_map(|r| scene.intersect_with_leaf(r)) {
            scene.occluded_from_leaf(&Ray::new(glam::Vec3::ZERO, glam::Vec3::Y), leaf);
            std::hint::black_box(hit);
        }
        let ropes_seconds = start.elapsed().as_secs_f64();
        let plain = || primary.iter().filter(|r| scene.intersect(std::hint::black_box(r)).is_some()).count();
        let reporting =
            || primary.iter().filter(|r| scene.intersect_with_leaf(std::hint::black_box(r)).is_some()).count();
        let primary_hits = plain();
        let timed = |pass: &dyn Fn() -> usize| setup::checked_pass_seconds("primary", primary_hits, pass);
        let rounds = setup::alternating(ROUNDS, &mut [&mut || timed(&plain), &mut || timed(&reporting)]);
        let reporting_ratio = rounds.median_ratio(1, 0);
        let runs = [Kind::Shadow, Kind::Diffuse]
            .into_iter()
            .map(|kind| {
                let rays = secondary(&scene, &view, kind);
                let differing = rays
                    .iter()
                    .filter(|(ray, leaf)| answer(&scene, kind, (ray, None)) != answer(&scene, kind, (ray, Some(*leaf))))
                    .count();
                assert_eq!(differing, 0, "{name} {}: answers from the leaf differ from the root's", kind.name());
                let hits = rays.iter().filter(|(ray, _)| answer(&scene, kind, (ray, None)).is_some()).count();
                let in_leaf = rays.iter().filter(|(ray, leaf)| scene.leaf_at(ray.origin) == Some(*leaf)).count();
                let in_leaf = in_leaf as f64 / rays.len().max(1) as f64;
                Run { kind, rays, hits, in_leaf }
            })
            .collect();
        SceneBench {
            name: name.to_string(),
            triangles: mesh.triangle_count(),
            scene,
            runs,
            reporting_ratio,
            ropes_seconds,
        }
    }

    fn bench(&self, criterion: &mut Criterion) {
        for run in &self.runs {
            let mut group = criterion.benchmark_group(format!("{}/{}", self.name, run.kind.name()));
            group.sample_size(SAMPLE_SIZE).warm_up_time(WARM_UP).measurement_time(MEASUREMENT);
            group.sampling_mode(SamplingMode::Flat).throughput(Throughput::Elements(run.rays.len() as u64));
            group.bench_function("root", |b| b.iter(|| pass(&self.scene, run, false)));
            group.bench_function("leaf", |b| b.iter(|| pass(&self.scene, run, true)));
            group.finish();
        }
    }

    fn summary_rows(&self, table: &mut String) {
        for run in &self.runs {
            let what = format!("{} {}", self.name, run.kind.name());
            let timed =
                |from_leaf: bool| setup::checked_pass_seconds(&what, run.hits, || pass(&self.scene, run, from_leaf));
            let rounds = setup::alternating(ROUNDS, &mut [&mut || timed(false), &mut || timed(true)]);
            let ratios = rounds.ratios(1, 0);
            let mrays = |s: f64| run.rays.len() as f64 / s / 1e6;
            let percent = |r: f64| format!("{:+.1}%", 100.0 * (r - 1.0));
            writeln!(
                table,
                "| {} | {} | {} | {} | {:.1}% | {:.2} | {:.2} | {} | {} | {} | {} | {:.1} |",
                self.name,
                self.triangles,
                run.kind.name(),
                run.rays.len(),
                100.0 * run.in_leaf,
                mrays(rounds.best_seconds(0)),
                mrays(rounds.best_seconds(1)),
                percent(setup::median(ratios.clone())),
                percent(ratios[0]),
                percent(ratios[ratios.len() - 1]),
                percent(self.reporting_ratio),
                self.ropes_seconds * 1e3
            )
            .expect("writing to a String");
        }
    }
}

fn main() {
    let start = Instant::now();
    let benches: Vec<SceneBench> = setup::scenes(&DEFAULT_SCENES).iter().map(|n| SceneBench::prepare(n)).collect();
    setup::criterion_groups(&benches, |criterion, bench| bench.bench(criterion));
    if !setup::measuring() {
        return;
    }
    let mut table = String::new();
    let _ = writeln!(table, "## Secondary rays from the leaf of their hit against from the root\n");
    let _ = writeln!(
        table,
        "Machine: {}. Date: {}. Command: `cargo bench --bench leaf_start`. Rust API, one ray at a time, \
         MEDIUM trees, the standard views at 1024 x 768; {ROUNDS} rounds, each one pass of each way on the \
         on-CPU clock, in alternating order; the gain is the from-leaf speed over the root's in the same \
         round. The leaf of each ray is the one its primary query found its hit in \
         (`intersect_with_leaf`); the *primary query reporting its leaf* is that query's speed over `intersect`'s \
         (median of the rounds); *ropes* their making, once per commit.\n",
        setup::machine(),
        setup::now()
    );
    let _ = writeln!(
        table,
        "| scene | triangles | kind | rays | origin in the hit's leaf | root Mrays/s (best) | from leaf Mrays/s (best) | gain, median | lowest | highest | primary query reporting its leaf | ropes ms |"
    );
    let _ = writeln!(table, "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for bench in &benches {
        bench.summary_rows(&mut table);
    }
    println!("\n{table}");
    setup::write_summary(SUMMARY_FILE, &table);
    println!("Total time: {:.0} s", start.elapsed().as_secs_f64());
}
