//! Every split search and every kind of candidate, on the shared scenes: the tree keeps its
//! invariants (`kdtree::validate`), answers what brute force answers on a sample of rays, and
//! the same input gives the same tree. The sorted-events builder gives the exact sweep's tree.

mod common;

use common::reference::{closest_hit, prepared, triangles};
use glam::Vec3;
use kdrt::Ray;
use kdrt::geometry::{Aabb, LeafTriangle, ShearedRay, Triangle};
use kdrt::kdtree::builder::{Candidates, SplitMethod};
use kdrt::kdtree::{BuildConfig, BuildQuality, KdTree, build, traverse, validate::validate};
use kdrt::simd::ScalarLeaves;
use kdrt_cli::workload::{View, load_scene, primary_rays, random_rays};

/// The leaf triangles of `tree` over `tris`, in the order of its references (as a commit lays
/// them out for the scalar path).
fn leaf_triangles(tree: &KdTree, tris: &[Triangle]) -> Vec<LeafTriangle> {
    let leaf = |r: u32| LeafTriangle { triangle: tris[r as usize], geom_id: 0, prim_id: r, mask: u32::MAX };
    tree.refs.iter().map(|&r| leaf(r)).collect()
}

/// The closest hit of `ray` in `tree` with its leaf triangles `leaf`, through the library's
/// scalar leaves.
fn trace(tree: &KdTree, leaf: &[LeafTriangle], ray: &Ray) -> Option<f32> {
    let mut leaves = ScalarLeaves::<ShearedRay>::new(leaf, ray);
    traverse::<_, false>(tree, ray, &mut leaves);
    leaves.hit.map(|h| h.t)
}

const METHODS: [SplitMethod; 5] =
    [SplitMethod::Median, SplitMethod::Binned, SplitMethod::FastBinned, SplitMethod::Sweep, SplitMethod::SortedEvents];
const CANDIDATES: [Candidates; 3] = [Candidates::Bounds, Candidates::Perfect, Candidates::Hybrid];

/// Every search, each with one kind of candidates: the kind rotates with `scene_index`, so over
/// the four scenes every search meets every kind. With `extras`, also the parameters' extremes.
fn configs(scene_index: usize, extras: bool) -> Vec<(String, BuildConfig)> {
    let mut out = Vec::new();
    for (m, &method) in METHODS.iter().enumerate() {
        let candidates = CANDIDATES[(m + scene_index) % CANDIDATES.len()];
        let config = BuildConfig { method, candidates, hybrid_threshold: 256, ..Default::default() };
        out.push((format!("{method:?}/{candidates:?}"), config));
    }
    if extras {
        let extremes = [
            ("binned k=1", BuildConfig { method: SplitMethod::Binned, bin_exponent: 1, ..Default::default() }),
            ("binned k=12", BuildConfig { method: SplitMethod::Binned, bin_exponent: 12, ..Default::default() }),
            ("fast binned k=1", BuildConfig { method: SplitMethod::FastBinned, bin_exponent: 1, ..Default::default() }),
            (
                "fast binned, leaf size 2",
                BuildConfig { method: SplitMethod::FastBinned, max_leaf_size: Some(2), ..Default::default() },
            ),
            ("leaf size 2 + retract", BuildConfig { max_leaf_size: Some(2), retract: true, ..Default::default() }),
            ("groups of 8 + retract", BuildConfig { leaf_group_size: 8, retract: true, ..Default::default() }),
            (
                "sorted events + lookahead",
                BuildConfig {
                    method: SplitMethod::SortedEvents,
                    lookahead: true,
                    max_leaf_size: Some(4),
                    ..Default::default()
                },
            ),
            (
                "p=1.5, min cells",
                BuildConfig { area_exponent: 1.5, min_cell_extent: 1e-4, min_cell_area: 1e-6, ..Default::default() },
            ),
        ];
        out.extend(extremes.into_iter().map(|(n, c)| (n.to_string(), c)));
    }
    out
}

/// Builds `name` with the configurations of [`configs`] and checks each tree.
fn check_scene(name: &str, scene_index: usize, extras: bool, stride: usize) {
    let mesh = load_scene(name).unwrap();
    let tris = triangles(&mesh);
    let prepared = prepared(&tris);
    let bounds = tris.iter().fold(Aabb::EMPTY, |acc, t| acc.union(Aabb::from_points(t)));
    let mut rays = primary_rays(&View::for_scene(name, &mesh));
    rays.extend(random_rays(bounds.min, bounds.max, 20_000, 7));
    let sample: Vec<Ray> = rays.into_iter().step_by(stride).collect();
    let expected: Vec<Option<f32>> = sample.iter().map(|r| closest_hit(&prepared, r).map(|(t, _)| t)).collect();
    for (label, config) in configs(scene_index, extras) {
        let tree = build(&tris, &config).unwrap_or_else(|e| panic!("{name} {label}: {e}"));
        validate(&tree, &tris).unwrap_or_else(|e| panic!("{name} {label}: {e}"));
        let leaf = leaf_triangles(&tree, &prepared);
        for (ray, want) in sample.iter().zip(&expected) {
            assert_eq!(trace(&tree, &leaf, ray), *want, "{name} {label}: ray {ray:?}");
        }
        let again = build(&tris, &config).unwrap();
        assert!(again.nodes == tree.nodes && again.refs == tree.refs, "{name} {label}: the rebuild differs");
    }
}

