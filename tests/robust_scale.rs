//! Scale and translation: the answers do not depend on where or how big the scene is.
//!
//! Proves, for each shared scene but the dragon (left out to keep the test short; it is the
//! slowest to build five times), in robust mode, that scaled by 2^-66, 2^-33, 2^33 and 2^66
//! (exact in `f32`), with the rays scaled alike, at least 99.99% of 20,000 rays (random and
//! primary) hit the same triangle as in the unscaled scene, or one at the same distance
//! (coincident faces), or miss in both; and translated by
//! 1e4 times its size, at least 99.99% of 4,000 rays agree with a double-precision brute-force
//! answer on the stored (translated, rounded) geometry. Default mode is held to the same
//! targets when scaled (at 2^+-66, beyond its `f32` range, the commit chooses robust mode, as
//! the scenes report); its translated figures are printed.

mod common;

use common::reference::{agrees, closest_hit_f64, valid_triangles};
use common::robust::commit;
use glam::Vec3;
use kdrt::{CommittedScene, Ray, TriangleMesh};
use kdrt_cli::workload::{self, View};

const SCENES: [&str; 4] = ["cornell_box", "bunny", "sponza", "sibenik"];
const MIN_AGREEMENT: f64 = 0.9999;

fn scaled(mesh: &TriangleMesh, s: f32, shift: Vec3) -> TriangleMesh {
    let positions = mesh.positions.iter().map(|p| (Vec3::from(*p) * s + shift).to_array()).collect();
    TriangleMesh::new(positions, mesh.indices.clone())
}

fn sample_rays(name: &str, mesh: &TriangleMesh, n: usize) -> Vec<Ray> {
    let (min, max) = workload::mesh_bounds(mesh).unwrap();
    let mut rays = workload::random_rays(min, max, n / 2, 11);
    let view = View::for_scene(name, mesh).with_size(100, n as u32 / 200);
    rays.extend(workload::primary_rays(&view));
    rays
}

fn prims(scene: &CommittedScene, rays: &[Ray]) -> Vec<Option<(f32, u32)>> {
    rays.iter().map(|r| scene.intersect(r).map(|h| (h.t, h.prim_id))).collect()
}

/// The same triangle, or (a tie between coincident faces, as the Cornell box has) another one
/// at the same distance.
fn same(a: &Option<(f32, u32)>, b: &Option<(f32, u32)>) -> bool {
    agrees(*a, b.map(|(t, p)| (t as f64, p)))
}

#[test]
fn scaled_scenes_hit_the_same_triangles() {
    for name in SCENES {
        let mesh = workload::load_scene(name).unwrap();
        let rays = sample_rays(name, &mesh, 20_000);
        for robust in [true, false] {
            let reference = prims(&commit(&mesh, robust), &rays);
            for e in [-66, -33, 33, 66] {
                let s = 2f32.powi(e);
                let scene = commit(&scaled(&mesh, s, Vec3::ZERO), robust);
                // Beyond the default test's f32 range (it agreed on 8% to 54% of the rays at
                // 2^+-66 before), the commit chooses robust mode itself.
                assert_eq!(scene.is_robust(), robust || e.abs() > 33, "{name} x 2^{e}: the mode chosen");
                let moved: Vec<Ray> =
                    rays.iter().map(|r| Ray::segment(r.origin * s, r.direction * s, r.tnear, r.tfar)).collect();
                let same = prims(&scene, &moved).iter().zip(&reference).filter(|(a, b)| same(a, b)).count();
                let fraction = same as f64 / rays.len() as f64;
                println!(
                    "{name} x 2^{e} (robust {robust}): {:.4}% of {} rays hit the same",
                    100.0 * fraction,
                    rays.len()
                );
                assert!(fraction >= MIN_AGREEMENT, "{name} x 2^{e} (robust {robust}): {fraction}");
            }
        }
    }
}

#[test]
fn translated_scenes_agree_with_double_precision() {
    let mut worst = 1.0f64;
    for name in SCENES {
        let mesh = workload::load_scene(name).unwrap();
        let (min, max) = workload::mesh_bounds(&mesh).unwrap();
        let shift = Vec3::splat((max - min).max_element() * 1e4);
        let rays = sample_rays(name, &mesh, 4_000);
        let moved_mesh = scaled(&mesh, 1.0, shift);
        let tris = valid_triangles(&moved_mesh);
        let moved: Vec<Ray> =
            rays.iter().map(|r| Ray::segment(r.origin + shift, r.direction, r.tnear, r.tfar)).collect();
        let reference: Vec<_> = moved.iter().map(|r| closest_hit_f64(&tris, r)).collect();
        for robust in [true, false] {
            let scene = commit(&moved_mesh, robust);
            let good = moved
                .iter()
                .zip(&reference)
                .filter(|(r, want)| agrees(scene.intersect(r).map(|h| (h.t, h.prim_id)), **want))
                .count();
            let fraction = good as f64 / rays.len() as f64;
            println!(
                "{name} + {shift} (robust {robust}): {:.4}% of {} rays agree with f64",
                100.0 * fraction,
                rays.len()
            );
            if robust {
                worst = worst.min(fraction);
            }
        }
    }
    assert!(worst >= MIN_AGREEMENT, "translated, robust: only {worst} agree");
}
