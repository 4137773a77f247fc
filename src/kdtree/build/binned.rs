//! Binned ("pigeonhole") split selection, the reference paper's section 3.3.
//!
//! Each axis of the cell is cut into `2^k` equal bins. One pass over the boxes drops their
//! events (starts, ends, planars, as in [`super::sweep`]) into the bins, keeping per bin its
//! event counts and its lowest and highest event position; a second pass counts the events at
//! exactly those positions (two branch-free passes are faster than one that branches). At each inner bin boundary the candidates nearest to it on either side (the
//! highest event below it and the lowest above it) are evaluated; since no event lies between
//! such a candidate and the boundary, the cumulative bin counts give its exact left, planar and
//! right counts. (Taking only the nearer of the two, the paper's literal reading, cost sibenik's
//! tree 4% of SAH against the exact sweep at 32 bins; both cost nothing measurable.) The
//! binning is `O(n + 2^k)` per axis instead of the sweep's `O(n log n)`.
//!
//! A cell with no more events than bins uses the exact sweep, which then evaluates every
//! candidate for less work (the paper's observation that binning loses nothing in small cells).

use super::CostModel;
use super::split::{Best, Counts};
use super::sweep::{self, EVENT_END, EVENT_PLANAR, EVENT_START, splittable};
use crate::geometry::Aabb;

/// The events that fell into one bin.
#[derive(Clone, Copy, Debug)]
pub struct Bin {
    /// Ends, planars and starts in the bin (indexed by event kind).
    total: [u32; 3],
    /// The lowest event position in the bin, and the events of each kind exactly there.
    lo: f32,
    lo_count: [u32; 3],
    /// The highest event position in the bin, and the events of each kind exactly there.
    hi: f32,
    hi_count: [u32; 3],
}

impl Bin {
    const EMPTY: Bin =
        Bin { total: [0; 3], lo: f32::INFINITY, lo_count: [0; 3], hi: f32::NEG_INFINITY, hi_count: [0; 3] };

    /// First pass: counts and extremes (branch-free).
    #[inline(always)]
    fn record(&mut self, x: f32, kind: usize) {
        self.total[kind] += 1;
        self.lo = self.lo.min(x);
        self.hi = self.hi.max(x);
    }

    /// Second pass, once the extremes are known: the events exactly at them.
    #[inline(always)]
    fn record_extreme(&mut self, x: f32, kind: usize) {
        self.lo_count[kind] += u32::from(x == self.lo);
        self.hi_count[kind] += u32::from(x == self.hi);
    }

    fn is_empty(&self) -> bool {
        self.total == [0; 3]
    }
}

/// Scratch space of the binned search, reused across cells.
#[derive(Default)]
pub struct BinScratch {
    bins: Vec<Bin>,
    events: Vec<u64>,
}

/// Offers to `best` the candidates nearest to the `2^bin_exponent` bin boundaries of each
/// axis of `cell`.
pub fn find_split(
    cell: &Aabb,
    boxes: &[Aabb],
    bin_exponent: u32,
    model: &CostModel,
    scratch: &mut BinScratch,
    best: &mut Best,
) {
    let bin_count = 1usize << bin_exponent;
    if 2 * boxes.len() <= bin_count {
        return sweep::find_split(cell, boxes, model, &mut scratch.events, best);
    }
    if !splittable(cell) {
        return;
    }
    for axis in 0..3 {
        bin_axis(cell, boxes, axis, bin_count, &mut scratch.bins);
        let area = cell.surface_area_f64();
        candidates(boxes.len(), &scratch.bins, |position, counts| {
            best.consider(cell, axis, position, area, counts, model)
        });
    }
}

