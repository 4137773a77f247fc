//! The leaf test of robust mode (`KDRT_SCENE_FLAG_ROBUST`): the watertight ray/triangle test
//! of Woop, Benthin and Wald with its error bounds and double-precision fallback, on the
//! triangles' exact vertices (the leaf triangles hold them as given).
//!
//! This scalar loop is robust mode's reference path (`isa=scalar`) and the test of the default
//! mode's outliers; the packed paths run the 1:W form of the same test
//! ([`crate::simd::intersect_watertight_group`]), which gives this loop's answers bit for bit.

use super::leaf::closest_in_leaf;
use crate::geometry::Hit;
use crate::geometry::LeafTriangle;
use crate::geometry::{Ray, WatertightRay};
use crate::kdtree::Leaves;

/// The leaves of one robust committed scene, with the per-ray precomputation and the hit
/// recorded during one query.
pub struct WatertightLeaves<'a> {
    /// The leaf triangles (exact vertices, IDs, masks), in leaf order.
    pub triangles: &'a [LeafTriangle],
    /// The ray, prepared for the watertight test.
    pub ray: WatertightRay,
    /// The hit recorded so far, if any.
    pub hit: Option<Hit>,
}

impl<'a> WatertightLeaves<'a> {
    /// Prepares `ray` for the leaves `triangles`.
    pub fn new(triangles: &'a [LeafTriangle], ray: &Ray) -> Self {
        WatertightLeaves { triangles, ray: WatertightRay::new(ray.origin, ray.direction), hit: None }
    }
}

impl Leaves for WatertightLeaves<'_> {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool {
        let (triangles, prepared) = (self.triangles, &self.ray);
        closest_in_leaf::<ANY_HIT>(triangles, first, count, ray, tfar, &mut self.hit, |i, tfar| {
            let t = &triangles[i].triangle;
            prepared.intersect(t.p0, t.p1, t.p2, ray.tnear, tfar)
        })
    }
}
