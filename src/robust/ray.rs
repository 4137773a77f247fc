//! The watertight ray/triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013, with error bounds that send every case rounding could
//! decide wrongly to a double-precision path.
//!
//! The ray is turned, once per ray, into a coordinate frame where it runs along +z from the
//! origin: the axes are permuted so that `kz` is the largest component of the direction, and the
//! other two are sheared away (`Sx`, `Sy`, `Sz`). Each vertex is transformed on its own, so a
//! vertex shared by two triangles gets the same coordinates in both, and the 2D edge functions
//! `U`, `V`, `W` of a shared edge are computed from the same operands in both (one is the exact
//! negation of the other: no FMA contraction happens in Rust).
//!
//! The paper trusts the sign of any non-zero `f32` edge function, exact only for the rounded
//! sheared vertices. Here each edge function and the distance are compared with a bound on
//! their rounding error (`bounds.rs`), and a case left in doubt is decided in `f64` by
//! [`super::f64`]: which path decides depends on the ray and the triangle, never `tnear`, `tfar`.
//!
//! The `f64` path rebuilds each vertex's sheared coordinates on its own, so a shared edge still
//! gets exactly negated values in every triangle that takes it, and its error is far below the
//! `f32` bound that sent a triangle there: both paths agree on every edge either one decides,
//! so a ray through a shared edge or vertex still hits at least one of the triangles and no ray
//! escapes a closed mesh.

use super::bounds::{
    BOUND_SAFETY, DET_OVER_EDGE_ERROR, EDGE_TO_DISTANCE, GAMMA_DEPTH, GAMMA_EDGE, GAMMA_SHEAR, MAX_RELATIVE_ERROR,
    SAFE_MAX, SAFE_MIN,
};
use super::f64::{RayF64, intersect_f64, plane_hit};
use crate::geometry::frame::{NEXT_AXIS, largest_axis, max2, min2};
use crate::geometry::{PreparedRay, Ray, Triangle, TriangleHit};
use glam::Vec3;

/// A ray prepared for robust mode's test, scalar ([`RobustRay::intersect`]) and 1:W
/// (`super::lanes`) alike: the axis permutation and the shear, with the origin in the frame's
/// axis order for the lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustRay {
    /// The ray origin; vertices are taken relative to it.
    pub origin: Vec3,
    /// The ray direction, for the `f64` path.
    pub direction: Vec3,
    /// Axis of the largest `|direction|` component, the new z.
    pub kz: usize,
    /// The new x: `(kz + 1) % 3`, swapped with `ky` when `direction[kz] < 0` (keeps the winding).
    pub kx: usize,
    /// The new y.
    pub ky: usize,
    /// `direction[kx] / direction[kz]`.
    pub sx: f32,
    /// `direction[ky] / direction[kz]`.
    pub sy: f32,
    /// `1 / direction[kz]`.
    pub sz: f32,
    /// `origin[kx]`, `origin[ky]`, `origin[kz]`.
    pub frame_origin: [f32; 3],
    /// Start of the segment; hits need `t >= tnear` (and `t > 0`).
    pub tnear: f32,
    /// The ray's mask.
    pub mask: u32,
}

/// A vertex in the ray's sheared frame (relative to the origin).
#[derive(Clone, Copy)]
pub(crate) struct Sheared {
    pub(crate) x: f32,
    pub(crate) y: f32,
    pub(crate) z: f32,
    /// `(p - o)[kz]`, before the scaling by `Sz`: the error of `x` and `y` grows with it.
    pub(crate) along: f32,
}

/// The largest of three magnitudes; see [`max2`] for NaN.
#[inline(always)]
fn max_abs(a: f32, b: f32, c: f32) -> f32 {
    max2(max2(a.abs(), b.abs()), c.abs())
}

/// `kx` and `ky` of the frame of `kz` for `direction`: swapped when `direction[kz] < 0`, which
/// keeps the winding (`det` has the sign of the triangle's orientation seen along the ray).
#[inline(always)]
fn frame_axes(direction: Vec3, kz: usize) -> (usize, usize) {
    let (kx, ky) = (NEXT_AXIS[kz], NEXT_AXIS[NEXT_AXIS[kz]]);
    if direction[kz] < 0.0 { (ky, kx) } else { (kx, ky) }
}

