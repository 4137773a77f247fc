//! Packets walking the kd-tree together (N:1, `CommittedScene::intersect_packet`) against the
//! same rays traced lane after lane (`CommittedScene::intersect`), through the Rust API on one
//! thread: the measurement behind the C API's choice to walk packets of every width together.
//!
//! The rays are each scene's primary rays (its standard view) cut into tiles of 2 x 2, 4 x 2 and
//! 4 x 4 pixels, every lane active. Criterion's groups are `<scene>/<tile>` with benchmarks
//! `together` and `lane_by_lane` (throughput in rays); a summary follows, each figure the best
//! of [`SUMMARY_PASSES`] full passes, and the run panics unless both ways find the same hits.
//! `KDRT_BENCH_SCENES=sponza,bunny` picks the scenes (default: sponza, sibenik, bunny).
//!
//! Run with `cargo bench --bench walk`.

mod setup;

use criterion::{Criterion, SamplingMode, Throughput};
use kdrt::{CommittedScene, Ray, Scene};
use kdrt_cli::workload::{self, View};
use std::time::{Duration, Instant};

/// Scenes measured when `KDRT_BENCH_SCENES` is not set.
const DEFAULT_SCENES: [&str; 3] = ["sponza", "sibenik", "bunny"];
/// The summary's figures are the best of this many full passes.
const SUMMARY_PASSES: usize = 3;
/// Criterion samples per benchmark (its minimum).
const SAMPLE_SIZE: usize = 10;

/// The rays of `rays` (an image `width` pixels wide, row after row) in tiles of `tile_width`
/// by `P / tile_width` pixels; rows and columns that do not fill a tile are left out.
fn tiles<const P: usize>(rays: &[Ray], width: usize, tile_width: usize) -> Vec<[Ray; P]> {
    let tile_height = P / tile_width;
    let height = rays.len() / width;
    let mut out = Vec::new();
    for y in (0..height - height % tile_height).step_by(tile_height) {
        for x in (0..width - width % tile_width).step_by(tile_width) {
            out.push(std::array::from_fn(|i| rays[(y + i / tile_width) * width + x + i % tile_width]));
        }
    }
    out
}

/// Hits found by walking each tile together.
fn together<const P: usize>(scene: &CommittedScene, tiles: &[[Ray; P]]) -> usize {
    let all = u32::MAX >> (32 - P);
    tiles.iter().map(|t| scene.intersect_packet(t, all).iter().filter(|h| h.is_some()).count()).sum()
}

/// Hits found by tracing each lane alone.
fn lane_by_lane<const P: usize>(scene: &CommittedScene, tiles: &[[Ray; P]]) -> usize {
    tiles.iter().flatten().filter(|r| scene.intersect(r).is_some()).count()
}

/// Mrays/s of `pass` over `rays` rays, the best of [`SUMMARY_PASSES`].
fn best_mrays(rays: usize, mut pass: impl FnMut() -> usize) -> f64 {
    let best = (0..SUMMARY_PASSES)
        .map(|_| {
            let start = Instant::now();
            std::hint::black_box(pass());
            start.elapsed()
        })
        .min()
        .unwrap_or(Duration::MAX);
    rays as f64 / best.as_secs_f64() / 1e6
}

/// Benchmarks and summarises one scene and tile shape; returns the summary row.
fn measure<const P: usize>(
    c: &mut Criterion,
    name: &str,
    scene: &CommittedScene,
    view: &View,
    tile_width: usize,
) -> String {
    let tiles = tiles::<P>(&workload::primary_rays(view), view.width as usize, tile_width);
    let rays = tiles.len() * P;
    assert_eq!(together(scene, &tiles), lane_by_lane(scene, &tiles), "{name}: the two ways disagree");
    let tile = format!("{tile_width}x{}", P / tile_width);
    let mut group = c.benchmark_group(format!("{name}/{tile}"));
    group.sample_size(SAMPLE_SIZE).sampling_mode(SamplingMode::Flat).throughput(Throughput::Elements(rays as u64));
    group.bench_function("together", |b| b.iter(|| together(scene, &tiles)));
    group.bench_function("lane_by_lane", |b| b.iter(|| lane_by_lane(scene, &tiles)));
    group.finish();
    let (walked, alone) =
        (best_mrays(rays, || together(scene, &tiles)), best_mrays(rays, || lane_by_lane(scene, &tiles)));
    format!("| {name} | {tile} | {rays} | {walked:.2} | {alone:.2} | {:.2} |", walked / alone)
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();
    let names = setup::scenes(&DEFAULT_SCENES);
    let mut rows = Vec::new();
    for name in &names {
        let mesh = workload::load_scene(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut scene = Scene::new();
        scene.attach(mesh.clone());
        let scene = scene.commit().expect("the scene builds");
        let view = View::for_scene(name, &mesh);
        rows.push(measure::<4>(&mut criterion, name, &scene, &view, 2));
        rows.push(measure::<8>(&mut criterion, name, &scene, &view, 4));
        rows.push(measure::<16>(&mut criterion, name, &scene, &view, 4));
    }
    criterion.final_summary();
    println!("\nMachine: {}. Date: {}. Command: `cargo bench --bench walk`.", setup::machine(), setup::now());
    println!("\n| scene | tile | rays | together Mrays/s | lane by lane Mrays/s | ratio |");
    println!("|---|---|---:|---:|---:|---:|");
    for row in rows {
        println!("{row}");
    }
}
