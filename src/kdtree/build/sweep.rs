//! Exact split selection: a sorted sweep over every candidate plane on all three axes.
//!
//! Candidates are the bounds of the triangles' boxes clipped to the cell. On each axis the
//! box ends become events sorted by position (ends before planars before starts at the same
//! position, as in Wald and Havran 2006), so one pass knows, at every plane, how many
//! triangles lie left of it, right of it and in it.

use super::CostModel;
use super::split::{PlanarSide, Split};
use crate::geometry::Aabb;

/// Event kinds, in the order they sort at equal positions.
const EVENT_END: u64 = 0;
const EVENT_PLANAR: u64 = 1;
const EVENT_START: u64 = 2;
/// Bits of an event key that hold the kind.
const KIND_BITS: u32 = 2;
const KIND_MASK: u64 = (1 << KIND_BITS) - 1;

/// Maps an f32 to a u32 whose unsigned order is the float's order (for non-NaN values;
/// `-0` is folded into `+0` first so equal floats give equal keys).
fn ordered_bits(x: f32) -> u32 {
    let bits = (x + 0.0).to_bits();
    if bits & 0x8000_0000 != 0 { !bits } else { bits | 0x8000_0000 }
}

fn from_ordered_bits(key: u32) -> f32 {
    let bits = if key & 0x8000_0000 != 0 { key & 0x7fff_ffff } else { !key };
    f32::from_bits(bits)
}

fn event(position: f32, kind: u64) -> u64 {
    ((ordered_bits(position) as u64) << KIND_BITS) | kind
}

/// The cheapest split of `cell` for triangles with the given clipped `boxes`, if any split
/// costs less than a leaf. `events` is scratch space reused across calls.
pub fn find_split(cell: &Aabb, boxes: &[Aabb], model: &CostModel, events: &mut Vec<u64>) -> Option<Split> {
    let parent_area = cell.surface_area();
    if parent_area.is_nan() || parent_area <= 0.0 {
        return None;
    }
    let n = boxes.len();
    let mut best: Option<Split> = None;
    let mut best_cost = model.leaf(n);
    for axis in 0..3 {
        events.clear();
        for b in boxes {
            let (lo, hi) = (b.min[axis], b.max[axis]);
            if lo == hi {
                events.push(event(lo, EVENT_PLANAR));
            } else {
                events.push(event(lo, EVENT_START));
                events.push(event(hi, EVENT_END));
            }
        }
        events.sort_unstable();
        let (lower, upper) = (cell.min[axis], cell.max[axis]);
        let (mut n_left, mut n_right) = (0usize, n);
        let mut i = 0;
        while i < events.len() {
            let key = events[i] >> KIND_BITS;
            let mut counts = [0usize; 3];
            while i < events.len() && events[i] >> KIND_BITS == key {
                counts[(events[i] & KIND_MASK) as usize] += 1;
                i += 1;
            }
            let [ending, planar, starting] = counts;
            let position = from_ordered_bits(key as u32);
            n_right -= ending + planar;
            if position > lower && position < upper {
                let candidate = evaluate(cell, axis, position, parent_area, n_left, planar, n_right, model);
                if candidate.cost < best_cost {
                    best_cost = candidate.cost;
                    best = Some(candidate);
                }
            }
            n_left += starting + planar;
        }
    }
    best
}

/// Cost of the plane at `position`, with the paper's rule for the `planar` triangles lying
/// in it: they go into the child of smaller area, unless sending them to the larger one
/// leaves the smaller child empty.
#[allow(clippy::too_many_arguments)]
fn evaluate(
    cell: &Aabb,
    axis: usize,
    position: f32,
    parent_area: f32,
    n_left: usize,
    planar: usize,
    n_right: usize,
    model: &CostModel,
) -> Split {
    let mut probe = Split { axis, position, planar: PlanarSide::Left, cost: 0.0 };
    let (left_cell, right_cell) = probe.cells(cell);
    let left_fraction = left_cell.surface_area() / parent_area;
    let right_fraction = right_cell.surface_area() / parent_area;
    let left_is_smaller = left_fraction <= right_fraction;
    let smaller_count = if left_is_smaller { n_left } else { n_right };
    let to_smaller = !(planar > 0 && smaller_count == 0);
    probe.planar = match (left_is_smaller, to_smaller) {
        (true, true) | (false, false) => PlanarSide::Left,
        _ => PlanarSide::Right,
    };
    let (nl, nr) = match probe.planar {
        PlanarSide::Left => (n_left + planar, n_right),
        PlanarSide::Right => (n_left, n_right + planar),
    };
    probe.cost = model.split(left_fraction, right_fraction, nl, nr);
    probe
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::build::BuildConfig;
    use glam::Vec3;

    #[test]
    fn ordered_bits_preserve_order_and_round_trip() {
        let values = [-1e30f32, -2.0, -0.0, 0.0, 1e-30, 3.5, f32::MAX];
        for pair in values.windows(2) {
            assert!(ordered_bits(pair[0]) <= ordered_bits(pair[1]));
        }
        for v in values {
            assert_eq!(from_ordered_bits(ordered_bits(v)), v + 0.0);
        }
    }

    #[test]
    fn cuts_off_empty_space_next_to_a_cluster() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::splat(10.0));
        let boxes: Vec<Aabb> = (0..50)
            .map(|i| {
                let x = i as f32 * 0.01;
                Aabb::new(Vec3::new(x, 1.0, 1.0), Vec3::new(x + 0.5, 2.0, 2.0))
            })
            .collect();
        let model = CostModel::new(&BuildConfig::default());
        let split = find_split(&cell, &boxes, &model, &mut Vec::new()).expect("a split pays");
        assert!(split.cost < model.leaf(boxes.len()));
        assert!(split.position > 0.0 && split.position < 10.0);
    }

    #[test]
    fn no_split_for_one_triangle_filling_the_cell() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let model = CostModel::new(&BuildConfig::default());
        assert_eq!(find_split(&cell, &[cell], &model, &mut Vec::new()), None);
    }
}
