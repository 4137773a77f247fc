//! The watertight ray/triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013.
//!
//! The ray is turned, once per ray, into a coordinate frame where it runs along +z from the
//! origin: the axes are permuted so that `kz` is the largest component of the direction, and the
//! other two are sheared away (`Sx`, `Sy`, `Sz`). Each vertex is transformed on its own, so a
//! vertex shared by two triangles gets the same coordinates in both, and the 2D edge functions
//! `U`, `V`, `W` of a shared edge are computed from the same operands in both (one is the exact
//! negation of the other: no FMA contraction happens in Rust). Since rounding is monotonic, a
//! non-zero, finite `f32` edge function has the sign of the exact one; where it rounds to zero (or
//! overflows) all three are recomputed in `f64`, where the products of `f32` values are exact and
//! the difference is rounded once, so the sign is exact. A ray through a shared edge or vertex
//! therefore hits at least one of the triangles: no ray escapes a closed mesh.
//!
//! The distance is `T / det` with `T` and `det` from the edge functions. When they are not safely
//! in `f32` range (far tiny or huge scenes) they are recomputed in `f64`, which keeps the test right
//! at scales of 2^-66 to 2^66 where the `f32` products underflow or overflow.

use super::TriangleHit;
use glam::Vec3;

/// `|det|` and `|T|` below this are recomputed in `f64`: `f32` products of such values lose
/// digits to underflow (2^-100, far above the smallest normal 2^-126).
const SAFE_MIN: f32 = 7.888_609e-31;
/// `|det|` and `|T|` above this are recomputed in `f64`: their products would overflow (2^100).
const SAFE_MAX: f32 = 1.267_650_6e30;

const _: () = assert!(SAFE_MIN == 1.0 / (1u128 << 100) as f32 && SAFE_MAX == (1u128 << 100) as f32);

/// The per-ray precomputation of the watertight test: the axis permutation and the shear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WatertightRay {
    /// The ray origin; vertices are taken relative to it.
    pub origin: Vec3,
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
}

/// A vertex in the ray's sheared frame (relative to the origin).
#[derive(Clone, Copy)]
struct Sheared {
    x: f32,
    y: f32,
    z: f32,
}

impl WatertightRay {
    /// Prepares a ray. For a zero or non-finite direction the shear constants are NaN or
    /// infinite and every test misses (no panic).
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        let abs = direction.abs();
        let kz = if abs.x >= abs.y && abs.x >= abs.z {
            0
        } else if abs.y >= abs.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if direction[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let dz = direction[kz];
        WatertightRay { origin, kz, kx, ky, sx: direction[kx] / dz, sy: direction[ky] / dz, sz: 1.0 / dz }
    }

    #[inline(always)]
    fn shear(&self, p: Vec3) -> Sheared {
        let a = p - self.origin;
        Sheared { x: a[self.kx] - self.sx * a[self.kz], y: a[self.ky] - self.sy * a[self.kz], z: self.sz * a[self.kz] }
    }

    /// The hit of this ray with the triangle `(p0, p1, p2)` over `tnear < t <= tfar`, or
    /// `None`. Both faces are hit; `u` weights `p1` and `v` weights `p2` (Embree's
    /// conventions). Degenerate triangles (`det` = 0) and any NaN miss.
    #[inline(always)]
    pub fn intersect(&self, p0: Vec3, p1: Vec3, p2: Vec3, tnear: f32, tfar: f32) -> Option<TriangleHit> {
        let (a, b, c) = (self.shear(p0), self.shear(p1), self.shear(p2));
        // Edge functions: U weights p0 (the edge p1-p2), V weights p1, W weights p2.
        let mut u = c.x * b.y - c.y * b.x;
        let mut v = a.x * c.y - a.y * c.x;
        let mut w = b.x * a.y - b.y * a.x;
        let exact = !(u != 0.0 && v != 0.0 && w != 0.0 && (u + v + w).is_finite());
        let wide = if exact { Some(edges_f64(a, b, c)) } else { None };
        if let Some((u64_, v64, w64)) = wide {
            // Only the signs matter below; the f64 values are kept for det and T.
            (u, v, w) = (sign_of(u64_), sign_of(v64), sign_of(w64));
        }
        let front = u >= 0.0 && v >= 0.0 && w >= 0.0;
        let back = u <= 0.0 && v <= 0.0 && w <= 0.0;
        if !(front || back) {
            return None;
        }
        match wide {
            None => {
                let det = u + v + w;
                let t_scaled = u * a.z + v * b.z + w * c.z;
                let (abs_det, abs_t) = (det.abs(), t_scaled.abs());
                let safe = SAFE_MIN..=SAFE_MAX;
                if safe.contains(&abs_det) && safe.contains(&abs_t) {
                    return finish_f32(det, t_scaled, v, w, tnear, tfar);
                }
                let (u, v, w) = edges_f64(a, b, c);
                finish_f64(u, v, w, a, b, c, tnear, tfar)
            }
            Some((u, v, w)) => finish_f64(u, v, w, a, b, c, tnear, tfar),
        }
    }
}

