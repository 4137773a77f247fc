//! Queries from a leaf (`CommittedScene::leaf_at`, `occluded_from_leaf`, `intersect_from_leaf`):
//! secondary rays traced from the leaf their origin lies in, along the tree's ropes, give every
//! ray the answer the root traversal gives, on every shared scene and every preset; rays that do
//! not start in the given leaf, and scenes the ropes do not serve, are traced from the root.

use glam::{Affine3A, Vec3};
use kdrt::scene::Instance;
use kdrt::{BuildQuality, CommittedScene, Hit, Ray, Scene};
use kdrt_cli::workload::{self, DIFFUSE_SEED, RANDOM_SEED, View};
use std::sync::Arc;

fn commit(name: &str, quality: BuildQuality) -> (CommittedScene, View) {
    let mesh = workload::load_scene(name).unwrap();
    let view = View::for_scene(name, &mesh).with_size(160, 120);
    let mut scene = Scene::new();
    scene.set_build_quality(quality);
    scene.attach(mesh);
    (scene.commit().unwrap(), view)
}

/// Shadow and diffuse rays from the primary hits of `view`, each with the leaf its origin is in.
fn secondary(scene: &CommittedScene, view: &View) -> Vec<(Ray, u32)> {
    let mut rays = Vec::new();
    for (i, ray) in workload::primary_rays(view).iter().enumerate() {
        let Some(hit) = scene.intersect(ray) else { continue };
        let Some((origin, _)) = workload::surface_origin(ray, &hit) else { continue };
        let leaf = scene.leaf_at(origin).expect("a point off a hit lies in the tree");
        let (one, hits) = (std::slice::from_ref(ray), [Some(hit)]);
        let made = workload::shadow_rays(one, &hits, view.light).into_iter();
        let made = made.chain(workload::diffuse_rays(one, &hits, DIFFUSE_SEED + i as u64));
        rays.extend(made.map(|r| (r, leaf)));
    }
    rays
}

/// Asserts that every ray's answers from `leaf` are the root's, bit for bit.
fn assert_same_answers(scene: &CommittedScene, rays: &[(Ray, u32)], what: &str) {
    let mut hits = 0;
    for (ray, leaf) in rays {
        let (root, from_leaf): (Option<Hit>, Option<Hit>) =
            (scene.intersect(ray), scene.intersect_from_leaf(ray, *leaf));
        assert_eq!(from_leaf, root, "{what}: {ray:?} from leaf {leaf}");
        assert_eq!(scene.occluded_from_leaf(ray, *leaf), scene.occluded(ray), "{what}: {ray:?} from leaf {leaf}");
        hits += usize::from(root.is_some());
    }
    assert!(hits > rays.len() / 50, "{what}: too few hits to prove anything ({hits} of {})", rays.len());
}

#[test]
fn secondary_rays_from_their_leaf_answer_as_from_the_root() {
    for name in ["cornell_box", "sponza", "sibenik", "bunny", "dragon"] {
        for quality in [BuildQuality::Low, BuildQuality::Medium, BuildQuality::High] {
            if name == "dragon" && quality == BuildQuality::High {
                continue; // the slowest build, and LOW and MEDIUM cover the dragon's tree shapes
            }
            let (scene, view) = commit(name, quality);
            let rays = secondary(&scene, &view);
            assert_same_answers(&scene, &rays, &format!("{name} {quality:?}"));
        }
    }
}

#[test]
fn random_rays_from_the_leaf_of_their_origin_answer_as_from_the_root() {
    for name in ["sponza", "bunny"] {
        let (scene, _) = commit(name, BuildQuality::Medium);
        let bounds = scene.bounds();
        let rays: Vec<(Ray, u32)> = workload::random_rays(bounds.min, bounds.max, 8192, RANDOM_SEED)
            .into_iter()
            .filter_map(|r| Some((r, scene.leaf_at(r.origin)?)))
            .collect();
        assert!(rays.len() > 4096, "most random origins lie in the tree");
        assert_same_answers(&scene, &rays, name);
    }
}

