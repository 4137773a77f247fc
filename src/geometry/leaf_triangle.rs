//! A triangle as a leaf test reads it: its vertices, the IDs a hit reports and the mask a ray
//! must match. Every leaf reference gets its own copy, so a leaf's triangles are contiguous in
//! memory and the test reads nothing else (48 bytes a reference).

use super::{Hit, NO_INSTANCE, Triangle, TriangleHit};

/// One triangle reference of a leaf.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeafTriangle {
    /// The vertices.
    pub triangle: Triangle,
    /// Geometry ID to report.
    pub geom_id: u32,
    /// Primitive ID to report.
    pub prim_id: u32,
    /// The geometry's mask; a ray hits only when `ray.mask & mask != 0`.
    pub mask: u32,
}

impl LeafTriangle {
    /// The answer a query reports for hit `h` of this triangle.
    #[inline(always)]
    pub fn hit(&self, h: TriangleHit) -> Hit {
        let (geom_id, prim_id, inst_id) = (self.geom_id, self.prim_id, NO_INSTANCE);
        Hit { t: h.t, u: h.u, v: h.v, ng: self.triangle.normal(), geom_id, prim_id, inst_id }
    }
}