/// +1, -1 or 0 (NaN gives NaN, which fails every comparison).
#[inline(always)]
fn sign_of(x: f64) -> f32 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x as f32
    }
}

/// The edge functions in `f64`: each product of two `f32` values is exact there and the
/// difference is rounded once, so the signs are exact.
#[cold]
#[inline(never)]
fn edges_f64(a: Sheared, b: Sheared, c: Sheared) -> (f64, f64, f64) {
    let f = |x: f32| x as f64;
    let u = f(c.x) * f(b.y) - f(c.y) * f(b.x);
    let v = f(a.x) * f(c.y) - f(a.y) * f(c.x);
    let w = f(b.x) * f(a.y) - f(b.y) * f(a.x);
    (u, v, w)
}

/// The scaled distance test and the division, in `f32`. The test `tnear < T / det <= tfar` is
/// first made without dividing (`T` and `tnear * |det|` with the sign of `det` folded in), then
/// on the divided `t` itself, so the reported `t` always lies in `(tnear, tfar]`.
#[inline(always)]
fn finish_f32(det: f32, t_scaled: f32, v: f32, w: f32, tnear: f32, tfar: f32) -> Option<TriangleHit> {
    let sign = if det < 0.0 { -1.0f32 } else { 1.0 };
    let (abs_det, t_signed) = (det * sign, t_scaled * sign);
    if !(t_signed > tnear * abs_det && t_signed <= tfar * abs_det) {
        return None;
    }
    let inv = 1.0 / det;
    let t = t_scaled * inv;
    (t > tnear && t <= tfar).then_some(TriangleHit { t, u: v * inv, v: w * inv })
}

/// [`finish_f32`] in `f64`, for `det` or `T` out of safe `f32` range, or exact edge functions.
#[cold]
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn finish_f64(
    u: f64,
    v: f64,
    w: f64,
    a: Sheared,
    b: Sheared,
    c: Sheared,
    tnear: f32,
    tfar: f32,
) -> Option<TriangleHit> {
    let det = u + v + w;
    if det == 0.0 || det.is_nan() {
        return None;
    }
    let t_scaled = u * a.z as f64 + v * b.z as f64 + w * c.z as f64;
    let t = (t_scaled / det) as f32;
    (t > tnear && t <= tfar).then_some(TriangleHit { t, u: (v / det) as f32, v: (w / det) as f32 })
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f32 = f32::INFINITY;

    fn hit(o: Vec3, d: Vec3, p: [Vec3; 3]) -> Option<TriangleHit> {
        WatertightRay::new(o, d).intersect(p[0], p[1], p[2], 0.0, INF)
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
    fn respects_the_open_closed_segment() {
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let r = WatertightRay::new(Vec3::new(0.25, 0.25, 1.0), -Vec3::Z);
        assert!(r.intersect(tri[0], tri[1], tri[2], 0.0, 0.999).is_none());
        assert!(r.intersect(tri[0], tri[1], tri[2], 0.0, 1.0).is_some());
        assert!(r.intersect(tri[0], tri[1], tri[2], 1.0, 2.0).is_none());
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
        let r = WatertightRay::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z);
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
                let r = WatertightRay::new(o, d);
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
        let r = WatertightRay::new(Vec3::new(0.3, 0.3, 1.0), -Vec3::Z);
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
}
