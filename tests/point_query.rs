//! Point queries (`CommittedScene::point_query`, the core of `kdrtPointQuery`) against brute
//! force in double precision:
//! - closest points: a closest-point visitor (shrinking the radius to the nearest distance
//!   found, as Embree's `closest_point` tutorial does) finds, for a few thousand random points
//!   near each shared scene, exactly the distance an `f64` search over every triangle finds;
//! - on every leaf path (each ISA this CPU runs, the scalar path, robust mode, a dynamic scene's
//!   parts) the same triangles are offered for a fixed radius, and the same distance is found;
//! - every triangle is offered at most once per query, and with an infinite radius that never
//!   shrinks, exactly once;
//! - pruning: with a fixed radius, every triangle within it is offered and none whose box is
//!   beyond it; a closest-point search offers a small fraction of the scene;
//! - instances with a rotation and a uniform scale (a similarity: the visitor measures in object
//!   space and divides by `similarity_scale`) and with a non-uniform scale (`similarity_scale`
//!   0: the visitor measures in world space), against brute force over the moved triangles;
//! - signed distance (the point query's distance, with the sign of a ray's crossing count) on
//!   closed meshes, against brute force with the winding number.

mod common;

use common::robust::{subdivided_cube, uv_sphere};
use glam::{Affine3A, DAffine3, DVec3, Quat, Vec3};
use kdrt::rng::SplitMix64;
use kdrt::scene::Instance;
use kdrt::{CommittedScene, PointPrimitive, PointQuery, PointVisit, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::load_scene;
use std::collections::{BTreeSet, HashSet};
use std::sync::Arc;

/// Queries per shared scene (the dragon gets fewer: its brute force is 871,414 triangles a point).
const QUERIES: usize = 2000;
/// Queries on the dragon.
const DRAGON_QUERIES: usize = 100;
/// `Hit::inst_id` of a scene's own triangle.
const NO_INSTANCE: u32 = u32::MAX;

/// The closest point to `p` on the triangle `a b c` (Ericson, "Real-Time Collision Detection",
/// 5.1.5: the Voronoi regions of the vertices, the edges and the face).
fn closest_point(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// The distance from `p` to the triangle `t`.
fn distance(p: DVec3, t: [DVec3; 3]) -> f64 {
    (closest_point(p, t[0], t[1], t[2]) - p).length()
}

/// A triangle as the brute force knows it: its key `(instID, geomID, primID)` and its world
/// vertices in `f64`.
type Reference = ((u32, u32, u32), [DVec3; 3]);

/// The triangles of `mesh` as geometry `geom_id`, moved by `place` (in `f64`), reached through
/// instance `inst_id`.
fn references(mesh: &TriangleMesh, geom_id: u32, inst_id: u32, place: &DAffine3) -> Vec<Reference> {
    let vertex = |i: u32| place.transform_point3(Vec3::from(mesh.positions[i as usize]).as_dvec3());
    let triangles = mesh.indices.iter().enumerate();
    triangles.map(|(prim, t)| ((inst_id, geom_id, prim as u32), t.map(vertex))).collect()
}

/// The nearest distance from `p` over `triangles`.
fn brute_distance(triangles: &[Reference], p: DVec3) -> f64 {
    triangles.iter().map(|(_, t)| distance(p, *t)).fold(f64::INFINITY, f64::min)
}

/// `d` rounded up to `f32`, so that a radius shrunk to it never leaves out a triangle at `d`.
fn radius_above(d: f64) -> f32 {
    let r = d as f32;
    if f64::from(r) < d { r.next_up() } else { r }
}

/// The world-space vertices of `prim` in `f64`.
fn world_triangle(prim: &PointPrimitive) -> [DVec3; 3] {
    let t = prim.triangle.expect("the scene holds triangles only");
    let place = prim.instance.map_or(DAffine3::IDENTITY, |i| i.object_to_world().as_daffine3());
    [t.p0, t.p1, t.p2].map(|v| place.transform_point3(v.as_dvec3()))
}

/// The distance from the world point `p` to `prim` as Embree's tutorial measures it: in object
/// space divided by the similarity scale, or in world space when the map is no similarity.
fn measured(prim: &PointPrimitive, p: Vec3) -> f64 {
    if prim.similarity_scale > 0.0 {
        let to_object = prim.instance.map_or(DAffine3::IDENTITY, |i| i.world_to_object().as_daffine3());
        let t = prim.triangle.expect("the scene holds triangles only");
        let local = distance(to_object.transform_point3(p.as_dvec3()), [t.p0, t.p1, t.p2].map(|v| v.as_dvec3()));
        local / f64::from(prim.similarity_scale)
    } else {
        distance(p.as_dvec3(), world_triangle(prim))
    }
}

/// What a closest-point search found: the distance, the triangle's key, and how many triangles
/// were offered.
#[derive(Clone, Copy, Debug)]
struct Closest {
    distance: f64,
    key: (u32, u32, u32),
    offers: usize,
}

/// The closest point search of Embree's tutorial from `p`, checking that no triangle is
/// offered twice and that each one offered has its box within the radius of the moment.
fn closest(scene: &CommittedScene, p: Vec3) -> Closest {
    let mut found = Closest { distance: f64::INFINITY, key: (0, 0, 0), offers: 0 };
    let mut radius = f32::INFINITY;
    let mut seen = HashSet::new();
    scene.point_query(&PointQuery::new(p, f32::INFINITY), &mut |prim| {
        let key = (prim.instance.map_or(NO_INSTANCE, |i| i.inst_id()), prim.geom_id, prim.prim_id);
        assert!(seen.insert(key), "{key:?} offered twice from {p}");
        found.offers += 1;
        if prim.similarity_scale > 0.0 {
            // In the triangle's space, where the radius is scaled by the similarity.
            let to_object = prim.instance.map_or(DAffine3::IDENTITY, |i| i.world_to_object().as_daffine3());
            let local = box_distance(prim, to_object.transform_point3(p.as_dvec3()));
            let scaled = f64::from(radius) * f64::from(prim.similarity_scale);
            // Up to the rounding of the point's move into object space.
            assert!(local <= scaled * (1.0 + 1e-5) + 1e-6, "{key:?} is {local} from {p}, beyond {scaled}");
        }
        let d = measured(prim, p);
        if d < found.distance {
            (found.distance, found.key, radius) = (d, key, radius_above(d));
            return PointVisit::Shrink(radius);
        }
        PointVisit::Continue
    });
    found
}

/// The distance from `p` to the box of `prim`'s triangle in its own space.
fn box_distance(prim: &PointPrimitive, p: DVec3) -> f64 {
    let t = prim.triangle.expect("the scene holds triangles only");
    let (lo, hi) = (t.p0.min(t.p1).min(t.p2).as_dvec3(), t.p0.max(t.p1).max(t.p2).as_dvec3());
    (lo - p).max(p - hi).max(DVec3::ZERO).length()
}

/// `count` query points for `bounds`: uniform in the box enlarged by a tenth of its diagonal
/// on every side, and every other one near a vertex of `mesh`.
fn query_points(mesh: &TriangleMesh, count: usize, seed: u64) -> Vec<Vec3> {
    let (lo, hi) = mesh
        .positions
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| (lo.min(Vec3::from(p)), hi.max(Vec3::from(p))));
    let margin = (hi - lo).length() * 0.1;
    let mut rng = SplitMix64::new(seed);
    let mut unit = || Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
    (0..count)
        .map(|i| {
            if i % 2 == 0 {
                lo - margin + unit() * (hi - lo + 2.0 * margin)
            } else {
                let v = Vec3::from(
                    mesh.positions[(unit().x * mesh.positions.len() as f32) as usize % mesh.positions.len()],
                );
                v + (unit() - 0.5) * margin * 0.05
            }
        })
        .collect()
}

/// `mesh` alone in a scene committed with `setup`.
fn commit_with(mesh: &TriangleMesh, setup: impl FnOnce(&mut Scene)) -> CommittedScene {
    let mut scene = Scene::new();
    setup(&mut scene);
    scene.attach(mesh.clone());
    scene.commit().expect("the scene builds")
}

#[test]
fn closest_points_on_the_shared_scenes_are_brute_forces() {
    for (name, count) in [
        ("cornell_box", QUERIES),
        ("bunny", QUERIES),
        ("sponza", QUERIES),
        ("sibenik", QUERIES),
        ("dragon", DRAGON_QUERIES),
    ] {
        let mesh = load_scene(name).unwrap();
        let scene = commit_with(&mesh, |_| ());
        let triangles = references(&mesh, 0, NO_INSTANCE, &DAffine3::IDENTITY);
        let (mut offers, mut worst) = (0, 0.0f64);
        for p in query_points(&mesh, count, 11) {
            let found = closest(&scene, p);
            let expected = brute_distance(&triangles, p.as_dvec3());
            worst = worst.max((found.distance - expected).abs());
            assert_eq!(found.distance, expected, "{name}: the closest distance from {p}");
            offers += found.offers;
        }
        let mean = offers as f64 / count as f64;
        println!(
            "{name}: {count} points, max error {worst:e}, {mean:.1} triangles offered a point of {}",
            triangles.len()
        );
        // The pruning: a closest-point search offers a small part of a large scene.
        if triangles.len() > 10_000 {
            assert!(mean < 0.01 * triangles.len() as f64, "{name}: {mean} triangles offered a point");
        }
    }
}

/// The keys of the triangles offered for a fixed `radius` round `p`, with no shrinking.
fn offered_within(scene: &CommittedScene, p: Vec3, radius: f32) -> BTreeSet<(u32, u32, u32)> {
    let mut offered = BTreeSet::new();
    scene.point_query(&PointQuery::new(p, radius), &mut |prim| {
        let key = (prim.instance.map_or(NO_INSTANCE, |i| i.inst_id()), prim.geom_id, prim.prim_id);
        assert!(offered.insert(key), "{key:?} offered twice");
        assert!(box_distance(prim, p.as_dvec3()) <= f64::from(radius) * (1.0 + 1e-6), "{key:?} is beyond {radius}");
        PointVisit::Continue
    });
    offered
}

#[test]
fn a_fixed_radius_offers_every_triangle_within_it_and_every_path_the_same() {
    let mesh = load_scene("bunny").unwrap();
    let triangles = references(&mesh, 0, NO_INSTANCE, &DAffine3::IDENTITY);
    // Every leaf path of one tree (the ISAs, robust mode: the same build) offers the same
    // triangles; a dynamic scene's part is a tree of its own, whose leaves may reach a
    // triangle whose box meets the sphere where the other tree's do not.
    let mut same_tree = Vec::new();
    for isa in common::isa::kdrt_paths() {
        same_tree.push((format!("{isa:?}"), commit_with(&mesh, |s| s.set_isa(isa).unwrap())));
        let robust = commit_with(&mesh, |s| {
            s.set_isa(isa).unwrap();
            s.set_robust(true);
        });
        same_tree.push((format!("robust {isa:?}"), robust));
    }
    let scene = commit_with(&mesh, |_| ());
    let dynamic = commit_with(&mesh, |s| s.set_dynamic(true));
    let diagonal = (scene.bounds().max - scene.bounds().min).length();
    for (k, p) in query_points(&mesh, 120, 5).into_iter().enumerate() {
        let radius = diagonal * [0.0, 0.01, 0.03, 0.1][k % 4];
        let within: BTreeSet<_> = triangles
            .iter()
            .filter(|(_, t)| distance(p.as_dvec3(), *t) <= f64::from(radius))
            .map(|(key, _)| *key)
            .collect();
        let reference = offered_within(&scene, p, radius);
        assert!(
            reference.is_superset(&within),
            "from {p} within {radius}: {:?} not offered",
            within.difference(&reference)
        );
        assert!(reference.len() < triangles.len() / 10, "{} offered within {radius}", reference.len());
        assert!(offered_within(&dynamic, p, radius).is_superset(&within), "dynamic: from {p} within {radius}");
        for (name, other) in &same_tree {
            assert_eq!(offered_within(other, p, radius), reference, "{name}: offered from {p} within {radius}");
        }
        if k % 10 == 0 {
            let expected = closest(&scene, p).distance;
            for (name, other) in same_tree.iter().chain([&("dynamic".to_string(), dynamic.clone())]) {
                assert_eq!(closest(other, p).distance, expected, "{name}: the closest distance from {p}");
            }
        }
    }
}

#[test]
fn an_infinite_radius_that_never_shrinks_offers_every_triangle_once() {
    let mesh = load_scene("sponza").unwrap();
    for scene in [commit_with(&mesh, |_| ()), commit_with(&mesh, |s| s.set_dynamic(true))] {
        let offered = offered_within(&scene, Vec3::new(1.0, 2.0, 3.0), f32::INFINITY);
        assert_eq!(offered.len(), mesh.indices.len());
    }
    // A visitor may stop the query: nothing more is offered.
    let scene = commit_with(&mesh, |_| ());
    let mut calls = 0;
    scene.point_query(&PointQuery::new(Vec3::ZERO, f32::INFINITY), &mut |_| {
        calls += 1;
        if calls == 10 { PointVisit::Stop } else { PointVisit::Continue }
    });
    assert_eq!(calls, 10);
    // Invalid queries offer nothing.
    for query in [
        PointQuery::new(Vec3::NAN, 1.0),
        PointQuery::new(Vec3::INFINITY, f32::INFINITY),
        PointQuery::new(Vec3::ZERO, -1.0),
        PointQuery::new(Vec3::ZERO, f32::NAN),
    ] {
        scene.point_query(&query, &mut |_| panic!("{query:?} offered a triangle"));
    }
}

/// The bunny placed three times: by a similarity (a rotation and a scale of 0.5, so that the
/// map into object space scales by 2), by a rotation with a non-uniform scale, and moved only.
fn placements() -> [Affine3A; 3] {
    let rotation = Quat::from_rotation_y(0.7) * Quat::from_rotation_x(0.3);
    [
        Affine3A::from_scale_rotation_translation(Vec3::splat(0.5), rotation, Vec3::new(0.3, 0.0, 0.0)),
        Affine3A::from_rotation_translation(rotation, Vec3::new(-0.3, 0.1, 0.0))
            * Affine3A::from_scale(Vec3::new(1.0, 2.0, 0.5)),
        Affine3A::from_translation(Vec3::new(0.0, 0.0, 0.4)),
    ]
}

#[test]
fn closest_points_through_instances_are_brute_forces_over_the_moved_triangles() {
    let mesh = load_scene("bunny").unwrap();
    let child = Arc::new(commit_with(&mesh, |_| ()));
    for dynamic in [false, true] {
        let mut scene = Scene::new();
        scene.set_dynamic(dynamic);
        scene.set_robust(dynamic);
        // A few triangles of the scene's own beside the instances.
        let own = TriangleMesh::new(vec![[0.0, -0.2, 0.0], [0.2, -0.2, 0.0], [0.0, -0.2, 0.2]], vec![[0, 1, 2]]);
        let own_id = scene.attach(own.clone());
        let mut triangles = references(&own, own_id, NO_INSTANCE, &DAffine3::IDENTITY);
        for place in placements() {
            let inst_id = scene.attach_instance(Instance::new(Arc::clone(&child), place));
            triangles.extend(references(&mesh, 0, inst_id, &place.as_daffine3()));
        }
        let scene = scene.commit().unwrap();
        let mut scales = BTreeSet::new();
        // Points round every placed copy: the vertices of the moved triangles.
        let moved = triangles.iter().flat_map(|(_, t)| t.map(|v| v.as_vec3().to_array())).collect();
        let (mut worst, points) = (0.0f64, query_points(&TriangleMesh::new(moved, vec![]), 400, 3));
        for &p in points.iter().step_by(10) {
            scene.point_query(&PointQuery::new(p, 0.1), &mut |prim| {
                scales.insert((prim.instance.map(|i| i.inst_id()), prim.similarity_scale.to_bits()));
                PointVisit::Continue
            });
        }
        for &p in &points {
            let found = closest(&scene, p);
            let expected = brute_distance(&triangles, p.as_dvec3());
            // The visitor measures through the `f32` inverse where the brute force moves the
            // triangles by the transform itself: the two differ by rounding only.
            worst = worst.max((found.distance - expected).abs());
            assert!((found.distance - expected).abs() <= 1e-6, "from {p}: {} for {expected}", found.distance);
        }
        println!("instances (dynamic {dynamic}): {} points, max error {worst:e}", points.len());
        let scale = |inst: Option<u32>| scales.iter().filter(move |(i, _)| *i == inst).map(|(_, s)| f32::from_bits(*s));
        let similar: Vec<f32> = scale(Some(1)).collect();
        assert!(similar.len() == 1 && (similar[0] - 2.0).abs() < 1e-5, "the similarity's scale: {similar:?}");
        assert_eq!(scale(Some(2)).collect::<Vec<_>>(), [0.0], "the non-uniform scale is no similarity");
        assert_eq!(scale(Some(3)).collect::<Vec<_>>(), [1.0], "a translation keeps the scale");
        assert_eq!(scale(None).collect::<Vec<_>>(), [1.0], "world space");
    }
}

/// The winding number of the closed mesh `triangles` round `p` (van Oosterom and Strackee's
/// solid angle of each triangle, over 4 pi): 1 inside, 0 outside.
fn winding_number(triangles: &[Reference], p: DVec3) -> f64 {
    let solid_angle = |[a, b, c]: [DVec3; 3]| {
        let (a, b, c) = (a - p, b - p, c - p);
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let numerator = a.dot(b.cross(c));
        let denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        2.0 * numerator.atan2(denominator)
    };
    triangles.iter().map(|(_, t)| solid_angle(*t)).sum::<f64>() / (4.0 * std::f64::consts::PI)
}

/// The crossings of the ray from `p` along `direction` with `scene`: each hit counted once, the
/// next looked for beyond it (robust mode's interval is closed at `tnear`; two triangles met
/// at the same distance, at a shared edge, are one crossing).
fn crossings(scene: &CommittedScene, p: Vec3, direction: Vec3) -> usize {
    let mut ray = Ray::new(p, direction);
    let mut count = 0;
    while let Some(hit) = scene.intersect(&ray) {
        count += 1;
        ray.tnear = hit.t.next_up();
    }
    count
}

/// The convex `mesh` round the origin with every triangle facing out, as the winding number
/// needs (the closed meshes of the support crate are closed, not consistently oriented).
fn outward(mut mesh: TriangleMesh) -> TriangleMesh {
    let positions = mesh.positions.clone();
    for t in &mut mesh.indices {
        let [a, b, c] = t.map(|i| Vec3::from(positions[i as usize]));
        if (b - a).cross(c - a).dot(a + b + c) < 0.0 {
            t.swap(1, 2);
        }
    }
    mesh
}

#[test]
fn signed_distances_on_closed_meshes_are_brute_forces() {
    for (name, mesh) in [("uv sphere", outward(uv_sphere(48))), ("cube", outward(subdivided_cube(6)))] {
        let scene = commit_with(&mesh, |s| s.set_robust(true));
        let triangles = references(&mesh, 0, NO_INSTANCE, &DAffine3::IDENTITY);
        let mut rng = SplitMix64::new(17);
        let (mut inside, mut worst) = (0, 0.0f64);
        for p in query_points(&mesh, QUERIES, 23) {
            let direction = common::robust::random_direction(&mut rng);
            let sign = if crossings(&scene, p, direction) % 2 == 1 { -1.0 } else { 1.0 };
            let signed = sign * closest(&scene, p).distance;
            let winding = winding_number(&triangles, p.as_dvec3());
            let expected = if winding > 0.5 { -1.0 } else { 1.0 } * brute_distance(&triangles, p.as_dvec3());
            assert!(
                (winding.round() - winding).abs() < 1e-6,
                "{name}: a closed mesh's winding number at {p} is {winding}"
            );
            worst = worst.max((signed - expected).abs());
            assert_eq!(signed, expected, "{name}: the signed distance at {p}");
            inside += usize::from(sign < 0.0);
        }
        println!("{name}: {QUERIES} points, {inside} inside, max error {worst:e}");
        assert!(inside > QUERIES / 10, "{name}: the points test both signs");
    }
}
