//! What a closest-hit query reports.

use glam::Vec3;

/// [`Hit::inst_id`] of a hit on a scene's own triangles (Embree's `RTC_INVALID_GEOMETRY_ID`).
pub const NO_INSTANCE: u32 = u32::MAX;

/// A ray/triangle hit, in Embree's conventions.
///
/// `ng` is `cross(p1 - p0, p2 - p0)`, unnormalised and not flipped toward the ray;
/// the hit point is `(1 - u - v) * p0 + u * p1 + v * p2`.
///
/// The fields are in the order of Embree's `RTCHit` (normal, `u`, `v`, primitive, geometry,
/// instance), `t` last, so the C layer writes a hit with a few wide moves. A hit on an
/// instanced scene's triangle has `ng`, `u`, `v`, `prim_id` and `geom_id` of that scene, in
/// its object space, and the instance's geometry ID in `inst_id` (Embree's conventions). A
/// hit on a quad mesh is reported on the quad (`TriangleMesh::from_quads`): `prim_id` is the
/// quad's, `u` and `v` its coordinates (from its first vertex toward its second and its
/// fourth), `ng` the normal of the half that was hit.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Hit {
    /// Unnormalised geometric normal.
    pub ng: Vec3,
    /// Barycentric weight of `p1`.
    pub u: f32,
    /// Barycentric weight of `p2`.
    pub v: f32,
    /// Index of the triangle (of the quad, in a quad mesh) in its geometry.
    pub prim_id: u32,
    /// Geometry the triangle belongs to.
    pub geom_id: u32,
    /// The instance the triangle was hit through, or [`NO_INSTANCE`].
    pub inst_id: u32,
    /// Ray parameter of the hit.
    pub t: f32,
}

/// Decides, hit by hit, which hits a query keeps (Embree's filter functions): a query asks it
/// about every hit it finds, in the order the traversal finds them, and goes on as if there
/// were none where it answers false. It may change the hit it keeps (the C layer's filters may).
pub trait HitFilter {
    /// False when no hit is ever refused: the queries then skip every call (see [`NoFilter`]).
    const ACTIVE: bool = true;

    /// True when the query keeps `hit` (as changed here).
    fn accept(&self, hit: &mut Hit) -> bool;
}

/// The filter of unfiltered queries: keeps every hit, and compiles to nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoFilter;

impl HitFilter for NoFilter {
    const ACTIVE: bool = false;

    #[inline(always)]
    fn accept(&self, _: &mut Hit) -> bool {
        true
    }
}

impl<F: Fn(&mut Hit) -> bool> HitFilter for F {
    #[inline]
    fn accept(&self, hit: &mut Hit) -> bool {
        self(hit)
    }
}
