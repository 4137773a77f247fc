//! A committed scene answers queries from many threads at once, through the C API, exactly as
//! it answers them from one.

mod common;

use common::capi::committed_scene;
use kdrt::Ray;
use kdrt::capi::*;
use kdrt_cli::workload::{RANDOM_SEED, View, load_scene, primary_rays, random_rays};

const THREADS: usize = 4;

fn trace(scene: KDRTScene, rays: &[Ray]) -> Vec<KDRTRayHit> {
    rays.iter()
        .map(|r| {
            let ray = KDRTRay {
                org_x: r.origin.x,
                org_y: r.origin.y,
                org_z: r.origin.z,
                tnear: r.tnear,
                dir_x: r.direction.x,
                dir_y: r.direction.y,
                dir_z: r.direction.z,
                tfar: r.tfar,
                mask: u32::MAX,
                ..KDRTRay::default()
            };
            let hit = KDRTHit { geomID: u32::MAX, ..KDRTHit::default() };
            let mut rayhit = KDRTRayHit { ray, hit };
            // SAFETY: a live committed scene and a valid, aligned ray/hit.
            unsafe { kdrtIntersect1(scene, std::ptr::null_mut(), &mut rayhit) };
            rayhit
        })
        .collect()
}

/// The scene handle, sent to worker threads: kdrt promises committed scenes are thread-safe.
#[derive(Clone, Copy)]
struct SharedScene(KDRTScene);
// SAFETY: queries on a committed scene are thread-safe (the C API's contract), and the handle
// outlives the scope the threads run in.
unsafe impl Send for SharedScene {}
// SAFETY: as above.
unsafe impl Sync for SharedScene {}

impl SharedScene {
    /// The handle (a method, so closures capture the whole `Send` wrapper).
    fn get(self) -> KDRTScene {
        self.0
    }
}

#[test]
fn four_threads_answer_as_one() {
    let mesh = load_scene("bunny").unwrap();
    let view = View::for_scene("bunny", &mesh);
    // SAFETY: NULL config is allowed.
    let device = unsafe { kdrtNewDevice(std::ptr::null()) };
    // SAFETY: the device made above, live.
    let scene = SharedScene(unsafe { committed_scene(device, &mesh) });
    let bounds = kdrt_cli::workload::mesh_bounds(&mesh).unwrap();
    let mut rays = primary_rays(&view);
    rays.extend(random_rays(bounds.0, bounds.1, 100_000, RANDOM_SEED));

    let alone = trace(scene.0, &rays);
    let chunk = rays.len().div_ceil(THREADS);
    let together: Vec<KDRTRayHit> = std::thread::scope(|s| {
        let workers: Vec<_> = rays.chunks(chunk).map(|part| s.spawn(move || trace(scene.get(), part))).collect();
        workers.into_iter().flat_map(|w| w.join().unwrap()).collect()
    });
    assert_eq!(alone.len(), together.len());
    let hits = alone.iter().filter(|h| h.hit.geomID != u32::MAX).count();
    assert!(hits > rays.len() / 10, "too few hits ({hits}) to mean anything");
    for (i, (a, b)) in alone.iter().zip(&together).enumerate() {
        assert_eq!(a, b, "ray {i} differs between one thread and {THREADS}");
    }
    // SAFETY: handles are released once, after all use.
    unsafe {
        kdrtReleaseScene(scene.0);
        kdrtReleaseDevice(device);
        assert_eq!(kdrtGetDeviceError(std::ptr::null_mut()), KDRTError::KDRT_ERROR_NONE);
    }
}

/// Threads that query while another thread commits the same scene again and again see one
/// commit or the other, whole: every answer is the geometry's hit or, while it is disabled, a
/// miss, and nothing crashes.
#[test]
fn queries_during_commits_see_one_commit_or_the_other() {
    /// Commits the main thread makes while the workers query.
    const COMMITS: usize = 16;
    let mesh = load_scene("bunny").unwrap();
    let view = View::for_scene("bunny", &mesh).with_size(64, 48);
    let rays = primary_rays(&view);
    // SAFETY: NULL config is allowed.
    let device = unsafe { kdrtNewDevice(std::ptr::null()) };
    // SAFETY: the device made above, live.
    let scene = SharedScene(unsafe { committed_scene(device, &mesh) });
    let enabled = trace(scene.get(), &rays);
    let hits = enabled.iter().filter(|h| h.hit.geomID != u32::MAX).count();
    assert!(hits > rays.len() / 10, "too few hits ({hits}) to mean anything");
    let done = std::sync::atomic::AtomicBool::new(false);
    let seen_hits: usize = std::thread::scope(|s| {
        let workers: Vec<_> = (0..THREADS)
            .map(|_| {
                let (enabled, done, rays) = (&enabled, &done, &rays);
                s.spawn(move || {
                    let mut seen_hits = 0;
                    // One more pass after the last commit (which enables the geometry).
                    let mut last = false;
                    while !last {
                        last = done.load(std::sync::atomic::Ordering::Acquire);
                        for (i, got) in trace(scene.get(), rays).iter().enumerate() {
                            let miss = got.hit.geomID == u32::MAX && got.ray.tfar == rays[i].tfar;
                            assert!(miss || *got == enabled[i], "ray {i}: an answer of neither commit");
                            seen_hits += usize::from(!miss && enabled[i].hit.geomID != u32::MAX);
                        }
                    }
                    seen_hits
                })
            })
            .collect();
        // SAFETY: the scene and its geometry 0 are live; commits may race queries (the contract).
        unsafe {
            let geometry = kdrtGetGeometry(scene.get(), 0);
            for commit in 0..COMMITS {
                if commit % 2 == 0 {
                    kdrtDisableGeometry(geometry);
                } else {
                    kdrtEnableGeometry(geometry);
                }
                kdrtCommitScene(scene.get());
            }
        }
        done.store(true, std::sync::atomic::Ordering::Release);
        workers.into_iter().map(|w| w.join().unwrap()).sum()
    });
    assert!(seen_hits >= THREADS * hits, "each worker's last pass sees the last commit's hits");
    // SAFETY: handles are released once, after all use.
    unsafe {
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE);
        kdrtReleaseScene(scene.0);
        kdrtReleaseDevice(device);
    }
}