/// Drops the events of `boxes` on `axis` into `bin_count` equal bins over the cell.
fn bin_axis(cell: &Aabb, boxes: &[Aabb], axis: usize, bin_count: usize, bins: &mut Vec<Bin>) {
    bins.clear();
    bins.resize(bin_count, Bin::EMPTY);
    let (lower, upper) = (cell.min[axis], cell.max[axis]);
    let scale = bin_count as f32 / (upper - lower);
    let last = bin_count - 1;
    // Monotone in `x` (float rounding is), so a lower bin only holds lower positions; the
    // saturating cast sends anything below the cell (and NaN) to bin 0.
    let bin_of = |x: f32| (((x - lower) * scale) as usize).min(last);
    // A flat box gives one planar event; counting it as a start and an end at the same place
    // and correcting afterwards would cost more than this branch.
    for b in boxes {
        let (lo, hi) = (b.min[axis], b.max[axis]);
        if lo == hi {
            bins[bin_of(lo)].record(lo, EVENT_PLANAR as usize);
        } else {
            bins[bin_of(lo)].record(lo, EVENT_START as usize);
            bins[bin_of(hi)].record(hi, EVENT_END as usize);
        }
    }
    for b in boxes {
        let (lo, hi) = (b.min[axis], b.max[axis]);
        if lo == hi {
            bins[bin_of(lo)].record_extreme(lo, EVENT_PLANAR as usize);
        } else {
            bins[bin_of(lo)].record_extreme(lo, EVENT_START as usize);
            bins[bin_of(hi)].record_extreme(hi, EVENT_END as usize);
        }
    }
}

/// Calls `visit` with the event positions nearest to each inner bin boundary, the highest below
/// it and the lowest above it, and their counts.
fn candidates(n: usize, bins: &[Bin], mut visit: impl FnMut(f32, Counts)) {
    const END: usize = EVENT_END as usize;
    const PLANAR: usize = EVENT_PLANAR as usize;
    const START: usize = EVENT_START as usize;
    // Ends, planars and starts in the bins below the current boundary.
    let mut below = [0usize; 3];
    for j in 1..bins.len() {
        let (under, over) = (&bins[j - 1], &bins[j]);
        for (count, total) in below.iter_mut().zip(under.total) {
            *count += total as usize;
        }
        // The highest event below the boundary: the starts and planars exactly at it are not
        // left of it; every end up to it is.
        if !under.is_empty() {
            let c = under.hi_count;
            let left = below[START] - c[START] as usize + below[PLANAR] - c[PLANAR] as usize;
            let right = n - below[END] - below[PLANAR];
            visit(under.hi, Counts { left, planar: c[PLANAR] as usize, right });
        }
        // The lowest event above the boundary: the ends and planars exactly at it are not right
        // of it.
        if !over.is_empty() && !(over.lo == under.hi) {
            let c = over.lo_count;
            let left = below[START] + below[PLANAR];
            let right = n - below[END] - c[END] as usize - below[PLANAR] - c[PLANAR] as usize;
            visit(over.lo, Counts { left, planar: c[PLANAR] as usize, right });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::build::BuildConfig;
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
    fn counts_of_every_binned_candidate_are_exact() {
        use crate::kdtree::build::split::{PlanarSide, Side, Split};
        let cell = Aabb::new(Vec3::ZERO, Vec3::splat(10.0));
        let boxes = boxes();
        for k in [1, 3, 5, 8] {
            for axis in 0..3 {
                let mut bins = Vec::new();
                bin_axis(&cell, &boxes, axis, 1 << k, &mut bins);
                let mut visited = 0;
                candidates(boxes.len(), &bins, |position, counts| {
                    visited += 1;
                    let split = Split { axis, position, planar: PlanarSide::Left, cost: 0.0, n_left: 0, n_right: 0 };
                    let (left, right) = boxes.iter().fold((0, 0), |(l, r), b| match split.side(b) {
                        Side::Left => (l + 1, r),
                        Side::Right => (l, r + 1),
                        Side::Both => (l + 1, r + 1),
                    });
                    assert_eq!((left, right), (counts.left + counts.planar, counts.right), "k {k} axis {axis}");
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
            find_split(&cell, &boxes, k, &model, &mut BinScratch::default(), &mut binned);
            let cost = binned.cheapest.unwrap().cost;
            assert!(cost >= exact, "binning cannot beat the exact sweep");
            assert!(cost <= previous * 1.05, "k = {k}: {cost} after {previous}");
            previous = cost;
        }
        assert!(previous <= exact * 1.01, "1024 bins: {previous} against {exact}");
    }
}
