//! Scenes whose size leaves the range where the default test's `f32` arithmetic holds.
//!
//! The default ray/triangle test ([`crate::geometry::Triangle::intersect`] and its SIMD
//! twins) multiplies three lengths of the scene's size: the plane distance `Ng . (p0 - o)` with
//! `Ng = (p1 - p0) x (p2 - p0)` (its edge functions multiply two). Past about 7e12 (the cube
//! root of `f32::MAX`) that product overflows and triangles are missed; for a scene much smaller
//! than 2^-36 it falls under the normal range (2^-126), where precision drains away, and answers
//! turn to noise. The watertight test of robust mode decides such cases in `f64`. So in a scene
//! committed in the default mode, a few triangles with coordinates beyond [`MAX_COORDINATE`] (at
//! most [`MAX_OUTLIERS`]) are left out of the tree and tested one by one with the watertight test
//! ([`super::Outliers`]), and a scene with more of them, or smaller than [`MIN_EXTENT`], gets
//! robust mode altogether: slower, and right (`tests/robust_scale.rs` at 2^-66 and 2^66,
//! `tests/robust_hostile_values.rs` at 1e38).

use crate::geometry::Aabb;

/// The largest coordinate magnitude the default test is trusted with: 2^42, a factor 2^0.6
/// below the cube root of `f32::MAX`, so a product of three such lengths stays finite.
pub const MAX_COORDINATE: f32 = 4_398_046_511_104.0;
/// The smallest scene extent (the longest side of its bounds) the default test is trusted
/// with: 2^-36, so a product of three such lengths (2^-108) leaves a factor 2^18 above the
/// least normal `f32` (2^-126) for triangles smaller than the scene. (`tests/robust_scale.rs`
/// shows the default test agreeing on every ray at 2^-33, where the bunny's extent is 2^-35.8,
/// and on far fewer at 2^-66; figures in `docs/robustness.md`.)
pub const MIN_EXTENT: f32 = 1.0 / 68_719_476_736.0;

/// The most triangles beyond [`MAX_COORDINATE`] a default-mode scene tests one by one beside
/// its tree; a scene with more is committed in robust mode.
pub const MAX_OUTLIERS: usize = 16;

/// True when a scene of `bounds` is too small for the default test (see the module
/// documentation). An empty scene is not.
pub fn is_too_small(bounds: &Aabb) -> bool {
    !bounds.is_empty() && (bounds.max - bounds.min).max_element() < MIN_EXTENT
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn cube(lo: f32, hi: f32) -> Aabb {
        Aabb { min: Vec3::splat(lo), max: Vec3::splat(hi) }
    }

    #[test]
    fn limits_are_the_powers_of_two_they_name() {
        assert_eq!(MAX_COORDINATE, 2f32.powi(42));
        assert_eq!(MIN_EXTENT, 2f32.powi(-36));
        assert!(MAX_COORDINATE.powi(3).is_finite());
    }

    #[test]
    fn ordinary_scenes_keep_the_default_test() {
        assert!(!is_too_small(&cube(-30.0, 30.0)));
        assert!(!is_too_small(&cube(0.0, 2f32.powi(-30))));
        assert!(!is_too_small(&Aabb::EMPTY));
    }

    #[test]
    fn tiny_scenes_are_beyond_the_range() {
        assert!(is_too_small(&cube(0.0, 2f32.powi(-60))));
        assert!(is_too_small(&cube(1.0, 1.0)), "a point");
    }
}
