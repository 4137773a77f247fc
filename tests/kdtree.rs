//! The kd-tree over real scenes: its invariants hold after every build, it answers what brute
//! force answers, and the same input always gives the same tree.

mod common;

use common::reference::{closest_hit, prepared, triangles};
use kdrt::kdtree::{BuildConfig, build, validate::validate};
use kdrt::{Ray, Scene};
use kdrt_cli::workload::{View, load_scene, primary_rays, random_rays};

#[test]
fn trees_of_the_small_scenes_are_valid() {
    for name in ["cornell_box", "bunny", "sponza", "sibenik"] {
        let tris = triangles(&load_scene(name).unwrap());
        let tree = build(&tris, &BuildConfig::default()).unwrap();
        validate(&tree, &tris).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn same_input_gives_the_same_tree() {
    let tris = triangles(&load_scene("bunny").unwrap());
    let a = build(&tris, &BuildConfig::default()).unwrap();
    let b = build(&tris, &BuildConfig::default()).unwrap();
    assert_eq!(a.nodes, b.nodes);
    assert_eq!(a.refs, b.refs);
}

/// Every primary ray of the Cornell box and a sample of sponza's primary and random rays get
/// the same closest distance from the tree as from testing every triangle.
#[test]
fn real_scenes_match_brute_force() {
    const SAMPLE_STRIDE: usize = 97;
    for name in ["cornell_box", "sponza"] {
        let mesh = load_scene(name).unwrap();
        let tris = triangles(&mesh);
        let reference = prepared(&tris);
        let mut scene = Scene::new();
        scene.attach(mesh.clone());
        let committed = scene.commit().unwrap();
        let view = View::for_scene(name, &mesh);
        let bounds = committed.bounds();
        let mut rays: Vec<Ray> = primary_rays(&view);
        rays.extend(random_rays(bounds.min, bounds.max, 20_000, 1));
        let stride = if tris.len() < 100 { 1 } else { SAMPLE_STRIDE };
        let mut compared = 0;
        for ray in rays.iter().step_by(stride) {
            let expected = closest_hit(&reference, ray).map(|(t, _)| t);
            assert_eq!(committed.intersect(ray).map(|h| h.t), expected, "{name}: ray {ray:?}");
            assert_eq!(committed.occluded(ray), expected.is_some(), "{name}: ray {ray:?}");
            compared += 1;
        }
        assert!(compared > 5_000, "{name}: only {compared} rays compared");
    }
}
