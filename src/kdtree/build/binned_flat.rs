//! One-pass binned split selection: every axis binned in one pass over the boxes, candidates
//! snapped to the geometry, counts from the bins alone.
//!
//! Each axis of the cell is cut into `2^k` equal bins. Per bin the pass keeps how many boxes
//! start and end in it, the lowest start and the highest end. At every inner bin boundary two
//! candidates are evaluated: the highest end below it and the lowest start above it (so the
//! planes that cut off the empty space around the geometry are exact). A flat box counts as a
//! start and an end at the same place, which puts triangles lying in a "highest end" plane on
//! its left and those in a "lowest start" plane on its right; the split is made that way.
//!
//! The counts come from the cumulative bin totals: exact on the side the candidate faces
//! (right of a highest end, left of a lowest start), and on the other side they also count
//! the boxes that only touch the plane or start (end) between it and the bin boundary. Such a
//! cost is never too low, so a chosen split is never worse than its cost says. Costs are
//! compared in f32 first; only a candidate that may beat the best so far goes through
//! [`super::split::evaluate`].

use super::CostModel;
use super::split::{Best, Counts, PlanarSide, evaluate};
use super::sweep::{self, splittable};
use crate::geometry::Aabb;
use glam::{Vec3, Vec3A};

static APPROX: std::sync::OnceLock<usize> = std::sync::OnceLock::new();

/// What one bin of one axis holds: its box starts and ends, its lowest and highest event and
/// how many boxes start exactly at the highest and end exactly at the lowest (flat boxes, which
/// count as a start and an end, left out of those two).
#[derive(Clone, Copy, Debug)]
struct Bin {
    starts: u32,
    ends: u32,
    lowest: f32,
    ends_at_lowest: u32,
    highest: f32,
    starts_at_highest: u32,
}

impl Bin {
    const EMPTY: Bin = Bin {
        starts: 0,
        ends: 0,
        lowest: f32::INFINITY,
        ends_at_lowest: 0,
        highest: f32::NEG_INFINITY,
        starts_at_highest: 0,
    };

    /// A box starts at `x`; `solid` is 1 unless the box is flat on this axis. Branch-free.
    /// Without `EXACT`, only the extremes (not the counts at them) are kept.
    #[inline(always)]
    fn start<const EXACT: bool>(&mut self, x: f32, solid: u32) {
        self.starts += 1;
        if !EXACT {
            self.highest = fast_max(self.highest, x);
            self.lowest = fast_min(self.lowest, x);
            return;
        }
        // Masks rather than branches: whether a position is a bin's new extreme is as good
        // as random, so a branch would mispredict about half the time.
        let above = u32::from(x > self.highest);
        let at = u32::from(x == self.highest);
        let keep = above.wrapping_sub(1); // all ones unless `x` is the new highest
        self.starts_at_highest = (self.starts_at_highest.wrapping_add(solid & at) & keep) | (solid & !keep);
        self.highest = fast_max(self.highest, x);
        self.ends_at_lowest &= u32::from(x < self.lowest).wrapping_sub(1);
        self.lowest = fast_min(self.lowest, x);
    }

    /// A box ends at `x`; as [`Bin::start`].
    #[inline(always)]
    fn end<const EXACT: bool>(&mut self, x: f32, solid: u32) {
        self.ends += 1;
        if !EXACT {
            self.highest = fast_max(self.highest, x);
            self.lowest = fast_min(self.lowest, x);
            return;
        }
        let below = u32::from(x < self.lowest);
        let at = u32::from(x == self.lowest);
        let keep = below.wrapping_sub(1);
        self.ends_at_lowest = (self.ends_at_lowest.wrapping_add(solid & at) & keep) | (solid & !keep);
        self.lowest = fast_min(self.lowest, x);
        self.starts_at_highest &= u32::from(x > self.highest).wrapping_sub(1);
        self.highest = fast_max(self.highest, x);
    }

    fn is_empty(&self) -> bool {
        self.starts + self.ends == 0
    }
}

/// Scratch space of the search, reused across cells: the bins of all three axes.
#[derive(Default)]
pub struct FlatBinScratch {
    bins: Vec<Bin>,
    events: Vec<u64>,
}

