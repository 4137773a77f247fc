//! The default ray/triangle test, the scalar reference every packed path of the default mode
//! must agree with bit for bit: the watertight test of Woop, Benthin and Wald ("Watertight
//! Ray/Triangle Intersection", JCGT 2(1), 2013) in `f32` only.
//!
//! Robust mode's form of the same test (`crate::robust`) adds error bounds and a
//! double-precision fallback, which make its answers exact for the stored vertices (needles,
//! rays starting on a triangle, vertices of 1e38). Watertightness does not need them: each
//! vertex is sheared on its own, so a vertex shared by two triangles gets the same `f32`
//! coordinates in both, and the edge function of an edge `(p, q)`, `q.x p.y - q.y p.x`, is the
//! exact negation of that of `(q, p)` (the products commute and no FMA contraction happens in
//! Rust). Its sign is the exact sign of the 2D determinant of the rounded sheared vertices or
//! zero (rounding is monotone, so the two products cannot swap order), and the inside test
//! accepts zero on either side: of the triangles around a shared edge or vertex, the one
//! whose rounded projection holds the ray is always accepted, and no ray passes between them.

use super::frame::{NEXT_AXIS, largest_axis, max2, min2};
use super::ray::Ray;
use glam::Vec3;

/// A triangle: its three vertices, exactly as given (the same values in every triangle that
/// shares them, which the watertight tests need).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// First vertex.
    pub p0: Vec3,
    /// Second vertex (weighted by `u`).
    pub p1: Vec3,
    /// Third vertex (weighted by `v`).
    pub p2: Vec3,
}

/// Where a ray meets a triangle: ray parameter and barycentrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Ray parameter.
    pub t: f32,
    /// Weight of `p1`.
    pub u: f32,
    /// Weight of `p2`.
    pub v: f32,
}

/// A ray prepared once per query for one triangle test, the scalar leaves' and the 1:W
/// groups' alike: [`ShearedRay`] for the default test, `crate::robust::RobustRay` for robust
/// mode's.
pub trait PreparedRay: Copy {
    /// `ray` prepared.
    fn prepare(ray: &Ray) -> Self;

    /// The ray's mask, matched against each triangle's.
    fn mask(&self) -> u32;

    /// The hit of this ray with `triangle` over `(tnear, tfar]` of the prepared ray's `tnear`.
    fn intersect(&self, triangle: &Triangle, tfar: f32) -> Option<TriangleHit>;
}

/// A ray prepared for the default test, scalar ([`Triangle::intersect_sheared`]) and 1:W
/// (`crate::simd`) alike: the frame of axis `kz`, the largest `|direction|` component, with
/// `kx = (kz + 1) % 3` and `ky = (kz + 2) % 3` (no swap to keep the winding, which robust mode
/// makes: the default test hits both faces, and with the axes fixed by `kz` the 1:W form
/// computes the same bits; the swap negates the edge functions exactly except that `x - x` is
/// `+0` both ways, which would flip the sign of a zero barycentric), and the shear made from one
/// reciprocal, `Sz = 1 / d[kz]`, `Sx = d[kx] Sz`, `Sy = d[ky] Sz` (one division where robust
/// mode makes three; `Sx` and `Sy` rounded twice, which the default test, having no error
/// bounds, may take). Depths stay unscaled, so no `Sz` is kept.
///
/// The origin and direction stay in the world's axis order: the 1:W kernel is instantiated once
/// per `kz` with constant indices, and indexing by a run-time axis there added work to every
/// query. Each value is broadcast to the lanes where it is used (one load either way; a struct
/// of splatted vectors made a packet's per-lane state ten vectors large and cost copies of it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearedRay {
    /// The axis of the largest `|direction|` component.
    pub kz: usize,
    /// The origin, by world axis.
    pub origin: [f32; 3],
    /// `Sx`, `Sy`.
    pub shear: [f32; 2],
    /// The direction, by world axis.
    pub dir: [f32; 3],
    /// Start of the segment; hits need `t > tnear`.
    pub tnear: f32,
    /// The ray's mask.
    pub mask: u32,
}

impl ShearedRay {
    /// `ray` prepared for the default test. For a zero or non-finite direction the shear is NaN
    /// or infinite and every test misses (no panic).
    #[inline(always)]
    pub fn new(ray: &Ray) -> Self {
        let (o, d) = (ray.origin.to_array(), ray.direction.to_array());
        let kz = largest_axis(ray.direction);
        let (kx, ky) = (NEXT_AXIS[kz], NEXT_AXIS[NEXT_AXIS[kz]]);
        let sz = 1.0 / d[kz];
        ShearedRay { kz, origin: o, shear: [d[kx] * sz, d[ky] * sz], dir: d, tnear: ray.tnear, mask: ray.mask }
    }
}

impl PreparedRay for ShearedRay {
    #[inline(always)]
    fn prepare(ray: &Ray) -> Self {
        ShearedRay::new(ray)
    }

