//! The leaf test of robust mode (`KDRT_SCENE_FLAG_ROBUST`): the watertight ray/triangle test
//! of Woop, Benthin and Wald on the triangles' exact vertices.
//!
//! The default leaves hold `p0` and two edges; `p0 + e1` is not always `p1` in `f32`, and the
//! watertight test needs the very same vertex values in every triangle sharing them, so robust
//! scenes keep a copy of the three vertices of every reference, in leaf order (36 more bytes a
//! reference). IDs and masks still come from the default leaf data.
//!
//! This scalar loop is robust mode's reference path (`isa=scalar`) and the test of the default
//! mode's outliers; the packed paths run the 1:W form of the same test
//! ([`crate::simd::intersect_watertight_group`]), which gives this loop's answers bit for bit.

use super::leaf::{LeafTriangle, closest_in_leaf};
use crate::geometry::Hit;
use crate::geometry::{Ray, WatertightRay};
use crate::kdtree::Leaves;
use glam::Vec3;

/// The leaves of one robust committed scene, with the per-ray precomputation and the hit
/// recorded during one query.
pub struct WatertightLeaves<'a> {
    /// The default leaf data (IDs, masks), in leaf order.
    pub triangles: &'a [LeafTriangle],
    /// The exact vertices of each reference, in the same order.
    pub vertices: &'a [[Vec3; 3]],
    /// The ray, prepared for the watertight test.
    pub ray: WatertightRay,
    /// The hit recorded so far, if any.
    pub hit: Option<Hit>,
}

impl<'a> WatertightLeaves<'a> {
    /// Prepares `ray` for the leaves `triangles` with their `vertices`.
    pub fn new(triangles: &'a [LeafTriangle], vertices: &'a [[Vec3; 3]], ray: &Ray) -> Self {
        debug_assert_eq!(triangles.len(), vertices.len());
        WatertightLeaves { triangles, vertices, ray: WatertightRay::new(ray.origin, ray.direction), hit: None }
    }
}

impl Leaves for WatertightLeaves<'_> {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool {
        let (vertices, prepared) = (self.vertices, &self.ray);
        closest_in_leaf::<ANY_HIT>(self.triangles, first, count, ray, tfar, &mut self.hit, |i, tfar| {
            let [p0, p1, p2] = vertices[i];
            prepared.intersect(p0, p1, p2, ray.tnear, tfar)
        })
    }
}
