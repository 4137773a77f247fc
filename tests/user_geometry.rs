//! User geometry in the core (`kdrt::scene::UserPrimitives`): a scene of triangles and spheres
//! answers as the triangles alone and a brute-force walk over the spheres together, on every
//! leaf path (packed, scalar, robust, a dynamic scene's parts), for single rays, packets and
//! occlusion, and through an instance; each primitive is asked once per query; boxes are read
//! at every commit, and those that are not finite or not ordered are left out; point queries
//! offer user primitives (a nearest-point search over points, as Embree's voronoi tutorial
//! makes one).

use glam::{Affine3A, Vec3};
use kdrt::scene::{Instance, PointQuery, PointVisit, UserPrimitive, UserPrimitives};
use kdrt::{Aabb, CommittedScene, Error, ErrorKind, Hit, Isa, NoFilter, Ray, Scene, SceneGeometry, TriangleMesh};
use kdrt_cli::workload::{self, RANDOM_SEED};
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// `Hit::inst_id` of a hit on a scene's own primitives.
const NO_INSTANCE: u32 = u32::MAX;

/// Spheres as user primitives, counting the boxes read and the calls of each query.
#[derive(Default)]
struct Spheres {
    spheres: Vec<(Vec3, f32)>,
    boxes_read: AtomicUsize,
    /// Calls of `intersect` and `occluded` by primitive, since the last `take_calls`.
    calls: Mutex<HashMap<u32, usize>>,
}

impl Spheres {
    fn new(spheres: Vec<(Vec3, f32)>) -> Arc<Spheres> {
        Arc::new(Spheres { spheres, ..Spheres::default() })
    }

    /// The nearer root of `ray` with sphere `prim_id` in `(tnear, tfar]`.
    fn t(&self, prim_id: u32, ray: &Ray) -> Option<f32> {
        let (centre, r) = self.spheres[prim_id as usize];
        let o = ray.origin - centre;
        let (a, b, c) = (ray.direction.dot(ray.direction), 2.0 * o.dot(ray.direction), o.dot(o) - r * r);
        let disc = b * b - 4.0 * a * c;
        let t = (-b - disc.sqrt()) / (2.0 * a);
        (disc >= 0.0 && t > ray.tnear && t <= ray.tfar).then_some(t)
    }

    fn take_calls(&self) -> HashMap<u32, usize> {
        std::mem::take(&mut *self.calls.lock().unwrap())
    }

    fn count_call(&self, prim_id: u32) {
        *self.calls.lock().unwrap().entry(prim_id).or_default() += 1;
    }
}

impl UserPrimitives for Spheres {
    fn count(&self) -> u32 {
        self.spheres.len() as u32
    }

    fn bounds(&self, prim_id: u32) -> Result<Aabb, Error> {
        self.boxes_read.fetch_add(1, Ordering::Relaxed);
        let (centre, r) = self.spheres[prim_id as usize];
        Ok(Aabb::new(centre - Vec3::splat(r), centre + Vec3::splat(r)))
    }

    fn intersect(&self, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
        self.count_call(at.prim_id);
        let t = self.t(at.prim_id, ray)?;
        let ng = ray.origin + t * ray.direction - self.spheres[at.prim_id as usize].0;
        Some(Hit { ng, u: 0.0, v: 0.0, prim_id: at.prim_id, geom_id: at.geom_id, inst_id: at.inst_id, t })
    }

    fn occluded(&self, at: UserPrimitive, ray: &Ray) -> bool {
        self.count_call(at.prim_id);
        self.t(at.prim_id, ray).is_some()
    }
}

/// `count` spheres inside `bounds`, of radii up to a twentieth of its extent.
fn spheres_in(bounds: &Aabb, count: usize) -> Vec<(Vec3, f32)> {
    let mut rng = kdrt::rng::SplitMix64::new(RANDOM_SEED);
    let extent = bounds.extent();
    (0..count)
        .map(|_| {
            let at = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
            (bounds.min + at * extent, (0.01 + 0.04 * rng.next_f32()) * extent.max_element())
        })
        .collect()
}

/// How a test commits its scenes.
#[derive(Clone, Copy, Debug)]
struct Setting {
    robust: bool,
    isa: Isa,
    dynamic: bool,
}

const SETTINGS: [Setting; 4] = [
    Setting { robust: false, isa: Isa::Portable, dynamic: false },
    Setting { robust: false, isa: Isa::Scalar, dynamic: false },
    Setting { robust: true, isa: Isa::Portable, dynamic: false },
    Setting { robust: false, isa: Isa::Portable, dynamic: true },
];

