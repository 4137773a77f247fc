//! Binned ("pigeonhole") split selection, the reference paper's section 3.3, in one pass over
//! a cell's boxes for all three axes and a second, as cheap, for exact counts.
//!
//! Each axis of the cell is cut into `2^k` equal bins. The first pass drops every box's start
//! and end into its bins, keeping per bin the starts, the ends, and the lowest and highest
//! event; the second counts the boxes that start exactly at a bin's highest event, end exactly
//! at its lowest, or lie flat there. At each inner bin boundary the candidates nearest to it
//! on either side (the highest event below it and the lowest above it) are evaluated: since no
//! event lies between such a candidate and the boundary, the cumulative bin counts give its
//! exact left, planar and right counts, and the paper's rule for the triangles in the plane
//! applies. (Only the nearer of the two, the paper's literal reading, gave sibenik a clearly
//! costlier tree than the exact sweep at 32 bins.) The counts compare positions as bits, which
//! the builder makes exact by folding `-0` into `+0` in every box.
//!
//! What keeps it fast (`cargo bench --bench build`, see `docs/builders.md`): no sorting and no
//! allocation (the bins live in a scratch reused from cell to cell); bin indices of a box
//! corner in a few `Vec3A` operations with a rounding constant instead of float-to-integer
//! casts; branch-free bin updates; a prefilter that computes a candidate's cost with per-axis
//! constants and only hands those that could win to [`evaluate`].
//!
//! A cell with no more events than bins uses the exact sweep, which then evaluates every
//! candidate for less work (the paper's observation that binning loses nothing in small cells).

use super::CostModel;
use super::split::{Best, Counts, PlanarSide, evaluate};
use super::sweep::{self, splittable};
use crate::geometry::Aabb;
use glam::{Vec3, Vec3A};

/// What one bin of one axis holds: its box starts and ends (a flat box counts as both), its
/// lowest and highest event, and from the second pass the solid boxes starting exactly at the
/// highest and ending exactly at the lowest, and the flat boxes lying at either.
#[derive(Clone, Copy, Debug)]
pub(super) struct Bin {
    starts: u32,
    ends: u32,
    lowest: f32,
    ends_at_lowest: u32,
    flat_at_lowest: u32,
    highest: f32,
    starts_at_highest: u32,
    flat_at_highest: u32,
}

impl Bin {
    pub(super) const EMPTY: Bin = Bin {
        starts: 0,
        ends: 0,
        lowest: f32::INFINITY,
        ends_at_lowest: 0,
        flat_at_lowest: 0,
        highest: f32::NEG_INFINITY,
        starts_at_highest: 0,
        flat_at_highest: 0,
    };

    /// First pass: a box starts (`start`) or ends at `x`.
    #[inline(always)]
    pub(super) fn record(&mut self, x: f32, start: bool) {
        if start {
            self.starts += 1;
        } else {
            self.ends += 1;
        }
        self.highest = fast_max(self.highest, x);
        self.lowest = fast_min(self.lowest, x);
    }

    /// Second pass: a box starts at `lo` (as bits; `solid` when it does not also end there).
    #[inline(always)]
    pub(super) fn count_start(&mut self, lo: u32, solid: bool) {
        let at_highest = u32::from(lo == self.highest.to_bits());
        let solid = u32::from(solid);
        self.starts_at_highest += solid & at_highest;
        self.flat_at_highest += !solid & at_highest;
    }

    /// Second pass: a box ends at `hi` (as bits; `solid` when it does not also start there).
    #[inline(always)]
    pub(super) fn count_end(&mut self, hi: u32, solid: bool) {
        let at_lowest = u32::from(hi == self.lowest.to_bits());
        let solid = u32::from(solid);
        self.ends_at_lowest += solid & at_lowest;
        self.flat_at_lowest += !solid & at_lowest;
    }

    fn is_empty(&self) -> bool {
        self.starts + self.ends == 0
    }
}

/// Scratch space of the search, reused across cells: the bins of all three axes.
#[derive(Default)]
pub struct BinScratch {
    pub(super) bins: Vec<Bin>,
    pub(super) events: Vec<u64>,
    /// [`super::fast_binned`]'s bins of each box's start and end, from its first pass.
    pub(super) box_bins: Vec<u32>,
}

/// `min` without NaN handling (one instruction); the bins' inputs are never NaN.
#[inline(always)]
fn fast_min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// `max` without NaN handling (one instruction); the bins' inputs are never NaN.
#[inline(always)]
pub(super) fn fast_max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// References per bin in the cells that get more than `2^bin_exponent` bins (see
/// [`bin_count`]). Fixed bins serve the big cells near the root badly: on sibenik, a scene of
/// many parallel planes, 32 bins everywhere give a tree whose primary rays test twice the
/// triangles of the exact sweep's, and one bin per 16 references in the big cells (with exact
/// counts) gives the sweep's tree back; sponza and the bunny change little. The counts come
/// from `kdrt profile --builder` with the `counters` feature (deterministic, unlike timings).
pub const REFS_PER_BIN: usize = 16;

