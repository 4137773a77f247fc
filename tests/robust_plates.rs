//! Axis-aligned plates, axis-aligned rays, origins on split planes: an exact analytic answer.
//!
//! Proves that for square plates lying in planes the builder splits at (checked on the tree),
//! rays with every direction from `{-1, -0, +0, +1}^3` (the eight zero directions excluded: they are
//! invalid and miss) from a grid of origins with many exactly on the plates' planes get
//! exactly the analytic closest distance, in robust mode. Such rays hit plates at integer
//! distances, run inside split planes, start on them or run parallel to them: the cases where
//! a kd-tree kernel tends to drop a cell or a triangle lying in a split plane. Default mode is
//! held to the same answer except on the plates' outer boundary, where its test may miss.

mod common;

use common::robust::commit;
use glam::Vec3;
use kdrt::{Ray, TriangleMesh};

/// Plates as `(axis, position)`; each covers `[0, 8]^2` in the other two axes.
const PLATES: [(usize, f32); 9] =
    [(2, 0.0), (2, 2.0), (2, 4.0), (2, 6.0), (2, 8.0), (0, 1.0), (0, 5.0), (1, 3.0), (1, 7.0)];
/// Origin coordinates: outside, on plate planes and in between.
const COORDS: [f32; 12] = [-1.0, 0.0, 1.0, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];

/// Each plate as a 4 x 4 grid of squares of two triangles.
fn plates() -> TriangleMesh {
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for &(axis, c) in &PLATES {
        let base = positions.len() as u32;
        for i in 0..5 {
            for j in 0..5 {
                let mut p = [0.0; 3];
                p[axis] = c;
                p[(axis + 1) % 3] = 2.0 * i as f32;
                p[(axis + 2) % 3] = 2.0 * j as f32;
                positions.push(p);
            }
        }
        for i in 0..4 {
            for j in 0..4 {
                let v = |a: u32, b: u32| base + a * 5 + b;
                indices.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
                indices.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
            }
        }
    }
    TriangleMesh::new(positions, indices)
}

/// The analytic closest hit: `(t, on the plate's outer boundary)`. A ray parallel to a plate
/// never hits it (Embree's rule: a ray in the plane of a triangle misses it).
fn analytic(ray: &Ray) -> Option<(f32, bool)> {
    let mut best: Option<(f32, bool)> = None;
    for &(axis, c) in &PLATES {
        let d = ray.direction[axis];
        if d == 0.0 {
            continue;
        }
        let t = (c - ray.origin[axis]) / d;
        if t <= 0.0 {
            continue;
        }
        let p = ray.at(t);
        let (a, b) = (p[(axis + 1) % 3], p[(axis + 2) % 3]);
        if !(0.0..=8.0).contains(&a) || !(0.0..=8.0).contains(&b) {
            continue;
        }
        let edge = a == 0.0 || a == 8.0 || b == 0.0 || b == 8.0;
        if best.is_none_or(|(bt, _)| t < bt) {
            best = Some((t, edge));
        } else if best.is_some_and(|(bt, _)| t == bt) && !edge {
            best = Some((t, false));
        }
    }
    best
}

fn rays() -> Vec<Ray> {
    let values = [-1.0f32, -0.0, 0.0, 1.0];
    let mut out = Vec::new();
    for &x in &COORDS {
        for &y in &COORDS {
            for &z in &COORDS {
                for d in 0..64 {
                    let dir = Vec3::new(values[d % 4], values[d / 4 % 4], values[d / 16]);
                    if dir != Vec3::ZERO {
                        out.push(Ray::new(Vec3::new(x, y, z), dir));
                    }
                }
            }
        }
    }
    out
}

#[test]
fn plates_and_signed_zero_directions_match_the_analytic_answer() {
    let mesh = plates();
    let rays = rays();
    // 64 sign patterns less the 8 of a zero direction (-0 == +0).
    assert_eq!(rays.len(), COORDS.len().pow(3) * 56);
    for robust in [true, false] {
        let scene = commit(&mesh, robust);
        // The builder splits at plate planes, so plates lie in split planes.
        let tree = scene.tree();
        let in_planes = tree
            .nodes
            .iter()
            .filter(|n| !n.is_leaf() && PLATES.iter().any(|&(a, c)| a == n.axis() && c == n.split()))
            .count();
        assert!(in_planes >= 1, "only {in_planes} splits at plate planes ({} nodes)", tree.nodes.len());
        let (mut wrong, mut boundary_misses, mut hits) = (0, 0, 0);
        for ray in &rays {
            let got = scene.intersect(ray).map(|h| h.t);
            let want = analytic(ray);
            hits += got.is_some() as usize;
            match (got, want) {
                (Some(t), Some((w, _))) if t == w => {}
                (None, None) => {}
                (None, Some((_, true))) if !robust => boundary_misses += 1,
                _ => {
                    wrong += 1;
                    if wrong < 5 {
                        eprintln!("robust {robust}: {ray:?}: got {got:?}, want {want:?}");
                    }
                }
            }
            // Occlusion agrees with the closest hit.
            assert_eq!(scene.occluded(ray), got.is_some(), "{ray:?}");
        }
        println!(
            "robust {robust}: {} rays, {hits} hits, {wrong} wrong, {boundary_misses} boundary misses, {in_planes} \
             splits in plate planes",
            rays.len()
        );
        assert_eq!(wrong, 0, "robust {robust}: {wrong} rays disagree with the analytic answer");
    }
}
