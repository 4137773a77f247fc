//! The scalar ray/triangle test, the reference every faster path must agree with.

use glam::Vec3;

/// A triangle prepared for intersection: `p0` and the two edges from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedTriangle {
    /// First vertex.
    pub p0: Vec3,
    /// `p1 - p0`.
    pub e1: Vec3,
    /// `p2 - p0`.
    pub e2: Vec3,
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

impl PreparedTriangle {
    /// Prepares the triangle `(p0, p1, p2)`.
    pub fn new(p0: Vec3, p1: Vec3, p2: Vec3) -> Self {
        PreparedTriangle { p0, e1: p1 - p0, e2: p2 - p0 }
    }

    /// The unnormalised geometric normal `cross(p1 - p0, p2 - p0)` (Embree's `Ng`).
    pub fn normal(&self) -> Vec3 {
        self.e1.cross(self.e2)
    }

    /// Möller-Trumbore in the form Embree uses: the determinant is the dot product of the
    /// geometric normal with the direction, the barycentrics are scaled by it (so the inside
    /// test does not depend on the rounding of a reciprocal), and the distance is the plane
    /// distance `dot(Ng, p0 - origin)`, which stays accurate for slivers where the edge-based
    /// form of the textbook loses digits. Only a surviving candidate pays for the division.
    ///
    /// With `c = p0 - origin`, `r = c x d` and `den = Ng . d`, Cramer's rule on
    /// `origin + t d = p0 + u e1 + v e2` gives `u = (e2 . r) / den`, `v = -(e1 . r) / den` and
    /// `t = (Ng . c) / den`.
    ///
    /// Both faces are hit. Returns `None` for a ray parallel to the plane (`den` = 0) and
    /// whenever any quantity is NaN (every comparison with NaN is false), and only reports
    /// `t` with `tnear < t <= tfar`.
    #[inline(always)]
    pub fn intersect(&self, origin: Vec3, dir: Vec3, tnear: f32, tfar: f32) -> Option<TriangleHit> {
        let ng = self.normal();
        let c = self.p0 - origin;
        let r = c.cross(dir);
        let den = ng.dot(dir);
        let sign = if den < 0.0 { -1.0 } else { 1.0 };
        let abs_den = den * sign;
        let u_scaled = self.e2.dot(r) * sign;
        let v_scaled = -self.e1.dot(r) * sign;
        let inside = abs_den > 0.0 && u_scaled >= 0.0 && v_scaled >= 0.0 && u_scaled + v_scaled <= abs_den;
        if !inside {
            return None;
        }
        let inv_den = 1.0 / abs_den;
        let t = ng.dot(c) * sign * inv_den;
        (t > tnear && t <= tfar).then_some(TriangleHit { t, u: u_scaled * inv_den, v: v_scaled * inv_den })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> PreparedTriangle {
        PreparedTriangle::new(Vec3::ZERO, Vec3::X, Vec3::Y)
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
