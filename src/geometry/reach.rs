//! The region a point query covers in one space: [`Reach`], a sphere round the query point or,
//! where a transform is not a similarity, a box round it (Embree's AABB point queries), and
//! the test of a box or a triangle's box against it that every traversal of a point query
//! shares (the tree's cells, the leaves' triangles, the parts' and instances' boxes).
//!
//! The test is conservative: a box whose exact distance from the centre is within the reach is
//! never refused for rounding. Its arithmetic is written once here for the scalar paths and
//! computed lane by lane in the same order by the packed paths' 1:W form (`crate::simd`), so
//! every path offers the same triangles.

use super::Triangle;
use super::rounding::gamma;
use glam::Vec3;

/// The factor the limits are widened by: a squared distance `(gx^2 + gy^2) + gz^2` of gaps
/// `gi = lo_i - c_i` takes four roundings (the gap, its square, two sums), the squared radius
/// one, and the widening's product one more; `1 + 2 gamma(6)` covers them all, and a gap
/// compared with a half extent (one rounding each) with room to spare.
pub const REACH_WIDENING: f32 = 1.0 + 2.0 * gamma(6);

/// `if a > b { a } else { b }`: the rule of the packed paths' `max` (x86's `maxps`), so every
/// path computes the same bits.
#[inline(always)]
pub fn max2(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// `if a < b { a } else { b }`: the rule of the packed paths' `min` (x86's `minps`).
#[inline(always)]
pub fn min2(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// The region a point query covers in one space: the boxes within [`Reach::gap_limit`] of
/// [`Reach::centre`] on every axis and within [`Reach::distance_limit`] of it in squared
/// distance. A sphere sets the first to infinity, a box the second.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// The query point in this space.
    pub centre: Vec3,
    /// The widened half extents of a box reach; infinite for a sphere.
    pub gap_limit: Vec3,
    /// The widened squared radius of a sphere reach; infinite for a box.
    pub distance_limit: f32,
}

impl Reach {
    /// The sphere of `radius` round `centre` (everything for an infinite radius).
    #[inline]
    pub fn sphere(centre: Vec3, radius: f32) -> Reach {
        Reach { centre, gap_limit: Vec3::INFINITY, distance_limit: radius * radius * REACH_WIDENING }
    }

    /// The box of half extents `half` round `centre`.
    #[inline]
    pub fn cuboid(centre: Vec3, half: Vec3) -> Reach {
        Reach { centre, gap_limit: half * REACH_WIDENING, distance_limit: f32::INFINITY }
    }

    /// True when the box `[lo, hi]` meets this reach (inclusive: a box at exactly the radius
    /// does). An empty box (`lo = +inf`, `hi = -inf`) meets only an infinite reach.
    #[inline(always)]
    pub fn meets_box(&self, lo: Vec3, hi: Vec3) -> bool {
        let c = self.centre;
        let gap = |axis: usize| max2(max2(lo[axis] - c[axis], c[axis] - hi[axis]), 0.0);
        let (gx, gy, gz) = (gap(0), gap(1), gap(2));
        let limit = self.gap_limit;
        let within = gx <= limit.x && gy <= limit.y && gz <= limit.z;
        within && (gx * gx + gy * gy) + gz * gz <= self.distance_limit
    }

    /// True when the box of `triangle` meets this reach: what the packed paths compute for
    /// each lane of a group.
    #[inline(always)]
    pub fn meets_triangle(&self, triangle: &Triangle) -> bool {
        let (a, b, c) = (triangle.p0, triangle.p1, triangle.p2);
        let axis_lo = |i: usize| min2(min2(a[i], b[i]), c[i]);
        let axis_hi = |i: usize| max2(max2(a[i], b[i]), c[i]);
        let lo = Vec3::new(axis_lo(0), axis_lo(1), axis_lo(2));
        let hi = Vec3::new(axis_hi(0), axis_hi(1), axis_hi(2));
        self.meets_box(lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sphere_meets_boxes_up_to_its_radius_inclusive() {
        let reach = Reach::sphere(Vec3::ZERO, 1.0);
        assert!(reach.meets_box(Vec3::new(1.0, -1.0, -1.0), Vec3::new(2.0, 1.0, 1.0)), "touching a face");
        assert!(!reach.meets_box(Vec3::new(1.001, -1.0, -1.0), Vec3::new(2.0, 1.0, 1.0)));
        // A corner at distance sqrt(3) * 0.6 > 1 is out, sqrt(3) * 0.57 < 1 is in.
        assert!(!reach.meets_box(Vec3::splat(0.6), Vec3::splat(2.0)));
        assert!(reach.meets_box(Vec3::splat(0.57), Vec3::splat(2.0)));
        let zero = Reach::sphere(Vec3::splat(0.5), 0.0);
        assert!(zero.meets_box(Vec3::ZERO, Vec3::ONE), "a zero radius still meets the box holding the point");
        assert!(!zero.meets_box(Vec3::ZERO, Vec3::splat(0.49)));
    }

    #[test]
    fn a_box_reach_meets_boxes_by_overlap() {
        let reach = Reach::cuboid(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0));
        assert!(reach.meets_box(Vec3::new(0.9, 1.9, 2.9), Vec3::splat(10.0)), "the corner region a sphere refuses");
        assert!(!reach.meets_box(Vec3::new(0.0, 2.1, 0.0), Vec3::splat(10.0)));
    }

    #[test]
    fn infinite_reaches_meet_everything_even_the_empty_box() {
        let reach = Reach::sphere(Vec3::new(1e30, -1e30, 0.0), f32::INFINITY);
        assert!(reach.meets_box(Vec3::splat(-1e38), Vec3::splat(-1e38)));
        assert!(reach.meets_box(Vec3::INFINITY, Vec3::NEG_INFINITY));
        assert!(!Reach::sphere(Vec3::ZERO, 1e3).meets_box(Vec3::INFINITY, Vec3::NEG_INFINITY));
    }

    #[test]
    fn a_triangle_is_tested_by_its_box() {
        let t = Triangle::new(Vec3::new(2.0, 0.0, 0.0), Vec3::new(3.0, 0.0, 0.0), Vec3::new(2.0, 1.0, 0.0));
        assert!(Reach::sphere(Vec3::ZERO, 2.0).meets_triangle(&t));
        assert!(!Reach::sphere(Vec3::ZERO, 1.99).meets_triangle(&t));
    }
}
