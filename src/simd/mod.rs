//! The SIMD leaf test: triangles packed at commit into groups of 4, 8 or 16, and one ray
//! tested against a whole group at once (the reference paper's 1:4 test, section 4, and its
//! wider variants). The only `unsafe` code outside the C layer lives here, in the three x86
//! files and the dispatch to them.
//!
//! | file | what it holds |
//! |---|---|
//! | `isa.rs` | [`Isa`]: the paths, their names, run-time detection |
//! | `group_buffer.rs` | [`GroupBuffer`]: the groups' memory, reusing the tree build's |
//! | `pack.rs` | [`Group`], [`Packed`] over any [`LaneGroup`]: the structure-of-arrays layout and the packing from any [`LeafTriangles`]; [`Traced`], a layout with its 1:W test, and [`LaneHit`], what the test finds |
//! | `lanes.rs` | [`Lanes`], the vector operations as a trait over the width, [`Portable`], and [`Query`], the work run with one width's lanes |
//! | `kernel.rs` | the 1:W test written once over [`Lanes`] |
//! | `leaves.rs` | a layout's traversal, and [`GroupLeaves`], the [`crate::kdtree::Leaves`] of packed groups, written once for both layouts |
//! | `sse.rs`, `avx2.rs`, `avx512.rs` | the x86 tokens: SSE4.2 (W=4), AVX2 (W=8), AVX-512F (W=16), each with one `#[target_feature]` entry point |
//! | `watertight.rs` | robust mode's 1:W watertight test over [`Lanes`], lanes in doubt sent to the scalar test, and [`WatertightGroup`], the default layout traced with it |
//! | `dispatch.rs` | [`PackedPaths`] ([`PackedLeaves`], [`PackedWatertightLeaves`]): a scene's packed leaves for one path, and the one dispatch of a [`Query`] to it |
//!
//! Every path computes the scalar reference's bits ([`crate::geometry::PreparedTriangle::intersect_prepared`]):
//! the same operations in the same order, no fused multiply-add, a correctly rounded division.

mod dispatch;
mod group_buffer;
mod isa;
mod kernel;
mod lanes;
mod leaves;
mod pack;
mod packet_steps;
#[cfg(test)]
mod testing;
mod watertight;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(target_arch = "x86_64")]
mod sse;

pub use dispatch::PackedPaths;
pub use group_buffer::{CACHE_LINE, GroupBuffer};
pub use isa::Isa;
pub use kernel::{RayLanes, intersect_group};
pub use lanes::{Lanes, Portable, Query};
pub use leaves::{GroupLeaves, trace_packet_with, trace_with};
pub use pack::{Group, LaneGroup, LaneHit, LeafTriangles, Packed, PackedGroups, Traced};
pub use watertight::{LaneDecisions, WatertightGroup, WatertightLanes, decide, intersect_watertight_group};

#[cfg(target_arch = "x86_64")]
pub use {avx2::Avx2, avx512::Avx512, sse::Sse42};

/// A scene's leaves packed for a packed path for the default 1:W test, with
/// [`PackedPaths::trace_packet`] for packets.
pub type PackedLeaves = PackedPaths<Group<4>, Group<8>, Group<16>>;

/// A robust scene's leaves packed for a packed path for the 1:W watertight test; queries give
/// the scalar watertight path's answers bit for bit. Packed as the default leaves are.
pub type PackedWatertightLeaves = PackedPaths<WatertightGroup<4>, WatertightGroup<8>, WatertightGroup<16>>;
