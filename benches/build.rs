//! Single-threaded build throughput of kdrt and Embree 3, every build quality, in the same run,
//! with Embree configured as its documentation tells its users.
//!
//! For each scene (`dragon`, `sponza`, `sibenik`; `KDRT_BENCH_SCENES=bunny,sponza` picks
//! others) the benchmark builds the mesh at build quality LOW, MEDIUM and HIGH in both
//! libraries through the same C calls ([`kdrt_support::capi::KdrtScene::build`],
//! [`embree::EmbreeScene::build_with_quality`]): the quality set on the scene and on the
//! geometry (Embree's fast Morton builder for dynamic scenes runs only when both are LOW), one
//! build thread on both sides (Embree's device `threads=1`; kdrt builds on the calling thread),
//! each timed over the same span, `NewScene` to the end of `CommitScene` (kdrt's commit copies
//! the shared buffers, Embree's reads them in place: a cost its users see), not making the
//! device or releasing the scene. kdrt's kd-tree alone (`kdrt::kdtree::build` over the
//! triangles' vertices) is timed beside it, to show what the rest of the commit (the leaf
//! triangle data and the SIMD leaf packing) costs.
//!
//! First come criterion's groups (`build-<scene>`, benchmarks `kdrt-commit-LOW`, `embree-LOW`,
//! ..., throughput in triangles), then a summary made for a shared machine: [`ROUNDS`] rounds,
//! each building once with each contender in rotating order on the on-CPU clock, reported as
//! median ms and Mtriangles/s with the median of the per-round ratios of kdrt's commit to
//! Embree's, and kdrt's tree statistics and SAH cost, printed as a Markdown table and written
//! to `target/criterion/kdrt-build-summary.md`. A criterion filter that matches nothing
//! (`cargo bench --bench build -- summary-only`) leaves only the summary.
//!
//! Run with `cargo bench --bench build`. For profiling, `KDRT_BUILD_ONCE=dragon:LOW` (any scene
//! and quality) builds that kd-tree once, prints its figures and exits (`dragon:LOW:commit`
//! makes a whole `Scene::commit` instead, toggle `kdrt::scene::Scene::commit`), e.g.
//! `KDRT_BUILD_ONCE=sibenik:LOW valgrind --tool=callgrind --toggle-collect='kdrt::kdtree::builder::build'
//! target/release/deps/build-HASH` counts the instructions of the build alone.

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

// The trace benchmark's query wrappers are not used here.
#[allow(dead_code)]
mod embree;
mod setup;

use criterion::{Criterion, SamplingMode, Throughput};
use embree::{EmbreeScene, RTC_BUILD_QUALITY_HIGH, RTC_BUILD_QUALITY_LOW, RTC_BUILD_QUALITY_MEDIUM};
use glam::Vec3;
use kdrt::{BuildConfig, BuildQuality, Isa, Scene, TriangleMesh, kdtree};
use kdrt_cli::workload;
use kdrt_support::capi::KdrtScene;
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// Scenes benchmarked when `KDRT_BENCH_SCENES` is not set.
const DEFAULT_SCENES: [&str; 3] = ["dragon", "sponza", "sibenik"];
/// Criterion samples per benchmark (its minimum).
const SAMPLE_SIZE: usize = 10;
/// Criterion warm-up per benchmark.
const WARM_UP: Duration = Duration::from_millis(100);
/// Criterion measurement time per benchmark; builds longer than a tenth of it still get their
/// [`SAMPLE_SIZE`] samples (criterion then runs over, and says so).
const MEASUREMENT: Duration = Duration::from_secs(2);
/// Rounds of the summary; each builds once with each contender. The first build in the process
/// pays for faulting in fresh memory, which the median rides out.
const ROUNDS: usize = 5;
/// Environment variable `SCENE:QUALITY`: build that tree once and exit (for profilers).
const ONCE_VARIABLE: &str = "KDRT_BUILD_ONCE";
/// The summary file, under the target directory.
const SUMMARY_FILE: &str = "criterion/kdrt-build-summary.md";