fn scene_with(setting: Setting) -> Scene {
    let mut scene = Scene::new();
    scene.set_robust(setting.robust);
    scene.set_isa(setting.isa).unwrap();
    scene.set_dynamic(setting.dynamic);
    scene
}

/// The bunny with spheres among it, and the bunny alone, committed with `setting`; the spheres'
/// geometry ID.
fn bunny_and_spheres(setting: Setting, spheres: &Arc<Spheres>) -> (CommittedScene, CommittedScene, u32) {
    let mesh = workload::load_scene("bunny").unwrap();
    let (mut mixed, mut alone) = (scene_with(setting), scene_with(setting));
    mixed.attach(mesh.clone());
    alone.attach(mesh);
    let id = mixed.attach_geometry(SceneGeometry::user(Arc::clone(spheres) as Arc<dyn UserPrimitives>));
    (mixed.commit().unwrap(), alone.commit().unwrap(), id)
}

/// The closest of the triangles' answer and the spheres' (brute force).
fn expected(alone: &CommittedScene, spheres: &Spheres, id: u32, ray: &Ray) -> Option<(u32, u32, f32)> {
    let triangles = alone.intersect(ray).map(|h| (h.geom_id, h.prim_id, h.t));
    let sphere =
        (0..spheres.count()).filter_map(|p| spheres.t(p, ray).map(|t| (id, p, t))).min_by(|a, b| a.2.total_cmp(&b.2));
    match (triangles, sphere) {
        (Some(a), Some(b)) => Some(if b.2 < a.2 { b } else { a }),
        (a, b) => a.or(b),
    }
}

fn bunny_bounds() -> Aabb {
    let mesh = workload::load_scene("bunny").unwrap();
    let mut scene = Scene::new();
    scene.attach(mesh);
    scene.commit().unwrap().bounds()
}

#[test]
fn spheres_among_triangles_answer_as_the_triangles_and_a_brute_force_walk_on_every_leaf_path() {
    let bounds = bunny_bounds();
    let spheres = Spheres::new(spheres_in(&bounds, 200));
    let rays = workload::random_rays(bounds.min, bounds.max, 4096, RANDOM_SEED);
    for setting in SETTINGS {
        let (mixed, alone, id) = bunny_and_spheres(setting, &spheres);
        assert_eq!(mixed.bounds(), alone.bounds().union(spheres_bounds(&spheres)), "{setting:?}");
        let (mut sphere_hits, mut triangle_hits) = (0, 0);
        for ray in &rays {
            let got = mixed.intersect(ray).map(|h| (h.geom_id, h.prim_id, h.t));
            let want = expected(&alone, &spheres, id, ray);
            assert_eq!(got, want, "{setting:?} {ray:?}");
            assert_eq!(mixed.occluded(ray), want.is_some(), "{setting:?} {ray:?}");
            match want {
                Some((g, ..)) if g == id => sphere_hits += 1,
                Some(_) => triangle_hits += 1,
                None => {}
            }
        }
        assert!(sphere_hits > 200 && triangle_hits > 200, "{setting:?}: {sphere_hits} and {triangle_hits} hits");
        for chunk in rays.chunks_exact(8) {
            let packet: [Ray; 8] = chunk.try_into().unwrap();
            let hits = mixed.intersect_packet(&packet, 0b1011_0111);
            let blocked = mixed.occluded_packet(&packet, 0b1011_0111);
            for (i, ray) in packet.iter().enumerate() {
                let active = 0b1011_0111 & (1 << i) != 0;
                let want = if active { mixed.intersect(ray) } else { None };
                assert_eq!(hits[i], want, "{setting:?} lane {i}");
                assert_eq!(blocked & (1 << i) != 0, want.is_some(), "{setting:?} lane {i}");
            }
        }
    }
}

/// The union of the spheres' boxes.
fn spheres_bounds(spheres: &Spheres) -> Aabb {
    (0..spheres.count()).map(|p| spheres.bounds(p).unwrap()).fold(Aabb::EMPTY, Aabb::union)
}