/// `min` without NaN handling (one instruction); the bins' inputs are never NaN.
#[inline(always)]
fn fast_min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// `max` without NaN handling (one instruction); the bins' inputs are never NaN.
#[inline(always)]
fn fast_max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// Offers to `best` the candidates nearest to the `2^bin_exponent` bin boundaries of each
/// axis of `cell`; cells with no more events than bins use the exact sweep.
pub fn find_split(
    cell: &Aabb,
    boxes: &[Aabb],
    bin_exponent: u32,
    model: &CostModel,
    scratch: &mut FlatBinScratch,
    best: &mut Best,
) {
    let bin_count = 1usize << bin_exponent;
    if 2 * boxes.len() <= bin_count {
        return sweep::find_split(cell, boxes, model, &mut scratch.events, best);
    }
    if !splittable(cell) {
        return;
    }
    if boxes.len()
        > *APPROX.get_or_init(|| std::env::var("KDRT_APPROX").ok().and_then(|v| v.parse().ok()).unwrap_or(usize::MAX))
    {
        bin_all::<false>(cell, boxes, bin_count, &mut scratch.bins);
    } else {
        bin_all::<true>(cell, boxes, bin_count, &mut scratch.bins);
    }
    let area = cell.surface_area_f64();
    for axis in 0..3 {
        let bins = &scratch.bins[axis * bin_count..(axis + 1) * bin_count];
        let costs = AxisCosts::new(cell, axis, area, model);
        let mut bars = best.bars();
        candidates(boxes.len(), bins, |position, counts, planar| {
            let bar = if counts.left.max(counts.right) < boxes.len() { bars.1 } else { bars.0 };
            if costs.cost(position, counts) >= bar {
                return;
            }
            if let Some(mut split) = evaluate(cell, axis, position, area, counts, model) {
                // No planar count was given, so the side is free; the counts assumed this one.
                split.planar = planar;
                best.offer(Some(split));
                bars = best.bars();
            }
        });
    }
}

/// The cost of candidates on one axis of a cell, as [`evaluate`] computes it (the same
/// operations, for counts without planar triangles) but without its checks: a prefilter.
struct AxisCosts<'a> {
    min: f64,
    max: f64,
    /// Product and sum of the cell's two other sides.
    product: f64,
    sum: f64,
    area: f64,
    model: &'a CostModel,
}

impl<'a> AxisCosts<'a> {
    fn new(cell: &Aabb, axis: usize, area: f64, model: &'a CostModel) -> Self {
        let extent = cell.max.as_dvec3() - cell.min.as_dvec3();
        let (b, c) = (extent[(axis + 1) % 3], extent[(axis + 2) % 3]);
        let (min, max) = (f64::from(cell.min[axis]), f64::from(cell.max[axis]));
        AxisCosts { min, max, product: b * c, sum: b + c, area, model }
    }

    #[inline(always)]
    fn cost(&self, position: f32, counts: Counts) -> f32 {
        let at = f64::from(position);
        let left_area = 2.0 * (self.product + (at - self.min) * self.sum);
        let right_area = 2.0 * (self.product + (self.max - at) * self.sum);
        let (left, right) = ((left_area / self.area) as f32, (right_area / self.area) as f32);
        self.model.split(left, right, counts.left, counts.right)
    }
}

/// Adding this to an f32 in `[0, 2^22]` leaves its value rounded to the nearest integer in the
/// low mantissa bits (the float's unit in the last place is then 1): a bin index without a
/// float-to-integer conversion, which with Rust's saturating `as` costs several instructions.
const ROUNDING_MAGIC: f32 = (1u32 << 23) as f32;

/// Fills `bins` (`bin_count` per axis, axis after axis) from `boxes` in one pass.
///
/// A position `x` goes to bin `floor((x - lower) * bin_count / extent)` of its axis (rounding
/// `x * scale - lower * scale - 1/2` to the nearest integer, clamped to the bins): monotone in
/// `x`, so a lower bin only holds lower positions, which is all the counts rely on.
#[inline(never)]
fn bin_all<const EXACT: bool>(cell: &Aabb, boxes: &[Aabb], bin_count: usize, bins: &mut Vec<Bin>) {
    bins.clear();
    bins.resize(3 * bin_count, Bin::EMPTY);
    let scale = Vec3A::splat(bin_count as f32) / Vec3A::from(cell.max - cell.min);
    let offset = Vec3A::from(cell.min) * scale + Vec3A::splat(0.5);
    let magic = ROUNDING_MAGIC.to_bits();
    // The three axes' indices of a corner in a few vector operations (glam's `Vec3A`).
    let bins_of = |corner: Vec3| {
        let v = (Vec3A::from(corner) * scale - offset).max(Vec3A::ZERO) + Vec3A::splat(ROUNDING_MAGIC);
        v.to_array().map(|f| f.to_bits().wrapping_sub(magic) as usize)
    };
    let (x, rest) = bins.split_at_mut(bin_count);
    let (y, z) = rest.split_at_mut(bin_count);
    for b in boxes {
        let (lo, hi) = (b.min, b.max);
        let (lo_bins, hi_bins) = (bins_of(lo), bins_of(hi));
        bin_box::<EXACT>(x, lo.x, hi.x, lo_bins[0], hi_bins[0]);
        bin_box::<EXACT>(y, lo.y, hi.y, lo_bins[1], hi_bins[1]);
        bin_box::<EXACT>(z, lo.z, hi.z, lo_bins[2], hi_bins[2]);
    }
}

