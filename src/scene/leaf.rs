//! Triangle data of the leaves, laid out for the intersection test.
//!
//! Every leaf reference gets its own copy of what the test needs (`p0` and both edges), plus
//! the IDs to report and the geometry mask, so that a leaf's triangles are contiguous in memory
//! and the test reads nothing else. 48 bytes a reference.

use crate::geometry::{PreparedTriangle, Ray};
use crate::kdtree::Leaves;
use glam::Vec3;

/// One triangle reference of a leaf.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeafTriangle {
    /// First vertex and edges.
    pub triangle: PreparedTriangle,
    /// Geometry ID to report.
    pub geom_id: u32,
    /// Primitive ID to report.
    pub prim_id: u32,
    /// The geometry's mask; a ray hits only when `ray.mask & mask != 0`.
    pub mask: u32,
}

/// The closest hit found so far by [`TriangleLeaves`].
#[derive(Clone, Copy, Debug, Default)]
pub struct LeafHit {
    /// Index of the reference hit.
    pub reference: usize,
    /// Ray parameter.
    pub t: f32,
    /// Barycentric `u`.
    pub u: f32,
    /// Barycentric `v`.
    pub v: f32,
}

/// The leaves of one committed scene, with the hit recorded during one query.
pub struct TriangleLeaves<'a> {
    /// All references, in leaf order.
    pub triangles: &'a [LeafTriangle],
    /// The hit recorded so far, if any.
    pub hit: Option<LeafHit>,
}

impl Leaves for TriangleLeaves<'_> {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool {
        let mut found = false;
        let origin: Vec3 = ray.origin;
        for (offset, tri) in self.triangles[first..first + count].iter().enumerate() {
            let Some(h) = tri.triangle.intersect(origin, ray.direction, ray.tnear, *tfar) else {
                continue;
            };
            if tri.mask & ray.mask == 0 {
                continue;
            }
            *tfar = h.t;
            self.hit = Some(LeafHit { reference: first + offset, t: h.t, u: h.u, v: h.v });
            found = true;
            if ANY_HIT {
                return true;
            }
        }
        found
    }
}
