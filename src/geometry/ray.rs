//! A ray segment: origin, direction and the interval `(tnear, tfar]` (closed at `tnear` in
//! robust mode, as in Embree).

use glam::{Vec3, Vec3A};

/// A ray segment `origin + t * direction` for `tnear < t <= tfar`.
///
/// `mask` is tested against each geometry's mask: a geometry is hit only when
/// `ray.mask & geometry.mask != 0` (Embree's semantics).
///
/// The fields are the first 40 bytes of Embree's `RTCRay`, in its order, so the C layer copies
/// a ray in whole 16-byte moves (`bytemuck`, no field by field). Each time the compiler chose to
/// store a ray in pieces, the traversal's 16-byte loads of it spanned two stores and stalled
/// (store forwarding fails): the C API then ran well behind the Rust API on the same rays
/// (`cargo bench --bench trace` times both), first with origin, direction and `tnear` in another
/// order, then with `tfar` right after the direction.
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Start of the segment; hits need `t > tnear` (in robust mode `t >= tnear` and `t > 0`:
    /// Embree's robust test is closed at `tnear` too).
    pub tnear: f32,
    /// Direction; need not be normalised (t is measured in units of its length).
    pub direction: Vec3,
    /// Unused (where `RTCRay` has its motion-blur time, which kdrt does not model).
    pub reserved: f32,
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
        Ray { origin, tnear, direction, reserved: 0.0, tfar, mask: u32::MAX }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.direction * t
    }

    /// True when the ray can be traced: finite components, a non-zero direction and
    /// `0 <= tnear <= tfar` (`tfar` may be `+inf`). Invalid rays are answered as misses.
    ///
    /// Every ray of every query is checked, so the checks are combined without branches
    /// (`&`, not `&&`) and the vectors' in SIMD lanes, which takes about half the work of the
    /// short-circuit form. `tnear <= tfar` is false for a NaN `tfar`.
    #[inline]
    pub fn is_valid(&self) -> bool {
        let (origin, direction) = (Vec3A::from(self.origin), Vec3A::from(self.direction));
        let finite = (origin.is_finite_mask() & direction.is_finite_mask()).all();
        let moving = direction.cmpne(Vec3A::ZERO).any();
        let tnear = self.tnear;
        finite & moving & (0.0..f32::INFINITY).contains(&tnear) & (tnear <= self.tfar)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rule as the documentation states it, one check after another.
    fn valid_by_the_rule(ray: &Ray) -> bool {
        ray.origin.is_finite()
            && ray.direction.is_finite()
            && ray.direction != Vec3::ZERO
            && ray.tnear.is_finite()
            && ray.tnear >= 0.0
            && !ray.tfar.is_nan()
            && ray.tnear <= ray.tfar
    }

    #[test]
    fn validity_follows_the_rule_for_every_special_value() {
        let specials = [0.0, -0.0, 1.0, -2.5, f32::MIN_POSITIVE, 1e38, f32::INFINITY, f32::NEG_INFINITY, f32::NAN];
        let base = Ray::segment(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.0, 1.0), 0.5, 10.0);
        let mut checked = 0;
        for field in 0..8 {
            for &value in &specials {
                let mut ray = base;
                match field {
                    0..3 => ray.origin[field] = value,
                    3..6 => ray.direction[field - 3] = value,
                    6 => ray.tnear = value,
                    _ => ray.tfar = value,
                }
                assert_eq!(ray.is_valid(), valid_by_the_rule(&ray), "{ray:?}");
                checked += 1;
            }
        }
        assert_eq!(checked, 72);
        let zero_direction = Ray { direction: Vec3::new(-0.0, 0.0, -0.0), ..base };
        assert!(!zero_direction.is_valid());
        assert!(Ray { tnear: -0.0, tfar: f32::INFINITY, ..base }.is_valid());
    }
}
