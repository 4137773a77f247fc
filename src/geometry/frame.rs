//! The ray's sheared frame that both triangle tests work in (the default one in
//! `triangle.rs` and robust mode's in `crate::robust`): the axis along which a ray runs, the
//! order of the other two, and the `min`/`max` their inside tests take.

use glam::Vec3;

/// The axis after each: the sheared frame of `kz` has `kx = NEXT_AXIS[kz]`,
/// `ky = NEXT_AXIS[kx]` (robust mode swaps the two when `direction[kz] < 0`).
pub const NEXT_AXIS: [usize; 3] = [1, 2, 0];

/// The axis of the largest `|direction|` component, the first among equals: the sheared
/// frame's `kz`.
#[inline(always)]
pub fn largest_axis(direction: Vec3) -> usize {
    let abs = direction.abs();
    if abs.x >= abs.y && abs.x >= abs.z {
        0
    } else if abs.y >= abs.z {
        1
    } else {
        2
    }
}

/// The larger of `a` and `b`, one `maxss` (unlike `f32::max`, whose NaN rule adds compares
/// and selects in the hot tests), and what the 1:W tests' `maxps` computes. With a NaN operand
/// the result is unspecified; both tests have rejected or rerouted NaN input before it matters
/// (a NaN makes `det` NaN).
#[inline(always)]
pub fn max2(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// The smaller of `a` and `b`; see [`max2`].
#[inline(always)]
pub fn min2(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}
