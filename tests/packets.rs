//! The packet queries of the C API (`kdrtIntersect4/8/16`, `kdrtOccluded4/8/16`): every active
//! lane ends exactly as the single-ray query leaves the same ray (all fields, bit for bit), and
//! every inactive lane is left exactly as it was, with random valid masks, on real scenes and
//! with every leaf-test path; misaligned or NULL pointers are refused.

mod common;

use common::capi::committed_scene;
use kdrt::capi::*;
use kdrt::{Isa, Ray, TriangleMesh};
use kdrt_cli::workload::{self, RANDOM_SEED, SplitMix64, View};
use std::ffi::CString;

/// `KDRT_INVALID_GEOMETRY_ID`.
const INVALID: u32 = kdrt_support::constants::kdrt::INVALID_GEOMETRY_ID;

/// A device made with `config`, and a committed scene over `mesh` on it.
fn c_scene(config: &str, mesh: &TriangleMesh) -> (KDRTDevice, KDRTScene) {
    let config = CString::new(config).unwrap();
    // SAFETY: a NUL-terminated configuration string.
    let device = unsafe { kdrtNewDevice(config.as_ptr()) };
    assert!(!device.is_null(), "kdrtNewDevice({config:?}) failed");
    // SAFETY: the device made above, live.
    (device, unsafe { committed_scene(device, mesh) })
}

/// A random 32-bit pattern (any float, NaNs included) for fields the query must not touch.
fn junk(rng: &mut SplitMix64) -> u32 {
    rng.next_u64() as u32
}

/// A random valid mask: about half the lanes active (-1); the others 0 or some other non-(-1)
/// value, which must count as inactive too.
fn valid_mask<const W: usize>(rng: &mut SplitMix64) -> [i32; W] {
    std::array::from_fn(|_| match rng.next_u64() % 4 {
        0 | 1 => -1,
        2 => 0,
        _ => 1 + (rng.next_u64() % 1000) as i32,
    })
}

/// A single ray(hit) with the ray `ray` and every hit field random, as lane `i` of a packet
/// starts.
fn single(ray: &Ray, rng: &mut SplitMix64) -> KDRTRayHit {
    let f = |rng: &mut SplitMix64| f32::from_bits(junk(rng));
    let ray = KDRTRay {
        org_x: ray.origin.x,
        org_y: ray.origin.y,
        org_z: ray.origin.z,
        tnear: ray.tnear,
        dir_x: ray.direction.x,
        dir_y: ray.direction.y,
        dir_z: ray.direction.z,
        time: f(rng),
        tfar: ray.tfar,
        mask: if rng.next_u64().is_multiple_of(8) { 0 } else { u32::MAX },
        id: junk(rng),
        flags: junk(rng),
    };
    let hit = KDRTHit {
        Ng_x: f(rng),
        Ng_y: f(rng),
        Ng_z: f(rng),
        u: f(rng),
        v: f(rng),
        primID: junk(rng),
        geomID: INVALID,
        instID: [junk(rng); KDRT_MAX_INSTANCE_LEVEL_COUNT],
    };
    KDRTRayHit { ray, hit }
}

/// A single ray(hit) of pure junk, for inactive lanes.
fn junk_single(rng: &mut SplitMix64) -> KDRTRayHit {
    let f = |rng: &mut SplitMix64| f32::from_bits(junk(rng));
    let ray = Ray { origin: glam::Vec3::new(f(rng), f(rng), f(rng)), ..Ray::new(glam::Vec3::ZERO, glam::Vec3::X) };
    let mut rh = single(&ray, rng);
    (rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z, rh.ray.tnear, rh.ray.tfar) = (f(rng), f(rng), f(rng), f(rng), f(rng));
    rh.hit.geomID = junk(rng);
    rh
}

/// All fields of a single ray(hit), as bits.
fn bits(rh: &KDRTRayHit) -> Vec<u32> {
    let (r, h) = (&rh.ray, &rh.hit);
    let mut v = vec![r.org_x, r.org_y, r.org_z, r.tnear, r.dir_x, r.dir_y, r.dir_z, r.time, r.tfar]
        .into_iter()
        .map(f32::to_bits)
        .collect::<Vec<_>>();
    v.extend([r.mask, r.id, r.flags]);
    v.extend([h.Ng_x, h.Ng_y, h.Ng_z, h.u, h.v].map(f32::to_bits));
    v.extend([h.primID, h.geomID]);
    v.extend(h.instID);
    v
}