impl RobustRay {
    /// `ray` prepared. For a zero or non-finite direction the shear constants are NaN or
    /// infinite and every test misses (no panic).
    pub fn new(ray: &Ray) -> Self {
        let (origin, direction) = (ray.origin, ray.direction);
        let kz = largest_axis(direction);
        let (kx, ky) = frame_axes(direction, kz);
        let dz = direction[kz];
        RobustRay {
            origin,
            direction,
            kz,
            kx,
            ky,
            sx: direction[kx] / dz,
            sy: direction[ky] / dz,
            sz: 1.0 / dz,
            frame_origin: [origin[kx], origin[ky], origin[kz]],
            tnear: ray.tnear,
            mask: ray.mask,
        }
    }

    /// `p` in the ray's sheared frame: `x = (p - o)[kx] - Sx (p - o)[kz]`, `y` likewise,
    /// `z = Sz (p - o)[kz]`. A function of the vertex alone, so every triangle sharing it gets
    /// the same values.
    #[inline(always)]
    pub(crate) fn shear(&self, p: Vec3) -> Sheared {
        let a = p - self.origin;
        let along = a[self.kz];
        Sheared { x: a[self.kx] - self.sx * along, y: a[self.ky] - self.sy * along, z: self.sz * along, along }
    }

    /// The hit of this ray with the triangle `(p0, p1, p2)` over `[tnear, tfar]` and `t > 0`, or
    /// `None` (closed at `tnear`, as Embree's robust test is: a query continued at a hit's `t`
    /// finds it again, one continued at `t.next_up()` does not; an origin on the triangle
    /// never hits it). Both faces are hit; `u` weights `p1` and `v` weights `p2` (Embree's
    /// conventions). Degenerate triangles (`det` = 0) and any NaN miss.
    #[inline(always)]
    pub fn intersect(&self, p0: Vec3, p1: Vec3, p2: Vec3, tnear: f32, tfar: f32) -> Option<TriangleHit> {
        let (a, b, c) = (self.shear(p0), self.shear(p1), self.shear(p2));
        // Edge functions: U weights p0 (the edge p1-p2), V weights p1, W weights p2.
        let u = c.x * b.y - c.y * b.x;
        let v = a.x * c.y - a.y * c.x;
        let w = b.x * a.y - b.y * a.x;
        let det = u + v + w;
        let (max_x, max_y) = (max_abs(a.x, b.x, c.x), max_abs(a.y, b.y, c.y));
        let xy = max_x * max_y;
        // NaN anywhere makes det NaN; huge or tiny coordinates leave the bounds' range.
        if !(det.is_finite() && (SAFE_MIN..=SAFE_MAX).contains(&xy)) {
            return self.exact(p0, p1, p2, tnear, tfar);
        }
        let max_along = max_abs(a.along, b.along, c.along);
        let (err_x, err_y) = (GAMMA_SHEAR * (max_x + max_along), GAMMA_SHEAR * (max_y + max_along));
        // pbrt's deltaE: the products' rounding and the sheared coordinates' errors.
        let err_e = BOUND_SAFETY * 2.0 * (GAMMA_EDGE * xy + max_x * err_y + max_y * err_x);
        let (lo, hi) = (min2(min2(u, v), w), max2(max2(u, v), w));
        if lo < -err_e && hi > err_e {
            return None;
        }
        if !(lo > err_e || hi < -err_e) {
            return self.exact(p0, p1, p2, tnear, tfar);
        }
        let t_scaled = u * a.z + v * b.z + w * c.z;
        let safe = SAFE_MIN..=SAFE_MAX;
        if !(safe.contains(&det.abs()) && safe.contains(&t_scaled.abs())) {
            return self.exact(p0, p1, p2, tnear, tfar);
        }
        let abs_det = det.abs();
        // False for NaN too, which then goes to the f64 path.
        let det_known = DET_OVER_EDGE_ERROR * err_e <= abs_det;
        if !det_known {
            return self.exact(p0, p1, p2, tnear, tfar);
        }
        // The bound of |t - t_exact| |det|. t = T / det is the average of the depths z_i
        // weighted by e_i / det (all of one sign here, summing to 1), so the depths' rounding
        // and the sum's add up to 2 gamma(3) sum |e_i z_i| / |det|, the division's to
        // gamma(2) |t|, and the edge errors move the average by at most
        // sum |de_i| |z_i - t| / |det_exact| <= 3 err_e span_z / (|det| - 3 err_e), which is
        // at most 4 err_e span_z / |det| since |det| >= 12 err_e.
        let (z_min, z_max) = (min2(min2(a.z, b.z), c.z), max2(max2(a.z, b.z), c.z));
        let weighted = u.abs() * a.z.abs() + v.abs() * b.z.abs() + w.abs() * c.z.abs();
        let err_t = BOUND_SAFETY * (2.0 * GAMMA_DEPTH * weighted + GAMMA_EDGE * t_scaled.abs())
            + EDGE_TO_DISTANCE * err_e * (z_max - z_min);
        let t_signed = if det < 0.0 { -t_scaled } else { t_scaled };
        // Clearly behind the origin: a miss for every tnear >= 0.
        if t_signed < -err_t && tnear >= 0.0 {
            return None;
        }
        // The choice depends on the ray and the triangle only, never on tnear or tfar, so a
        // query continued from a hit (tnear = its t) finds the same t again, and one continued
        // from just past it does not find the triangle.
        let t_known = err_t <= MAX_RELATIVE_ERROR * t_scaled.abs();
        if !t_known {
            let inv = 1.0 / det;
            return plane_hit(&self.f64_ray(), [p0, p1, p2], v * inv, w * inv, tnear, tfar);
        }
        finish_f32(det, t_scaled, v, w, tnear, tfar)
    }

