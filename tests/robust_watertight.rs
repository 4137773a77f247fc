//! Watertightness: rays from inside closed meshes never escape in robust mode.
//!
//! Proves, for a UV sphere of 500 segments, a cube with faces cut into 100 x 100 squares and
//! the dragon (the one shared scene that is closed: after welding equal positions every edge
//! has an even number of triangles; the others have boundary edges), that of 1,000,000 rays
//! from inside each mesh (random directions, and rays aimed exactly at vertices and at edge
//! midpoints) robust mode (`Scene::set_robust`, the C flag `KDRT_SCENE_FLAG_ROBUST`) lets none
//! escape, and default mode at most 2e-5 of each kind (the threshold of Embree's own
//! watertightness test; of the rays aimed exactly at vertices and edges, a test that is not
//! watertight lets through far more, as Embree's default build does).
//! The same rays go through system Embree (default build); the escape rates per kind of ray
//! are printed side by side (`--nocapture`).

mod common;
#[allow(dead_code)]
#[path = "../benches/embree/mod.rs"]
mod embree;

use common::robust::{commit, random_direction, subdivided_cube, uv_sphere};
use glam::Vec3;
use kdrt::capi::{
    KDRT_MAX_INSTANCE_LEVEL_COUNT, KDRTHit, KDRTIntersectContext, KDRTRay, KDRTRayHit, RawIntersectContextFlags,
};
use kdrt::{CommittedScene, Ray, TriangleMesh};
use kdrt_cli::workload::{SplitMix64, load_scene};

/// Rays per mesh.
const RAYS: usize = 1_000_000;
/// The most default mode may let escape (Embree's test suite threshold).
const DEFAULT_MAX_ESCAPE: f64 = 2e-5;

/// `RAYS` rays from the origins `inside` produces: first at (up to) a quarter million vertices,
/// then at as many edge midpoints, the rest in random directions.
fn rays(mesh: &TriangleMesh, seed: u64, mut inside: impl FnMut(&mut SplitMix64) -> Vec3) -> Vec<Ray> {
    let mut rng = SplitMix64::new(seed);
    let quarter = RAYS / 4;
    let mut out = Vec::with_capacity(RAYS);
    let step = (mesh.positions.len() / quarter).max(1);
    for p in mesh.positions.iter().step_by(step).take(quarter) {
        let o = inside(&mut rng);
        out.push(Ray::new(o, Vec3::from(*p) - o));
    }
    let step = (mesh.indices.len() * 3 / quarter).max(1);
    for k in (0..mesh.indices.len() * 3).step_by(step).take(quarter) {
        let tri = mesh.indices[k / 3];
        let (a, b) =
            (Vec3::from(mesh.positions[tri[k % 3] as usize]), Vec3::from(mesh.positions[tri[(k + 1) % 3] as usize]));
        let o = inside(&mut rng);
        out.push(Ray::new(o, (a + b) * 0.5 - o));
    }
    while out.len() < RAYS {
        let o = inside(&mut rng);
        out.push(Ray::new(o, random_direction(&mut rng)));
    }
    out
}

/// Which rays of `rays` `scene` does not hit, on two threads.
fn kdrt_escapes(scene: &CommittedScene, rays: &[Ray]) -> Vec<bool> {
    std::thread::scope(|s| {
        let handles: Vec<_> = rays
            .chunks(rays.len().div_ceil(2))
            .map(|chunk| s.spawn(move || chunk.iter().map(|r| scene.intersect(r).is_none()).collect::<Vec<_>>()))
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    })
}

/// Which rays of `rays` Embree does not hit.
fn embree_escapes(mesh: &TriangleMesh, rays: &[Ray]) -> Vec<bool> {
    let (scene, _) = embree::EmbreeScene::build(mesh);
    let invalid = u32::MAX;
    let mut context = KDRTIntersectContext {
        flags: RawIntersectContextFlags(0),
        filter: None,
        instID: [invalid; KDRT_MAX_INSTANCE_LEVEL_COUNT],
    };
    let trace = |r: &Ray| {
        let (o, d) = (r.origin, r.direction);
        let ray = KDRTRay {
            org_x: o.x,
            org_y: o.y,
            org_z: o.z,
            tnear: r.tnear,
            dir_x: d.x,
            dir_y: d.y,
            dir_z: d.z,
            time: 0.0,
            tfar: r.tfar,
            mask: u32::MAX,
            id: 0,
            flags: 0,
        };
        let hit = KDRTHit { geomID: invalid, instID: [invalid; KDRT_MAX_INSTANCE_LEVEL_COUNT], ..KDRTHit::default() };
        let mut rayhit = KDRTRayHit { ray, hit };
        scene.intersect(&mut context, &mut rayhit);
        rayhit.hit.geomID == invalid
    };
    rays.iter().map(trace).collect()
}

