//! Building the kd-tree: a recursive top-down driver over a split heuristic.
//!
//! Each node's triangles carry their bounding boxes clipped to the node's cell. The driver
//! asks the heuristic for the cheapest split; when none beats a leaf (the paper's "no
//! positive Cost_delta") or the depth limit is reached, the node becomes a leaf. Children are
//! allocated as adjacent pairs so a node stores one child index.

mod config;
mod cost;
mod split;
mod sweep;

pub use config::{
    BuildConfig, BuildQuality, DEFAULT_EMPTY_BONUS, DEFAULT_TRAVERSAL_OVER_INTERSECTION, MAX_DEPTH_LIMIT,
};
pub use cost::CostModel;
pub use split::{PlanarSide, Side, Split};

use super::KdTree;
use super::node::{MAX_PAYLOAD, Node};
use crate::Error;
use crate::geometry::Aabb;
use glam::Vec3;

/// Builds a kd-tree over `triangles` (each three finite vertices). References in the leaves
/// are indices into `triangles`.
pub fn build(triangles: &[[Vec3; 3]], config: &BuildConfig) -> Result<KdTree, Error> {
    config.validate()?;
    let boxes: Vec<Aabb> = triangles.iter().map(|t| Aabb::from_points(t)).collect();
    let bounds = boxes.iter().fold(Aabb::EMPTY, |acc, b| acc.union(*b));
    let mut builder = Builder {
        model: CostModel::new(config),
        depth_limit: config.depth_limit(triangles.len()),
        nodes: vec![Node::leaf(0, 0)],
        refs: Vec::new(),
        events: Vec::new(),
        depth: 0,
    };
    let prims: Vec<u32> = (0..triangles.len() as u32).collect();
    builder.build_node(0, bounds, prims, boxes, 0)?;
    Ok(KdTree { nodes: builder.nodes, refs: builder.refs, bounds, depth: builder.depth })
}

struct Builder {
    model: CostModel,
    depth_limit: u32,
    nodes: Vec<Node>,
    refs: Vec<u32>,
    events: Vec<u64>,
    depth: u32,
}

impl Builder {
    fn build_node(
        &mut self,
        index: usize,
        cell: Aabb,
        prims: Vec<u32>,
        boxes: Vec<Aabb>,
        depth: u32,
    ) -> Result<(), Error> {
        self.depth = self.depth.max(depth);
        let split = if depth < self.depth_limit && !prims.is_empty() {
            sweep::find_split(&cell, &boxes, &self.model, &mut self.events)
        } else {
            None
        };
        let Some(split) = split else {
            return self.make_leaf(index, &prims);
        };
        let (left_cell, right_cell) = split.cells(&cell);
        let mut left = (Vec::new(), Vec::new());
        let mut right = (Vec::new(), Vec::new());
        for (&prim, b) in prims.iter().zip(&boxes) {
            let side = split.side(b);
            if side != Side::Right {
                left.0.push(prim);
                left.1.push(b.intersection(left_cell));
            }
            if side != Side::Left {
                right.0.push(prim);
                right.1.push(b.intersection(right_cell));
            }
        }
        drop((prims, boxes));
        let first_child = self.nodes.len();
        if first_child + 1 > MAX_PAYLOAD as usize {
            return Err(Error::out_of_memory("kd-tree node count exceeds the node format's limit"));
        }
        self.nodes.push(Node::leaf(0, 0));
        self.nodes.push(Node::leaf(0, 0));
        self.nodes[index] = Node::interior(split.axis, split.position, first_child as u32);
        self.build_node(first_child, left_cell, left.0, left.1, depth + 1)?;
        self.build_node(first_child + 1, right_cell, right.0, right.1, depth + 1)
    }

    fn make_leaf(&mut self, index: usize, prims: &[u32]) -> Result<(), Error> {
        let first = self.refs.len();
        if prims.len() > MAX_PAYLOAD as usize || first + prims.len() > u32::MAX as usize {
            return Err(Error::out_of_memory("kd-tree reference count exceeds the node format's limit"));
        }
        self.refs.extend_from_slice(prims);
        self.nodes[index] = Node::leaf(first as u32, prims.len() as u32);
        Ok(())
    }
}