/// The bins per axis for a cell of `n` references: `2^bin_exponent`, or in a big cell one per
/// [`REFS_PER_BIN`] references (rounded up to a power of two) up to `2^max_bin_exponent`.
///
/// One split near the root shapes the whole tree, and there the best plane is often one that
/// many triangles touch exactly (a wall, a floor, a row of columns): a bin boundary lands near
/// it only when bins are fine, and its counts are right only when counted exactly. Binning
/// costs the same per reference whatever the bin count; more bins cost more candidates to
/// evaluate, a few per reference.
pub fn bin_count(n: usize, bin_exponent: u32, max_bin_exponent: u32) -> usize {
    let fine = n.div_ceil(REFS_PER_BIN).next_power_of_two();
    let (base, most) = (1usize << bin_exponent, 1usize << max_bin_exponent.max(bin_exponent));
    fine.clamp(base, most)
}

/// Offers to `best` the candidates nearest to the bin boundaries of each axis of `cell`
/// ([`bin_count`] bins); cells with no more events than `2^bin_exponent` use the exact sweep.
pub fn find_split(
    cell: &Aabb,
    boxes: &[Aabb],
    (bin_exponent, max_bin_exponent): (u32, u32),
    model: &CostModel,
    scratch: &mut BinScratch,
    best: &mut Best,
) {
    if 2 * boxes.len() <= 1usize << bin_exponent {
        return sweep::find_split(cell, boxes, model, &mut scratch.events, best);
    }
    if !splittable(cell) {
        return;
    }
    let bin_count = bin_count(boxes.len(), bin_exponent, max_bin_exponent);
    bin_all(cell, boxes, bin_count, &mut scratch.bins);
    for axis in 0..3 {
        let bins = &scratch.bins[axis * bin_count..(axis + 1) * bin_count];
        offer_axis(cell, axis, bins, (boxes.len(), boxes.len()), model, best);
    }
}

