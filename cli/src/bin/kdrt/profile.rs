//! `kdrt profile`: the reference paper's per-ray figures (section 2: cycles per ray, `Nx`; section
//! 3.2: `Nt`) for each scene and ray kind, as a Markdown table.
//!
//! Each scene is built once with the default preset (MEDIUM, as `Scene::new` and the C API build) through the Rust API
//! (`CommittedScene`) and traced with the rays `cargo bench --bench trace` uses: the primary rays
//! of the standard view, a shadow (occlusion) and a diffuse ray per primary hit, and
//! [`RANDOM_RAY_COUNT`] random rays, one ray at a time on one thread.
//!
//! Counting and timing are separate passes: one untimed pass counts traversal steps and triangle
//! tests (with the cargo feature `counters`; without it there are no counts and the table says
//! `n/a`), then the fastest of `--passes` timed passes gives the speed. With the feature compiled
//! in, the timed passes still pay a thread-local add per traversal step and per leaf, and the
//! output says so; for counter-free times run a build without the feature.

use crate::configs;
use crate::trade::machine;
use crate::workset::{Clock, FrameRays, LoadedScene, busy_machine_warning, cpu_ghz, fastest_of, parse_isa, scene_file};
use crate::workset::{TimingArgs, time_closest, time_occluded};
use clap::Args;
use kdrt::kdtree::counters::{self, Counts};
use kdrt::{CommittedScene, Ray};
use kdrt_cli::workload::{self, DEFAULT_HEIGHT, DEFAULT_WIDTH, RANDOM_SEED, RayKind};
use std::hint::black_box;

/// The scenes profiled when no `--scene` is given: those of `cargo bench --bench trace`.
const DEFAULT_SCENES: [&str; 4] = ["sponza", "sibenik", "bunny", "dragon"];
/// Random rays per scene, as in `benches/trace.rs`.
const RANDOM_RAY_COUNT: usize = 262_144;
/// The tree traced when no `--builder` is given: the default preset of `Scene::new` and the
/// C API, which `cargo bench --bench trace` traces.
const DEFAULT_BUILDER: &str = "MEDIUM";
/// Nanoseconds per second.
const NS: f64 = 1e9;
/// Rays per million.
const MEGA: f64 = 1e6;
/// The header of the table; the tests check the shape of the rows against it.
const TABLE_HEADER: &str = "| scene | triangles | kind | rays | hit % | Mrays/s | ns/ray | cycles/ray | Nt | Nx |\n|---|---:|---|---:|---:|---:|---:|---:|---:|---:|";

/// Options of `kdrt profile`.
#[derive(Args)]
pub struct ProfileArgs {
    /// A scene of `tests/scenes` by name (`sponza`, `cornell_box`, ...) or an OBJ file (`.obj`
    /// or `.obj.gz`); repeat for several. Default: sponza, sibenik, bunny and dragon.
    #[arg(long = "scene", value_name = "NAME|FILE")]
    scenes: Vec<String>,
    /// Image width of the primary rays (the standard view of the scene).
    #[arg(long, default_value_t = DEFAULT_WIDTH)]
    width: u32,
    /// Image height of the primary rays.
    #[arg(long, default_value_t = DEFAULT_HEIGHT)]
    height: u32,
    /// Random rays per scene.
    #[arg(long, default_value_t = RANDOM_RAY_COUNT)]
    random: usize,
    /// The tree to trace, by its name in `kdrt trade`'s table: a preset (`LOW`, `MEDIUM`,
    /// `HIGH`) or a split method with default parameters (`median`, `binned 32`, `sweep`,
    /// `sorted events`).
    #[arg(long, default_value = DEFAULT_BUILDER)]
    builder: String,
    /// Changes a field of the builder's configuration, `KEY=VALUE` (repeat for several), e.g.
    /// `--set traversal_over_intersection=8 --set empty_bonus=0.05`: the numeric fields of
    /// `BuildConfig`, named as there.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    settings: Vec<String>,
    #[command(flatten)]
    timing: TimingArgs,
}