/// The ray subsets of [`rays`]: aimed at vertices, at edge midpoints, random.
const SUBSETS: [(&str, std::ops::Range<usize>); 3] =
    [("at vertices", 0..RAYS / 4), ("at edge midpoints", RAYS / 4..RAYS / 2), ("random", RAYS / 2..RAYS)];

/// Traces the rays in both modes and through Embree, prints the rates per subset and checks
/// the targets: no escape in robust mode; at most [`DEFAULT_MAX_ESCAPE`] of each subset in
/// default mode (rays aimed exactly at edges and vertices are where a test that is not
/// watertight leaks; Embree's default build lets up to 1.9e-1 of them through).
fn check(name: &str, mesh: &TriangleMesh, rays: &[Ray]) {
    assert_eq!(rays.len(), RAYS);
    let robust = kdrt_escapes(&commit(mesh, true), rays);
    let default = kdrt_escapes(&commit(mesh, false), rays);
    let embree = embree_escapes(mesh, rays);
    let count = |v: &[bool], r: &std::ops::Range<usize>| v[r.clone()].iter().filter(|&&e| e).count();
    println!("{name}: {} triangles, {} rays from inside", mesh.triangle_count(), rays.len());
    println!("  | rays | count | kdrt robust | kdrt default | Embree 3 default |");
    let all = ("all", 0..RAYS);
    for (label, range) in SUBSETS.iter().chain(std::iter::once(&all)) {
        let n = range.len() as f64;
        let (r, d, e) = (count(&robust, range), count(&default, range), count(&embree, range));
        println!(
            "  | {label} | {} | {r} ({:.1e}) | {d} ({:.1e}) | {e} ({:.1e}) |",
            range.len(),
            r as f64 / n,
            d as f64 / n,
            e as f64 / n
        );
    }
    assert_eq!(count(&robust, &(0..RAYS)), 0, "{name}: rays escaped in robust mode");
    for (label, range) in &SUBSETS {
        let rate = count(&default, range) as f64 / range.len() as f64;
        assert!(rate <= DEFAULT_MAX_ESCAPE, "{name}: default mode let {rate:.1e} of the rays {label} escape");
    }
}

#[test]
fn no_ray_escapes_a_uv_sphere() {
    let mesh = uv_sphere(500);
    let rays =
        rays(&mesh, 1, |rng| Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32()) * 0.5);
    check("UV sphere, 500 segments", &mesh, &rays);
}

#[test]
fn no_ray_escapes_a_subdivided_cube() {
    let mesh = subdivided_cube(100);
    let rays =
        rays(&mesh, 2, |rng| Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32()) * 0.9);
    check("cube, 100 x 100 squares a face", &mesh, &rays);
}

/// Crossings of the surface along `dir` from `o`, counted with robust queries.
fn crossings(scene: &CommittedScene, o: Vec3, dir: Vec3) -> usize {
    let mut n = 0;
    let mut tnear = 0.0;
    while let Some(h) = scene.intersect(&Ray::segment(o, dir, tnear, f32::INFINITY)) {
        n += 1;
        // Robust mode's interval is closed at tnear: go on from just past the hit.
        tnear = h.t.next_up();
        if n > 10_000 {
            break;
        }
    }
    n
}

#[test]
fn no_ray_escapes_the_dragon() {
    let mesh = load_scene("dragon").expect("the dragon loads");
    let (min, max) = kdrt_cli::workload::mesh_bounds(&mesh).unwrap();
    let robust = commit(&mesh, true);
    // Origins inside: random points with an odd number of crossings along three axes.
    let mut rng = SplitMix64::new(3);
    let mut origins = Vec::new();
    while origins.len() < 2_000 {
        let t = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
        let o = min + (max - min) * t;
        if [Vec3::X, -Vec3::Y, Vec3::new(0.3, 0.5, -0.8)].iter().all(|&d| crossings(&robust, o, d) % 2 == 1) {
            origins.push(o);
        }
    }
    drop(robust);
    let rays = rays(&mesh, 4, |rng| origins[(rng.next_u64() % origins.len() as u64) as usize]);
    check("dragon", &mesh, &rays);
}
