//! Hostile values: no crash, no hang, the documented answer.
//!
//! Proves that vertices of NaN and infinity and out-of-range indices leave their triangles out
//! (the rest of the scene answers exactly as without them), that vertices of 1e38 are kept and
//! traced (a huge triangle is hit where brute force says), and that rays with NaN or infinite
//! components, a zero direction, `tnear < 0`, `tnear > tfar` or `tfar` NaN miss (README:
//! "invalid rays miss") and are not blocked, in both modes. What these inputs cost in time
//! (none should run much slower than the clean scene) is measured by `cargo bench --bench
//! robust`, not asserted here: a test asserts behaviour, never time.

mod common;

use common::reference::hit_f64;
use common::robust::{commit, hostile_rays, huge_triangle, poisoned};
use glam::Vec3;
use kdrt::{Ray, TriangleMesh};
use kdrt_cli::workload::{self, SplitMix64};

#[test]
fn hostile_vertices_and_rays_get_the_documented_answer() {
    let mesh = workload::load_scene("bunny").unwrap();
    let (min, max) = workload::mesh_bounds(&mesh).unwrap();
    let rays = workload::random_rays(min, max, 20_000, 5);
    let mut rng = SplitMix64::new(9);
    let bad_rays = hostile_rays(&mut rng, 20_000);
    for robust in [false, true] {
        let clean = commit(&mesh, robust);
        let dirty = commit(&poisoned(&mesh), robust);
        assert_eq!(dirty.stats().triangles, clean.stats().triangles, "hostile triangles are left out");
        for r in &rays {
            assert_eq!(clean.intersect(r), dirty.intersect(r), "{r:?}");
        }
        for r in &bad_rays {
            assert!(dirty.intersect(r).is_none() && !dirty.occluded(r), "invalid ray {r:?} hit");
        }
    }
}

/// A triangle with vertices of 1e38 beside the bunny is traced (its cost in time is measured by
/// `cargo bench --bench robust`; the builder's areas are computed in f64, so they do not
/// overflow). Robust mode hits the huge triangle wherever it should: the watertight test's
/// f32 products overflow there, so it takes its f64 path, whose plane-equation distance does
/// not cancel (see src/robust/f64.rs). Default mode's f32 test could not (the
/// normal `cross(e1, e2)` of edges near 1e38 overflows; Embree drops vertices beyond 1.8e18
/// outright), so in default mode a triangle with coordinates beyond 2^42 is kept out of the
/// tree and tested beside it with the watertight test (the rest of the scene keeps the fast
/// test): both modes are held to the same answers and the same speed bound.
#[test]
fn vertices_of_1e38_are_traced() {
    let mesh = workload::load_scene("bunny").unwrap();
    let (min, max) = workload::mesh_bounds(&mesh).unwrap();
    let rays = workload::random_rays(min, max, 20_000, 6);
    let (big, huge) = huge_triangle(&mesh);
    for robust in [false, true] {
        let clean = commit(&mesh, robust);
        let scene = commit(&big, robust);
        let mut wrong = 0;
        for r in &rays {
            let plane = hit_f64(r.origin.as_dvec3(), r.direction.as_dvec3(), &huge, 0.0, f64::INFINITY);
            let want = match (clean.intersect(r), plane) {
                (Some(h), Some(t)) if (h.t as f64) < t => Some(h.prim_id),
                (_, Some(_)) => Some(mesh.indices.len() as u32),
                (h, None) => h.map(|h| h.prim_id),
            };
            wrong += (scene.intersect(r).map(|h| h.prim_id) != want) as usize;
        }
        // Packets see the huge triangle too: each lane answers as its single ray does.
        for chunk in rays.chunks_exact(8).take(500) {
            let packet: [kdrt::Ray; 8] = std::array::from_fn(|i| chunk[i]);
            let together = scene.intersect_packet(&packet, 0xff).map(|h| h.map(|h| h.prim_id));
            assert_eq!(together, packet.map(|r| scene.intersect(&r).map(|h| h.prim_id)), "robust {robust}");
        }
        println!("robust {robust}: 1e38 triangle: {wrong} of {} rays wrong", rays.len());
        assert_eq!(scene.is_robust(), robust, "one huge triangle does not make the scene robust");
        assert!(wrong as f64 <= 1e-4 * rays.len() as f64, "robust {robust}: {wrong} wrong");
    }
}

/// A tiny model beside one huge triangle: the huge one is kept out of the tree and the rest of
/// the scene is too small for the default test, so the commit turns robust; the huge triangle
/// is still hit, in both modes, by single rays and packets.
#[test]
fn a_huge_triangle_beside_a_tiny_model_is_still_hit() {
    let s = 2f32.powi(-60);
    let mut positions = vec![[0.0, 0.0, 0.0], [s, 0.0, 0.0], [0.0, s, 0.0]];
    positions.extend([[-1e38, -1e38, -1.0], [1e38, -1e38, -1.0], [0.0, 1e38, -1.0]]);
    let mesh = TriangleMesh::new(positions, vec![[0, 1, 2], [3, 4, 5]]);
    let tiny_hit = Ray::segment(Vec3::new(s / 4.0, s / 4.0, 1.0), Vec3::NEG_Z, 0.0, f32::INFINITY);
    let huge_hit = Ray::segment(Vec3::new(5.0, 5.0, 1.0), Vec3::NEG_Z, 0.0, f32::INFINITY);
    for robust in [false, true] {
        let scene = commit(&mesh, robust);
        assert!(scene.is_robust(), "robust {robust}: a scene this small is committed robust");
        assert_eq!(scene.intersect(&tiny_hit).map(|h| h.prim_id), Some(0), "robust {robust}");
        let hit = scene.intersect(&huge_hit).expect("the huge triangle is hit");
        assert_eq!((hit.prim_id, hit.t), (1, 2.0), "robust {robust}");
        assert!(scene.occluded(&huge_hit), "robust {robust}");
        let packet = scene.intersect_packet(&[huge_hit, tiny_hit, huge_hit, tiny_hit], 0b1111);
        assert_eq!(packet.map(|h| h.map(|h| h.prim_id)), [Some(1), Some(0), Some(1), Some(0)], "robust {robust}");
    }
}