/// One scene's rays of one kind, counted and timed.
struct Row {
    scene: String,
    triangles: usize,
    kind: RayKind,
    rays: usize,
    hits: usize,
    seconds: f64,
    counts: Option<Counts>,
}

/// Profiles every scene and prints the table with the conditions it was measured under.
pub fn run(args: &ProfileArgs) -> Result<(), String> {
    if args.width == 0 || args.height == 0 {
        return Err("--width and --height must be positive".into());
    }
    let ghz = cpu_ghz(args.timing.ghz)?;
    let isa = args.timing.isa.as_deref().map(parse_isa).transpose()?;
    let clock = args.timing.clock.unwrap_or_else(Clock::best);
    let names: Vec<String> = if args.scenes.is_empty() {
        DEFAULT_SCENES.iter().map(|s| s.to_string()).collect()
    } else {
        args.scenes.clone()
    };
    let builders = configs::trade_configs(Vec::new());
    let Some(mut builder) = builders.iter().find(|b| b.name == args.builder).cloned() else {
        let names: Vec<&str> = builders.iter().map(|b| b.name.as_str()).collect();
        return Err(format!("unknown --builder `{}`; one of: {}", args.builder, names.join(", ")));
    };
    for setting in &args.settings {
        configs::apply_setting(&mut builder.config, setting).map_err(|e| format!("--set {e}"))?;
    }
    builder.config.validate().map_err(|e| format!("--set: {}", e.message))?;
    if !args.settings.is_empty() {
        builder.name = format!("{} with {}", builder.name, args.settings.join(", "));
    }
    if let Some(warning) = busy_machine_warning() {
        eprintln!("{warning}");
    }
    let mut rows = Vec::new();
    let mut leaf_test = None;
    for name in &names {
        let mut scene = LoadedScene::load(&scene_file(name))?;
        scene.isa = isa;
        let committed = scene.build(&builder.config)?;
        leaf_test = Some(committed.isa());
        for (kind, rays) in ray_kinds(&scene, &committed, args) {
            rows.push(measure(&scene.name, &committed, kind, &rays, clock, args.timing.passes));
        }
    }
    println!("Machine: {}. Date: {}.", machine::describe(), machine::today());
    println!(
        "kdrt profile: builder `{}`, Rust API, one ray at a time on one thread, leaf test `{}`; fastest of {} \
         passes on the {} clock; cycles at {ghz:.3} GHz.",
        builder.name,
        leaf_test.map_or("none", |isa| isa.name()),
        args.timing.passes.max(1),
        clock.name()
    );
    println!();
    println!("{TABLE_HEADER}");
    for row in &rows {
        println!("{}", format_row(row, ghz));
    }
    println!();
    println!("{}", counters_note());
    Ok(())
}

/// The four kinds of rays of `scene`, as `benches/trace.rs` makes them (secondary rays from the
/// hits of `committed`, random rays in the enlarged bounds).
fn ray_kinds(scene: &LoadedScene, committed: &CommittedScene, args: &ProfileArgs) -> Vec<(RayKind, Vec<Ray>)> {
    let frame = FrameRays::new(committed, &scene.view(args.width, args.height));
    let random = match workload::mesh_bounds(&scene.mesh) {
        Some((min, max)) => workload::random_rays(min, max, args.random, RANDOM_SEED),
        None => Vec::new(),
    };
    vec![
        (RayKind::Primary, frame.primary),
        (RayKind::Shadow, frame.shadow),
        (RayKind::Diffuse, frame.diffuse),
        (RayKind::Random, random),
    ]
}

