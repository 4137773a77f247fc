//! Degenerate input: the build ends with bounded depth and memory, and answers are right.
//!
//! Proves, for zero-area, needle and collinear triangles, duplicates, overlapping coplanar
//! triangles, a whole scene in one plane, a million identical triangles, one triangle and none,
//! in both modes: the build succeeds, the tree is no deeper than the limit, it holds at most
//! a bounded number of references per triangle, the tree invariants hold (`validate`), and
//! rays (random, and aimed at the triangles) get the double-precision brute-force answer: all of
//! them in robust mode, all but 0.5% in default mode (its f32 test misjudges needles thinner
//! than its rounding error).

mod common;

use common::reference::{agrees, closest_hit_f64, valid_triangles};
use common::robust::{commit, random_direction};
use glam::Vec3;
use kdrt::kdtree::{self, builder::MAX_DEPTH_LIMIT};
use kdrt::{Ray, TriangleMesh};
use kdrt_cli::workload::SplitMix64;

fn mesh(tris: &[[[f32; 3]; 3]]) -> TriangleMesh {
    let positions = tris.iter().flatten().copied().collect();
    let indices = (0..tris.len() as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
    TriangleMesh::new(positions, indices)
}

fn random_tris(n: usize, seed: u64, mut f: impl FnMut(&mut SplitMix64) -> [[f32; 3]; 3]) -> Vec<[[f32; 3]; 3]> {
    let mut rng = SplitMix64::new(seed);
    (0..n).map(|_| f(&mut rng)).collect()
}

fn point(rng: &mut SplitMix64) -> [f32; 3] {
    [rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32()]
}

/// Builds `mesh` in both modes and checks the tree's bounds and `rays` random and aimed rays.
fn check(name: &str, mesh: &TriangleMesh, rays: usize) {
    let tris = valid_triangles(mesh);
    let mut rng = SplitMix64::new(7);
    let mut ray_list = Vec::new();
    for k in 0..rays {
        let o = Vec3::from(point(&mut rng)) * 2.0;
        let dir = if k % 2 == 0 || tris.is_empty() {
            random_direction(&mut rng)
        } else {
            let (_, t) = tris[k % tris.len()];
            let (a, b) = (rng.next_f32(), rng.next_f32());
            t[0] + (t[1] - t[0]) * a * (1.0 - b) + (t[2] - t[0]) * b - o
        };
        ray_list.push(Ray::new(o, dir));
    }
    for robust in [false, true] {
        let scene = commit(mesh, robust);
        let stats = scene.stats();
        assert!(stats.depth <= MAX_DEPTH_LIMIT, "{name}: depth {}", stats.depth);
        assert!(
            stats.references <= 64 * stats.triangles.max(1),
            "{name}: {} references for {} triangles",
            stats.references,
            stats.triangles
        );
        if stats.triangles <= 100_000 {
            // The commit drops its tree's references once the leaves hold the triangles, so
            // the same build (a scene's default configuration) is validated on its own.
            let vertices: Vec<[Vec3; 3]> = tris.iter().map(|t| t.1).collect();
            let tree = kdtree::build(&vertices, scene.build_config()).expect("the tree builds");
            assert_eq!(tree.nodes.len(), stats.nodes, "{name}: the commit built another tree");
            kdtree::validate::validate(&tree, &vertices).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        }
        let wrong = ray_list
            .iter()
            .filter(|r| !agrees(scene.intersect(r).map(|h| (h.t, h.prim_id)), closest_hit_f64(&tris, r)))
            .count();
        println!(
            "{name} (robust {robust}): {} triangles, depth {}, {} references, {} bytes, {wrong} of {} rays wrong",
            stats.triangles,
            stats.depth,
            stats.references,
            stats.bytes,
            ray_list.len()
        );
        // Default mode's f32 test may differ from f64 on needles thinner than its rounding.
        let allowed = if robust { 0 } else { ray_list.len() / 200 };
        assert!(wrong <= allowed, "{name} (robust {robust}): {wrong} rays disagree with brute force");
    }
}

#[test]
fn zero_area_needle_and_collinear_triangles() {
    let mut tris = random_tris(300, 1, |rng| {
        let p = point(rng);
        [p, p, p]
    });
    tris.extend(random_tris(300, 2, |rng| {
        let (p, q) = (point(rng), point(rng));
        [p, q, [p[0] + 1e-7, p[1], p[2]]]
    }));
    tris.extend(random_tris(300, 3, |rng| {
        let (p, q) = (Vec3::from(point(rng)), Vec3::from(point(rng)));
        [p.to_array(), q.to_array(), p.lerp(q, 0.25).to_array()]
    }));
    tris.extend(random_tris(300, 4, |rng| [point(rng), point(rng), point(rng)]));
    check("zero-area, needle, collinear and ordinary", &mesh(&tris), 4000);
}

#[test]
fn duplicates_and_overlapping_coplanar_triangles() {
    let base = random_tris(200, 5, |rng| [point(rng), point(rng), point(rng)]);
    let mut tris: Vec<_> = base.iter().flat_map(|t| [*t; 5]).collect();
    tris.extend(random_tris(500, 6, |rng| {
        let (x, y) = (rng.next_signed_f32(), rng.next_signed_f32());
        [[x, y, 0.25], [x + 0.5, y, 0.25], [x, y + 0.5, 0.25]]
    }));
    check("duplicates and overlapping coplanar", &mesh(&tris), 4000);
}

#[test]
fn a_whole_scene_in_one_plane() {
    let tris = random_tris(2000, 8, |rng| {
        let p = [rng.next_signed_f32(), rng.next_signed_f32(), 0.5];
        [p, [p[0] + 0.1, p[1], 0.5], [p[0], p[1] + 0.1, 0.5]]
    });
    check("all in the plane z = 0.5", &mesh(&tris), 4000);
}

#[test]
fn a_million_identical_triangles() {
    let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let mesh = TriangleMesh::new(tri.to_vec(), vec![[0, 1, 2]; 1_000_000]);
    check("a million identical", &mesh, 8);
}

#[test]
fn one_triangle_and_none() {
    check("one triangle", &mesh(&[[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]), 4000);
    check("no triangle", &TriangleMesh::default(), 1000);
}
