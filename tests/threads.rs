//! A committed scene answers queries from many threads at once, through the C API, exactly as
//! it answers them from one.

mod common;

use common::capi::committed_scene;
use kdrt::Ray;
use kdrt::capi::*;
use kdrt::workload::{RANDOM_SEED, View, load_scene, primary_rays, random_rays};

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
    let scene = SharedScene(committed_scene(device, &mesh));
    let bounds = kdrt::workload::mesh_bounds(&mesh).unwrap();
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