#[test]
fn each_primitive_is_asked_once_per_query_and_only_where_its_box_meets_the_ray() {
    let bounds = bunny_bounds();
    // Large spheres, so that each crosses many cells of the tree.
    let mut list = spheres_in(&bounds, 100);
    list.iter_mut().for_each(|(_, r)| *r *= 4.0);
    let spheres = Spheres::new(list);
    let mut scene = Scene::new();
    scene.attach_geometry(SceneGeometry::user(Arc::clone(&spheres) as Arc<dyn UserPrimitives>));
    let scene = scene.commit().unwrap();
    let (mut calls, mut asked_twice, mut asked_missing_box) = (0, 0, 0);
    for ray in workload::random_rays(bounds.min, bounds.max, 2048, RANDOM_SEED) {
        for occlusion in [false, true] {
            spheres.take_calls();
            if occlusion {
                scene.occluded(&ray);
            } else {
                scene.intersect(&ray);
            }
            for (prim_id, count) in spheres.take_calls() {
                calls += count;
                asked_twice += usize::from(count > 1);
                let b = spheres.bounds(prim_id).unwrap();
                let grown = Aabb::new(b.min - b.extent() * 1e-3, b.max + b.extent() * 1e-3);
                asked_missing_box +=
                    usize::from(grown.clip(ray.origin, Vec3::ONE / ray.direction, 0.0, f32::MAX).is_none());
            }
        }
    }
    assert!(calls > 1000, "too few calls to prove anything: {calls}");
    assert_eq!(asked_twice, 0, "a primitive was asked twice in one query");
    assert_eq!(asked_missing_box, 0, "a primitive was asked about a ray that misses its box");
}

/// Primitives with the boxes `boxes`, which never hit.
struct Boxes(Vec<Aabb>, AtomicUsize);

impl UserPrimitives for Boxes {
    fn count(&self) -> u32 {
        self.0.len() as u32
    }

    fn bounds(&self, prim_id: u32) -> Result<Aabb, Error> {
        self.1.fetch_add(1, Ordering::Relaxed);
        Ok(self.0[prim_id as usize])
    }
}

#[test]
fn boxes_are_read_at_every_commit_and_those_not_finite_or_not_ordered_are_left_out() {
    let kept = [Aabb::new(Vec3::ZERO, Vec3::ONE), Aabb::new(Vec3::splat(5.0), Vec3::splat(5.0))];
    let left_out = [
        Aabb::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::ONE),
        Aabb::new(Vec3::ZERO, Vec3::new(f32::INFINITY, 1.0, 1.0)),
        Aabb::new(Vec3::ZERO, Vec3::new(kdrt::scene::USER_BOUNDS_LIMIT, 1.0, 1.0)),
        Aabb::new(Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 1.0)),
    ];
    let boxes = Arc::new(Boxes([&left_out[..2], &kept[..], &left_out[2..]].concat(), AtomicUsize::new(0)));
    let mut scene = Scene::new();
    scene.attach_geometry(SceneGeometry::user(Arc::clone(&boxes) as Arc<dyn UserPrimitives>));
    let committed = scene.commit().unwrap();
    assert_eq!(committed.bounds(), Aabb::new(Vec3::ZERO, Vec3::splat(5.0)), "the finite, ordered boxes alone");
    assert_eq!(committed.stats().user_primitives, kept.len());
    assert_eq!(boxes.1.load(Ordering::Relaxed), 6, "every box was read once");
    scene.commit().unwrap();
    assert_eq!(boxes.1.load(Ordering::Relaxed), 12, "and again at the next commit");
}

/// Primitives whose boxes cannot be read.
struct Failing;

impl UserPrimitives for Failing {
    fn count(&self) -> u32 {
        1
    }

    fn bounds(&self, _: u32) -> Result<Aabb, Error> {
        Err(Error::unknown("the host's bounds function threw"))
    }
}

#[test]
fn a_box_that_cannot_be_read_fails_the_commit_with_its_error() {
    let mut scene = Scene::new();
    scene.attach_geometry(SceneGeometry::user(Arc::new(Failing)));
    let error = scene.commit().unwrap_err();
    assert_eq!(error.kind, ErrorKind::Unknown, "{error}");
}

