//! The kd-tree: packed nodes, the builder, the traversal loops and the invariant checks.
//!
//! There are three traversal loops, one per way of walking the tree, each generic over the
//! leaf test and over closest hit and any hit:
//!
//! - `traverse.rs`, [`traverse`]: one ray from the root, with a stack of far children; every
//!   query that has no better way takes it.
//! - `traverse_packet.rs`, [`traverse_packet`]: the rays of a packet together, sharing the
//!   node fetches, with lane masks for the lanes that go to each child and a stack of lane
//!   groups; a single-ray loop run once per lane would fetch every node once per lane.
//! - `ropes.rs`, [`Ropes::traverse`]: one ray from a known leaf, along the leaves' neighbour
//!   links, with no stack and no descent from the root; it can give up where rounding leaves
//!   the next cell in doubt, which the other two never do.
//!
//! Their state and their steps differ (a stack of intervals, of lane masks, none), so one loop
//! over all three would branch on the way of walking at every node. What must not differ, the
//! rounding bound of a plane distance, the widening of the intervals made from it and the side
//! of a split plane a ray visits first, is written once in `rules.rs`: each lane of a packet
//! and each walk along the ropes makes the single-ray kernel's decisions, so all three give
//! the same answers bit for bit.

pub mod builder;
pub mod counters;
mod node;
mod ropes;
mod rules;
mod traverse;
mod traverse_packet;
pub mod validate;

pub use builder::{BuildConfig, BuildQuality, Parallelism, Primitives, Triangles, build, build_with};
pub use node::{AXIS_MASK, LEAF_TAG, MAX_PAYLOAD, Node};
pub use ropes::Ropes;
pub use traverse::{Leaves, STACK_CAPACITY, ray_meets, traverse};
pub use traverse_packet::{PACKET_STACK_CAPACITY, PacketLeaves, PacketRays, PacketSteps, ScalarSteps, traverse_packet};

use crate::geometry::Aabb;

/// A built kd-tree over a list of triangles.
#[derive(Clone, Debug, Default)]
pub struct KdTree {
    /// Nodes; the root is node 0 and an interior node's children are adjacent.
    pub nodes: Vec<Node>,
    /// Triangle references of all leaves, leaf after leaf (a leaf's `first_ref` indexes this).
    pub refs: Vec<u32>,
    /// The root cell: the bounds of all triangles.
    pub bounds: Aabb,
    /// Depth of the deepest node (the root is at depth 0).
    pub depth: u32,
}

impl KdTree {
    /// Number of leaves.
    pub fn leaf_count(&self) -> usize {
        self.nodes.iter().filter(|n| n.is_leaf()).count()
    }

    /// Bytes used by nodes and references.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.nodes.as_slice()) + std::mem::size_of_val(self.refs.as_slice())
    }
}
