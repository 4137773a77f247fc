//! What a closest-hit query reports.

use glam::Vec3;

/// A ray/triangle hit, in Embree's conventions.
///
/// `ng` is `cross(p1 - p0, p2 - p0)`, unnormalised and not flipped toward the ray;
/// the hit point is `(1 - u - v) * p0 + u * p1 + v * p2`.
///
/// The fields are in the order of Embree's `RTCHit` (normal, `u`, `v`, primitive, geometry),
/// `t` last, so the C layer writes a hit with a few wide moves.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Hit {
    /// Unnormalised geometric normal.
    pub ng: Vec3,
    /// Barycentric weight of `p1`.
    pub u: f32,
    /// Barycentric weight of `p2`.
    pub v: f32,
    /// Index of the triangle in its geometry.
    pub prim_id: u32,
    /// Geometry the triangle belongs to.
    pub geom_id: u32,
    /// Ray parameter of the hit.
    pub t: f32,
}