/// Offers to `best` the candidates of one `axis` of `cell` from its `bins`, filled from
/// `binned` of the cell's `n` boxes (`(binned, n)`; fewer binned than `n` when the search bins
/// a sample, whose counts are then scaled up to `n`).
pub(super) fn offer_axis(
    cell: &Aabb,
    axis: usize,
    bins: &[Bin],
    (binned, n): (usize, usize),
    model: &CostModel,
    best: &mut Best,
) {
    let area = cell.surface_area_f64();
    let costs = AxisCosts::new(cell, axis, area, model);
    let mut bars = best.bars();
    let scale = |count: usize| if binned == n { count } else { (count * n + binned / 2) / binned };
    candidates(
        binned,
        bins,
        #[inline(always)]
        |position, counts, planar| {
            let counts = Counts { left: scale(counts.left), planar: scale(counts.planar), right: scale(counts.right) };
            // The prefilter knows no planar rule; the rare candidates with flat boxes in the
            // plane go straight to `evaluate`.
            let bar = if counts.left.max(counts.right) < n { bars.1 } else { bars.0 };
            if counts.planar == 0 && costs.cost(position, counts) >= bar {
                return;
            }
            if let Some(mut split) = evaluate(cell, axis, position, area, counts, model) {
                if counts.planar == 0 {
                    // Flat boxes in the plane (if any) were counted on the given side.
                    split.planar = planar;
                }
                best.offer(Some(split));
                bars = best.bars();
            }
        },
    );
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
/// float-to-integer conversion, which Rust's saturating `as` makes a sequence of compares.
pub(super) const ROUNDING_MAGIC: f32 = (1u32 << 23) as f32;

/// Fills `bins` (`bin_count` per axis, axis after axis) from `boxes`: one pass for the counts
/// and extremes, one for the boxes at the extremes.
///
/// A position `x` goes to bin `floor((x - lower) * bin_count / extent)` of its axis (rounding
/// `x * scale - lower * scale - 1/2` to the nearest integer, clamped to the bins): monotone in
/// `x`, so a lower bin only holds lower positions, which is all the counts rely on.
#[inline(never)]
fn bin_all(cell: &Aabb, boxes: &[Aabb], bin_count: usize, bins: &mut Vec<Bin>) {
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
    // First pass: counts and extremes (a few operations an event). The axes are spelled out:
    // indexing a `Vec3` by a variable axis costs a match.
    for b in boxes {
        let (lo, hi) = (bins_of(b.min), bins_of(b.max));
        record(x, b.min.x, b.max.x, lo[0], hi[0]);
        record(y, b.min.y, b.max.y, lo[1], hi[1]);
        record(z, b.min.z, b.max.z, lo[2], hi[2]);
    }
    // Second pass, the extremes known: the solid boxes starting at a bin's highest event and
    // ending at its lowest (two passes of a few operations cost less than one pass that
    // tracks the counts as the extremes move).
    for b in boxes {
        let (lo, hi) = (bins_of(b.min), bins_of(b.max));
        count_at_extremes(x, b.min.x, b.max.x, lo[0], hi[0]);
        count_at_extremes(y, b.min.y, b.max.y, lo[1], hi[1]);
        count_at_extremes(z, b.min.z, b.max.z, lo[2], hi[2]);
    }
}

/// First pass over one axis's `bins` for a box spanning `[lo, hi]` (in bins `lo_bin`, `hi_bin`).
#[inline(always)]
fn record(bins: &mut [Bin], lo: f32, hi: f32, lo_bin: usize, hi_bin: usize) {
    // `min` on the slice's own length lets the compiler drop the bounds checks.
    let last = bins.len() - 1;
    bins[lo_bin.min(last)].record(lo, true);
    bins[hi_bin.min(last)].record(hi, false);
}

/// Second pass over one axis's `bins`, as [`record`].
#[inline(always)]
fn count_at_extremes(bins: &mut [Bin], lo: f32, hi: f32, lo_bin: usize, hi_bin: usize) {
    // Compared as bits, which is cheaper than as floats (no NaN case) and as exact: the
    // builder folds `-0` into `+0` in every box (`super::context::zero_folded`).
    debug_assert!(lo.to_bits() != (-0.0f32).to_bits() && hi.to_bits() != (-0.0f32).to_bits());
    let (lo, hi) = (lo.to_bits(), hi.to_bits());
    let last = bins.len() - 1;
    bins[lo_bin.min(last)].count_start(lo, lo != hi);
    bins[hi_bin.min(last)].count_end(hi, lo != hi);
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
            let (planar, at) = (under.flat_at_highest as usize, under.starts_at_highest as usize);
            let counts = Counts { left: starts_below - at - planar, planar, right: n - ends_below };
            visit(under.highest, counts, PlanarSide::Left);
        }
        // The lowest event above the boundary: the boxes starting below it are left of it, and
        // those ending exactly at it not right (a flat box there goes right).
        if !over.is_empty() {
            let (planar, at) = (over.flat_at_lowest as usize, over.ends_at_lowest as usize);
            let counts = Counts { left: starts_below, planar, right: n - ends_below - at - planar };
            visit(over.lowest, counts, PlanarSide::Right);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::builder::BuildConfig;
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
    fn counts_of_every_candidate_are_exact() {
        let cell = Aabb::new(Vec3::ZERO, Vec3::splat(10.0));
        let boxes = boxes();
        for k in [1, 3, 5, 8] {
            let count = 1 << k;
            let mut bins = Vec::new();
            bin_all(&cell, &boxes, count, &mut bins);
            for axis in 0..3 {
                let mut visited = 0;
                candidates(boxes.len(), &bins[axis * count..(axis + 1) * count], |position, counts, _| {
                    visited += 1;
                    let (lo, hi) = (|b: &Aabb| b.min[axis], |b: &Aabb| b.max[axis]);
                    let planar = boxes.iter().filter(|b| lo(b) == position && hi(b) == position).count();
                    let left = boxes.iter().filter(|b| lo(b) < position && hi(b) != lo(b)).count();
                    let right = boxes.iter().filter(|b| hi(b) > position && hi(b) != lo(b)).count();
                    // Flat boxes off the plane: on one side.
                    let flat_left = boxes.iter().filter(|b| lo(b) == hi(b) && lo(b) < position).count();
                    let flat_right = boxes.iter().filter(|b| lo(b) == hi(b) && lo(b) > position).count();
                    let expected = Counts { left: left + flat_left, planar, right: right + flat_right };
                    assert_eq!(counts, expected, "k {k} axis {axis} at {position}");
                });
                assert!(visited > 0);
            }
        }
    }

    #[test]
    fn big_cells_get_one_bin_per_sixteen_references_within_the_limits() {
        assert_eq!(bin_count(100, 5, 12), 32, "a small cell keeps 2^k");
        assert_eq!(bin_count(16_384, 5, 12), 1024);
        assert_eq!(bin_count(16_385, 5, 12), 2048, "rounded up to a power of two");
        assert_eq!(bin_count(75_000, 5, 12), 4096, "at most 2^max");
        assert_eq!(bin_count(75_000, 5, 5), 32, "max = k: fixed bins");
        assert_eq!(bin_count(75_000, 6, 2), 64, "max below k acts as k");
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
            find_split(&cell, &boxes, (k, k), &model, &mut BinScratch::default(), &mut binned);
            let cost = binned.cheapest.unwrap().cost;
            assert!(cost >= exact, "binning cannot beat the exact sweep");
            assert!(cost <= previous * 1.05, "k = {k}: {cost} after {previous}");
            previous = cost;
        }
        assert!(previous <= exact * 1.02, "1024 bins: {previous} against {exact}");
    }
}
