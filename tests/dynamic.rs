//! Dynamic scenes (`Scene::set_dynamic`): a tree per mesh and one over them answer every query
//! as one tree over all the triangles; a commit keeps the trees of the meshes that did not
//! change and rebuilds the others; a dynamic scene builds with the LOW preset unless told
//! otherwise, and can be instanced.

use glam::{Affine3A, Quat, Vec3};
use kdrt::scene::Instance;
use kdrt::{BuildConfig, BuildQuality, CommittedScene, Hit, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{self, RANDOM_SEED};
use std::sync::Arc;

/// `mesh` with its vertices moved by `transform`.
fn moved(mesh: &TriangleMesh, transform: Affine3A) -> TriangleMesh {
    let positions = mesh.positions.iter().map(|&p| transform.transform_point3(Vec3::from(p)).to_array()).collect();
    TriangleMesh::new(positions, mesh.indices.clone())
}

/// The bunny four times, overlapping, and the Cornell box around them.
fn meshes() -> Vec<Arc<TriangleMesh>> {
    let bunny = workload::load_scene("bunny").unwrap();
    let places = [
        Affine3A::IDENTITY,
        Affine3A::from_translation(Vec3::new(0.05, 0.0, 0.02)),
        Affine3A::from_rotation_translation(Quat::from_rotation_y(1.2), Vec3::new(-0.08, 0.01, 0.0)),
        Affine3A::from_scale_rotation_translation(Vec3::splat(0.5), Quat::from_rotation_x(0.4), Vec3::Y * 0.1),
    ];
    let mut meshes: Vec<_> = places.iter().map(|&t| Arc::new(moved(&bunny, t))).collect();
    let room = workload::load_scene("cornell_box").unwrap();
    let (low, high) = workload::mesh_bounds(&bunny).unwrap();
    let (room_low, room_high) = workload::mesh_bounds(&room).unwrap();
    // The box scaled to hold every bunny, around them.
    let scale = 4.0 * (high - low).max_element() / (room_high - room_low).max_element();
    let centre = (low + high) / 2.0 - (room_low + room_high) / 2.0 * scale;
    let place = Affine3A::from_scale_rotation_translation(Vec3::splat(scale), Quat::IDENTITY, centre);
    meshes.push(Arc::new(moved(&room, place)));
    meshes
}

fn scene_of(meshes: &[Arc<TriangleMesh>], dynamic: bool) -> Scene {
    let mut scene = Scene::new();
    scene.set_dynamic(dynamic);
    for mesh in meshes {
        scene.attach(Arc::clone(mesh));
    }
    scene
}

/// Random rays through the bounds of `scene`.
fn rays_through(scene: &CommittedScene, count: usize) -> Vec<Ray> {
    let bounds = scene.bounds();
    workload::random_rays(bounds.min, bounds.max, count, RANDOM_SEED)
}

/// Asserts that `got` answers every ray as `want`: the same distance, bit for bit (each
/// triangle's distance is computed alike in any tree), and the same triangle, except where two
/// triangles meet the ray at that same distance and the trees found them in another order.
/// Returns the hits.
fn assert_same_answers(got: &CommittedScene, want: &CommittedScene, rays: &[Ray]) -> usize {
    let (mut hits, mut ties) = (0, 0);
    for ray in rays {
        let (g, w) = (got.intersect(ray), want.intersect(ray));
        assert_eq!(g.map(|h| h.t.to_bits()), w.map(|h| h.t.to_bits()), "{ray:?}");
        if let (Some(g), Some(w)) = (g, w) {
            hits += 1;
            if (g.geom_id, g.prim_id) != (w.geom_id, w.prim_id) {
                ties += 1;
            } else {
                assert_eq!(g, w, "{ray:?}");
            }
        }
        assert_eq!(got.occluded(ray), w.is_some(), "{ray:?}");
    }
    assert!(ties * 1000 <= hits, "{ties} of {hits} hits on other triangles at the same distance");
    assert!(hits > rays.len() / 4, "too few hits to prove anything: {hits} of {}", rays.len());
    hits
}

#[test]
fn a_dynamic_scene_answers_as_one_tree_over_all_its_triangles() {
    let meshes = meshes();
    for quality in [BuildQuality::Low, BuildQuality::Medium] {
        let (mut dynamic, mut flat) = (scene_of(&meshes, true), scene_of(&meshes, false));
        dynamic.set_build_quality(quality);
        flat.set_build_quality(quality);
        let (dynamic, flat) = (dynamic.commit().unwrap(), flat.commit().unwrap());
        let stats = dynamic.stats();
        assert_eq!((stats.parts, stats.parts_rebuilt), (meshes.len(), meshes.len()));
        assert_eq!(stats.triangles, flat.stats().triangles);
        assert_eq!(dynamic.bounds(), flat.bounds());
        assert_same_answers(&dynamic, &flat, &rays_through(&flat, 16384));
    }
}

#[test]
fn packets_of_a_dynamic_scene_answer_as_its_single_rays() {
    let dynamic = scene_of(&meshes(), true).commit().unwrap();
    let rays = rays_through(&dynamic, 4096);
    for packet in rays.chunks_exact(8) {
        let packet: &[Ray; 8] = packet.try_into().unwrap();
        let lanes = 0b1011_0111;
        let got = dynamic.intersect_packet(packet, lanes);
        let blocked = dynamic.occluded_packet(packet, lanes);
        for (i, ray) in packet.iter().enumerate() {
            let want = if lanes & (1 << i) != 0 { dynamic.intersect(ray) } else { None };
            assert_eq!(got[i], want, "{ray:?}");
            assert_eq!(blocked & (1 << i) != 0, want.is_some(), "{ray:?}");
        }
    }
}

#[test]
fn a_commit_rebuilds_only_the_meshes_that_changed() {
    let mut meshes = meshes();
    let mut scene = scene_of(&meshes, true);
    assert_eq!(scene.commit().unwrap().stats().parts_rebuilt, meshes.len());
    let again = scene.commit().unwrap().stats();
    assert_eq!((again.parts, again.parts_rebuilt), (meshes.len(), 0), "nothing changed");

    // One bunny moves: its tree alone is built anew, and the scene answers as a new one.
    meshes[1] = Arc::new(moved(&meshes[1], Affine3A::from_translation(Vec3::new(0.0, 0.03, -0.04))));
    scene.geometry_mut(1).unwrap().shape = kdrt::scene::Shape::Triangles(Arc::clone(&meshes[1]));
    let after = scene.commit().unwrap();
    assert_eq!(after.stats().parts_rebuilt, 1);
    let fresh = scene_of(&meshes, false).commit().unwrap();
    assert_same_answers(&after, &fresh, &rays_through(&fresh, 8192));

    // A new mask, or another build quality, is a change; disabling a mesh is not one of the others.
    scene.geometry_mut(2).unwrap().mask = 0b10;
    assert_eq!(scene.commit().unwrap().stats().parts_rebuilt, 1);
    scene.geometry_mut(3).unwrap().enabled = false;
    let fewer = scene.commit().unwrap().stats();
    assert_eq!((fewer.parts, fewer.parts_rebuilt), (meshes.len() - 1, 0));
    scene.set_build_quality(BuildQuality::Medium);
    assert_eq!(scene.commit().unwrap().stats().parts_rebuilt, meshes.len() - 1);
}

#[test]
fn masks_hold_in_a_dynamic_scene() {
    let meshes = meshes();
    let mut scene = scene_of(&meshes, true);
    scene.geometry_mut(0).unwrap().mask = 0b01;
    for id in 1..meshes.len() as u32 {
        scene.geometry_mut(id).unwrap().mask = 0b10;
    }
    let committed = scene.commit().unwrap();
    let (mut only_first, mut others) = (0, 0);
    for ray in rays_through(&committed, 4096) {
        if let Some(hit) = committed.intersect(&Ray { mask: 0b01, ..ray }) {
            assert_eq!(hit.geom_id, 0);
            only_first += 1;
        }
        if let Some(hit) = committed.intersect(&Ray { mask: 0b10, ..ray }) {
            assert_ne!(hit.geom_id, 0);
            others += 1;
        }
    }
    assert!(only_first > 0 && others > 0, "{only_first} and {others} hits");
}

#[test]
fn a_dynamic_scene_builds_with_low_unless_told_otherwise() {
    let mut scene = Scene::new();
    assert_eq!(scene.build_config(), BuildConfig::preset(BuildQuality::Medium));
    scene.set_dynamic(true);
    assert_eq!(scene.build_config(), BuildConfig::preset(BuildQuality::Low));
    scene.set_build_quality(BuildQuality::High);
    assert_eq!(scene.build_config(), BuildConfig::preset(BuildQuality::High));
}

#[test]
fn an_instance_of_a_dynamic_scene_answers_as_the_dynamic_scene() {
    let meshes = meshes();
    let dynamic = Arc::new(scene_of(&meshes, true).commit().unwrap());
    let mut outer = Scene::new();
    let inst_id = outer.attach_instance(Instance::new(Arc::clone(&dynamic), Affine3A::IDENTITY));
    let outer = outer.commit().unwrap();
    let rays = rays_through(&dynamic, 4096);
    for ray in &rays {
        let want = dynamic.intersect(ray).map(|hit| Hit { inst_id, ..hit });
        assert_eq!(outer.intersect(ray), want, "{ray:?}");
    }
}

#[test]
fn a_dynamic_scene_of_no_valid_triangle_is_empty() {
    let mut scene = Scene::new();
    scene.set_dynamic(true);
    scene.attach(TriangleMesh::new(vec![[f32::NAN; 3]; 3], vec![[0, 1, 2]]));
    let committed = scene.commit().unwrap();
    assert!(committed.bounds().is_empty());
    let ray = Ray::new(Vec3::ZERO, Vec3::X);
    assert_eq!(committed.intersect(&ray), None);
    assert_eq!(committed.stats().triangles, 0);
}
