//! Exact split selection: a sorted sweep over every candidate plane on all three axes.
//!
//! Candidates are the bounds of the triangles' boxes clipped to the cell. On each axis the
//! box ends become events sorted by position (ends before planars before starts at the same
//! position, as in Wald and Havran 2006), so one pass knows, at every plane, how many
//! triangles lie left of it, right of it and in it.

use super::CostModel;
use super::split::{Best, Counts};
use crate::geometry::Aabb;

/// Event kinds, in the order they sort at equal positions.
pub(super) const EVENT_END: u64 = 0;
pub(super) const EVENT_PLANAR: u64 = 1;
pub(super) const EVENT_START: u64 = 2;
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

/// The sort key of an event of `kind` at `position`.
#[inline]
pub(super) fn event(position: f32, kind: u64) -> u64 {
    ((ordered_bits(position) as u64) << KIND_BITS) | kind
}

/// Calls `push` with the events of a box on `axis`: one planar event for a flat box, a start
/// and an end otherwise.
#[inline]
pub(super) fn box_events(b: &Aabb, axis: usize, mut push: impl FnMut(u64)) {
    let (lo, hi) = (b.min[axis], b.max[axis]);
    if lo == hi {
        push(event(lo, EVENT_PLANAR));
    } else {
        push(event(lo, EVENT_START));
        push(event(hi, EVENT_END));
    }
}

/// Offers to `best` every plane of `axis` in `cell` given the cell's `n` triangles' events
/// sorted by key (`key` reads one from an element of `events`): one pass knows, at every plane,
/// how many triangles lie left of it, right of it and in it.
#[inline]
pub(super) fn sweep_sorted<T>(
    cell: &Aabb,
    axis: usize,
    n: usize,
    events: &[T],
    key: impl Fn(&T) -> u64,
    model: &CostModel,
    best: &mut Best,
) {
    let parent_area = cell.surface_area_f64();
    let (mut n_left, mut n_right) = (0usize, n);
    let mut i = 0;
    while i < events.len() {
        let position_key = key(&events[i]) >> KIND_BITS;
        let mut counts = [0usize; 3];
        while i < events.len() && key(&events[i]) >> KIND_BITS == position_key {
            counts[(key(&events[i]) & KIND_MASK) as usize] += 1;
            i += 1;
        }
        let [ending, planar, starting] = counts;
        let position = from_ordered_bits(position_key as u32);
        n_right -= ending + planar;
        best.consider(cell, axis, position, parent_area, Counts { left: n_left, planar, right: n_right }, model);
        n_left += starting + planar;
    }
}

/// True when `cell` can be split at all (a positive, finite surface area).
#[inline]
pub(super) fn splittable(cell: &Aabb) -> bool {
    let area = cell.surface_area_f64();
    area.is_finite() && area > 0.0
}

/// Offers to `best` every candidate of `cell` for triangles with the given clipped `boxes`,
/// sorting their events on each axis. `events` is scratch space reused across calls.
pub fn find_split(cell: &Aabb, boxes: &[Aabb], model: &CostModel, events: &mut Vec<u64>, best: &mut Best) {
    if !splittable(cell) {
        return;
    }
    for axis in 0..3 {
        events.clear();
        for b in boxes {
            box_events(b, axis, |e| events.push(e));
        }
        events.sort_unstable();
        sweep_sorted(cell, axis, boxes.len(), events, |&e| e, model, best);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::builder::BuildConfig;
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
        let mut best = Best::new(boxes.len());
        find_split(&cell, &boxes, &model, &mut Vec::new(), &mut best);
        let split = best.cheapest.expect("a candidate");
        assert!(split.cost < model.leaf(boxes.len()));
        assert!(split.position > 0.0 && split.position < 10.0);
    }

    #[test]
    fn no_split_for_one_triangle_filling_the_cell() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let model = CostModel::new(&BuildConfig::default());
        let mut best = Best::new(1);
        find_split(&cell, &[cell], &model, &mut Vec::new(), &mut best);
        assert!(best.cheapest.is_none_or(|s| s.cost >= model.leaf(1)));
    }
}
