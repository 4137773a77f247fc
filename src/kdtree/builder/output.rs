//! The tree a build writes: [`Output`].

use super::context::Context;
use super::split::Split;
use crate::Error;
use crate::geometry::Aabb;
use crate::kdtree::node::{MAX_PAYLOAD, Node};

/// The tree being written: nodes in depth-first order, leaf references leaf after leaf.
pub(super) struct Output {
    pub(super) nodes: Vec<Node>,
    pub(super) refs: Vec<u32>,
}

impl Output {
    /// An output holding only its root, node 0, a leaf to be written.
    pub(super) fn root() -> Output {
        Output { nodes: vec![Node::leaf(0, 0)], refs: Vec::new() }
    }

    /// Appends `subtree` (built as an output of its own, its root at 0) as the subtree of
    /// node `slot`: its root goes to `slot`, the rest after the nodes so far, with child and
    /// reference indices moved along, exactly where building it in place would have put them
    /// (depth-first, children in adjacent pairs, references leaf after leaf).
    pub(super) fn splice(&mut self, slot: usize, subtree: Output) -> Result<(), Error> {
        // Local node k >= 1 lands at base + k - 1; local reference r at ref_base + r.
        let (base, ref_base) = (self.nodes.len() as u32 - 1, self.refs.len() as u32);
        if base as usize + subtree.nodes.len() > MAX_PAYLOAD as usize
            || ref_base as usize + subtree.refs.len() > u32::MAX as usize
        {
            return Err(Error::out_of_memory("kd-tree node count exceeds the node format's limit"));
        }
        let mut moved = subtree.nodes.iter().map(|node| {
            if node.is_leaf() {
                Node::leaf(ref_base + node.first_ref() as u32, node.count() as u32)
            } else {
                Node::interior(node.axis(), node.split(), base + node.first_child() as u32)
            }
        });
        self.nodes[slot] = moved.next().expect("a subtree has its root");
        self.nodes.extend(moved);
        self.refs.extend_from_slice(&subtree.refs);
        Ok(())
    }

    /// Makes node `index` a leaf over `prims`; returns its weighted cost.
    pub(super) fn leaf(&mut self, context: &Context, index: usize, cell: &Aabb, prims: &[u32]) -> Result<f64, Error> {
        let first = self.refs.len();
        if prims.len() > MAX_PAYLOAD as usize || first + prims.len() > u32::MAX as usize {
            return Err(Error::out_of_memory("kd-tree reference count exceeds the node format's limit"));
        }
        self.refs.extend_from_slice(prims);
        self.nodes[index] = Node::leaf(first as u32, prims.len() as u32);
        Ok(context.weight(cell) * context.model.leaf(prims.len()) as f64)
    }

    /// Makes node `index` an interior node for `split` with two fresh children; returns the
    /// index of the first and the reference count so far (for [`Output::finish`]).
    pub(super) fn split(&mut self, index: usize, split: &Split) -> Result<(usize, usize), Error> {
        let first_child = self.nodes.len();
        if first_child + 1 > MAX_PAYLOAD as usize {
            return Err(Error::out_of_memory("kd-tree node count exceeds the node format's limit"));
        }
        self.nodes.push(Node::leaf(0, 0));
        self.nodes.push(Node::leaf(0, 0));
        self.nodes[index] = Node::interior(split.axis, split.position, first_child as u32);
        Ok((first_child, self.refs.len()))
    }

    /// Completes the interior node `index` whose subtree (nodes from `first_child`, references
    /// from `refs_mark`) costs `children` (weighted); with retraction on, collapses it into a
    /// leaf when a leaf of its `n` triangles would be cheaper (but never above the maximum
    /// leaf size, whose forced splits would all be undone). Returns the node's cost.
    pub(super) fn finish(
        &mut self,
        context: &Context,
        index: usize,
        cell: &Aabb,
        n: usize,
        (first_child, refs_mark): (usize, usize),
        children: f64,
    ) -> Result<f64, Error> {
        let weight = context.weight(cell);
        let cost = weight * context.model.traversal() as f64 + children;
        let forced = context.config.max_leaf_size.is_some_and(|limit| n > limit as usize);
        if !context.config.retract || forced || cost <= weight * context.model.leaf(n) as f64 {
            return Ok(cost);
        }
        // The subtree's nodes and references are the last ones written (depth-first order).
        let mut prims = self.refs.split_off(refs_mark);
        prims.sort_unstable();
        prims.dedup();
        self.nodes.truncate(first_child);
        self.leaf(context, index, cell, &prims)
    }
}
