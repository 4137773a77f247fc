//! The few triangles of a default-mode scene too large for its test (see [`super::range`]),
//! tested one by one with the watertight test beside the tree, so one hostile triangle costs
//! a query one test instead of turning the whole scene robust.

use super::RobustRay;
use crate::geometry::{Hit, HitFilter, LeafTriangle, Ray};
use crate::kdtree::Leaves;
use crate::simd::ScalarLeaves;

/// Triangles kept out of the tree (their leaf triangles hold the exact vertices).
#[derive(Clone, Debug, Default)]
pub struct Outliers {
    triangles: Vec<LeafTriangle>,
}

impl Outliers {
    /// The outliers `triangles` (what `crate::scene::CommitTriangles::take_outliers` took out).
    pub fn new(triangles: Vec<LeafTriangle>) -> Outliers {
        Outliers { triangles }
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// True when the scene has no outliers (nearly every scene).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The triangles.
    pub fn triangles(&self) -> &[LeafTriangle] {
        &self.triangles
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.triangles.as_slice())
    }

    /// The answer to a query of the valid `ray` whose tree walk answered `found`: a nearer hit
    /// among these triangles that `filter` accepts replaces it (with `ANY_HIT`, any hit will do).
    ///
    /// Every query passes here, and nearly every scene has no outliers: the empty check is
    /// inlined and the test itself is not (with the check out of line too, every query paid a
    /// call and the copies of the hit in and out).
    #[inline(always)]
    pub fn trace<const ANY_HIT: bool, F: HitFilter>(&self, ray: &Ray, found: Option<Hit>, filter: &F) -> Option<Hit> {
        if self.is_empty() || (ANY_HIT && found.is_some()) {
            return found;
        }
        self.test::<ANY_HIT, F>(ray, found, filter)
    }

    /// [`Self::trace`] with outliers to test.
    #[inline(never)]
    fn test<const ANY_HIT: bool, F: HitFilter>(&self, ray: &Ray, found: Option<Hit>, filter: &F) -> Option<Hit> {
        let mut tfar = found.map_or(ray.tfar, |h| h.t);
        let mut leaves = ScalarLeaves::<RobustRay, F>::filtered(&self.triangles, ray, filter);
        if leaves.intersect::<ANY_HIT>(0, self.triangles.len(), ray, &mut tfar) { leaves.hit } else { found }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Triangle;
    use glam::Vec3;

    #[test]
    fn a_huge_triangle_is_found_beside_the_tree() {
        let triangle = Triangle::new(Vec3::ZERO, Vec3::new(1e38, 0.0, 0.0), Vec3::new(0.0, 1e38, 0.0));
        let outliers = Outliers::new(vec![LeafTriangle { triangle, geom_id: 0, prim_id: 1, mask: u32::MAX }]);
        let ray = Ray::segment(Vec3::new(1e30, 1e30, 1.0), Vec3::NEG_Z, 0.0, f32::INFINITY);
        let hit = outliers.trace::<false, _>(&ray, None, &crate::geometry::NoFilter).expect("the huge triangle is hit");
        assert_eq!(hit.prim_id, 1);
        assert!((hit.t - 1.0).abs() < 1e-6);
    }
}
