//! Single-level instancing in the core (`kdrt::scene::Instance`): an instanced scene answers as
//! the same triangles placed in the scene directly, with the instance's ID in `inst_id` and
//! the normal in object space; masks, filters, packets and occlusion see instances as they
//! see triangles; what cannot be placed is left out, and a second level is refused.

use glam::{Affine3A, Quat, Vec3};
use kdrt::scene::Instance;
use kdrt::{CommittedScene, ErrorKind, Hit, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{self, RANDOM_SEED, View};
use std::sync::Arc;

/// `Hit::inst_id` of a hit on a scene's own triangles.
const NO_INSTANCE: u32 = u32::MAX;

/// The bunny, committed on its own.
fn bunny() -> (TriangleMesh, Arc<CommittedScene>) {
    let mesh = workload::load_scene("bunny").unwrap();
    let mut scene = Scene::new();
    scene.attach(mesh.clone());
    (mesh.clone(), Arc::new(scene.commit().unwrap()))
}

/// `mesh` with its vertices moved by `transform`.
fn moved(mesh: &TriangleMesh, transform: &Affine3A) -> TriangleMesh {
    let positions = mesh.positions.iter().map(|&p| transform.transform_point3(Vec3::from(p)).to_array()).collect();
    TriangleMesh::new(positions, mesh.indices.clone())
}

/// Primary rays of a view of `bounds` and random rays through them.
fn rays_through(scene: &CommittedScene) -> Vec<Ray> {
    let bounds = scene.bounds();
    let box_mesh = TriangleMesh::new(vec![bounds.min.to_array(), bounds.max.to_array()], vec![]);
    let mut rays = workload::primary_rays(&View::for_scene("bunny", &box_mesh).with_size(64, 48));
    rays.extend(workload::random_rays(bounds.min, bounds.max, 16384, RANDOM_SEED));
    rays
}

/// Transforms that leave every float computation of the test exact: the ray taken to object
/// space by a power of two is what the triangles moved to world space by its inverse see.
#[test]
fn an_instance_scaled_by_a_power_of_two_answers_bit_for_bit_as_its_moved_triangles() {
    let (mesh, child) = bunny();
    let transform = Affine3A::from_scale(Vec3::splat(2.0));
    let mut instanced = Scene::new();
    let inst_id = instanced.attach_instance(Instance::new(Arc::clone(&child), transform));
    let instanced = instanced.commit().unwrap();
    let mut flat = Scene::new();
    flat.attach(moved(&mesh, &transform));
    let flat = flat.commit().unwrap();
    assert_eq!(instanced.bounds(), flat.bounds());
    let (mut hits, rays) = (0, rays_through(&flat));
    for ray in &rays {
        let (got, want) = (instanced.intersect(ray), flat.intersect(ray));
        assert_eq!(got.is_some(), want.is_some(), "{ray:?}");
        if let (Some(got), Some(want)) = (got, want) {
            hits += 1;
            // The normal is the object-space one: a quarter of the moved triangle's.
            let expected = Hit { inst_id, ng: want.ng / 4.0, ..want };
            assert_eq!(got, expected, "{ray:?}");
        }
        assert_eq!(instanced.occluded(ray), want.is_some());
    }
    assert!(hits > rays.len() / 4, "too few hits to prove anything: {hits} of {}", rays.len());
}

/// A scene of its own triangles and four instances under rotations, non-uniform scales and
/// translations, against the same triangles placed directly: the same geometry is hit at the
/// same distance, up to the rounding of the transforms (a ray grazing an edge may fall on the
/// other side of it).
#[test]
fn instances_under_general_transforms_answer_as_their_moved_triangles() {
    let (mesh, child) = bunny();
    let transforms = [
        Affine3A::from_scale_rotation_translation(Vec3::new(1.0, 0.5, 2.0), Quat::from_rotation_y(0.7), Vec3::X * 0.3),
        Affine3A::from_rotation_translation(Quat::from_rotation_x(-1.1), Vec3::new(-0.3, 0.1, 0.0)),
        Affine3A::from_scale_rotation_translation(Vec3::splat(0.5), Quat::from_rotation_z(2.0), Vec3::Z * -0.2),
        Affine3A::from_translation(Vec3::new(0.0, 0.25, 0.25)),
    ];
    let (mut instanced, mut flat) = (Scene::new(), Scene::new());
    instanced.attach(mesh.clone());
    flat.attach(mesh.clone());
    for t in &transforms {
        instanced.attach_instance(Instance::new(Arc::clone(&child), *t));
        flat.attach(moved(&mesh, t));
    }
    let (instanced, flat) = (instanced.commit().unwrap(), flat.commit().unwrap());
    assert_eq!(instanced.stats().instances, transforms.len());
    let rays = rays_through(&flat);
    let (mut hits, mut differ) = (0, 0);
    for ray in &rays {
        let (got, want) = (instanced.intersect(ray), flat.intersect(ray));
        match (got, want) {
            (Some(got), Some(want)) => {
                hits += 1;
                // Geometry 0 is the scene's own mesh; geometry k, instance k.
                let placed = if got.inst_id == NO_INSTANCE { got.geom_id } else { got.inst_id };
                let same = placed == want.geom_id && (got.t - want.t).abs() <= 1e-4 * want.t.max(1.0);
                differ += usize::from(!same);
            }
            (None, None) => {}
            _ => differ += 1,
        }
        assert_eq!(instanced.occluded(ray), got.is_some(), "occlusion disagrees with the closest hit: {ray:?}");
    }
    eprintln!("{hits} hits, {differ} rays answered otherwise, of {}", rays.len());
    assert!(hits > rays.len() / 20, "too few hits to prove anything: {hits} of {}", rays.len());
    assert!(differ * 500 <= rays.len(), "{differ} of {} rays answer otherwise than the moved triangles", rays.len());
}

/// A scene of two instances of the bunny, side by side.
fn two_bunnies(child: &Arc<CommittedScene>, masks: [u32; 2]) -> CommittedScene {
    let mut scene = Scene::new();
    for (k, mask) in masks.into_iter().enumerate() {
        let id = scene
            .attach_instance(Instance::new(Arc::clone(child), Affine3A::from_translation(Vec3::X * k as f32 * 0.1)));
        scene.geometry_mut(id).unwrap().mask = mask;
    }
    scene.commit().unwrap()
}

#[test]
fn packets_answer_as_single_rays_through_instances() {
    let (_, child) = bunny();
    let scene = two_bunnies(&child, [u32::MAX; 2]);
    let rays = rays_through(&scene);
    for chunk in rays.chunks_exact(8) {
        let packet: [Ray; 8] = chunk.try_into().unwrap();
        let hits = scene.intersect_packet(&packet, 0xff);
        let blocked = scene.occluded_packet(&packet, 0xff);
        for (i, ray) in packet.iter().enumerate() {
            assert_eq!(hits[i], scene.intersect(ray), "{ray:?}");
            assert_eq!(blocked & (1 << i) != 0, scene.occluded(ray), "{ray:?}");
        }
    }
}

#[test]
fn a_ray_enters_only_the_instances_its_mask_meets() {
    let (_, child) = bunny();
    let both = two_bunnies(&child, [0b01, 0b10]);
    let first_only = two_bunnies(&child, [0b01, 0]);
    let rays = rays_through(&both);
    let mut entered = [0; 2];
    for ray in &rays {
        let masked = Ray { mask: 0b01, ..*ray };
        let hit = both.intersect(&masked);
        assert_eq!(hit, first_only.intersect(ray), "{ray:?}");
        if let Some(h) = both.intersect(ray) {
            entered[h.inst_id as usize] += 1;
        }
    }
    assert!(entered.iter().all(|&n| n > 100), "both instances must be hit unmasked: {entered:?}");
}

#[test]
fn a_filter_sees_the_instance_and_can_refuse_it() {
    let (_, child) = bunny();
    let both = two_bunnies(&child, [u32::MAX; 2]);
    let mut only_second = Scene::new();
    only_second.attach_instance(Instance::new(Arc::clone(&child), Affine3A::IDENTITY));
    only_second.attach_instance(Instance::new(Arc::clone(&child), Affine3A::from_translation(Vec3::X * 0.1)));
    only_second.geometry_mut(0).unwrap().enabled = false;
    let only_second = only_second.commit().unwrap();
    let refuse_first = |hit: &mut Hit| hit.inst_id != 0;
    let mut refused = 0;
    for ray in &rays_through(&both) {
        assert_eq!(both.intersect_filtered(ray, &refuse_first), only_second.intersect(ray), "{ray:?}");
        assert_eq!(both.occluded_filtered(ray, &refuse_first), only_second.occluded(ray), "{ray:?}");
        refused += usize::from(both.intersect(ray).is_some_and(|h| h.inst_id == 0));
    }
    assert!(refused > 100, "the filter must have refused hits: {refused}");
}

#[test]
fn instances_that_cannot_be_placed_are_left_out() {
    let (_, child) = bunny();
    let mut scene = Scene::new();
    scene.attach_instance(Instance::new(Arc::clone(&child), Affine3A::from_scale(Vec3::new(1.0, 0.0, 1.0))));
    scene.attach_instance(Instance::new(Arc::clone(&child), Affine3A::from_translation(Vec3::NAN)));
    scene.attach_instance(Instance::new(Arc::new(Scene::new().commit().unwrap()), Affine3A::IDENTITY));
    let kept = scene.attach_instance(Instance::new(Arc::clone(&child), Affine3A::from_translation(Vec3::Y)));
    let committed = scene.commit().unwrap();
    assert_eq!(committed.stats().instances, 1);
    let bounds = child.bounds();
    assert_eq!(committed.bounds().min, bounds.min + Vec3::Y);
    assert_eq!(committed.bounds().max, bounds.max + Vec3::Y);
    assert!(committed.instance(kept).is_some() && committed.instance(0).is_none());
}

#[test]
fn an_instance_of_a_scene_with_instances_is_refused() {
    let (_, child) = bunny();
    let mut middle = Scene::new();
    middle.attach_instance(Instance::new(child, Affine3A::IDENTITY));
    let middle = Arc::new(middle.commit().unwrap());
    let mut top = Scene::new();
    top.attach_instance(Instance::new(middle, Affine3A::IDENTITY));
    let error = top.commit().unwrap_err();
    assert_eq!(error.kind, ErrorKind::InvalidOperation, "{error}");
    assert!(error.to_string().contains("one level of instancing"), "{error}");
}