/// The three qualities, with kdrt's preset and Embree's `RTC_BUILD_QUALITY_*` value.
const QUALITIES: [(&str, BuildQuality, u32); 3] = [
    ("LOW", BuildQuality::Low, RTC_BUILD_QUALITY_LOW),
    ("MEDIUM", BuildQuality::Medium, RTC_BUILD_QUALITY_MEDIUM),
    ("HIGH", BuildQuality::High, RTC_BUILD_QUALITY_HIGH),
];

/// One scene, loaded, with its triangles as vertices for `kdtree::build`.
struct SceneInput {
    name: String,
    mesh: TriangleMesh,
    triangles: Vec<[Vec3; 3]>,
}

impl SceneInput {
    fn load(name: &str) -> SceneInput {
        let mesh = workload::load_scene(name).unwrap_or_else(|e| panic!("cannot load scene {name}: {e}"));
        let vertex = |i: u32| Vec3::from(mesh.positions[i as usize]);
        let triangles = mesh.indices.iter().map(|t| t.map(vertex)).collect();
        SceneInput { name: name.to_string(), mesh, triangles }
    }

    /// Builds the kd-tree alone with `config`.
    fn tree(&self, config: &BuildConfig) -> kdtree::KdTree {
        kdtree::build(&self.triangles, config).expect("kdrt builds the tree")
    }

    /// An uncommitted kdrt scene holding a copy of the mesh, to build with `config`.
    fn scene(&self, config: &BuildConfig) -> Scene {
        let mut scene = Scene::new();
        scene.attach(self.mesh.clone());
        scene.set_build_config(*config).expect("a valid preset");
        scene
    }

    /// Commits a whole kdrt scene with `config` through the Rust API, for its statistics.
    fn commit(&self, config: &BuildConfig) -> kdrt::CommittedScene {
        self.scene(config).commit().expect("kdrt builds the scene")
    }

    /// kdrt's build at `rtc_quality` through the C API, as a C program makes it (see
    /// [`KdrtScene::build`]), with its time.
    fn c_build(&self, rtc_quality: u32) -> (KdrtScene, Duration) {
        KdrtScene::build(&self.mesh, rtc_quality, Isa::best())
    }

    /// Embree's build at `rtc_quality`, with its time.
    fn embree_build(&self, rtc_quality: u32) -> (EmbreeScene, Duration) {
        EmbreeScene::build_with_quality(&self.mesh, rtc_quality)
    }
}

/// Criterion's measurement of `iters` builds timed by `build` itself (the time it returns),
/// so setting up the input and dropping the result stay outside.
fn timed_iters<T>(iters: u64, mut build: impl FnMut() -> (T, Duration)) -> Duration {
    (0..iters).map(|_| build().1).sum()
}

/// The seconds `build` reports for its own span; what it built is dropped outside that span.
fn seconds<T>(build: impl FnOnce() -> (T, Duration)) -> f64 {
    build().1.as_secs_f64()
}

/// Criterion's groups for one scene.
fn criterion_groups(c: &mut Criterion, input: &SceneInput) {
    let mut group = c.benchmark_group(format!("build-{}", input.name));
    group
        .sample_size(SAMPLE_SIZE)
        .warm_up_time(WARM_UP)
        .measurement_time(MEASUREMENT)
        .sampling_mode(SamplingMode::Flat)
        .throughput(Throughput::Elements(input.triangles.len() as u64));
    for (label, quality, rtc_quality) in QUALITIES {
        let config = BuildConfig::preset(quality);
        group.bench_function(format!("kdrt-tree-{label}"), |b| b.iter(|| input.tree(&config)));
        group.bench_function(format!("kdrt-commit-{label}"), |b| {
            b.iter_custom(|iters| timed_iters(iters, || input.c_build(rtc_quality)))
        });
        group.bench_function(format!("embree-{label}"), |b| {
            b.iter_custom(|iters| timed_iters(iters, || input.embree_build(rtc_quality)))
        });
    }
    group.finish();
}

/// Mtriangles per second for `triangles` built in `seconds`.
fn mtris(triangles: usize, seconds: f64) -> f64 {
    triangles as f64 / seconds / 1e6
}