    /// This ray for the `f64` path.
    #[inline(always)]
    fn f64_ray(&self) -> RayF64 {
        RayF64 { origin: self.origin, direction: self.direction, axes: [self.kx, self.ky, self.kz] }
    }

    /// The `f64` path for this ray.
    #[inline(always)]
    fn exact(&self, p0: Vec3, p1: Vec3, p2: Vec3, tnear: f32, tfar: f32) -> Option<TriangleHit> {
        intersect_f64(&self.f64_ray(), [p0, p1, p2], tnear, tfar)
    }
}

impl PreparedRay for RobustRay {
    #[inline(always)]
    fn prepare(ray: &Ray) -> Self {
        RobustRay::new(ray)
    }

    #[inline(always)]
    fn mask(&self) -> u32 {
        self.mask
    }

    #[inline(always)]
    fn intersect(&self, triangle: &Triangle, tfar: f32) -> Option<TriangleHit> {
        RobustRay::intersect(self, triangle.p0, triangle.p1, triangle.p2, self.tnear, tfar)
    }
}

/// The scaled distance test and the division, in `f32`. The test `0 < T / det <= tfar` is first
/// made without dividing (`T` and `tfar * |det|` with the sign of `det` folded in), then on the
/// divided `t` itself, with `t >= tnear`, so the reported `t` always lies in `[tnear, tfar]`
/// and a query continued at it (`tnear = t`) computes the same `t` and finds it again.
#[inline(always)]
fn finish_f32(det: f32, t_scaled: f32, v: f32, w: f32, tnear: f32, tfar: f32) -> Option<TriangleHit> {
    let sign = if det < 0.0 { -1.0f32 } else { 1.0 };
    let (abs_det, t_signed) = (det * sign, t_scaled * sign);
    if !(t_signed > 0.0 && t_signed <= tfar * abs_det) {
        return None;
    }
    let inv = 1.0 / det;
    let t = t_scaled * inv;
    (t > 0.0 && t >= tnear && t <= tfar).then_some(TriangleHit { t, u: v * inv, v: w * inv })
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f32 = f32::INFINITY;

    fn hit(o: Vec3, d: Vec3, p: [Vec3; 3]) -> Option<TriangleHit> {
        RobustRay::new(&Ray::new(o, d)).intersect(p[0], p[1], p[2], 0.0, INF)
    }

    #[test]
    fn hits_front_and_back_in_embree_conventions() {
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let front = hit(Vec3::new(0.25, 0.5, 1.0), -Vec3::Z, tri).unwrap();
        assert_eq!(front, TriangleHit { t: 1.0, u: 0.25, v: 0.5 });
        let back = hit(Vec3::new(0.25, 0.5, -2.0), Vec3::Z, tri).unwrap();
        assert_eq!(back, TriangleHit { t: 2.0, u: 0.25, v: 0.5 });
        // Every axis as kz, with either sign.
        for axis in 0..3 {
            for s in [-1.0f32, 1.0] {
                let rot = |p: Vec3| Vec3::from_array(std::array::from_fn(|i| p[(i + 3 - axis) % 3]));
                let tri = tri.map(rot);
                let o = rot(Vec3::new(0.1, 0.2, -3.0 * s));
                let h = hit(o, rot(Vec3::Z * s), tri).unwrap();
                assert!((h.t - 3.0).abs() < 1e-6 && (h.u - 0.1).abs() < 1e-6 && (h.v - 0.2).abs() < 1e-6, "{h:?}");
            }
        }
    }

    #[test]
    fn respects_the_closed_segment_and_never_hits_at_the_origin() {
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let r = RobustRay::new(&Ray::new(Vec3::new(0.25, 0.25, 1.0), -Vec3::Z));
        assert!(r.intersect(tri[0], tri[1], tri[2], 0.0, 0.999).is_none());
        assert!(r.intersect(tri[0], tri[1], tri[2], 0.0, 1.0).is_some());
        assert!(r.intersect(tri[0], tri[1], tri[2], 1.0, 2.0).is_some());
        assert!(r.intersect(tri[0], tri[1], tri[2], 1.0f32.next_up(), 2.0).is_none());
        let on = RobustRay::new(&Ray::new(Vec3::new(0.25, 0.25, 0.0), -Vec3::Z));
        assert!(on.intersect(tri[0], tri[1], tri[2], 0.0, 2.0).is_none(), "t = 0 hits");
    }

    #[test]
    fn misses_outside_degenerate_parallel_and_nan() {
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert!(hit(Vec3::new(0.75, 0.75, 1.0), -Vec3::Z, tri).is_none());
        assert!(hit(Vec3::new(0.2, 0.2, 1.0), Vec3::X, tri).is_none());
        assert!(hit(Vec3::new(f32::NAN, 0.2, 1.0), -Vec3::Z, tri).is_none());
        assert!(hit(Vec3::new(0.2, 0.2, 1.0), Vec3::new(0.0, f32::NAN, -1.0), tri).is_none());
        assert!(hit(Vec3::new(0.2, 0.2, 1.0), Vec3::ZERO, tri).is_none());
        let needle = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        assert!(hit(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z, needle).is_none());
        let nan = [Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y];
        assert!(hit(Vec3::new(0.1, 0.1, 1.0), -Vec3::Z, nan).is_none());
        let r = RobustRay::new(&Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z));
        assert!(r.intersect(tri[0], tri[1], tri[2], 0.0, f32::NAN).is_none());
    }

    /// A fan of `n` triangles around `centre` in a tilted plane; `rim[i]` are the outer vertices.
    fn fan(n: usize) -> (Vec3, Vec<Vec3>) {
        let centre = Vec3::new(0.1, 0.3, 0.7);
        let rim = (0..n)
            .map(|i| {
                let a = i as f32 / n as f32 * std::f32::consts::TAU;
                centre + Vec3::new(a.cos() * 1.3, a.sin() * 0.9, 0.3 * a.cos() + 0.2 * a.sin())
            })
            .collect();
        (centre, rim)
    }

    #[test]
    fn rays_at_shared_edges_and_vertices_of_a_fan_always_hit() {
        let (centre, rim) = fan(37);
        let n = rim.len();
        let tris: Vec<[Vec3; 3]> = (0..n).map(|i| [centre, rim[i], rim[(i + 1) % n]]).collect();
        let mut targets = vec![centre];
        for &r in &rim {
            for k in 1..16 {
                targets.push(centre.lerp(r, k as f32 / 16.0));
            }
        }
        let mut rays = 0;
        for (j, &target) in targets.iter().enumerate() {
            for k in 0..40 {
                let s = (j * 40 + k) as f32;
                let origin = Vec3::new((s * 0.618).sin() * 3.0, (s * 0.377).cos() * 3.0, 2.0 + (s * 0.1).sin());
                let (o, d) = if k % 2 == 0 { (origin, target - origin) } else { (origin, (target - origin) * 0.37) };
                let r = RobustRay::new(&Ray::new(o, d));
                let hits = tris.iter().filter(|t| r.intersect(t[0], t[1], t[2], 0.0, INF).is_some()).count();
                assert!(hits >= 1, "ray {o} -> {target} slipped through the fan");
                rays += 1;
            }
        }
        assert!(rays > 10_000);
    }

    #[test]
    fn exact_zero_edges_take_the_double_path() {
        // The ray runs exactly along the line x = y through the diagonal edge of two triangles
        // of a unit square: U of the shared edge is exactly 0 in f32.
        let (p00, p10, p01, p11) = (Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0));
        let r = RobustRay::new(&Ray::new(Vec3::new(0.3, 0.3, 1.0), -Vec3::Z));
        let a = r.intersect(p00, p10, p11, 0.0, INF);
        let b = r.intersect(p00, p11, p01, 0.0, INF);
        assert!(a.is_some() && b.is_some(), "{a:?} {b:?}");
    }

    #[test]
    fn works_at_extreme_scales() {
        for scale in [2f32.powi(-66), 2f32.powi(-33), 2f32.powi(33), 2f32.powi(66)] {
            let tri = [Vec3::ZERO, Vec3::new(30.0, 0.0, 0.0), Vec3::new(0.0, 30.0, 5.0)].map(|p| p * scale);
            let o = Vec3::new(3.0, 7.0, 20.0) * scale;
            let d = Vec3::new(0.01, -0.02, -1.0) * scale;
            let h = hit(o, d, tri).unwrap_or_else(|| panic!("scale {scale}"));
            let reference = hit(o / scale, d / scale, tri.map(|p| p / scale)).unwrap();
            assert!((h.t - reference.t).abs() <= 1e-5 * reference.t, "{h:?} {reference:?}");
        }
    }
    #[test]
    fn a_ray_starting_on_a_far_wall_does_not_hit_it() {
        // An axis-aligned wall far from the origin; the ray starts exactly in its plane, where
        // the f32 T is a rounding residue of either sign and the exact t is 0 (never a hit).
        let shift = 348_200.0f32;
        let wall = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(37.0, 0.0, 0.0), Vec3::new(0.0, 29.0, 0.0)];
        let wall = wall.map(|p| p + Vec3::splat(shift));
        for k in 0..1000 {
            let s = k as f32;
            let o = Vec3::new(shift + 3.0 + (s * 0.37).fract() * 20.0, shift + 2.0 + (s * 0.61).fract() * 10.0, shift);
            let d = Vec3::new((s * 0.7).sin(), (s * 1.3).cos(), 0.2 + (s * 0.11).fract());
            assert!(hit(o, d, wall).is_none(), "ray {k} from the wall hit it");
            assert!(hit(o, -d, wall).is_none(), "ray {k} from the wall hit it");
        }
    }

    #[test]
    fn a_query_continued_at_a_hit_finds_it_again_and_one_continued_past_it_does_not() {
        let tri = [Vec3::new(-1.0, -1.0, 0.3), Vec3::new(2.0, -0.5, 0.1), Vec3::new(0.1, 1.7, -0.2)];
        for k in 0..2000 {
            let s = k as f32;
            let o = Vec3::new((s * 0.3).sin(), (s * 0.7).cos(), 3.0 + (s * 0.13).sin());
            let d = Vec3::new((s * 0.17).fract() - 0.5, (s * 0.29).fract() - 0.5, -1.0) * (1.0 + s * 1e-3);
            let r = RobustRay::new(&Ray::new(o, d));
            if let Some(h) = r.intersect(tri[0], tri[1], tri[2], 0.0, INF) {
                assert_eq!(r.intersect(tri[0], tri[1], tri[2], h.t, INF), Some(h), "ray {k} at tnear = t");
                assert!(r.intersect(tri[0], tri[1], tri[2], h.t.next_up(), INF).is_none(), "ray {k} hit twice");
            }
        }
    }

    #[test]
    fn needles_are_judged_on_their_exact_vertices() {
        // A needle one ulp wide: rays through its inside hit, rays just beside it miss, as the
        // exact answer (Möller-Trumbore in f64 on the rounded direction) says, though the f32
        // rounding of |p - o| is wider than the needle.
        let (p, q) = (Vec3::new(0.7512, 0.2531, 0.5077), Vec3::new(-0.5123, -0.2467, -0.7539));
        let needle = [p, q, Vec3::new(f32::from_bits(p.x.to_bits() + 1), p.y, p.z)];
        let o = Vec3::new(0.3131, 1.7173, 1.9041);
        let [a, b, c] = needle.map(|v| v.as_dvec3());
        for k in 1..200 {
            let s = k as f64 / 200.0;
            let beside = [0.5, -0.5, 1.5][k % 3];
            // A point at fraction s along the needle, across it at `beside` of its width.
            let target = a + (b - a) * s + (c - a) * (1.0 - s) * beside;
            let d = (target - o.as_dvec3()).as_vec3();
            let exact = {
                let (o, d) = (o.as_dvec3(), d.as_dvec3());
                let (e1, e2) = (b - a, c - a);
                let pv = d.cross(e2);
                let det = e1.dot(pv);
                let (sv, qv) = (o - a, (o - a).cross(e1));
                let (u, v) = (sv.dot(pv) / det, d.dot(qv) / det);
                u >= 0.0 && v >= 0.0 && u + v <= 1.0
            };
            assert_eq!(hit(o, d, needle).is_some(), exact, "ray {k}");
        }
    }

    #[test]
    fn a_triangle_of_1e38_is_hit_at_the_right_distance() {
        let huge = [Vec3::new(-1e38, -1e38, -0.5), Vec3::new(1e38, -1e38, -0.5), Vec3::new(0.0, 1e38, -0.5)];
        for d in [Vec3::new(0.9, 0.1, -0.2), Vec3::new(-0.2, 0.8, -0.1), Vec3::new(0.0, 0.0, -1.0)] {
            let h = hit(Vec3::new(0.01, 0.02, 0.03), d, huge).expect("the huge triangle is hit");
            let want = 0.53 / -d.z;
            assert!((h.t - want).abs() <= 1e-6 * want, "{h:?}, want t = {want}");
        }
    }
    /// Random triangles of sizes 1e-3 to 1e3, translated up to 1e5, hit by rays aimed at points
    /// on and a few ulps beside their edges and vertices (the hardest cases for the bounds),
    /// and at random points: whenever the f32 test decides, it decides as the f64 path, and
    /// its distance lies within its stated bound of the f64 one.
    #[test]
    fn the_f32_decisions_agree_with_the_f64_path() {
        let mut rng = crate::rng::SplitMix64::new(17);
        let mut r = move || rng.next_signed_f32();
        let mut near_edge = 0;
        for k in 0..200_000 {
            let size = 10f32.powf(3.0 * r());
            let shift = Vec3::new(r(), r(), r()) * 10f32.powf(5.0 * r().abs());
            let p = [0; 3].map(|_| shift + Vec3::new(r(), r(), r()) * size);
            let o = shift + Vec3::new(r(), r(), r()) * size * 10f32.powf(2.0 * r());
            let (a, b) = (r().abs(), r().abs());
            let target = match k % 4 {
                0 => p[0].lerp(p[1], a),
                1 => p[k % 3],
                2 => p[0].lerp(p[2], a) + Vec3::new(r(), r(), r()) * size * 1e-7,
                _ => p[0] + (p[1] - p[0]) * a * (1.0 - b) + (p[2] - p[0]) * b,
            };
            let d = target - o;
            let ray = RobustRay::new(&Ray::new(o, d));
            let fast = ray.intersect(p[0], p[1], p[2], 0.0, INF);
            let exact = intersect_f64(&ray.f64_ray(), p, 0.0, INF);
            near_edge += (k % 4 != 3) as usize;
            assert_eq!(fast.is_some(), exact.is_some(), "case {k}: {fast:?} against f64 {exact:?}");
            if let (Some(f), Some(e)) = (fast, exact) {
                let bound = 2.0 * MAX_RELATIVE_ERROR * e.t + f32::EPSILON * e.t;
                assert!((f.t - e.t).abs() <= bound, "case {k}: t {} against f64 {}", f.t, e.t);
            }
        }
        assert!(near_edge > 100_000);
    }
}
