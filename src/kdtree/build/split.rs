//! A chosen split plane and how triangles are sorted to its sides.

use crate::geometry::Aabb;

/// Which side triangles lying exactly in the split plane go to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanarSide {
    /// Into the lower child.
    Left,
    /// Into the upper child.
    Right,
}

/// An axis-aligned split plane with its cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Split {
    /// 0, 1 or 2.
    pub axis: usize,
    /// Position of the plane along `axis`, strictly inside the cell.
    pub position: f32,
    /// Where triangles in the plane go.
    pub planar: PlanarSide,
    /// Normalised cost of the split (see [`super::CostModel::split`]).
    pub cost: f32,
}

/// The sides a triangle's (clipped) box falls on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Only the lower child.
    Left,
    /// Only the upper child.
    Right,
    /// Both children.
    Both,
}

impl Split {
    /// The side of `bounds`, consistently with the counts of the sweep: a box ending at the
    /// plane goes left, one starting at it goes right, one lying in it follows `planar`.
    pub fn side(&self, bounds: &Aabb) -> Side {
        let lo = bounds.min[self.axis];
        let hi = bounds.max[self.axis];
        if lo == self.position && hi == self.position {
            match self.planar {
                PlanarSide::Left => Side::Left,
                PlanarSide::Right => Side::Right,
            }
        } else if hi <= self.position {
            Side::Left
        } else if lo >= self.position {
            Side::Right
        } else {
            Side::Both
        }
    }

    /// The two child cells of `cell`.
    pub fn cells(&self, cell: &Aabb) -> (Aabb, Aabb) {
        let mut left = *cell;
        let mut right = *cell;
        left.max[self.axis] = self.position;
        right.min[self.axis] = self.position;
        (left, right)
    }
}