    #[inline(always)]
    fn mask(&self) -> u32 {
        self.mask
    }

    #[inline(always)]
    fn intersect(&self, triangle: &Triangle, tfar: f32) -> Option<TriangleHit> {
        triangle.intersect_sheared(self, tfar)
    }
}

impl Triangle {
    /// The triangle `(p0, p1, p2)`.
    pub fn new(p0: Vec3, p1: Vec3, p2: Vec3) -> Self {
        Triangle { p0, p1, p2 }
    }

    /// The unnormalised geometric normal `cross(p1 - p0, p2 - p0)` (Embree's `Ng`).
    pub fn normal(&self) -> Vec3 {
        (self.p1 - self.p0).cross(self.p2 - self.p0)
    }

    /// [`Self::intersect_sheared`] for a ray prepared on the spot (for one-off tests; a
    /// traversal prepares its ray once).
    #[inline(always)]
    pub fn intersect(&self, origin: Vec3, dir: Vec3, tnear: f32, tfar: f32) -> Option<TriangleHit> {
        self.intersect_sheared(&ShearedRay::new(&Ray::segment(origin, dir, tnear, tfar)), tfar)
    }

    /// The default test over `(ray.tnear, tfar]`. With the vertices sheared into the ray's
    /// frame, the edge functions `U` (edge `p1 p2`, weighting `p0`), `V` and `W` are 2D cross
    /// products; the ray misses when one is negative and another positive (zero counts as
    /// inside, on both sides of an edge) or when `det = U + V + W` is zero. Then `u = V / det`,
    /// `v = W / det`, and the distance comes from the plane, `t = Ng . (p0 - o) / Ng . d` (the
    /// dot products summed in the frame's axis order), as in Embree's Moller-Trumbore: Woop's
    /// `T / det` is a rounding residue for a ray starting on or near the triangle (a shadow or
    /// diffuse ray leaving a surface), which then hits its own surface again.
    ///
    /// Both faces are hit. Returns `None` for a ray in the triangle's plane or a degenerate
    /// triangle (`det` or `Ng . d` = 0) and whenever any quantity is NaN (a NaN makes `det`
    /// NaN, and every comparison with NaN is false), and only reports `t` with
    /// `tnear < t <= tfar`. The mask is not looked at.
    #[inline(always)]
    pub fn intersect_sheared(&self, ray: &ShearedRay, tfar: f32) -> Option<TriangleHit> {
        let k = [NEXT_AXIS[ray.kz], NEXT_AXIS[NEXT_AXIS[ray.kz]], ray.kz];
        let origin = Vec3::from_array(ray.origin);
        // `p` in the frame: `(p - o)[kx] - Sx (p - o)[kz]`, `(p - o)[ky] - Sy (p - o)[kz]`; a
        // function of the vertex alone, so every triangle sharing it gets the same values.
        let shear = |p: Vec3| {
            let a = p - origin;
            (a[k[0]] - ray.shear[0] * a[k[2]], a[k[1]] - ray.shear[1] * a[k[2]])
        };
        let (a, b, c) = (shear(self.p0), shear(self.p1), shear(self.p2));
        let u = c.0 * b.1 - c.1 * b.0;
        let v = a.0 * c.1 - a.1 * c.0;
        let w = b.0 * a.1 - b.1 * a.0;
        let det = u + v + w;
        let (lo, hi) = (min2(min2(u, v), w), max2(max2(u, v), w));
        let outside = lo < 0.0 && hi > 0.0;
        // False for NaN too.
        let nonzero = det.abs() > 0.0;
        if outside || !nonzero {
            return None;
        }
        let d = ray.dir;
        let (ng, to_p0) = (self.normal(), self.p0 - origin);
        let den = ng[k[0]] * d[k[0]] + ng[k[1]] * d[k[1]] + ng[k[2]] * d[k[2]];
        let t = (ng[k[0]] * to_p0[k[0]] + ng[k[1]] * to_p0[k[1]] + ng[k[2]] * to_p0[k[2]]) / den;
        // False for NaN too.
        let crosses = den.abs() > 0.0;
        if !(crosses && t > ray.tnear && t <= tfar) {
            return None;
        }
        let inv = 1.0 / det;
        Some(TriangleHit { t, u: v * inv, v: w * inv })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// The default test kdrt had before (Embree's form of Moller-Trumbore: edges from `p0`,
    /// barycentrics scaled by `det`), kept here as the control that shows the watertightness
    /// test below can fail: its edge functions of a shared edge come from different vertices
    /// in the two triangles, so rays through the edge can miss both.
    fn moller_trumbore(p: [Vec3; 3], origin: Vec3, dir: Vec3) -> bool {
        let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
        let ng = e1.cross(e2);
        let r = (p[0] - origin).cross(dir);
        let den = ng.dot(dir);
        let sign = if den < 0.0 { -1.0 } else { 1.0 };
        let (abs_den, u, v) = (den * sign, e2.dot(r) * sign, -e1.dot(r) * sign);
        abs_den > 0.0 && u >= 0.0 && v >= 0.0 && u + v <= abs_den && ng.dot(p[0] - origin) * sign > 0.0
    }

    /// Slopes of the plane of [`escapes`]'s grid.
    const SLOPE_X: f32 = 0.37;
    /// See [`SLOPE_X`].
    const SLOPE_Y: f32 = -0.21;

    /// Rays from random origins on either side, aimed exactly at the shared vertices and at
    /// points of the shared edges of a grid of `n x n` quads (two triangles each, vertices
    /// jittered within the plane, so no ray merely touches a ridge) in a tilted plane far from
    /// the coordinate origin, crossing it at 40 degrees or less from its normal: how many rays
    /// the test `hits` misses on every triangle.
    fn escapes(n: usize, hits: impl Fn([Vec3; 3], Vec3, Vec3) -> bool) -> usize {
        let mut rng = SplitMix64::new(7);
        let offset = Vec3::new(1234.5, -987.25, 321.0);
        let grid: Vec<Vec3> = (0..(n + 1) * (n + 1))
            .map(|k| {
                let (i, j) = ((k % (n + 1)) as f32, (k / (n + 1)) as f32);
                let (x, y) = (i + rng.next_signed_f32() * 0.3, j + rng.next_signed_f32() * 0.3);
                offset + Vec3::new(x, y, SLOPE_X * x + SLOPE_Y * y)
            })
            .collect();
        let at = |i: usize, j: usize| grid[j * (n + 1) + i];
        let normal = Vec3::new(-SLOPE_X, -SLOPE_Y, 1.0).normalize();
        let mut tris = Vec::new();
        for j in 0..n {
            for i in 0..n {
                tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
        let mut missed = 0;
        for j in 1..n {
            for i in 1..n {
                let p = at(i, j);
                let targets = [p, p.lerp(at(i + 1, j), 0.5), p.lerp(at(i + 1, j + 1), 0.3), p.lerp(at(i, j + 1), 0.7)];
                for target in targets {
                    for _ in 0..8 {
                        let tilt = Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32());
                        let dir = normal + tilt * 0.5;
                        let side = if rng.next_u64().is_multiple_of(2) { 1.0 } else { -1.0 };
                        let origin = target + dir * side * (5.0 + 50.0 * rng.next_f32());
                        let d = target - origin;
                        missed += usize::from(!tris.iter().any(|&t| hits(t, origin, d)));
                    }
                }
            }
        }
        missed
    }

    #[test]
    fn rays_at_shared_vertices_and_edges_never_pass_between_triangles() {
        const N: usize = 24;
        let control = escapes(N, moller_trumbore);
        assert!(control > 0, "the control (Moller-Trumbore) must let some rays through");
        println!("Moller-Trumbore let {control} of {} rays through", (N - 1) * (N - 1) * 32);
        let missed =
            escapes(N, |p, o, d| Triangle::new(p[0], p[1], p[2]).intersect(o, d, 0.0, f32::INFINITY).is_some());
        assert_eq!(missed, 0, "rays passed between triangles ({control} with Moller-Trumbore)");
    }

    fn unit() -> Triangle {
        Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y)
    }

    #[test]
    fn hits_front_and_back_with_barycentrics() {
        let tri = unit();
        let front = tri.intersect(Vec3::new(0.25, 0.5, 1.0), -Vec3::Z, 0.0, f32::INFINITY).unwrap();
        assert_eq!(front, TriangleHit { t: 1.0, u: 0.25, v: 0.5 });
        let back = tri.intersect(Vec3::new(0.25, 0.5, -2.0), Vec3::Z, 0.0, f32::INFINITY).unwrap();
        assert_eq!(back.t, 2.0);
        assert_eq!(tri.normal(), Vec3::Z);
    }

    #[test]
    fn respects_the_segment() {
        let tri = unit();
        let o = Vec3::new(0.25, 0.25, 1.0);
        assert!(tri.intersect(o, -Vec3::Z, 0.0, 0.999).is_none());
        assert!(tri.intersect(o, -Vec3::Z, 0.0, 1.0).is_some());
        assert!(tri.intersect(o, -Vec3::Z, 1.0, 2.0).is_none());
    }

    #[test]
    fn misses_outside_parallel_and_nan() {
        let tri = unit();
        assert!(tri.intersect(Vec3::new(0.75, 0.75, 1.0), -Vec3::Z, 0.0, f32::INFINITY).is_none());
        assert!(tri.intersect(Vec3::new(0.2, 0.2, 1.0), Vec3::X, 0.0, f32::INFINITY).is_none());
        let nan = Vec3::new(f32::NAN, 0.2, 1.0);
        assert!(tri.intersect(nan, -Vec3::Z, 0.0, f32::INFINITY).is_none());
    }
}
