//! The kd-tree: packed nodes, the builder, the one traversal kernel and the invariant checks.

pub mod builder;
pub mod counters;
mod node;
mod ropes;
mod traverse;
mod traverse_packet;
pub mod validate;

pub use builder::{
    BuildConfig, BuildQuality, Parallelism, Primitives, Triangles, build, build_from, build_keeping_scratch, build_with,
};
pub use node::{AXIS_MASK, LEAF_TAG, MAX_PAYLOAD, Node};
pub use ropes::Ropes;
pub use traverse::{Leaves, STACK_CAPACITY, traverse};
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
