//! Quad meshes in the core (`TriangleMesh::from_quads`), on the shared scenes made quads as
//! Embree's `--convert-triangles-to-quads` makes them (consecutive triangles that share an edge
//! paired into one quad, the edge its diagonal; the rest `v0 v1 v2 v2`), on every leaf-test
//! path, in both modes:
//!
//! - against the quads' halves as a triangle mesh (the same triangles in the same order, hence
//!   the same tree): the same hits bit for bit, the quad's primID the triangle's halved, its
//!   `u`, `v` the first half's barycentrics or one minus the second's, the same normal; for
//!   single rays, packets, occlusion, filters (which see the quad's hit), the queries that call
//!   a host for user primitives, instances and dynamic scenes;
//! - against the scene's own triangles (paired into quads, the halves' vertices rotated): the
//!   same rays hit, at the same distances to rounding, on the triangles the quads were made of.

use glam::{Affine3A, Vec3};
use kdrt::scene::Instance;
use kdrt::{CommittedScene, Hit, Isa, NoFilter, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{self, RANDOM_SEED, View};
use std::cell::Cell;
use std::sync::Arc;

/// The scenes compared (the dragon is left out for time: its 870k triangles per path and mode).
const SCENES: [&str; 4] = ["cornell_box", "bunny", "sponza", "sibenik"];

/// Random rays per scene, beside the primary rays of a small view.
const RANDOM_RAYS: usize = 4096;

/// A packet's width in the packet comparison.
const PACKET: usize = 8;

/// Difference allowed between a distance to a quad's half and to the triangle it was made of
/// (whose vertices it takes in another order), relative to the distance and, for rays that
/// start near a surface, to the scene's size (the rounding of a vertex's coordinates).
const T_TOLERANCE: f32 = 1e-5;
const EXTENT_TOLERANCE: f32 = 1e-6;

/// The share of rays allowed to hit, at the same distance, a triangle the quad hit was not made
/// of: a ray through an edge between quads, which either side may report.
const MAX_ELSEWHERE: f64 = 1e-2;

/// The share of rays allowed to hit or miss differently from the scene's own triangles: rays
/// that graze a silhouette edge, where the rotated vertices round to the other side.
const MAX_DIFFERING: f64 = 1e-3;

/// The position in `a` of the vertex of `a` not in `b`, when the triangles share exactly an
/// edge (two vertices); and in `b` of its vertex not in `a`.
fn shared_edge(a: [u32; 3], b: [u32; 3]) -> Option<(usize, usize)> {
    let lone_a: Vec<usize> = (0..3).filter(|&i| !b.contains(&a[i])).collect();
    let lone_b: Vec<usize> = (0..3).filter(|&i| !a.contains(&b[i])).collect();
    match (lone_a.as_slice(), lone_b.as_slice()) {
        ([i], [j]) => Some((*i, *j)),
        _ => None,
    }
}

/// `mesh` as quads, as Embree's `convert_triangles_to_quads` makes them: triangle `i` and
/// `i + 1` sharing an edge make a quad whose diagonal `v1`-`v3` is that edge and one of whose
/// halves is triangle `i` (its vertices rotated); a triangle left alone is `v0 v1 v2 v2`. With
/// the quads, the triangles they were made of (for each quad, its triangles' indices).
fn as_quads(mesh: &TriangleMesh) -> (TriangleMesh, Vec<[u32; 2]>) {
    let (mut quads, mut made_of) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < mesh.indices.len() {
        let a = mesh.indices[i];
        let pair = mesh.indices.get(i + 1).and_then(|&b| shared_edge(a, b).map(|(lone, other)| (lone, b[other])));
        let Some((lone, b)) = pair else {
            quads.push([a[0], a[1], a[2], a[2]]);
            made_of.push([i as u32; 2]);
            i += 1;
            continue;
        };
        // The lone vertex of `a` is v0, the shared edge runs v1 ... v3, and `b`'s is v2: the
        // first half (v0, v1, v3) is `a` rotated.
        let [v0, v1, v3] = [a[lone], a[(lone + 1) % 3], a[(lone + 2) % 3]];
        quads.push([v0, v1, b, v3]);
        made_of.push([i as u32, i as u32 + 1]);
        i += 2;
    }
    (TriangleMesh::from_quads(mesh.positions.clone(), quads), made_of)
}

/// The halves of the quad mesh `quads` as a plain triangle mesh: the same triangles in the
/// same order.
fn halves(quads: &TriangleMesh) -> TriangleMesh {
    TriangleMesh::new(quads.positions.clone(), quads.indices.clone())
}

/// `mesh` committed alone on `isa`, robust or not, dynamic or not.
fn commit(mesh: &TriangleMesh, isa: Isa, robust: bool, dynamic: bool) -> Arc<CommittedScene> {
    let mut scene = Scene::new();
    scene.set_isa(isa).unwrap();
    scene.set_robust(robust);
    scene.set_dynamic(dynamic);
    scene.attach(mesh.clone());
    Arc::new(scene.commit().unwrap())
}

/// A scene placing `scene` at geometry ID 3, moved by a power-of-two scale and a shift (exact
/// in `f32`, so the rays in object space are the same for both scenes compared).
fn instanced(scene: &Arc<CommittedScene>) -> CommittedScene {
    let mut top = Scene::new();
    top.attach_at(3, kdrt::SceneGeometry::instance(Instance::new(Arc::clone(scene), placement()))).unwrap();
    top.commit().unwrap()
}

/// The instances' transform.
fn placement() -> Affine3A {
    Affine3A::from_scale_rotation_translation(Vec3::splat(2.0), glam::Quat::IDENTITY, Vec3::new(8.0, -4.0, 16.0))
}

/// Primary rays of the scene's view and random rays through its box, moved by `transform`.
fn rays(name: &str, mesh: &TriangleMesh, transform: Affine3A) -> Vec<Ray> {
    let view = View::for_scene(name, mesh).with_size(48, 36);
    let (min, max) = workload::mesh_bounds(mesh).unwrap();
    let mut rays = workload::primary_rays(&view);
    rays.extend(workload::random_rays(min, max, RANDOM_RAYS, RANDOM_SEED));
    rays.iter()
        .map(|r| Ray {
            origin: transform.transform_point3(r.origin),
            direction: transform.transform_vector3(r.direction),
            ..*r
        })
        .collect()
}

/// The hit on a quad that the hit `on_half` on triangle `2q + h` of the halves' mesh stands
/// for: Embree's conventions, written out.
fn expected(on_half: Hit) -> Hit {
    let (prim_id, second) = (on_half.prim_id / 2, on_half.prim_id % 2 == 1);
    let (u, v) = if second { (1.0 - on_half.u, 1.0 - on_half.v) } else { (on_half.u, on_half.v) };
    Hit { prim_id, u, v, ..on_half }
}

/// Every query of `quads` answers as the same query of `halves` with its hits mapped.
fn same_as_halves(quads: &CommittedScene, halves: &CommittedScene, rays: &[Ray], what: &str, quad_count: usize) {
    let mut hits = 0;
    for (i, ray) in rays.iter().enumerate() {
        let want = halves.intersect(ray).map(expected);
        assert_eq!(quads.intersect(ray), want, "{what}: ray {i}");
        // What the C layer asks of a scene with user geometry and no filter.
        assert_eq!(quads.intersect_calling(ray, &NoFilter), want, "{what}: ray {i} calling");
        assert_eq!(quads.occluded(ray), halves.occluded(ray), "{what}: ray {i} occluded");
        hits += usize::from(want.is_some());
    }
    assert!(hits * 4 > rays.len(), "{what}: only {hits} of {} rays hit", rays.len());
    for (k, chunk) in rays.chunks_exact(PACKET).enumerate() {
        let packet: &[Ray; PACKET] = chunk.try_into().unwrap();
        let want = packet.map(|r| halves.intersect(&r).map(expected));
        assert_eq!(quads.intersect_packet(packet, u32::MAX), want, "{what}: packet {k}");
    }
    // A filter refusing the hits on even quads: shown the quad's hit, it refuses both halves.
    let seen_quad_hits = Cell::new(true);
    let even_quads = |hit: &mut Hit| {
        seen_quad_hits.set(seen_quad_hits.get() && (hit.prim_id as usize) < quad_count);
        hit.prim_id % 2 == 1
    };
    let even_halves = |hit: &mut Hit| hit.prim_id % 4 >= 2;
    for (i, ray) in rays.iter().enumerate() {
        let want = halves.intersect_filtered(ray, &even_halves).map(expected);
        assert_eq!(quads.intersect_filtered(ray, &even_quads), want, "{what}: ray {i} filtered");
        assert_eq!(
            quads.occluded_filtered(ray, &even_quads),
            halves.occluded_filtered(ray, &even_halves),
            "{what}: ray {i} filtered occlusion"
        );
    }
    assert!(seen_quad_hits.get(), "{what}: the filter saw primIDs of quads, not of their halves");
}

#[test]
fn quads_answer_as_their_halves_on_every_path() {
    for name in SCENES {
        let mesh = workload::load_scene(name).unwrap();
        let (quads, _) = as_quads(&mesh);
        let halves = halves(&quads);
        let direct = rays(name, &mesh, Affine3A::IDENTITY);
        let through_instances = rays(name, &mesh, placement());
        for isa in kdrt_support::isa::kdrt_paths() {
            for robust in [false, true] {
                let what = format!("{name}, isa={isa}, robust {robust}");
                let (q, h) = (commit(&quads, isa, robust, false), commit(&halves, isa, robust, false));
                let count = quads.quads().len();
                same_as_halves(&q, &h, &direct, &what, count);
                let (qi, hi) = (instanced(&q), instanced(&h));
                same_as_halves(&qi, &hi, &through_instances, &format!("{what}, instanced"), count);
                if !robust {
                    let (q, h) = (commit(&quads, isa, false, true), commit(&halves, isa, false, true));
                    same_as_halves(&q, &h, &direct, &format!("{what}, dynamic"), count);
                }
            }
        }
    }
}

#[test]
fn quads_hit_what_their_triangles_hit() {
    for name in SCENES {
        let mesh = workload::load_scene(name).unwrap();
        let (quads, made_of) = as_quads(&mesh);
        let paired = made_of.iter().filter(|[a, b]| a != b).count();
        assert!(paired * 4 > made_of.len(), "{name}: only {paired} of {} quads are pairs", made_of.len());
        let rays = rays(name, &mesh, Affine3A::IDENTITY);
        let (min, max) = workload::mesh_bounds(&mesh).unwrap();
        let slack = EXTENT_TOLERANCE * (max - min).length();
        for isa in kdrt_support::isa::kdrt_paths() {
            for robust in [false, true] {
                let (q, t) = (commit(&quads, isa, robust, false), commit(&mesh, isa, robust, false));
                let (mut differing, mut elsewhere) = (0, 0);
                for (i, ray) in rays.iter().enumerate() {
                    match (q.intersect(ray), t.intersect(ray)) {
                        (None, None) => {}
                        (Some(on_quad), Some(on_triangle)) => {
                            let what = format!("{name}, isa={isa}, robust {robust}: ray {i}");
                            let close = (on_quad.t - on_triangle.t).abs() <= T_TOLERANCE * on_triangle.t + slack;
                            assert!(close, "{what}: t {} on the quad, {} on the triangle", on_quad.t, on_triangle.t);
                            let [a, b] = made_of[on_quad.prim_id as usize];
                            let on_its_triangles = on_triangle.prim_id == a || on_triangle.prim_id == b;
                            // Where a ray meets an edge, either side may report it, at the same t.
                            elsewhere += usize::from(!on_its_triangles);
                            assert!((0.0..=1.0).contains(&on_quad.u) && (0.0..=1.0).contains(&on_quad.v), "{what}");
                        }
                        _ => differing += 1,
                    }
                }
                let what = format!("{name}, isa={isa}, robust {robust}");
                eprintln!("{what}: {differing} hit or miss differently, {elsewhere} hit another triangle");
                let share = differing as f64 / rays.len() as f64;
                assert!(share <= MAX_DIFFERING, "{what}: {differing} rays hit or miss differently");
                let share = elsewhere as f64 / rays.len() as f64;
                assert!(share <= MAX_ELSEWHERE, "{what}: {elsewhere} rays hit another triangle");
            }
        }
    }
}