/// Packet types of one width: moving a single ray(hit) into and out of lane `i`.
macro_rules! packet_lanes {
    ($name:ident, $rayhit:ident, $w:literal) => {
        mod $name {
            use super::*;

            /// Writes `s` to lane `i` of `p`.
            pub fn put(p: &mut $rayhit, i: usize, s: &KDRTRayHit) {
                let (r, h) = (&mut p.ray, &mut p.hit);
                (r.org_x[i], r.org_y[i], r.org_z[i], r.tnear[i]) = (s.ray.org_x, s.ray.org_y, s.ray.org_z, s.ray.tnear);
                (r.dir_x[i], r.dir_y[i], r.dir_z[i], r.time[i]) = (s.ray.dir_x, s.ray.dir_y, s.ray.dir_z, s.ray.time);
                (r.tfar[i], r.mask[i], r.id[i], r.flags[i]) = (s.ray.tfar, s.ray.mask, s.ray.id, s.ray.flags);
                (h.Ng_x[i], h.Ng_y[i], h.Ng_z[i], h.u[i], h.v[i]) =
                    (s.hit.Ng_x, s.hit.Ng_y, s.hit.Ng_z, s.hit.u, s.hit.v);
                (h.primID[i], h.geomID[i]) = (s.hit.primID, s.hit.geomID);
                for (level, id) in h.instID.iter_mut().zip(s.hit.instID) {
                    level[i] = id;
                }
            }

            /// Lane `i` of `p` as a single ray(hit).
            pub fn get(p: &$rayhit, i: usize) -> KDRTRayHit {
                let (r, h) = (&p.ray, &p.hit);
                let ray = KDRTRay {
                    org_x: r.org_x[i],
                    org_y: r.org_y[i],
                    org_z: r.org_z[i],
                    tnear: r.tnear[i],
                    dir_x: r.dir_x[i],
                    dir_y: r.dir_y[i],
                    dir_z: r.dir_z[i],
                    time: r.time[i],
                    tfar: r.tfar[i],
                    mask: r.mask[i],
                    id: r.id[i],
                    flags: r.flags[i],
                };
                let hit = KDRTHit {
                    Ng_x: h.Ng_x[i],
                    Ng_y: h.Ng_y[i],
                    Ng_z: h.Ng_z[i],
                    u: h.u[i],
                    v: h.v[i],
                    primID: h.primID[i],
                    geomID: h.geomID[i],
                    instID: std::array::from_fn(|level| h.instID[level][i]),
                };
                KDRTRayHit { ray, hit }
            }

            /// A packet of zeros (every field is then set lane by lane).
            pub fn zeroed() -> $rayhit {
                // SAFETY: the packet is plain integers and floats, for which all zeros is valid.
                unsafe { std::mem::zeroed() }
            }
        }
    };
}

packet_lanes!(lanes4, KDRTRayHit4, 4);
packet_lanes!(lanes8, KDRTRayHit8, 8);
packet_lanes!(lanes16, KDRTRayHit16, 16);