#[test]
fn cornell_box() {
    check_scene("cornell_box", 0, true, 1);
}

#[test]
fn bunny() {
    check_scene("bunny", 1, true, 211);
}

#[test]
fn sponza() {
    check_scene("sponza", 2, false, 211);
}

#[test]
fn sibenik() {
    check_scene("sibenik", 3, false, 211);
}

/// The sorted-events builder sorts once, the sweep at every node; the trees are the same.
#[test]
fn sorted_events_give_the_sweeps_tree() {
    for name in ["bunny"] {
        let tris = triangles(&load_scene(name).unwrap());
        for candidates in [Candidates::Bounds, Candidates::Hybrid] {
            let sweep = BuildConfig { method: SplitMethod::Sweep, candidates, ..Default::default() };
            let events = BuildConfig { method: SplitMethod::SortedEvents, ..sweep };
            let (a, b) = (build(&tris, &sweep).unwrap(), build(&tris, &events).unwrap());
            assert!(a.nodes == b.nodes && a.refs == b.refs, "{name} {candidates:?}");
        }
    }
}

/// The presets are ordered as they promise on a real scene: MEDIUM's tree is cheaper than LOW's
/// under the default cost model, and HIGH's the cheapest of the three under the model it is
/// built for (leaves costed by whole SIMD groups, its own `tt/tx`), which is not the default's.
#[test]
fn presets_order_the_sah_cost() {
    let tris = triangles(&load_scene("sponza").unwrap());
    let trees = [BuildQuality::Low, BuildQuality::Medium, BuildQuality::High].map(|q| {
        let tree = build(&tris, &BuildConfig::preset(q)).unwrap();
        validate(&tree, &tris).unwrap();
        tree
    });
    let [low, medium, high] = trees.each_ref().map(|t| t.sah_cost(&BuildConfig::default()));
    assert!(medium <= low, "default SAH: low {low}, medium {medium}, high {high}");
    let model = BuildConfig::preset(BuildQuality::High);
    let [low, medium, high] = trees.each_ref().map(|t| t.sah_cost(&model));
    assert!(high <= medium && high <= low, "HIGH's SAH: low {low}, medium {medium}, high {high}");
}

/// `-0` and `+0` are one position to every search: sponza, whose vertices have both, gives the
/// same trees with its zeros all made `+0`. (The binned searches compare positions as bits;
/// with a `-0` in a bin's extreme they once missed the boxes at `+0`, and chose a worse plane
/// than z = 0 in a big cell.)
#[test]
fn the_sign_of_a_zero_does_not_change_the_tree() {
    let tris = triangles(&load_scene("sponza").unwrap());
    let positive: Vec<[Vec3; 3]> = tris.iter().map(|t| t.map(|v| v + Vec3::ZERO)).collect();
    assert!(tris.iter().flatten().any(|v| v.to_array().iter().any(|c| c.to_bits() == (-0.0f32).to_bits())));
    let binned = BuildConfig { method: SplitMethod::Binned, ..Default::default() };
    let configs = [
        ("binned", binned),
        ("LOW", BuildConfig::preset(BuildQuality::Low)),
        ("MEDIUM", BuildConfig::preset(BuildQuality::Medium)),
    ];
    for (label, config) in configs {
        let (a, b) = (build(&tris, &config).unwrap(), build(&positive, &config).unwrap());
        assert!(a.nodes == b.nodes && a.refs == b.refs, "{label}");
    }
}

/// The dragon (the large scene) with the fast presets: valid and deterministic.
#[test]
fn dragon_with_the_low_preset() {
    let tris = triangles(&load_scene("dragon").unwrap());
    let config = BuildConfig::preset(BuildQuality::Low);
    let tree = build(&tris, &config).unwrap();
    validate(&tree, &tris).unwrap();
    let again = build(&tris, &config).unwrap();
    assert!(again.nodes == tree.nodes && again.refs == tree.refs);
}

#[test]
fn invalid_configurations_are_refused_naming_the_field() {
    let tris = [[Vec3::ZERO, Vec3::X, Vec3::Y]];
    let bad = BuildConfig { bin_exponent: 0, ..Default::default() };
    let error = build(&tris, &bad).unwrap_err();
    assert!(error.message.contains("bin_exponent"), "{}", error.message);
}
