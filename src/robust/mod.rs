//! Robust mode (`KDRT_SCENE_FLAG_ROBUST`, [`crate::Scene::set_robust`]): the watertight
//! ray/triangle test of Woop, Benthin and Wald with error bounds and a double-precision
//! fallback, so answers are exact for the stored vertices where the default test's `f32`
//! arithmetic rounds; and the range beyond which a default-mode scene needs it. See
//! `docs/robustness.md`.
//!
//! | file | what it holds |
//! |---|---|
//! | `ray.rs` | [`RobustRay`]: the ray prepared for the test, and the scalar test |
//! | `bounds.rs` | the error bounds both forms of the test compare their values with |
//! | `f64.rs` | the double-precision path the scalar test takes when a sign or a distance is in doubt |
//! | `lanes.rs` | the 1:W form over [`crate::simd::Lanes`], lanes in doubt sent to the scalar test, and [`RobustGroup`], the default group layout traced with it |
//! | `range.rs` | the coordinates and extents beyond which the default test's `f32` arithmetic fails |
//! | `outliers.rs` | [`Outliers`]: the few triangles beyond that range, tested beside a default-mode tree |
//!
//! The traversal and the leaves' loops are the default mode's (`crate::kdtree::traverse`,
//! `crate::simd::ScalarLeaves` and `GroupLeaves`), generic over the test; this module holds
//! only what differs.

mod bounds;
mod f64;
mod lanes;
mod outliers;
pub mod range;
mod ray;

pub use lanes::{LaneDecisions, RobustGroup, decide, intersect_robust_group};
pub use outliers::Outliers;
pub use ray::RobustRay;

use crate::simd::PackedPath;

/// A robust scene's leaves packed for a packed path for the 1:W watertight test; queries give
/// the scalar robust path's answers bit for bit. Packed as the default leaves are.
pub type RobustPackedPath = PackedPath<RobustGroup<4>, RobustGroup<8>, RobustGroup<16>>;
