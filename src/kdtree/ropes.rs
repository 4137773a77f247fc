//! Ropes (Havran's neighbour links): for every leaf, its cell and, across each of its six
//! faces, the node whose cell lies on the other side, so that a ray whose origin is known to lie
//! in a leaf starts there and walks from cell to cell without a stack and without descending
//! from the root.

use super::rules::{PLANE_ERROR, below_first, near_far};
use super::{KdTree, Leaves};
use crate::geometry::{Aabb, Ray};

/// No neighbour: the face is on the root cell's boundary.
pub const NO_ROPE: u32 = u32::MAX;

/// The ropes of one tree, indexed by node (entries of interior nodes are unused).
#[derive(Clone, Debug, Default)]
pub struct Ropes {
    cells: Vec<Aabb>,
    /// Across the faces `-x, +x, -y, +y, -z, +z`.
    links: Vec<[u32; 6]>,
    /// The leaf whose references start at each index (the first group of a packed leaf), or
    /// [`NO_ROPE`]: what a closest-hit query knows of the leaf it found its hit in.
    leaf_of_first: Vec<u32>,
}

impl Ropes {
    /// The ropes of `tree`.
    pub fn new(tree: &KdTree) -> Self {
        let firsts = tree.nodes.iter().filter(|n| n.is_leaf() && n.count() > 0).map(|n| n.first_index() + 1).max();
        let mut ropes = Ropes {
            cells: vec![Aabb::EMPTY; tree.nodes.len()],
            links: vec![[NO_ROPE; 6]; tree.nodes.len()],
            leaf_of_first: vec![NO_ROPE; firsts.unwrap_or(0)],
        };
        if !tree.nodes.is_empty() {
            let mut stack = vec![(0usize, tree.bounds, [NO_ROPE; 6])];
            while let Some((index, cell, links)) = stack.pop() {
                let node = tree.nodes[index];
                if node.is_leaf() {
                    if node.count() > 0 {
                        ropes.leaf_of_first[node.first_index()] = index as u32;
                    }
                    ropes.cells[index] = cell;
                    ropes.links[index] = std::array::from_fn(|face| tightened(tree, links[face], face, &cell));
                    continue;
                }
                let (axis, split, child) = (node.axis(), node.split(), node.first_child());
                let (mut left_cell, mut right_cell) = (cell, cell);
                left_cell.max[axis] = split;
                right_cell.min[axis] = split;
                let (mut left_links, mut right_links) = (links, links);
                left_links[2 * axis + 1] = (child + 1) as u32;
                right_links[2 * axis] = child as u32;
                stack.push((child, left_cell, left_links));
                stack.push((child + 1, right_cell, right_links));
            }
        }
        ropes
    }
}

/// The rope across `face` of a leaf's `cell` moved from `target` down to the smallest node whose
/// cell still holds the whole face (Havran's rope trees): a node split parallel to the face
/// gives its child next to the face; a node split across it, the child the face lies in wholly,
/// if one does.
fn tightened(tree: &KdTree, mut target: u32, face: usize, cell: &Aabb) -> u32 {
    let (face_axis, beyond_max) = (face / 2, face % 2 == 1);
    while target != NO_ROPE {
        let node = tree.nodes[target as usize];
        if node.is_leaf() {
            break;
        }
        let (axis, split, child) = (node.axis(), node.split(), node.first_child() as u32);
        target = if axis == face_axis {
            if beyond_max { child } else { child + 1 }
        } else if cell.max[axis] <= split {
            child
        } else if cell.min[axis] >= split {
            child + 1
        } else {
            break;
        };
    }
    target
}

impl Ropes {
    /// The leaf whose cell holds `point`, found from `node` down (ties go to the side
    /// `direction` points to); `None` when a split plane other than the exit face's (`exact`
    /// axis) lies within `tolerance` of the point on its axis, where rounding may have put the
    /// point on the wrong side.
    #[inline(always)]
    fn descend(
        tree: &KdTree,
        mut node: usize,
        point: [f32; 3],
        direction: [f32; 3],
        (exact, tolerance): (usize, [f32; 3]),
    ) -> Option<usize> {
        loop {
            let n = tree.nodes[node];
            if n.is_leaf() {
                return Some(node);
            }
            let (axis, split) = (n.axis(), n.split());
            if axis != exact && (point[axis] - split).abs() <= tolerance[axis] {
                return None;
            }
            let (p, d) = (point[axis], direction[axis]);
            (node, _) = near_far(n.first_child(), below_first(p < split, p <= split, d <= 0.0));
        }
    }

