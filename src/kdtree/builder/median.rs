//! The cheapest split search: the spatial median of the cell's longest side (the reference
//! paper, section 3.3). One candidate per cell; the cost model still decides whether to take
//! it or make a leaf, and its counts come from one pass over the boxes.

use super::CostModel;
use super::split::{Best, Counts};
use super::sweep::splittable;
use crate::geometry::Aabb;

/// Offers to `best` the plane through the middle of `cell`'s longest side.
pub fn find_split(cell: &Aabb, boxes: &[Aabb], model: &CostModel, best: &mut Best) {
    if !splittable(cell) {
        return;
    }
    let axis = cell.longest_axis();
    let position = 0.5 * (cell.min[axis] + cell.max[axis]);
    let mut counts = Counts { left: 0, planar: 0, right: 0 };
    for b in boxes {
        let (lo, hi) = (b.min[axis], b.max[axis]);
        if lo == position && hi == position {
            counts.planar += 1;
        } else {
            counts.left += usize::from(lo < position);
            counts.right += usize::from(hi > position);
        }
    }
    best.consider(cell, axis, position, cell.surface_area_f64(), counts, model);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::builder::BuildConfig;
    use glam::Vec3;

    #[test]
    fn splits_the_longest_side_in_the_middle_with_exact_counts() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::new(1.0, 8.0, 2.0));
        let boxes = [
            Aabb::new(Vec3::ZERO, Vec3::new(1.0, 1.0, 1.0)),
            Aabb::new(Vec3::new(0.0, 3.0, 0.0), Vec3::new(1.0, 5.0, 1.0)),
            Aabb::new(Vec3::new(0.0, 4.0, 0.0), Vec3::new(1.0, 4.0, 1.0)),
            Aabb::new(Vec3::new(0.0, 6.0, 0.0), Vec3::new(1.0, 8.0, 1.0)),
        ];
        let mut best = Best::new(boxes.len());
        find_split(&cell, &boxes, &CostModel::new(&BuildConfig::default()), &mut best);
        let split = best.cheapest.expect("the median is inside the cell");
        assert_eq!((split.axis, split.position), (1, 4.0));
        // One box left, one crossing, one in the plane, one right.
        assert_eq!(split.n_left + split.n_right, 5);
    }
}
