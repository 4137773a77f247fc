//! A chosen split plane, how triangles are sorted to its sides, and the evaluation of a
//! candidate that every split search shares.

use super::CostModel;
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
    /// Triangles of the lower child, those in the plane included when they go there.
    pub n_left: usize,
    /// Triangles of the upper child, those in the plane included when they go there.
    pub n_right: usize,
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
        match self.axis {
            0 => self.side_on::<0>(bounds),
            1 => self.side_on::<1>(bounds),
            _ => self.side_on::<2>(bounds),
        }
    }

    /// [`Split::side`] for a split on `AXIS` (`self.axis`), without a `match` on the axis to
    /// read the bounds (glam indexes a `Vec3` by a variable through one): for loops over many
    /// boxes.
    #[inline(always)]
    pub fn side_on<const AXIS: usize>(&self, bounds: &Aabb) -> Side {
        debug_assert_eq!(self.axis, AXIS);
        let lo = bounds.min[AXIS];
        let hi = bounds.max[AXIS];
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
        cell.split_at(self.axis, self.position)
    }
}

/// Counts of a candidate plane: triangles strictly below it (or crossing it), in it, and
/// above it (or crossing it). A crossing triangle counts on both sides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Counts {
    /// Triangles whose box starts below the plane and does not lie in it.
    pub left: usize,
    /// Triangles whose box lies in the plane.
    pub planar: usize,
    /// Triangles whose box ends above the plane and does not lie in it.
    pub right: usize,
}

/// The split of `cell` at `position` on `axis`, with the paper's rule for the triangles lying
/// in the plane: they go into the child of smaller area, unless sending them to the larger one
/// leaves the smaller child empty. `None` when the plane is not strictly inside the cell or a
/// child would be smaller than the model allows.
pub fn evaluate(
    cell: &Aabb,
    axis: usize,
    position: f32,
    parent_area: f64,
    counts: Counts,
    model: &CostModel,
) -> Option<Split> {
    if !(position > cell.min[axis] && position < cell.max[axis]) {
        return None;
    }
    let mut split = Split { axis, position, planar: PlanarSide::Left, cost: 0.0, n_left: 0, n_right: 0 };
    // Child areas without building the cells: the two other sides stay, this one is cut.
    // In f64, so that the areas of cells with huge coordinates do not overflow.
    let extent = cell.max.as_dvec3() - cell.min.as_dvec3();
    let (b, c) = (extent[(axis + 1) % 3], extent[(axis + 2) % 3]);
    let (min, max, at) = (f64::from(cell.min[axis]), f64::from(cell.max[axis]), f64::from(position));
    let (left_side, right_side) = (at - min, max - at);
    let left_area = 2.0 * (b * c + left_side * (b + c));
    let right_area = 2.0 * (b * c + right_side * (b + c));
    if model.too_small(left_side, left_area) || model.too_small(right_side, right_area) {
        return None;
    }
    let left_fraction = (left_area / parent_area) as f32;
    let right_fraction = (right_area / parent_area) as f32;
    let left_is_smaller = left_fraction <= right_fraction;
    let smaller_count = if left_is_smaller { counts.left } else { counts.right };
    let to_smaller = !(counts.planar > 0 && smaller_count == 0);
    split.planar = match (left_is_smaller, to_smaller) {
        (true, true) | (false, false) => PlanarSide::Left,
        _ => PlanarSide::Right,
    };
    (split.n_left, split.n_right) = match split.planar {
        PlanarSide::Left => (counts.left + counts.planar, counts.right),
        PlanarSide::Right => (counts.left, counts.right + counts.planar),
    };
    split.cost = model.split(left_fraction, right_fraction, split.n_left, split.n_right);
    Some(split)
}

/// The best candidates a search has seen in a cell of `n` triangles: the cheapest, and the
/// cheapest "useful" one, which leaves both children with fewer than `n` triangles (what a
/// forced split above the maximum leaf size needs). Earlier candidates win ties, so the
/// result depends only on the order of the search.
#[derive(Clone, Copy, Debug)]
pub struct Best {
    n: usize,
    /// The cheapest candidate.
    pub cheapest: Option<Split>,
    /// The cheapest candidate with both children smaller than the cell.
    pub useful: Option<Split>,
}

impl Best {
    /// Nothing seen yet, in a cell of `n` triangles.
    pub fn new(n: usize) -> Self {
        Best { n, cheapest: None, useful: None }
    }

    /// Takes `candidate` into account.
    #[inline]
    pub fn offer(&mut self, candidate: Option<Split>) {
        let Some(c) = candidate else { return };
        if self.cheapest.is_none_or(|b| c.cost < b.cost) {
            self.cheapest = Some(c);
        }
        if c.n_left.max(c.n_right) < self.n && self.useful.is_none_or(|b| c.cost < b.cost) {
            self.useful = Some(c);
        }
    }

    /// The costs a candidate must be under to change what this holds: one that leaves a
    /// child with all `n` triangles, and one that does not (a "useful" one). Infinite while
    /// nothing of the kind has been seen.
    #[inline]
    pub fn bars(&self) -> (f32, f32) {
        let cheapest = self.cheapest.map_or(f32::INFINITY, |s| s.cost);
        let useful = self.useful.map_or(f32::INFINITY, |s| s.cost);
        (cheapest, cheapest.max(useful))
    }

    /// Evaluates the plane at `position` and takes it into account.
    #[inline]
    pub fn consider(&mut self, cell: &Aabb, axis: usize, position: f32, area: f64, counts: Counts, model: &CostModel) {
        self.offer(evaluate(cell, axis, position, area, counts, model));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::builder::BuildConfig;
    use glam::Vec3;

    #[test]
    fn planar_triangles_go_to_the_smaller_child_unless_that_empties_it() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::splat(4.0));
        let model = CostModel::new(&BuildConfig::default());
        let area = cell.surface_area_f64();
        let counts = Counts { left: 3, planar: 2, right: 5 };
        let s = evaluate(&cell, 0, 1.0, area, counts, &model).unwrap();
        assert_eq!((s.planar, s.n_left, s.n_right), (PlanarSide::Left, 5, 5));
        let lonely = Counts { left: 0, planar: 2, right: 5 };
        let s = evaluate(&cell, 0, 1.0, area, lonely, &model).unwrap();
        assert_eq!((s.planar, s.n_left, s.n_right), (PlanarSide::Right, 0, 7));
        assert_eq!(evaluate(&cell, 0, 4.0, area, counts, &model), None);
    }

    #[test]
    fn best_keeps_the_first_of_equal_costs_and_tracks_useful_splits() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::splat(4.0));
        let model = CostModel::new(&BuildConfig::default());
        let mut best = Best::new(4);
        let area = cell.surface_area_f64();
        best.consider(&cell, 0, 0.5, area, Counts { left: 0, planar: 0, right: 4 }, &model);
        assert!(best.cheapest.is_some() && best.useful.is_none());
        best.consider(&cell, 1, 2.0, area, Counts { left: 2, planar: 0, right: 2 }, &model);
        assert_eq!(best.useful.map(|s| s.axis), Some(1));
    }
}