/// Counts steps, tests and hits in one untimed pass, then times the fastest of `passes`.
fn measure(name: &str, scene: &CommittedScene, kind: RayKind, rays: &[Ray], clock: Clock, passes: usize) -> Row {
    counters::take();
    let hits = count_hits(scene, kind, rays);
    let counts = counters::ENABLED.then(counters::take);
    let seconds = fastest_of(passes, || {
        if kind.is_occlusion() { time_occluded(clock, scene, rays) } else { time_closest(clock, scene, rays) }
    });
    Row { scene: name.to_string(), triangles: scene.stats().triangles, kind, rays: rays.len(), hits, seconds, counts }
}

/// Rays of `kind` that hit (closest hit) or are blocked (occlusion).
fn count_hits(scene: &CommittedScene, kind: RayKind, rays: &[Ray]) -> usize {
    if kind.is_occlusion() {
        rays.iter().filter(|r| scene.occluded(black_box(r))).count()
    } else {
        rays.iter().filter(|r| scene.intersect(black_box(r)).is_some()).count()
    }
}

/// One table row; speed columns are `n/a` for a kind with no rays, counts without the feature.
fn format_row(row: &Row, ghz: f64) -> String {
    let per_ray = |total: f64| if row.rays == 0 { None } else { Some(total / row.rays as f64) };
    let cell = |value: Option<f64>, digits: usize| value.map_or("n/a".to_string(), |v| format!("{v:.digits$}"));
    let ns = per_ray(row.seconds * NS).filter(|_| row.seconds > 0.0);
    let mrays = ns.map(|ns| NS / ns / MEGA);
    let hit_percent = per_ray(row.hits as f64 * 100.0);
    let nt = row.counts.and_then(|c| per_ray(c.traversal_steps as f64));
    let nx = row.counts.and_then(|c| per_ray(c.triangle_tests as f64));
    format!(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        row.scene,
        row.triangles,
        row.kind.name(),
        row.rays,
        cell(hit_percent, 1),
        cell(mrays, 2),
        cell(ns, 1),
        cell(ns.map(|ns| ns * ghz), 0),
        cell(nt, 1),
        cell(nx, 1)
    )
}

/// What the counts and times mean in this build.
fn counters_note() -> &'static str {
    if counters::ENABLED {
        "Nt (traversal steps, interior and leaf nodes) and Nx (triangles of the leaves visited: all of a leaf \
         counts, even after an any-hit exit, and SIMD padding lanes do not) per ray were counted in an untimed \
         pass. This build has the `counters` feature compiled in: the timed passes include a thread-local add \
         per traversal step and per leaf; build without it for counter-free times."
    } else {
        "Nt and Nx: n/a, this build has no counters (they need the cargo feature `counters`: \
         `cargo run --release --features counters -- profile`). Times are free of counter overhead."
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn row(rays: usize, counts: Option<Counts>) -> Row {
        Row { scene: "s".into(), triangles: 36, kind: RayKind::Shadow, rays, hits: rays / 2, seconds: 1e-3, counts }
    }

    #[test]
    fn rows_have_the_header_s_columns_and_per_ray_figures() {
        let counts = Counts { traversal_steps: 3000, triangle_tests: 8000 };
        let line = format_row(&row(1000, Some(counts)), 2.0);
        assert_eq!(line, "| s | 36 | shadow | 1000 | 50.0 | 1.00 | 1000.0 | 2000 | 3.0 | 8.0 |");
        let columns = TABLE_HEADER.lines().next().unwrap().matches('|').count();
        assert_eq!(line.matches('|').count(), columns);
    }

    #[test]
    fn missing_counts_and_empty_kinds_are_not_a_number() {
        assert!(format_row(&row(1000, None), 2.0).ends_with("| n/a | n/a |"));
        let empty = format_row(&row(0, Some(Counts::default())), 2.0);
        assert_eq!(empty, "| s | 36 | shadow | 0 | n/a | n/a | n/a | n/a | n/a | n/a |");
    }

    #[test]
    fn names_of_stored_scenes_become_their_files() {
        assert!(scene_file("bunny").ends_with("tests/scenes/bunny.obj.gz"));
        assert_eq!(scene_file("my/scene.obj"), PathBuf::from("my/scene.obj"));
    }
}
