//! The SIMD leaf test: triangles packed at commit into groups of 4, 8 or 16, and one ray
//! tested against a whole group at once (the reference paper's 1:4 test, section 4, and its
//! wider variants). The only `unsafe` code outside the C layer lives here, in the three x86
//! files and the dispatch to them.
//!
//! | file | what it holds |
//! |---|---|
//! | `isa.rs` | [`Isa`]: the paths, their names, run-time detection |
//! | `group_buffer.rs` | [`GroupBuffer`]: the groups' memory, reusing the tree build's |
//! | `pack.rs` | [`Group`], [`Packed`] over any [`LaneGroup`]: the structure-of-arrays layout and the packing from any [`TriangleSource`], pointing the tree's leaves at their groups; [`GroupTest`], a layout with its 1:W test, and [`LaneHit`], what the test finds |
//! | `lanes.rs` | [`Lanes`], the vector operations as a trait over the width, [`Portable`], and [`WithLanes`], work run with one width's lanes |
//! | `kernel.rs` | the default 1:W test written once over [`Lanes`] |
//! | `leaves.rs` | every [`crate::kdtree::Leaves`] of both modes: [`ScalarLeaves`] (scalar, over any [`crate::geometry::PreparedRay`]) and [`GroupLeaves`] (packed, over any [`GroupTest`]), and a layout's packet traversal |
//! | `sse.rs`, `avx2.rs`, `avx512.rs` | the x86 tokens: SSE4.2 (W=4), AVX2 (W=8), AVX-512F (W=16), each with one `#[target_feature]` entry point |
//! | `dispatch.rs` | [`PackedPath`] ([`DefaultPackedPath`], `crate::robust::RobustPackedPath`): a scene's packed leaves for one path, and the one dispatch of a [`PackedQuery`] to its lanes |
//! | `packet_steps.rs` | the packet kernel's per-lane node arithmetic on the path's lanes |
//! | `packet_leaf.rs` | the default layout's N:1 leaf test of packets: one triangle against all the packet's lanes |
//! | `reach.rs` | [`reached_lanes`]: a point query's test of a group's triangle boxes, 1:W |
//!
//! Robust mode's 1:W test builds on these in `crate::robust`. Every path computes its scalar
//! reference's bits ([`crate::geometry::Triangle::intersect_sheared`] for the default test):
//! the same operations in the same order, no fused multiply-add, a correctly rounded division.

mod dispatch;
mod group_buffer;
mod isa;
mod kernel;
mod lanes;
mod leaves;
mod pack;
mod packet_leaf;
mod packet_steps;
mod reach;
#[cfg(test)]
pub(crate) mod testing;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(target_arch = "x86_64")]
mod sse;

pub use dispatch::{PackedPath, PackedQuery};
pub use group_buffer::{CACHE_LINE, GroupBuffer};
pub use isa::Isa;
pub use kernel::intersect_group;
pub use lanes::{Lanes, Portable, SIGN_BIT, WithLanes};
pub use leaves::{GroupLeaves, ScalarLeaves, trace_packet_with};
pub use pack::{Group, GroupTest, LaneGroup, LaneHit, Packed, PackedGroups, TriangleSource};
pub use reach::reached_lanes;

#[cfg(target_arch = "x86_64")]
pub use {avx2::Avx2, avx512::Avx512, sse::Sse42};

/// A scene's leaves packed for a packed path for the default 1:W test, whose packets take the
/// N:1 test of `packet_leaf.rs` ([`GroupTest::trace_packet`]).
pub type DefaultPackedPath = PackedPath<Group<4>, Group<8>, Group<16>>;
