//! The rules every traversal loop of the tree shares (the single-ray kernel `traverse.rs`, the
//! packet kernel `traverse_packet.rs` and the walk along the ropes `ropes.rs`): the rounding
//! bound of a plane distance and the widening of intervals made from it, and the side of a
//! split plane a ray visits first. Written once, so that the loops cannot drift apart: the
//! packet kernel's lanes and the ropes' walk give the single-ray kernel's answers only as long
//! as they decide as it does.

use crate::geometry::rounding::gamma;
use std::ops::{BitAnd, BitOr};

/// The relative error bound of a plane distance `(plane - origin) * (1 / direction)`: three
/// roundings (pbrt, section 3.9).
pub(super) const PLANE_ERROR: f32 = gamma(3);

/// The traversal multiplies a computed entry distance by this, an exit distance by
/// [`WIDEN_UP`]: `1 -/+ 2 gamma(3)` (Ize, "Robust BVH Ray Traversal", JCGT 2013) bounds the
/// error of both the plane distance and the interval end it is compared with; twice that also
/// covers the rounding of the multiplication itself.
pub(super) const WIDEN_DOWN: f32 = 1.0 - 4.0 * PLANE_ERROR;
/// See [`WIDEN_DOWN`].
pub(super) const WIDEN_UP: f32 = 1.0 + 4.0 * PLANE_ERROR;
/// An interval end made from a plane distance is widened twice: once for its own error, once
/// for the raw plane distances it will be compared with (see [`super::traverse`]).
pub(super) const WIDEN_DOWN_TWICE: f32 = WIDEN_DOWN * WIDEN_DOWN;
/// See [`WIDEN_DOWN_TWICE`].
pub(super) const WIDEN_UP_TWICE: f32 = WIDEN_UP * WIDEN_UP;

/// The near-side rule: a ray visits the child below a split plane first when its origin lies
/// below the plane, or on it with a direction that does not point above it (`origin < split`,
/// `origin <= split`, `direction <= 0` on the split's axis; false for NaN). A ray starting on a
/// plane thus goes to the side it points to, and one lying in the plane below it first.
/// Generic over the truth values, so the single-ray loops take it on `bool`s and the packet
/// kernel on lane masks (`u32`), computing the same choice for each lane.
#[inline(always)]
pub(super) fn below_first<M: BitOr<Output = M> + BitAnd<Output = M>>(below: M, at_or_below: M, not_up: M) -> M {
    below | (at_or_below & not_up)
}

/// The near and far child of the interior node whose first child is `first_child`, from
/// [`below_first`]: the children are adjacent, the one below the plane first.
#[inline(always)]
pub(super) fn near_far(first_child: usize, below: bool) -> (usize, usize) {
    if below { (first_child, first_child + 1) } else { (first_child + 1, first_child) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plane_error_is_gamma_3() {
        assert_eq!(PLANE_ERROR, 3.0 * (f32::EPSILON * 0.5) / (1.0 - 3.0 * (f32::EPSILON * 0.5)));
    }

    #[test]
    fn the_near_side_is_the_side_the_ray_points_to_from_the_plane() {
        let side = |o: f32, d: f32| below_first(o < 1.0, o <= 1.0, d <= 0.0);
        assert!(side(0.5, 1.0) && !side(1.5, -1.0));
        assert!(side(1.0, -1.0) && side(1.0, 0.0) && !side(1.0, 1.0));
        assert!(!side(f32::NAN, -1.0) && !side(1.0, f32::NAN));
    }
}
