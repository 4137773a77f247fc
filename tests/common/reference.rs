//! Brute force: the closest hit of a ray found by testing every triangle, the reference a tree's
//! answer is compared with. Two tests, for two kinds of comparison:
//! - [`closest_hit`] runs kdrt's scalar test (`Triangle`) in `f32`, so a tree that
//!   visits the right leaves gives the same answer to the bit;
//! - [`closest_hit_f64`] runs Möller-Trumbore in `f64` on the stored vertices, the exact answer
//!   the robust mode is held to within a tolerance ([`agrees`]).

use glam::{DVec3, Vec3};
use kdrt::geometry::Triangle;
use kdrt::{Ray, TriangleMesh};

/// The triangles of `mesh` in index order, as vertex triples. Panics on an index out of range.
pub fn triangles(mesh: &TriangleMesh) -> Vec<[Vec3; 3]> {
    mesh.indices.iter().map(|idx| idx.map(|i| Vec3::from(mesh.positions[i as usize]))).collect()
}

/// `tris` ready for the scalar test, in the same order.
pub fn prepared(tris: &[[Vec3; 3]]) -> Vec<Triangle> {
    tris.iter().map(|&[a, b, c]| Triangle::new(a, b, c)).collect()
}

/// The closest hit of `ray` among `tris` by kdrt's scalar test: `(t, index into tris)`. On a tie
/// the first triangle in order keeps the hit.
pub fn closest_hit(tris: &[Triangle], ray: &Ray) -> Option<(f32, u32)> {
    let mut best: Option<(f32, u32)> = None;
    for (prim, tri) in tris.iter().enumerate() {
        let tfar = best.map_or(ray.tfar, |b| b.0);
        if let Some(h) = tri.intersect(ray.origin, ray.direction, ray.tnear, tfar) {
            best = Some((h.t, prim as u32));
        }
    }
    best
}

/// The valid triangles of `mesh` (indices in range, finite vertices) with their indices: what
/// the `f64` reference tests, where a mesh may hold hostile triangles.
pub fn valid_triangles(mesh: &TriangleMesh) -> Vec<(u32, [Vec3; 3])> {
    mesh.indices
        .iter()
        .enumerate()
        .filter_map(|(i, tri)| {
            let v = tri.map(|k| mesh.positions.get(k as usize).map(|&p| Vec3::from(p)));
            let [Some(a), Some(b), Some(c)] = v else { return None };
            [a, b, c].iter().all(|p| p.is_finite()).then_some((i as u32, [a, b, c]))
        })
        .collect()
}

/// The ray/triangle test in `f64` on the stored `f32` vertices (Möller-Trumbore, both faces,
/// `tnear < t <= tfar`): the reference answer.
pub fn hit_f64(o: DVec3, d: DVec3, tri: &[Vec3; 3], tnear: f64, tfar: f64) -> Option<f64> {
    let [p0, p1, p2] = tri.map(|p| p.as_dvec3());
    let (e1, e2) = (p1 - p0, p2 - p0);
    let pvec = d.cross(e2);
    let det = e1.dot(pvec);
    if det == 0.0 || det.is_nan() {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - p0;
    let u = s.dot(pvec) * inv;
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    let t = e2.dot(q) * inv;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > tnear && t <= tfar).then_some(t)
}

/// The closest hit of `ray` among `tris` in `f64`: `(t, index into mesh)`.
pub fn closest_hit_f64(tris: &[(u32, [Vec3; 3])], ray: &Ray) -> Option<(f64, u32)> {
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
    let mut best: Option<(f64, u32)> = None;
    for (prim, tri) in tris {
        let tfar = best.map_or(ray.tfar as f64, |b| b.0);
        if let Some(t) = hit_f64(o, d, tri, ray.tnear as f64, tfar) {
            best = Some((t, *prim));
        }
    }
    best
}

/// True when kdrt's answer `(t, prim)` matches the brute-force one: both miss, or both hit at
/// distances within `1e-4` relative (a hit on another triangle at the same distance, a tie on a
/// shared edge, agrees).
pub fn agrees(kdrt: Option<(f32, u32)>, reference: Option<(f64, u32)>) -> bool {
    match (kdrt, reference) {
        (None, None) => true,
        (Some((t, p)), Some((tr, pr))) => p == pr || (t as f64 - tr).abs() <= 1e-4 * tr.abs().max(1e-30),
        _ => false,
    }
}