/// Runs `rays` through packets of `W` (closest hit with `intersect`, else occlusion, reading
/// only the ray part as Embree's `RTCRayW`) and checks each lane against the single-ray query.
macro_rules! check_width {
    ($lanes:ident, $rayhit:ident, $w:literal, $intersect:ident, $occluded:ident) => {
        |scene: KDRTScene, rays: &[Ray], rng: &mut SplitMix64| -> usize {
            let mut hits = 0;
            for chunk in rays.chunks($w) {
                let valid = valid_mask::<$w>(rng);
                let mut packet = $lanes::zeroed();
                let mut expected = Vec::new();
                for i in 0..$w {
                    let active = valid[i] == -1 && i < chunk.len();
                    let lane = if active { single(&chunk[i], rng) } else { junk_single(rng) };
                    $lanes::put(&mut packet, i, &lane);
                    expected.push((valid[i] == -1 && i < chunk.len(), lane));
                }
                let valid: Aligned<[i32; $w]> =
                    Aligned(std::array::from_fn(|i| if i < chunk.len() { valid[i] } else { 0 }));
                let (mut closest, mut shadow) = (packet, packet);
                // SAFETY: a live committed scene; packets and masks are aligned locals.
                unsafe {
                    $intersect(valid.0.as_ptr(), scene, std::ptr::null_mut(), &mut closest);
                    $occluded(valid.0.as_ptr(), scene, std::ptr::null_mut(), &mut shadow.ray);
                }
                for (i, (active, start)) in expected.iter().enumerate() {
                    let (mut want_hit, mut want_blocked) = (*start, start.ray);
                    if *active {
                        // SAFETY: as above, single rays.
                        unsafe {
                            kdrtIntersect1(scene, std::ptr::null_mut(), &mut want_hit);
                            kdrtOccluded1(scene, std::ptr::null_mut(), &mut want_blocked);
                        }
                        hits += usize::from(want_hit.hit.geomID != INVALID);
                    }
                    let got = $lanes::get(&closest, i);
                    assert_eq!(bits(&got), bits(&want_hit), "W = {}, lane {i} (active {active}): closest hit", $w);
                    let got = $lanes::get(&shadow, i);
                    let want = KDRTRayHit { ray: want_blocked, hit: start.hit };
                    assert_eq!(bits(&got), bits(&want), "W = {}, lane {i} (active {active}): occlusion", $w);
                }
            }
            hits
        }
    };
}

/// A value aligned to 64 bytes (the strictest packet alignment).
#[repr(C, align(64))]
#[derive(Clone, Copy)]
struct Aligned<T>(T);

fn check_scene(name: &str, config: &str) {
    let mesh = workload::load_scene(name).unwrap();
    let (device, scene) = c_scene(config, &mesh);
    let view = View::for_scene(name, &mesh).with_size(96, 64);
    let (min, max) = workload::mesh_bounds(&mesh).unwrap();
    let mut rays = workload::primary_rays(&view);
    rays.extend(workload::random_rays(min, max, 4096, RANDOM_SEED));
    let mut rng = SplitMix64::new(7);
    let hits = [
        check_width!(lanes4, KDRTRayHit4, 4, kdrtIntersect4, kdrtOccluded4)(scene, &rays, &mut rng),
        check_width!(lanes8, KDRTRayHit8, 8, kdrtIntersect8, kdrtOccluded8)(scene, &rays, &mut rng),
        check_width!(lanes16, KDRTRayHit16, 16, kdrtIntersect16, kdrtOccluded16)(scene, &rays, &mut rng),
    ];
    assert!(hits.iter().all(|&h| h > 100), "{name}: too few hits to prove anything: {hits:?}");
    // SAFETY: the device reports no error, and both handles are released once.
    unsafe {
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE);
        kdrtReleaseScene(scene);
        kdrtReleaseDevice(device);
    }
}

#[test]
fn packet_lanes_equal_single_rays_and_inactive_lanes_are_untouched() {
    for name in ["cornell_box", "bunny", "sponza"] {
        check_scene(name, "");
    }
}

#[test]
fn packets_agree_on_every_leaf_test_path() {
    for isa in kdrt_support::isa::kdrt_paths() {
        check_scene("sibenik", &format!("isa={isa}"));
    }
}

