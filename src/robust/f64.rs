//! The double-precision path of the watertight test, taken when the `f32` test cannot
//! decide: an edge function within its rounding error bound of 0, a distance within its bound
//! of `tnear`, or values out of the range where the `f32` bounds hold.
//!
//! The ray frame is rebuilt in `f64` from the `f32` inputs (the origin, the direction and the
//! vertices are exact in `f64`), with the axes the `f32` test chose. Each vertex is again
//! transformed on its own and the edge functions are computed with the same operands in the
//! same order, so a shared edge gets exactly negated values in every triangle that takes this
//! path; the `f32` test sends a triangle here whenever the sign of one of its edges is in
//! doubt, and the `f64` error is some 10^9 times smaller than that doubt, so the two paths agree
//! on every edge either of them decides. Watertightness is kept and the signs are those of the
//! exact arithmetic except within about 10^-16 relative of an edge.
//!
//! The distance comes from the plane equation, `t = Ng . (p0 - o) / Ng . d`, rather than from
//! the sheared `T / det`: it is exact for axis-aligned triangles (a ray starting on a wall gets
//! `t = 0`, not a rounding residue) and it does not cancel for huge triangles near the origin
//! (vertices of 1e38), where the sheared depths are huge and of both signs.

use crate::geometry::TriangleHit;
use glam::{DVec3, Vec3};

/// The ray as the double-precision path needs it.
#[derive(Clone, Copy)]
pub(super) struct RayF64 {
    /// Origin.
    pub origin: Vec3,
    /// Direction.
    pub direction: Vec3,
    /// The axes of the sheared frame, as the `f32` test chose them: `[kx, ky, kz]`.
    pub axes: [usize; 3],
}

/// The hit of `ray` with the triangle `p` over `[tnear, tfar]` in double precision (and `t > 0`;
/// `tnear` is compared with the `f32` distance the query reports), with
/// the conventions of the `f32` test (both faces, `u` weights `p[1]`, degenerate triangles and
/// NaN miss).
#[cold]
#[inline(never)]
pub(super) fn intersect_f64(ray: &RayF64, p: [Vec3; 3], tnear: f32, tfar: f32) -> Option<TriangleHit> {
    let [kx, ky, kz] = ray.axes;
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
    let (sx, sy) = (d[kx] / d[kz], d[ky] / d[kz]);
    let shear = |p: Vec3| {
        let q = p.as_dvec3() - o;
        (q[kx] - sx * q[kz], q[ky] - sy * q[kz])
    };
    let (a, b, c) = (shear(p[0]), shear(p[1]), shear(p[2]));
    // The same operand order as the f32 test: U weights p0 (edge p1-p2), V p1, W p2.
    let u = c.0 * b.1 - c.1 * b.0;
    let v = a.0 * c.1 - a.1 * c.0;
    let w = b.0 * a.1 - b.1 * a.0;
    let front = u >= 0.0 && v >= 0.0 && w >= 0.0;
    let back = u <= 0.0 && v <= 0.0 && w <= 0.0;
    let det = u + v + w;
    if !(front || back) || det == 0.0 || !det.is_finite() {
        return None;
    }
    let q = p.map(Vec3::as_dvec3);
    let t = plane_distance(q, o, d);
    if !(t > 0.0 && t <= tfar as f64) {
        return None;
    }
    let t32 = t as f32;
    (t32 > 0.0 && t32 >= tnear && t32 <= tfar).then_some(TriangleHit {
        t: t32,
        u: (v / det) as f32,
        v: (w / det) as f32,
    })
}

/// The hit at the plane-equation distance in `f64`, for a triangle the `f32` test found the
/// ray inside (with barycentrics `u`, `v`) but whose `f32` distance is not known well enough.
#[cold]
#[inline(never)]
pub(super) fn plane_hit(ray: &RayF64, p: [Vec3; 3], u: f32, v: f32, tnear: f32, tfar: f32) -> Option<TriangleHit> {
    let t = plane_distance(p.map(Vec3::as_dvec3), ray.origin.as_dvec3(), ray.direction.as_dvec3());
    if !(t > 0.0 && t <= tfar as f64) {
        return None;
    }
    let t32 = t as f32;
    (t32 > 0.0 && t32 >= tnear && t32 <= tfar).then_some(TriangleHit { t: t32, u, v })
}

/// `Ng . (q0 - o) / Ng . d` with `Ng = (q1 - q0) x (q2 - q0)`: NaN for a zero normal or a ray
/// parallel to the plane (which then misses).
#[inline(always)]
fn plane_distance(q: [DVec3; 3], o: DVec3, d: DVec3) -> f64 {
    let ng = (q[1] - q[0]).cross(q[2] - q[0]);
    let den = ng.dot(d);
    if den == 0.0 {
        return f64::NAN;
    }
    ng.dot(q[0] - o) / den
}