/// The summary rows of one scene: [`ROUNDS`] rounds of the tree alone, kdrt's commit and
/// Embree's commit at each quality.
fn summary_rows(input: &SceneInput, table: &mut String) {
    let n = input.triangles.len();
    for (label, quality, rtc_quality) in QUALITIES {
        let config = BuildConfig::preset(quality);
        let rounds = setup::alternating(
            ROUNDS,
            &mut [
                &mut || setup::on_cpu_seconds(|| input.tree(&config)).1,
                &mut || seconds(|| input.c_build(rtc_quality)),
                &mut || seconds(|| input.embree_build(rtc_quality)),
            ],
        );
        let stats = input.commit(&config).stats();
        let figures = |i| {
            let time = rounds.median_seconds(i);
            format!("{:.1} | {:.2}", time * 1e3, mtris(n, time))
        };
        let row = format!(
            "| {} | {n} | {label} | {} | {} | {} | {:.2} | {} | {} | {:.2} |",
            input.name,
            figures(0),
            figures(1),
            figures(2),
            rounds.median_ratio(1, 2),
            stats.nodes,
            stats.references,
            stats.sah_cost,
        );
        eprintln!("{row}");
        writeln!(table, "{row}").expect("writing to a String");
    }
}

/// Builds the tree `spec` (`SCENE:QUALITY`, or `SCENE:QUALITY:commit` for a whole commit)
/// names once and prints its figures.
fn build_once(spec: &str) {
    let (spec, commit) = spec.strip_suffix(":commit").map_or((spec, false), |s| (s, true));
    let (name, label) = spec.split_once(':').unwrap_or((spec, "LOW"));
    let (_, quality, _) = QUALITIES
        .into_iter()
        .find(|(l, _, _)| l.eq_ignore_ascii_case(label))
        .unwrap_or_else(|| panic!("{ONCE_VARIABLE}: no quality {label}"));
    let input = SceneInput::load(name);
    let config = BuildConfig::preset(quality);
    if commit {
        let uncommitted = input.scene(&config);
        let faults = minor_faults();
        let (scene, time, on_cpu) = workload::timed_on_cpu(|| uncommitted.commit().expect("kdrt builds the scene"));
        let cpu = on_cpu.map_or(f64::NAN, |d| d.as_secs_f64() * 1e3);
        let commit_faults = minor_faults().zip(faults).map_or(0, |(end, start)| end - start);
        let stats = scene.stats();
        let dropped = Instant::now();
        drop(scene);
        let drop_ms = dropped.elapsed().as_secs_f64() * 1e3;
        let (ms, rate) = (time.as_secs_f64() * 1e3, mtris(input.triangles.len(), time.as_secs_f64()));
        let (nodes, refs, sah) = (stats.nodes, stats.references, stats.sah_cost);
        println!(
            "{name} {label} commit: {ms:.1} ms ({rate:.2} Mtris/s), on CPU {cpu:.1} ms, {commit_faults} page faults, dropped in {drop_ms:.1} ms, {nodes} nodes, {refs} references, SAH cost {sah:.2}"
        );
        return;
    }
    let (tree, time, on_cpu) = workload::timed_on_cpu(|| input.tree(&config));
    let cpu = on_cpu.map_or(f64::NAN, |d| d.as_secs_f64() * 1e3);
    println!(
        "{name} {label}: {:.1} ms ({:.2} Mtris/s), on CPU {cpu:.1} ms, {} nodes, {} references, depth {}, SAH cost {:.2}",
        time.as_secs_f64() * 1e3,
        mtris(input.triangles.len(), time.as_secs_f64()),
        tree.nodes.len(),
        tree.refs.len(),
        tree.depth,
        tree.sah_cost(&config)
    );
}

/// Minor page faults of this process so far (Linux's `/proc/self/stat`, field 10; `None`
/// elsewhere): fresh memory costs one fault a 4 KiB page.
fn minor_faults() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name, which is in parentheses and may hold spaces.
    let fields = text.rsplit_once(')')?.1;
    fields.split_whitespace().nth(7)?.parse().ok()
}

