//! Commits built on 1, 2 and 4 threads, and on the calling thread alone, give the same tree
//! bit for bit (nodes, leaf data) on every shared scene at every preset, and answer every ray
//! alike; a device's `threads=N` starts a pool of exactly N threads.

use kdrt::capi::*;
use kdrt::{BuildQuality, BuildThreads, CommittedScene, Scene, TriangleMesh};
use kdrt_cli::workload::{RANDOM_SEED, load_scene, mesh_bounds, random_rays};
use std::ffi::CString;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How long a released device's threads get to end.
const SETTLE: Duration = Duration::from_secs(2);

/// The thread settings compared: the calling thread, and pools of 1, 2 and 4 threads.
fn settings() -> Vec<(String, BuildThreads)> {
    let mut all = vec![("calling thread".to_string(), BuildThreads::Calling)];
    for n in [1, 2, 4] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("a pool starts");
        all.push((format!("{n} threads"), BuildThreads::Pool(Arc::new(pool))));
    }
    all
}

fn commit(mesh: &TriangleMesh, quality: BuildQuality, threads: BuildThreads) -> CommittedScene {
    let mut scene = Scene::new();
    scene.set_build_quality(quality);
    scene.set_threads(threads);
    scene.attach(mesh.clone());
    scene.commit().expect("the scene commits")
}

fn check(name: &str, qualities: &[BuildQuality]) {
    let mesh = load_scene(name).expect("the scene loads");
    let (min, max) = mesh_bounds(&mesh).unwrap();
    let rays = random_rays(min, max, 2048, RANDOM_SEED);
    for &quality in qualities {
        let mut reference: Option<CommittedScene> = None;
        for (label, threads) in settings() {
            let built = commit(&mesh, quality, threads);
            let Some(first) = &reference else {
                reference = Some(built);
                continue;
            };
            assert_eq!(built.tree().nodes, first.tree().nodes, "{name} {quality:?}: nodes on {label}");
            assert_eq!(built.tree().bounds, first.tree().bounds, "{name} {quality:?}: bounds on {label}");
            assert_eq!(built.stats().references, first.stats().references, "{name} {quality:?} on {label}");
            assert_eq!(built.bytes(), first.bytes(), "{name} {quality:?}: leaf data on {label}");
            for ray in &rays {
                assert_eq!(built.intersect(ray), first.intersect(ray), "{name} {quality:?} on {label}: {ray:?}");
            }
        }
    }
}

#[test]
fn the_small_scenes_build_the_same_trees_on_any_number_of_threads() {
    for name in ["cornell_box", "bunny"] {
        check(name, &[BuildQuality::Low, BuildQuality::Medium, BuildQuality::High]);
    }
}

#[test]
fn sponza_and_sibenik_build_the_same_trees_on_any_number_of_threads() {
    for name in ["sponza", "sibenik"] {
        check(name, &[BuildQuality::Low, BuildQuality::Medium]);
    }
}

#[test]
fn the_dragon_builds_the_same_trees_on_any_number_of_threads() {
    check("dragon", &[BuildQuality::Low, BuildQuality::Medium]);
}

/// The threads of this process.
fn thread_count() -> usize {
    std::fs::read_dir("/proc/self/task").expect("/proc/self/task lists the threads").count()
}

/// How many threads making a device with `config` starts: the smallest rise over several
/// tries, as other tests of this binary may start threads of their own meanwhile.
fn threads_started(config: &str) -> i64 {
    let config = CString::new(config).unwrap();
    (0..5)
        .map(|_| {
            let before = thread_count();
            // SAFETY: a NUL-terminated configuration; the device is released once.
            let device = unsafe { kdrtNewDevice(config.as_ptr()) };
            assert!(!device.is_null(), "{config:?}");
            let after = thread_count();
            // SAFETY: as above.
            unsafe { kdrtReleaseDevice(device) };
            // A released pool's threads end on their own: wait for them before the next try.
            let deadline = Instant::now() + SETTLE;
            while thread_count() > before && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(5));
            }
            after as i64 - before as i64
        })
        .min()
        .unwrap()
}

#[test]
fn a_device_starts_exactly_the_threads_it_is_asked_for() {
    assert_eq!(threads_started("threads=3"), 3, "threads=3 starts a pool of 3 threads");
    assert_eq!(threads_started("threads=1"), 0, "threads=1 builds on the committing thread");
}