#[test]
fn misaligned_or_null_pointers_are_refused_and_nothing_is_written() {
    let mesh = TriangleMesh::new(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]]);
    let (device, scene) = c_scene("", &mesh);
    let mut rng = SplitMix64::new(3);
    let ray = Ray::new(glam::Vec3::new(0.2, 0.2, 1.0), -glam::Vec3::Z);
    let mut storage = Aligned([lanes16::zeroed(); 2]);
    for i in 0..16 {
        lanes16::put(&mut storage.0[0], i, &single(&ray, &mut rng));
    }
    let valid = Aligned([-1i32; 32]);
    let before = storage.0;
    let base = storage.0.as_mut_ptr().cast::<u8>();
    // SAFETY: every pointer passed is NULL or inside `storage` / `valid`; kdrt must reject
    // each before reading or writing through it.
    unsafe {
        let check = |what: &str| {
            assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_INVALID_ARGUMENT, "{what}");
        };
        let ok = valid.0.as_ptr();
        let off = valid.0.as_ptr().add(1);
        kdrtIntersect4(ok, scene, std::ptr::null_mut(), base.add(4).cast());
        check("kdrtIntersect4, packet off by 4 bytes");
        kdrtIntersect4(off, scene, std::ptr::null_mut(), base.cast());
        check("kdrtIntersect4, valid off by 4 bytes");
        kdrtIntersect8(ok, scene, std::ptr::null_mut(), base.add(16).cast());
        check("kdrtIntersect8, packet 16- but not 32-byte aligned");
        kdrtIntersect16(ok, scene, std::ptr::null_mut(), base.add(32).cast());
        check("kdrtIntersect16, packet 32- but not 64-byte aligned");
        kdrtIntersect16(valid.0.as_ptr().add(8), scene, std::ptr::null_mut(), base.cast());
        check("kdrtIntersect16, valid 32- but not 64-byte aligned");
        kdrtIntersect16(std::ptr::null(), scene, std::ptr::null_mut(), base.cast());
        check("kdrtIntersect16, NULL valid");
        kdrtIntersect8(ok, scene, std::ptr::null_mut(), std::ptr::null_mut());
        check("kdrtIntersect8, NULL packet");
        kdrtOccluded4(ok, scene, std::ptr::null_mut(), base.add(8).cast());
        check("kdrtOccluded4, packet off by 8 bytes");
        kdrtOccluded8(off, scene, std::ptr::null_mut(), base.cast());
        check("kdrtOccluded8, valid off by 4 bytes");
        kdrtOccluded16(ok, scene, std::ptr::null_mut(), base.add(48).cast());
        check("kdrtOccluded16, packet off by 48 bytes");
        kdrtOccluded16(ok, std::ptr::null_mut(), std::ptr::null_mut(), base.cast());
        assert_eq!(kdrtGetDeviceError(std::ptr::null_mut()), KDRTError::KDRT_ERROR_INVALID_ARGUMENT, "NULL scene");
        for (a, b) in storage.0.iter().zip(&before) {
            for i in 0..16 {
                assert_eq!(bits(&lanes16::get(a, i)), bits(&lanes16::get(b, i)), "a refused call wrote lane {i}");
            }
        }
        // The aligned call goes through.
        kdrtIntersect16(ok, scene, std::ptr::null_mut(), base.cast());
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE);
        assert_eq!(lanes16::get(&storage.0[0], 5).hit.primID, 0);
        for prop in [
            KDRTDeviceProperty::KDRT_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED,
            KDRTDeviceProperty::KDRT_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED,
            KDRTDeviceProperty::KDRT_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED,
        ] {
            assert_eq!(kdrtGetDeviceProperty(device, RawDeviceProperty::from(prop)), 1, "{prop:?}");
        }
        kdrtReleaseScene(scene);
        kdrtReleaseDevice(device);
    }
}

#[test]
fn the_isa_config_key_is_checked() {
    for (config, expected) in [
        ("isa=avx1024", KDRTError::KDRT_ERROR_INVALID_ARGUMENT),
        ("isa", KDRTError::KDRT_ERROR_INVALID_ARGUMENT),
        ("threads=1,isa=", KDRTError::KDRT_ERROR_INVALID_ARGUMENT),
    ] {
        let text = CString::new(config).unwrap();
        // SAFETY: a NUL-terminated string.
        let device = unsafe { kdrtNewDevice(text.as_ptr()) };
        assert!(device.is_null(), "{config}");
        // SAFETY: NULL asks for the thread's global error.
        assert_eq!(unsafe { kdrtGetDeviceError(std::ptr::null_mut()) }, expected, "{config}");
    }
    for isa in Isa::ALL {
        let text = CString::new(format!("verbose=0, isa={isa}")).unwrap();
        // SAFETY: a NUL-terminated string.
        let device = unsafe { kdrtNewDevice(text.as_ptr()) };
        assert_eq!(!device.is_null(), isa.is_supported(), "{isa}");
        // SAFETY: NULL or a live device.
        unsafe {
            if device.is_null() {
                let error = kdrtGetDeviceError(std::ptr::null_mut());
                assert_eq!(error, KDRTError::KDRT_ERROR_UNSUPPORTED_CPU, "{isa}");
            }
            kdrtReleaseDevice(device);
        }
    }
}
