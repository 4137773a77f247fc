//! The cost of robust mode: Mrays/s of default and robust mode per scene and ray kind,
//! single-threaded, through the Rust API (best of 3 passes), robust mode both on the default
//! (SIMD, 1:W watertight) path and on the scalar watertight path. A measurement, not a check:
//! ignored in the normal suite; run with
//! `cargo test --release --test robust_cost -- --ignored --nocapture` (`KDRT_BENCH_SCENES`
//! picks the scenes, default `sponza,sibenik,bunny,dragon`). Prints a Markdown table.

mod robust_support;

use kdrt::workload::{self, DIFFUSE_SEED, RANDOM_SEED, RayKind, View};
use kdrt::{CommittedScene, Hit, Isa, Ray, Scene, TriangleMesh};
use robust_support::commit;
use std::time::Instant;

fn mrays(scene: &CommittedScene, kind: RayKind, rays: &[Ray]) -> f64 {
    let best = (0..3)
        .map(|_| {
            let start = Instant::now();
            let n = if kind.is_occlusion() {
                rays.iter().filter(|r| scene.occluded(r)).count()
            } else {
                rays.iter().filter(|r| scene.intersect(r).is_some()).count()
            };
            std::hint::black_box(n);
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    rays.len() as f64 / best / 1e6
}

/// `mesh` committed in robust mode on the scalar path.
fn commit_robust_scalar(mesh: &TriangleMesh) -> CommittedScene {
    let mut scene = Scene::new();
    scene.set_robust(true);
    scene.set_isa(Isa::Scalar).expect("the scalar path runs everywhere");
    scene.attach(mesh.clone());
    scene.commit().expect("the scene builds")
}

#[test]
#[ignore = "a measurement; run with --ignored --nocapture"]
fn robust_mode_cost() {
    let names = std::env::var("KDRT_BENCH_SCENES").unwrap_or_else(|_| "sponza,sibenik,bunny,dragon".into());
    println!(
        "| scene | kind | rays | default Mrays/s | robust scalar Mrays/s | robust Mrays/s ({}) | robust/default |",
        Isa::best()
    );
    println!("|---|---|---:|---:|---:|---:|---:|");
    for name in names.split(',') {
        let mesh = workload::load_scene(name).unwrap();
        let (fast, robust, scalar) = (commit(&mesh, false), commit(&mesh, true), commit_robust_scalar(&mesh));
        let view = View::for_scene(name, &mesh);
        let primaries = workload::primary_rays(&view);
        let hits: Vec<Option<Hit>> = primaries.iter().map(|r| fast.intersect(r)).collect();
        let (min, max) = workload::mesh_bounds(&mesh).unwrap();
        let kinds = [
            (RayKind::Shadow, workload::shadow_rays(&primaries, &hits, view.light)),
            (RayKind::Diffuse, workload::diffuse_rays(&primaries, &hits, DIFFUSE_SEED)),
            (RayKind::Random, workload::random_rays(min, max, 262_144, RANDOM_SEED)),
            (RayKind::Primary, primaries),
        ];
        for (kind, rays) in &kinds {
            let (a, s) = (mrays(&fast, *kind, rays), mrays(&scalar, *kind, rays));
            let b = mrays(&robust, *kind, rays);
            println!("| {name} | {} | {} | {a:.2} | {s:.2} | {b:.2} | {:.2} |", kind.name(), rays.len(), b / a);
        }
    }
}