    /// The leaf of `tree` whose cell holds `point` (`None` outside the root cell; a point on a
    /// split plane goes to the side above it).
    pub fn leaf_at(tree: &KdTree, point: glam::Vec3) -> Option<u32> {
        let inside = (0..3).all(|a| point[a] >= tree.bounds.min[a] && point[a] <= tree.bounds.max[a]);
        if !inside || tree.nodes.is_empty() {
            return None;
        }
        // A negative tolerance never finds a split in doubt: the descent always ends in a leaf.
        let exactly = (usize::MAX, [-1.0; 3]);
        Self::descend(tree, 0, point.to_array(), [0.0; 3], exactly).map(|leaf| leaf as u32)
    }

    /// The non-empty leaf whose references (or packed groups) start at `first`.
    pub fn leaf_of_first(&self, first: u32) -> Option<u32> {
        self.leaf_of_first.get(first as usize).copied().filter(|&leaf| leaf != NO_ROPE)
    }

    /// True when `leaf` is a leaf whose cell holds `point` (its faces included).
    pub fn contains(&self, leaf: u32, point: glam::Vec3) -> bool {
        let Some(cell) = self.cells.get(leaf as usize) else { return false };
        (0..3).all(|a| point[a] >= cell.min[a] && point[a] <= cell.max[a])
    }

    /// Traces `ray`, whose origin lies in the cell of leaf `start` (see [`Ropes::contains`]),
    /// from that leaf along the ropes, calling `leaves` for each leaf it meets front to back:
    /// whether a hit was found, or `None` when the walk met a place where rounding leaves the
    /// next cell in doubt (the ray leaves a cell within rounding of an edge or corner, or its
    /// exit point lies within rounding of a split plane on the way down to the next leaf), where
    /// the caller traces the ray from the root instead. Inlined into its caller, as
    /// [`super::traverse`] is, so that the leaf test is compiled with the caller's instruction
    /// set.
    #[inline(always)]
    pub fn traverse<L: Leaves, const ANY_HIT: bool>(
        &self,
        tree: &KdTree,
        start: u32,
        ray: &Ray,
        leaves: &mut L,
    ) -> Option<bool> {
        let (origin, dir) = (ray.origin.to_array(), ray.direction.to_array());
        let inv = (glam::Vec3::ONE / ray.direction).to_array();
        let mut index = start as usize;
        let mut tfar = ray.tfar;
        let mut found = false;
        loop {
            let cell = &self.cells[index];
            // The nearest exit face, and the next nearest exit distance.
            let (mut t_exit, mut t_next, mut face) = (f32::INFINITY, f32::INFINITY, usize::MAX);
            for axis in 0..3 {
                let (plane, side) = if dir[axis] > 0.0 { (cell.max[axis], 1) } else { (cell.min[axis], 0) };
                let t = (plane - origin[axis]) * inv[axis];
                if t < t_exit {
                    (t_next, t_exit, face) = (t_exit, t, 2 * axis + side);
                } else if t < t_next {
                    t_next = t;
                }
            }
            let node = tree.nodes[index];
            if node.count() > 0 && leaves.intersect::<ANY_HIT>(node.first_index(), node.count(), ray, &mut tfar) {
                found = true;
                if ANY_HIT || tfar <= t_exit {
                    return Some(true);
                }
            }
            if face == usize::MAX || t_exit >= tfar {
                return Some(found);
            }
            // An exit behind the origin (NaN included) means the origin was not in the cell.
            if t_exit.is_nan() || t_exit < 0.0 || t_next <= t_exit * AMBIGUOUS_EXIT {
                return None;
            }
            let next = self.links[index][face];
            if next == NO_ROPE {
                return Some(found);
            }
            let axis = face / 2;
            let mut point: [f32; 3] = std::array::from_fn(|a| origin[a] + dir[a] * t_exit);
            // On the exit plane exactly, so that the descent goes to the far side of it.
            point[axis] = if face % 2 == 1 { cell.max[axis] } else { cell.min[axis] };
            let tolerance = std::array::from_fn(|a| POINT_ERROR * (origin[a].abs() + (dir[a] * t_exit).abs()));
            index = Self::descend(tree, next as usize, point, dir, (axis, tolerance))?;
        }
    }
}

/// Two exit distances closer than this factor may be in either order.
const AMBIGUOUS_EXIT: f32 = 1.0 + 8.0 * PLANE_ERROR;
/// The error of an exit point's coordinate `origin + direction * t_exit`, relative to the
/// sizes of its terms (the distance's own error and two roundings), with a margin of two.
const POINT_ERROR: f32 = 2.0 * (PLANE_ERROR + 2.0 * f32::EPSILON);