#[test]
fn an_instanced_scene_of_spheres_answers_as_the_spheres_moved_with_the_instance_id() {
    let spheres = Spheres::new(vec![(Vec3::ZERO, 1.0), (Vec3::new(3.0, 0.0, 0.0), 1.0)]);
    let mut child = Scene::new();
    let local = child.attach_geometry(SceneGeometry::user(Arc::clone(&spheres) as Arc<dyn UserPrimitives>));
    let child = Arc::new(child.commit().unwrap());
    let mut top = Scene::new();
    top.attach(TriangleMesh::new(vec![[10.0, 0.0, 0.0], [11.0, 0.0, 0.0], [10.0, 1.0, 0.0]], vec![[0, 1, 2]]));
    let inst_id = top.attach_instance(Instance::new(child, Affine3A::from_translation(Vec3::new(0.0, 10.0, 0.0))));
    let top = top.commit().unwrap();
    let ray = Ray::new(Vec3::new(3.0, 10.0, -5.0), Vec3::Z);
    let hit = top.intersect(&ray).expect("the moved sphere is hit");
    assert_eq!((hit.inst_id, hit.geom_id, hit.prim_id), (inst_id, local, 1));
    assert_eq!(hit.t, 4.0);
    assert_eq!(hit.ng, Vec3::new(0.0, 0.0, -1.0), "the normal in object space");
    assert!(top.occluded(&ray));
    assert_ne!(hit.inst_id, NO_INSTANCE);
    assert_eq!(top.intersect(&Ray::new(Vec3::new(3.0, 0.0, -5.0), Vec3::Z)), None, "where the spheres were");
}

#[test]
fn the_c_layers_calls_report_quad_hits_on_their_quads_as_the_plain_query_does() {
    // A unit quad at z = 0 and a sphere above it: the C layer's queries of a scene with user
    // geometry bring calls of their own (`intersect_calling`), and must map quad hits as
    // `intersect` does.
    let quad = TriangleMesh::from_quads(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        vec![[0, 1, 2, 3]],
    );
    let spheres = Spheres::new(vec![(Vec3::new(5.0, 5.0, 0.0), 1.0)]);
    let mut scene = Scene::new();
    scene.attach(quad);
    scene.attach_geometry(SceneGeometry::user(Arc::clone(&spheres) as Arc<dyn UserPrimitives>));
    let scene = scene.commit().unwrap();
    let mut quad_hits = 0;
    for (x, y) in [(0.25, 0.25), (0.75, 0.75), (0.2, 0.7), (5.0, 5.0), (3.0, 3.0)] {
        let ray = Ray::new(Vec3::new(x, y, -5.0), Vec3::Z);
        let plain = scene.intersect(&ray);
        assert_eq!(scene.intersect_calling(&ray, &NoFilter), plain, "({x}, {y})");
        assert_eq!(scene.occluded_calling(&ray, &NoFilter), plain.is_some(), "({x}, {y})");
        quad_hits += usize::from(plain.is_some_and(|h| h.geom_id == 0));
        if let Some(hit) = plain.filter(|h| h.geom_id == 0) {
            assert_eq!(hit.prim_id, 0, "the quad's ID, not its half's");
        }
    }
    assert_eq!(quad_hits, 3);
}

#[test]
fn a_point_query_finds_the_nearest_of_points_made_user_primitives_as_brute_force_does() {
    let bounds = bunny_bounds();
    // Points (boxes of no extent), as the voronoi tutorial makes them, among the bunny.
    let points: Vec<Vec3> = spheres_in(&bounds, 128).into_iter().map(|(c, _)| c).collect();
    let boxes = Arc::new(Boxes(points.iter().map(|&p| Aabb::new(p, p)).collect(), AtomicUsize::new(0)));
    let mut scene = Scene::new();
    scene.attach(workload::load_scene("bunny").unwrap());
    let id = scene.attach_geometry(SceneGeometry::user(Arc::clone(&boxes) as Arc<dyn UserPrimitives>));
    let scene = scene.commit().unwrap();
    let mut rng = kdrt::rng::SplitMix64::new(RANDOM_SEED);
    for _ in 0..256 {
        let q = bounds.min + Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * bounds.extent();
        let (mut nearest, mut offered) = ((f32::INFINITY, u32::MAX), HashMap::new());
        scene.point_query(&PointQuery::new(q, f32::INFINITY), &mut |prim| {
            if prim.geom_id != id {
                return PointVisit::Continue;
            }
            assert!(prim.triangle.is_none(), "a user primitive has no triangle");
            *offered.entry(prim.prim_id).or_insert(0) += 1;
            let d = points[prim.prim_id as usize].distance(q);
            if d < nearest.0 {
                nearest = (d, prim.prim_id);
                return PointVisit::Shrink(d);
            }
            PointVisit::Continue
        });
        let want = (0..points.len()).min_by(|&a, &b| points[a].distance(q).total_cmp(&points[b].distance(q))).unwrap();
        assert_eq!(nearest.1, want as u32, "the nearest point to {q}");
        assert!(offered.values().all(|&n| n == 1), "a point offered twice");
        assert!(offered.len() < points.len(), "the shrinking radius pruned nothing");
    }
}
