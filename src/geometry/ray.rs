//! A ray segment: origin, direction and the open-closed interval `(tnear, tfar]`.

use glam::Vec3;

/// A ray segment `origin + t * direction` for `tnear < t <= tfar`.
///
/// `mask` is tested against each geometry's mask: a geometry is hit only when
/// `ray.mask & geometry.mask != 0` (Embree's semantics).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Direction; need not be normalised (t is measured in units of its length).
    pub direction: Vec3,
    /// Start of the segment; hits need `t > tnear`.
    pub tnear: f32,
    /// End of the segment; hits need `t <= tfar`.
    pub tfar: f32,
    /// Visibility mask, ANDed with the geometry mask.
    pub mask: u32,
}

impl Ray {
    /// A ray over `(0, +inf]` with every mask bit set.
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        Self::segment(origin, direction, 0.0, f32::INFINITY)
    }

    /// A ray over `(tnear, tfar]` with every mask bit set.
    pub fn segment(origin: Vec3, direction: Vec3, tnear: f32, tfar: f32) -> Self {
        Ray { origin, direction, tnear, tfar, mask: u32::MAX }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.direction * t
    }

    /// True when the ray can be traced: finite components, a non-zero direction and
    /// `0 <= tnear <= tfar` (`tfar` may be `+inf`). Invalid rays are answered as misses.
    pub fn is_valid(&self) -> bool {
        self.origin.is_finite()
            && self.direction.is_finite()
            && self.direction != Vec3::ZERO
            && self.tnear.is_finite()
            && self.tnear >= 0.0
            && !self.tfar.is_nan()
            && self.tnear <= self.tfar
    }
}
