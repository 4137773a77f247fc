//! Every leaf-test path answers exactly what the scalar reference answers, ray by ray and bit
//! for bit, on every shared scene and the four ray kinds, for closest-hit and any-hit queries:
//! in the default mode, and in robust mode (the 1:W watertight test against the scalar one).

use kdrt::{CommittedScene, Hit, Isa, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{self, DIFFUSE_SEED, RANDOM_SEED, View};

/// Image size of the primary rays (the shadow and diffuse rays start from their hits).
const WIDTH: u32 = 320;
/// See [`WIDTH`].
const HEIGHT: u32 = 240;
/// Random rays per scene.
const RANDOM_RAYS: usize = 50_000;

/// A hit as bits, so that `-0.0` and `0.0` differ and equality is exact.
fn key(hit: Option<Hit>) -> Option<[u32; 8]> {
    hit.map(|h| {
        let f = |x: f32| x.to_bits();
        [f(h.t), f(h.u), f(h.v), f(h.ng.x), f(h.ng.y), f(h.ng.z), h.geom_id, h.prim_id]
    })
}

/// `mesh` committed for `isa`, in robust mode when `robust`.
fn commit(mesh: &TriangleMesh, isa: Isa, robust: bool) -> CommittedScene {
    let mut scene = Scene::new();
    scene.set_robust(robust);
    scene.attach(mesh.clone());
    scene.set_isa(isa).expect("the path is supported");
    let committed = scene.commit().expect("the scene builds");
    assert_eq!(committed.isa(), isa);
    assert_eq!(committed.is_robust(), robust);
    committed
}

/// The rays of the four kinds for scene `name`, with hits found by `reference`.
fn rays(name: &str, mesh: &TriangleMesh, reference: &CommittedScene) -> Vec<(&'static str, Vec<Ray>)> {
    let view = View::for_scene(name, mesh).with_size(WIDTH, HEIGHT);
    let primaries = workload::primary_rays(&view);
    let hits: Vec<Option<Hit>> = primaries.iter().map(|r| reference.intersect(r)).collect();
    let (min, max) = workload::mesh_bounds(mesh).expect("the scene has vertices");
    vec![
        ("shadow", workload::shadow_rays(&primaries, &hits, view.light)),
        ("diffuse", workload::diffuse_rays(&primaries, &hits, DIFFUSE_SEED)),
        ("random", workload::random_rays(min, max, RANDOM_RAYS, RANDOM_SEED)),
        ("primary", primaries),
    ]
}

/// Every supported path of the mode `robust` answers as that mode's scalar path on every
/// scene, ray kind and query.
fn every_path_matches_the_scalar_path(robust: bool) {
    let paths = kdrt_support::isa::kdrt_paths();
    assert!(paths.contains(&Isa::Portable) && paths.contains(&Isa::Scalar));
    #[cfg(target_arch = "x86_64")]
    assert!(paths.contains(&Isa::Sse42), "every x86-64 CPU this runs on has SSE4.2");
    let mode = if robust { "robust" } else { "default" };
    for name in workload::SCENE_NAMES {
        let mesh = workload::load_scene(name).expect("the scene loads");
        let reference = commit(&mesh, Isa::Scalar, robust);
        let kinds = rays(name, &mesh, &reference);
        let expected: Vec<(Vec<_>, Vec<bool>)> = kinds
            .iter()
            .map(|(_, rays)| {
                (
                    rays.iter().map(|r| key(reference.intersect(r))).collect(),
                    rays.iter().map(|r| reference.occluded(r)).collect(),
                )
            })
            .collect();
        for &isa in paths.iter().filter(|&&isa| isa != Isa::Scalar) {
            let scene = commit(&mesh, isa, robust);
            for ((kind, rays), (hits, blocked)) in kinds.iter().zip(&expected) {
                let mut hit_count = 0;
                for (i, ray) in rays.iter().enumerate() {
                    let hit = key(scene.intersect(ray));
                    assert_eq!(hit, hits[i], "{mode} {name} {kind} ray {i}: {isa} closest hit differs from scalar");
                    assert_eq!(
                        scene.occluded(ray),
                        blocked[i],
                        "{mode} {name} {kind} ray {i}: {isa} occlusion differs"
                    );
                    hit_count += usize::from(hit.is_some());
                }
                assert!(hit_count > 0 || rays.is_empty(), "{name} {kind}: no ray hit, the test proves nothing");
            }
        }
    }
}

#[test]
fn every_path_matches_the_scalar_reference_on_every_scene() {
    every_path_matches_the_scalar_path(false);
}

#[test]
fn every_robust_path_matches_the_scalar_watertight_test_on_every_scene() {
    every_path_matches_the_scalar_path(true);
}

/// Packets of `P` consecutive rays, with lanes dropped at random, traced together: each active
/// lane gets exactly the scalar answer, each inactive lane none.
fn check_packets<const P: usize>(scene: &CommittedScene, rays: &[Ray], hits: &[Option<[u32; 8]>], blocked: &[bool]) {
    let mut rng = workload::SplitMix64::new(P as u64);
    for (chunk, start) in rays.chunks_exact(P).zip((0..).step_by(P)) {
        let packet: &[Ray; P] = chunk.try_into().unwrap();
        let lanes = (rng.next_u64() as u32 | rng.next_u64() as u32) & (u32::MAX >> (32 - P));
        let got = scene.intersect_packet(packet, lanes);
        let got_blocked = scene.occluded_packet(packet, lanes);
        for i in 0..P {
            let active = lanes & (1 << i) != 0;
            let want = if active { hits[start + i] } else { None };
            assert_eq!(key(got[i]), want, "ray {}: packet of {P}, lane {i}, closest hit", start + i);
            let want = active && blocked[start + i];
            assert_eq!(got_blocked & (1 << i) != 0, want, "ray {}: packet of {P}, lane {i}, occlusion", start + i);
        }
    }
}

/// Packets on every supported path of the mode `robust` answer as that mode's scalar path
/// answers each ray.
fn packets_match_the_scalar_path(robust: bool) {
    for name in workload::SCENE_NAMES {
        let mesh = workload::load_scene(name).expect("the scene loads");
        let reference = commit(&mesh, Isa::Scalar, robust);
        let kinds = rays(name, &mesh, &reference);
        for isa in kdrt_support::isa::kdrt_paths() {
            let scene = commit(&mesh, isa, robust);
            for (_, rays) in &kinds {
                let hits: Vec<_> = rays.iter().map(|r| key(reference.intersect(r))).collect();
                let blocked: Vec<bool> = rays.iter().map(|r| reference.occluded(r)).collect();
                check_packets::<4>(&scene, rays, &hits, &blocked);
                check_packets::<8>(&scene, rays, &hits, &blocked);
                check_packets::<16>(&scene, rays, &hits, &blocked);
            }
        }
    }
}

#[test]
fn packets_match_the_scalar_reference_on_every_scene() {
    packets_match_the_scalar_path(false);
}

#[test]
fn robust_packets_match_the_scalar_watertight_test_on_every_scene() {
    packets_match_the_scalar_path(true);
}

#[test]
fn the_default_path_is_the_best_supported() {
    assert_eq!(Scene::new().isa(), Isa::best());
    let mut scene = Scene::new();
    scene.attach(TriangleMesh::new(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]]));
    assert_eq!(scene.commit().unwrap().isa(), Isa::best());
    for isa in Isa::ALL {
        assert_eq!(scene.set_isa(isa).is_ok(), isa.is_supported(), "{isa}");
    }
}