/// Drops a box spanning `[lo, hi]` on one axis into that axis's `bins` (`lo` in bin `lo_bin`,
/// `hi` in `hi_bin`).
#[inline(always)]
fn bin_box<const EXACT: bool>(bins: &mut [Bin], lo: f32, hi: f32, lo_bin: usize, hi_bin: usize) {
    let solid = u32::from(lo != hi);
    // `min` on the slice's own length lets the compiler drop the bounds checks.
    let last = bins.len() - 1;
    bins[lo_bin.min(last)].start::<EXACT>(lo, solid);
    bins[hi_bin.min(last)].end::<EXACT>(hi, solid);
}

/// Calls `visit` with each candidate of one axis's `bins` over `n` boxes: its position, its
/// counts and the side the boxes lying in it go to.
fn candidates(n: usize, bins: &[Bin], mut visit: impl FnMut(f32, Counts, PlanarSide)) {
    let (mut starts_below, mut ends_below) = (0usize, 0usize);
    for j in 1..bins.len() {
        let (under, over) = (&bins[j - 1], &bins[j]);
        starts_below += under.starts as usize;
        ends_below += under.ends as usize;
        // The highest event below the boundary: the boxes ending up to it are not right of it,
        // and those starting exactly at it not left (a flat box there goes left).
        if !under.is_empty() {
            let left = starts_below - under.starts_at_highest as usize;
            visit(under.highest, Counts { left, planar: 0, right: n - ends_below }, PlanarSide::Left);
        }
        // The lowest event above the boundary: the boxes starting below it are left of it, and
        // those ending exactly at it not right (a flat box there goes right).
        if !over.is_empty() {
            let right = n - ends_below - over.ends_at_lowest as usize;
            visit(over.lowest, Counts { left: starts_below, planar: 0, right }, PlanarSide::Right);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::build::BuildConfig;
    use crate::kdtree::build::split::{Side, Split};
    use glam::Vec3;

    /// A few hundred boxes of varied size over a unit-ish cell, deterministic.
    fn boxes() -> Vec<Aabb> {
        let mut state = 12345u32;
        let mut next = move || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1 << 24) as f32
        };
        (0..300)
            .map(|_| {
                let lo = Vec3::new(next(), next(), next()) * 9.0;
                let size = Vec3::new(next(), next(), next()) * 0.5;
                let size = if next() < 0.1 { Vec3::new(0.0, size.y, size.z) } else { size };
                Aabb::new(lo, lo + size)
            })
            .collect()
    }

    #[test]
    fn counts_of_every_candidate_are_exact_with_flat_boxes_on_the_given_side() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::splat(10.0));
        let boxes = boxes();
        for k in [1, 3, 5, 8] {
            let count = 1 << k;
            let mut bins = Vec::new();
            bin_all::<true>(&cell, &boxes, count, &mut bins);
            for axis in 0..3 {
                let mut visited = 0;
                candidates(boxes.len(), &bins[axis * count..(axis + 1) * count], |position, counts, planar| {
                    visited += 1;
                    let split = Split { axis, position, planar, cost: 0.0, n_left: 0, n_right: 0 };
                    let (left, right) = boxes.iter().fold((0, 0), |(l, r), b| match split.side(b) {
                        Side::Left => (l + 1, r),
                        Side::Right => (l, r + 1),
                        Side::Both => (l + 1, r + 1),
                    });
                    let label = format!("k {k} axis {axis} at {position}");
                    assert_eq!((counts.left, counts.right), (left, right), "{label}");
                });
                assert!(visited > 0);
            }
        }
    }

    #[test]
    fn many_bins_come_close_to_the_exact_sweep() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::splat(10.0));
        let boxes = boxes();
        let model = CostModel::new(&BuildConfig::default());
        let mut exact = Best::new(boxes.len());
        sweep::find_split(&cell, &boxes, &model, &mut Vec::new(), &mut exact);
        let exact = exact.cheapest.unwrap().cost;
        let mut previous = f32::INFINITY;
        for k in [2, 6, 10] {
            let mut binned = Best::new(boxes.len());
            find_split(&cell, &boxes, k, &model, &mut FlatBinScratch::default(), &mut binned);
            let cost = binned.cheapest.unwrap().cost;
            assert!(cost >= exact, "binning cannot beat the exact sweep");
            assert!(cost <= previous * 1.05, "k = {k}: {cost} after {previous}");
            previous = cost;
        }
        assert!(previous <= exact * 1.02, "1024 bins: {previous} against {exact}");
    }
}
