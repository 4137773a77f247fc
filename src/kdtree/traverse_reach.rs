//! The point-query traversal: every leaf whose cell meets a [`Reach`] (a sphere or a box round
//! the query point), nearer cells first, the reach re-read after each leaf, since what a leaf
//! offers may shrink it.
//!
//! A depth-first walk with a stack of far children, as the single-ray kernel's: at an interior
//! node the child on the query point's side of the plane is visited first (it is as near as its
//! parent, so it needs no test), and the far child is pushed with its cell when its cell meets
//! the reach; a popped cell is tested again against the reach as it is then. The cells are the
//! exact boxes the split planes cut, carried on the stack, and the test is the conservative one
//! every point-query path shares ([`Reach::meets_box`]).

use super::KdTree;
use super::rules::near_far;
use super::traverse::STACK_CAPACITY;
use crate::geometry::{Aabb, Reach};
use arrayvec::ArrayVec;

/// The leaves of a point query as the traversal sees them.
pub trait ReachLeaves {
    /// The region the query covers now (a leaf's offers may have shrunk it).
    fn reach(&self) -> Reach;

    /// Offers what the leaf whose data starts at `first` holds (`count` triangles, or
    /// references); false when the query stops.
    fn visit(&mut self, first: usize, count: usize) -> bool;
}

/// A far child waiting on the stack, with its cell.
#[derive(Clone, Copy)]
struct Pending {
    node: u32,
    cell: Aabb,
}

/// Walks `tree`, calling `leaves` for every leaf whose cell meets its reach, nearer cells
/// first; returns false when a leaf stopped the query.
pub fn traverse_reach<L: ReachLeaves>(tree: &KdTree, leaves: &mut L) -> bool {
    let mut reach = leaves.reach();
    if tree.nodes.is_empty() || !reach.meets_box(tree.bounds.min, tree.bounds.max) {
        return true;
    }
    let nodes = tree.nodes.as_slice();
    let mut stack = ArrayVec::<Pending, STACK_CAPACITY>::new();
    let (mut node, mut cell) = (0usize, tree.bounds);
    loop {
        let current = nodes[node];
        if !current.is_leaf() {
            let (axis, split) = (current.axis(), current.split());
            let below = reach.centre[axis] < split;
            let (near, far) = near_far(current.first_child(), below);
            let (below_cell, above_cell) = cell.split_at(axis, split);
            let (near_cell, far_cell) = if below { (below_cell, above_cell) } else { (above_cell, below_cell) };
            if reach.meets_box(far_cell.min, far_cell.max) {
                stack.push(Pending { node: far as u32, cell: far_cell });
            }
            (node, cell) = (near, near_cell);
            continue;
        }
        if current.count() > 0 {
            if !leaves.visit(current.first_index(), current.count()) {
                return false;
            }
            reach = leaves.reach();
        }
        loop {
            let Some(pending) = stack.pop() else {
                return true;
            };
            if reach.meets_box(pending.cell.min, pending.cell.max) {
                (node, cell) = (pending.node as usize, pending.cell);
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Triangle;
    use crate::kdtree::{BuildConfig, Parallelism, build_with};
    use glam::Vec3;

    /// A row of `n` small triangles along x, one a unit apart.
    fn row(n: usize) -> Vec<Triangle> {
        (0..n)
            .map(|i| {
                let p = Vec3::new(i as f32, 0.0, 0.0);
                Triangle::new(p, p + Vec3::new(0.5, 0.0, 0.0), p + Vec3::new(0.0, 0.5, 0.0))
            })
            .collect()
    }

    /// Records the triangles of the leaves visited, shrinking nothing.
    struct Recorder<'a> {
        refs: &'a [u32],
        reach: Reach,
        seen: Vec<u32>,
    }

    impl ReachLeaves for Recorder<'_> {
        fn reach(&self) -> Reach {
            self.reach
        }
        fn visit(&mut self, first: usize, count: usize) -> bool {
            self.seen.extend_from_slice(&self.refs[first..first + count]);
            true
        }
    }

    #[test]
    fn visits_the_leaves_of_the_triangles_within_reach_and_prunes_the_rest() {
        let triangles = row(256);
        let vertices: Vec<[Vec3; 3]> = triangles.iter().map(|t| [t.p0, t.p1, t.p2]).collect();
        let (tree, _) = build_with(&vertices.as_slice(), &BuildConfig::default(), Parallelism::Serial).unwrap();
        let reach = Reach::sphere(Vec3::new(100.2, 0.1, 0.0), 2.0);
        let mut recorder = Recorder { refs: &tree.refs, reach, seen: Vec::new() };
        assert!(traverse_reach(&tree, &mut recorder));
        for (i, t) in triangles.iter().enumerate() {
            if reach.meets_triangle(t) {
                assert!(recorder.seen.contains(&(i as u32)), "triangle {i} is within reach");
            }
        }
        assert!(recorder.seen.len() < 64, "{} references visited of 256", recorder.seen.len());
    }
}
