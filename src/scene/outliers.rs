//! The few triangles of a default-mode scene too large for its test (see [`super::range`]),
//! tested one by one with the watertight test beside the tree, so one hostile triangle costs
//! a query one test instead of turning the whole scene robust.

use super::leaf::LeafTriangle;
use super::range;
use super::watertight_leaves::WatertightLeaves;
use crate::geometry::PreparedTriangle;
use crate::geometry::{Hit, Ray};
use crate::kdtree::Leaves;
use glam::Vec3;

/// Triangles kept out of the tree (their leaf triangles hold the exact vertices).
#[derive(Clone, Debug, Default)]
pub struct Outliers {
    triangles: Vec<LeafTriangle>,
}

impl Outliers {
    /// Moves the triangles beyond the default test's range ([`range::is_outlier`]) out of
    /// `vertices` and their `(geomID, primID, mask)` out of `ids` (which stay in order).
    pub fn take_from(vertices: &mut Vec<[Vec3; 3]>, ids: &mut Vec<(u32, u32, u32)>) -> Outliers {
        let mut outliers = Outliers::default();
        let mut kept = 0;
        for i in 0..vertices.len() {
            let (tri, (geom_id, prim_id, mask)) = (vertices[i], ids[i]);
            if range::is_outlier(&tri) {
                let [p0, p1, p2] = tri;
                let triangle = PreparedTriangle::new(p0, p1, p2);
                outliers.triangles.push(LeafTriangle { triangle, geom_id, prim_id, mask });
            } else {
                (vertices[kept], ids[kept]) = (tri, ids[i]);
                kept += 1;
            }
        }
        vertices.truncate(kept);
        ids.truncate(kept);
        outliers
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

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.triangles.as_slice())
    }

    /// The answer to a query of the valid `ray` whose tree walk answered `found`: a nearer hit
    /// among these triangles replaces it (with `ANY_HIT`, any hit will do).
    ///
    /// Every query passes here, and nearly every scene has no outliers: the empty check is
    /// inlined and the test itself is not (out of line, the check and the copies of the hit
    /// in and out took about 20 instructions a ray, callgrind, 2026-12-13).
    #[inline(always)]
    pub fn trace<const ANY_HIT: bool>(&self, ray: &Ray, found: Option<Hit>) -> Option<Hit> {
        if self.is_empty() || (ANY_HIT && found.is_some()) {
            return found;
        }
        self.test::<ANY_HIT>(ray, found)
    }

    /// [`Self::trace`] with outliers to test.
    #[inline(never)]
    fn test<const ANY_HIT: bool>(&self, ray: &Ray, found: Option<Hit>) -> Option<Hit> {
        let mut tfar = found.map_or(ray.tfar, |h| h.t);
        let mut leaves = WatertightLeaves::new(&self.triangles, ray);
        if leaves.intersect::<ANY_HIT>(0, self.triangles.len(), ray, &mut tfar) { leaves.hit } else { found }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_triangles_move_out_and_the_rest_keep_their_order() {
        let small = |x: f32| [Vec3::new(x, 0.0, 0.0), Vec3::new(x + 1.0, 0.0, 0.0), Vec3::new(x, 1.0, 0.0)];
        let huge = [Vec3::ZERO, Vec3::new(1e38, 0.0, 0.0), Vec3::new(0.0, 1e38, 0.0)];
        let mut vertices = vec![small(0.0), huge, small(2.0), huge, small(4.0)];
        let mut ids: Vec<(u32, u32, u32)> = (0..5).map(|i| (0, i, u32::MAX)).collect();
        let outliers = Outliers::take_from(&mut vertices, &mut ids);
        assert_eq!(outliers.len(), 2);
        assert_eq!(vertices, vec![small(0.0), small(2.0), small(4.0)]);
        assert_eq!(ids.iter().map(|&(_, p, _)| p).collect::<Vec<_>>(), vec![0, 2, 4]);
        let ray = Ray::segment(Vec3::new(1e30, 1e30, 1.0), Vec3::NEG_Z, 0.0, f32::INFINITY);
        let hit = outliers.trace::<false>(&ray, None).expect("the huge triangle is hit");
        assert!(hit.prim_id == 1 || hit.prim_id == 3);
        assert!((hit.t - 1.0).abs() < 1e-6);
    }
}
