//! The error bounds of robust mode's watertight test (`ray.rs`, and its 1:W form in
//! `lanes.rs`): the constants every bound is made from.
//!
//! The paper trusts the sign of any non-zero `f32` edge function. That sign is exact for the
//! *rounded* sheared vertices, which sit up to a few ulps of `|p - o|` away from the true ones:
//! a needle thinner than that, or a ray passing that close to an edge, may be judged against a
//! slightly different triangle. Here each edge function is compared with a bound on its
//! rounding error against the exact ray and triangle (pbrt, 3rd ed., section 3.9.6, the
//! bound `deltaE`): a triangle is rejected in `f32` only when one edge is clearly positive and
//! another clearly negative, accepted only when all three clearly share a sign, and otherwise
//! (or when the values leave the range where the bounds hold) decided in `f64` by
//! [`super::f64`]. The same is done for the distance: `t = T / det` is the average of
//! the vertices' depths weighted by `e_i / det`, so its error is bounded by the depths' rounding
//! plus `err_e` times the triangle's depth span over `|det|` (tighter than pbrt's `deltaT`,
//! which grows with distance over size). When that bound exceeds 2^-10 of `t` (typically a ray
//! starting on or very near the triangle, where the `f32` `T` is a rounding residue of either
//! sign), `t` is computed in `f64`.

use crate::geometry::rounding::gamma;

/// `|det|`, `|T|` and the product of the largest sheared `|x|` and `|y|` below this go to the
/// `f64` path: `f32` products of such values lose digits to underflow (2^-100, far above the
/// smallest normal 2^-126), which the error bounds do not cover.
pub(crate) const SAFE_MIN: f32 = 7.888_609e-31;
/// Those values above this go to the `f64` path: their products would overflow (2^100).
pub(crate) const SAFE_MAX: f32 = 1.267_650_6e30;

const _: () = assert!(SAFE_MIN == 1.0 / (1u128 << 100) as f32 && SAFE_MAX == (1u128 << 100) as f32);

/// The first-order error bounds are multiplied by this. It covers the rounding of the bounds'
/// own arithmetic and the second-order terms they leave out; a looser bound only sends a few
/// more triangles to the `f64` path, it never changes an answer.
pub(crate) const BOUND_SAFETY: f32 = 2.0;

/// Rounding error of a sheared `x = (p - o)[kx] - Sx (p - o)[kz]` relative to
/// `|x| + |(p - o)[kz]|`: one rounding each for `p - o`, `Sx`, the product and the difference
/// (pbrt's `gamma(5)`, `|Sx| <= 1`).
pub(crate) const GAMMA_SHEAR: f32 = gamma(5);
/// Rounding of the two products and the difference in an edge function.
pub(crate) const GAMMA_EDGE: f32 = gamma(2);
/// Rounding of a sheared depth `z = Sz (p - o)[kz]`, and of the three products and two sums of
/// `T` (and of `det`).
pub(crate) const GAMMA_DEPTH: f32 = gamma(3);

/// The `f32` distance is used only when its error bound is below this fraction of it (2^-10).
/// Otherwise, typically when the ray starts on or very near the triangle (`T` is then a
/// rounding residue whose sign says nothing), the `f64` path computes it.
pub(crate) const MAX_RELATIVE_ERROR: f32 = 1.0 / 1024.0;

/// `|det|` must be at least this many times the edge functions' error bound for the `f32`
/// distance bound (linear in the edge errors) to hold: the exact `|det|` is then at least
/// `1 - 3 / 12` of it.
pub(crate) const DET_OVER_EDGE_ERROR: f32 = 12.0;
/// The edge errors move `t |det|` by at most `3 err_e span_z |det| / (|det| - 3 err_e)`, which
/// is at most `4 err_e span_z` when `|det| >= 12 err_e` (`err_e` already holds the safety
/// factor).
pub(crate) const EDGE_TO_DISTANCE: f32 = 4.0;