#[test]
fn a_wrong_leaf_or_a_scene_without_ropes_is_traced_from_the_root() {
    let (scene, view) = commit("sponza", BuildQuality::Medium);
    let rays = secondary(&scene, &view);
    // Every ray told the leaf of another ray's origin (or one that is no leaf at all).
    let wrong: Vec<(Ray, u32)> =
        rays.iter().zip(rays.iter().rev()).map(|((ray, _), (_, other))| (*ray, *other)).collect();
    assert_same_answers(&scene, &wrong, "sponza, leaves of other rays");
    let nonsense: Vec<(Ray, u32)> = rays.iter().map(|(ray, _)| (*ray, u32::MAX)).collect();
    assert_same_answers(&scene, &nonsense, "sponza, no leaf");
    assert_eq!(scene.leaf_at(Vec3::splat(1e9)), None, "a point outside the tree has no leaf");

    // Instanced: the instance level is traced from the root.
    let mut outer = Scene::new();
    outer.attach_instance(Instance::new(Arc::new(scene), Affine3A::IDENTITY));
    let outer = outer.commit().unwrap();
    let moved: Vec<(Ray, u32)> = rays.iter().take(2000).map(|(ray, _)| (*ray, 0)).collect();
    for (ray, leaf) in &moved {
        assert_eq!(outer.intersect_from_leaf(ray, *leaf), outer.intersect(ray));
    }
    // Robust mode has no packed default leaves: traced from the root, the same answers.
    let mesh = workload::load_scene("bunny").unwrap();
    let mut robust = Scene::new();
    robust.set_robust(true);
    robust.attach(mesh);
    let robust = robust.commit().unwrap();
    let view = View::for_scene("bunny", &corners(&robust)).with_size(64, 48);
    assert_same_answers(&robust, &secondary(&robust, &view), "bunny, robust");
}

/// A mesh of the two corners of a committed scene's bounds, to frame a view of it.
fn corners(scene: &CommittedScene) -> kdrt::TriangleMesh {
    let b = scene.bounds();
    kdrt::TriangleMesh::new(vec![b.min.to_array(), b.max.to_array()], vec![])
}

#[test]
fn a_closest_hit_query_reports_the_leaf_its_secondary_rays_start_in() {
    for name in ["sponza", "bunny", "dragon"] {
        let (scene, view) = commit(name, BuildQuality::Medium);
        let (mut with_leaf, mut rays) = (0, Vec::new());
        for ray in workload::primary_rays(&view) {
            let reported = scene.intersect_with_leaf(&ray);
            assert_eq!(reported.map(|(hit, _)| hit), scene.intersect(&ray), "{name}: the same hit");
            let Some((hit, Some(leaf))) = reported else { continue };
            with_leaf += 1;
            let one = std::slice::from_ref(&ray);
            rays.extend(workload::diffuse_rays(one, &[Some(hit)], DIFFUSE_SEED).into_iter().map(|r| (r, leaf)));
        }
        assert!(with_leaf > rays.len() / 2, "{name}: hits come with their leaf");
        let in_leaf = rays.iter().filter(|(r, leaf)| scene.leaf_at(r.origin) == Some(*leaf)).count();
        assert!(
            in_leaf * 10 > rays.len() * 8,
            "{name}: most secondary rays start in their hit's leaf ({in_leaf} of {})",
            rays.len()
        );
        assert_same_answers(&scene, &rays, &format!("{name}, leaves reported by the primary query"));
    }
    // A scene the ropes do not serve reports no leaf.
    let mut robust = Scene::new();
    robust.set_robust(true);
    robust.attach(workload::load_scene("cornell_box").unwrap());
    let robust = robust.commit().unwrap();
    let ray = Ray::new(Vec3::new(0.0, 1.0, 3.0), Vec3::NEG_Z);
    assert!(matches!(robust.intersect_with_leaf(&ray), Some((_, None))));
}