/// The qualities of the thread-scaling rows (HIGH's sorted-events builder is serial).
const SCALING_QUALITIES: [(&str, u32); 2] = [("LOW", RTC_BUILD_QUALITY_LOW), ("MEDIUM", RTC_BUILD_QUALITY_MEDIUM)];

/// The rows of the thread-scaling table for one scene: both libraries' commits on one build
/// thread and on `threads`, in alternating rounds, wall clock (the committing thread waits for
/// the pool; [`setup::alternating`]'s clock counts that as time taken).
fn scaling_rows(input: &SceneInput, threads: u32, table: &mut String) {
    for (label, quality) in SCALING_QUALITIES {
        let mesh = &input.mesh;
        let rounds = setup::alternating(
            ROUNDS,
            &mut [
                &mut || seconds(|| KdrtScene::build_on(mesh, quality, Isa::best(), 1)),
                &mut || seconds(|| KdrtScene::build_on(mesh, quality, Isa::best(), threads)),
                &mut || seconds(|| EmbreeScene::build_on(mesh, quality, 1)),
                &mut || seconds(|| EmbreeScene::build_on(mesh, quality, threads)),
            ],
        );
        let ms = |i| rounds.median_seconds(i) * 1e3;
        let row = format!(
            "| {} | {label} | {:.1} | {:.1} | {:.2}x | {:.1} | {:.1} | {:.2}x | {:.2} | {:.2} |",
            input.name,
            ms(0),
            ms(1),
            rounds.median_ratio(1, 0),
            ms(2),
            ms(3),
            rounds.median_ratio(3, 2),
            rounds.median_ratio(0, 2),
            rounds.median_ratio(1, 3),
        );
        eprintln!("{row}");
        writeln!(table, "{row}").expect("writing to a String");
    }
}

fn main() {
    if let Ok(spec) = std::env::var(ONCE_VARIABLE) {
        return build_once(&spec);
    }
    let inputs: Vec<SceneInput> = setup::scenes(&DEFAULT_SCENES).iter().map(|name| SceneInput::load(name)).collect();
    setup::criterion_groups(&inputs, criterion_groups);

    if !setup::measuring() {
        return;
    }
    let mut table = String::new();
    writeln!(table, "## kdrt vs Embree: single-thread builds\n").expect("writing to a String");
    writeln!(
        table,
        "Machine: {}. Date: {}. Command: `cargo bench --bench build`. Medians of {ROUNDS} rounds (on-CPU clock); \
         both libraries build through the same C calls with the quality set on the scene and the geometry, one \
         build thread each; kdrt/Embree is the median of the per-round ratios of the commits' speeds.\n",
        setup::machine(),
        setup::now()
    )
    .expect("writing to a String");
    writeln!(
        table,
        "| scene | triangles | quality | kdrt tree ms | Mtris/s | kdrt commit ms | Mtris/s | Embree commit ms | Mtris/s | kdrt/Embree | nodes | references | SAH cost |"
    )
    .expect("writing to a String");
    writeln!(table, "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|").expect("writing to a String");
    eprintln!("{table}");
    for input in &inputs {
        summary_rows(input, &mut table);
    }
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get() as u32).max(2);
    writeln!(
        table,
        "\n## Build threads: one against {threads}\n\nMedians of {ROUNDS} rounds, wall clock (both libraries' \
         `threads=N`, the quality on scene and geometry); speed-up is the median of the per-round ratios of the \
         one-thread time to the {threads}-thread time, kdrt/Embree that of Embree's time to kdrt's.\n\n\
         | scene | quality | kdrt 1 thread ms | kdrt {threads} threads ms | kdrt speed-up | Embree 1 thread ms | \
         Embree {threads} threads ms | Embree speed-up | kdrt/Embree, 1 thread | kdrt/Embree, {threads} threads |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    )
    .expect("writing to a String");
    for input in &inputs {
        scaling_rows(input, threads, &mut table);
    }
    let path = setup::summary_path(SUMMARY_FILE);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).expect("creating the summary folder");
    }
    std::fs::write(&path, &table).expect("writing the summary");
    println!("\n{table}\nsummary written to {}", path.display());
}
