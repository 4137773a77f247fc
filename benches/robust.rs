//! What robustness costs in time, single-threaded, through the Rust API.
//!
//! Two tables, printed and written to `target/criterion/kdrt-robust-summary.md`:
//! - robust mode's cost: Mrays/s of the default mode and of robust mode (on the default SIMD
//!   path and on the scalar watertight path) per scene and ray kind, the medians of [`ROUNDS`]
//!   rounds alternating the three;
//! - hostile input's cost, in both modes, on the bunny: the time of the same random rays through
//!   the bunny with hostile triangles appended (NaN and infinite vertices, indices out of
//!   range), through the bunny beside a triangle of vertices of 1e38, and of invalid rays
//!   (`kdrt_support::robust::hostile_rays`) through the poisoned bunny, each over the clean
//!   run's time in the same round (median of the rounds). Embree's criterion for such input is
//!   at most 2.5 times the clean time ([`MAX_SLOWDOWN`], shown beside each ratio).
//!
//! What these inputs must answer is asserted by `tests/robust_*.rs`; this only measures.
//! Run with `cargo bench --bench robust` (`KDRT_BENCH_SCENES` picks the scenes of the first
//! table, default `sponza,sibenik,bunny,dragon`).

mod setup;

use kdrt::{CommittedScene, Hit, Isa, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{self, DIFFUSE_SEED, RANDOM_SEED, RayKind, SplitMix64, View};
use kdrt_support::robust::{commit, hostile_rays, huge_triangle, poisoned};
use std::fmt::Write as _;

/// Scenes of the robust-mode table when `KDRT_BENCH_SCENES` is not set.
const DEFAULT_SCENES: [&str; 4] = ["sponza", "sibenik", "bunny", "dragon"];
/// Rounds of every table.
const ROUNDS: usize = 5;
/// Random rays of the robust-mode table.
const RANDOM_RAY_COUNT: usize = 262_144;
/// Rays of the hostile-input table, each kind.
const HOSTILE_RAY_COUNT: usize = 100_000;
/// The most a hostile input may cost, as a multiple of the clean run's time.
const MAX_SLOWDOWN: f64 = 2.5;
/// The summary file, under the target directory.
const SUMMARY_FILE: &str = "criterion/kdrt-robust-summary.md";

/// One pass of `rays` of `kind` through `scene`: the rays that hit (or are blocked).
fn pass(scene: &CommittedScene, kind: RayKind, rays: &[Ray]) -> usize {
    if kind.is_occlusion() {
        rays.iter().filter(|r| scene.occluded(r)).count()
    } else {
        rays.iter().filter(|r| scene.intersect(r).is_some()).count()
    }
}

/// Seconds of one [`pass`] on the on-CPU clock.
fn timed(scene: &CommittedScene, kind: RayKind, rays: &[Ray]) -> f64 {
    let (hits, seconds) = setup::on_cpu_seconds(|| pass(scene, kind, rays));
    std::hint::black_box(hits);
    seconds
}

/// `mesh` committed in robust mode on the scalar path.
fn commit_robust_scalar(mesh: &TriangleMesh) -> CommittedScene {
    let mut scene = Scene::new();
    scene.set_robust(true);
    scene.set_isa(Isa::Scalar).expect("the scalar path runs everywhere");
    scene.attach(mesh.clone());
    scene.commit().expect("the scene builds")
}

/// The robust-mode table's rows for scene `name`.
fn robust_mode_rows(name: &str, table: &mut String) {
    let mesh = workload::load_scene(name).unwrap_or_else(|e| panic!("cannot load scene {name}: {e}"));
    let (fast, robust, scalar) = (commit(&mesh, false), commit(&mesh, true), commit_robust_scalar(&mesh));
    let view = View::for_scene(name, &mesh);
    let primaries = workload::primary_rays(&view);
    let hits: Vec<Option<Hit>> = primaries.iter().map(|r| fast.intersect(r)).collect();
    let (min, max) = workload::mesh_bounds(&mesh).expect("a scene has vertices");
    let kinds = [
        (RayKind::Shadow, workload::shadow_rays(&primaries, &hits, view.light)),
        (RayKind::Diffuse, workload::diffuse_rays(&primaries, &hits, DIFFUSE_SEED)),
        (RayKind::Random, workload::random_rays(min, max, RANDOM_RAY_COUNT, RANDOM_SEED)),
        (RayKind::Primary, primaries),
    ];
    for (kind, rays) in &kinds {
        let rounds = setup::alternating(
            ROUNDS,
            &mut [&mut || timed(&fast, *kind, rays), &mut || timed(&scalar, *kind, rays), &mut || {
                timed(&robust, *kind, rays)
            }],
        );
        let mrays = |i| rays.len() as f64 / rounds.median_seconds(i) / 1e6;
        let _ = writeln!(
            table,
            "| {name} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} |",
            kind.name(),
            rays.len(),
            mrays(0),
            mrays(1),
            mrays(2),
            rounds.median_ratio(2, 0)
        );
    }
}

/// The hostile-input table's rows, in both modes.
fn hostile_rows(table: &mut String) {
    let mesh = workload::load_scene("bunny").expect("the bunny is a shared scene");
    let (min, max) = workload::mesh_bounds(&mesh).expect("a scene has vertices");
    let rays = workload::random_rays(min, max, HOSTILE_RAY_COUNT, RANDOM_SEED);
    let bad_rays = hostile_rays(&mut SplitMix64::new(RANDOM_SEED), HOSTILE_RAY_COUNT);
    let (big, _) = huge_triangle(&mesh);
    let random = RayKind::Random;
    for robust in [false, true] {
        let (clean, dirty, huge) = (commit(&mesh, robust), commit(&poisoned(&mesh), robust), commit(&big, robust));
        let rounds = setup::alternating(
            ROUNDS,
            &mut [
                &mut || timed(&clean, random, &rays),
                &mut || timed(&dirty, random, &rays),
                &mut || timed(&huge, random, &rays),
                &mut || timed(&dirty, random, &bad_rays),
            ],
        );
        let mode = if robust { "robust" } else { "default" };
        let inputs = ["NaN/inf vertices, bad indices", "a triangle of 1e38", "invalid rays"];
        for (i, input) in inputs.iter().enumerate() {
            // The hostile run's time over the clean run's: the clean one's speed over its.
            let slowdown = rounds.median_ratio(0, i + 1);
            let _ = writeln!(table, "| {mode} | {input} | {slowdown:.2} | {MAX_SLOWDOWN} |");
        }
    }
}

fn main() {
    if !setup::measuring() {
        return;
    }
    let mut table = String::new();
    let _ = writeln!(table, "## The cost of robustness: single-thread, Rust API\n");
    let _ = writeln!(
        table,
        "Machine: {}. Date: {}. Command: `cargo bench --bench robust`. Medians of {ROUNDS} rounds alternating \
         the contenders (on-CPU clock).\n",
        setup::machine(),
        setup::now()
    );
    let _ = writeln!(
        table,
        "| scene | kind | rays | default Mrays/s | robust scalar Mrays/s | robust Mrays/s ({}) | robust/default |",
        Isa::best()
    );
    let _ = writeln!(table, "|---|---|---:|---:|---:|---:|---:|");
    for name in setup::scenes(&DEFAULT_SCENES) {
        robust_mode_rows(&name, &mut table);
    }
    let _ = writeln!(
        table,
        "\nHostile input on the bunny ({HOSTILE_RAY_COUNT} random rays; invalid rays through the poisoned \
         bunny): time over the clean run's in the same round.\n"
    );
    let _ = writeln!(table, "| mode | input | time / clean time | at most |");
    let _ = writeln!(table, "|---|---|---:|---:|");
    hostile_rows(&mut table);
    println!("\n{table}");
    setup::write_summary(SUMMARY_FILE, &table);
}
