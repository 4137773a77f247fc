//! The LOW preset's split search ([`super::SplitMethod::FastBinned`]): [`super::binned`]'s
//! bins on the cell's longest axis only, from a strided sample of the boxes in big cells.
//!
//! Binning all three axes costs three times the work of one, and in most cells the best split
//! lies across the longest side, so the longest axis alone builds the tree in about half the
//! work for a slightly costlier tree; scenes of walls and floors lose more than smooth meshes.
//! Also binning the two others in cells where no split across the longest beats a leaf cost
//! more work and gave a worse tree, so they are binned only when a forced split (above
//! [`super::BuildConfig::max_leaf_size`]) has found no useful candidate. Cells of at most
//! [`EXACT_COUNT_LIMIT`] boxes get the second pass for exact counts at the candidates, as in
//! [`super::binned`]: without it the trees hold many more references. The figures are in
//! `docs/builders.md` ("What LOW gives up"), from `cargo bench --bench build` and callgrind.
//!
//! A cell of more than [`SAMPLE_ABOVE`] boxes bins every `s`-th box only, `s` chosen so that
//! about [`SAMPLE_SIZE`] are binned, and the counts are scaled up to the whole cell: near the
//! root a split moves tens of thousands of triangles and its cost is a smooth function of the
//! position, which a sample estimates well; the candidate positions are the sampled boxes'
//! bounds. Below, every box is binned.

use super::binned::{Bin, BinScratch, ROUNDING_MAGIC, fast_max, offer_axis};
use super::split::Best;
use super::sweep::{self, splittable};
use super::{BIN_EXPONENT_RANGE, CostModel};
use crate::geometry::Aabb;

/// Cells of more boxes than this bin a strided sample of them, [`SAMPLE_SIZE`] a quarter of it.
/// On the dragon this limit saves a little work at no cost in the tree against a higher one,
/// and lower ones save a little more for a costlier tree. Cells that big are only the top few
/// levels: most of the work is in the many small cells.
pub const SAMPLE_ABOVE: usize = 1 << 14;
/// Boxes binned (about) in a sampled cell.
pub const SAMPLE_SIZE: usize = 1 << 12;

/// Cells of more boxes than this skip the second pass that counts the boxes starting (ending)
/// exactly at a bin's highest (lowest) event: those then count on both sides of the candidate,
/// and flat boxes in its plane on the side it was found from (the split sends them there). On a
/// smooth mesh the error is the few triangles sharing a vertex, and the dragon's tree is nearly
/// the same for less work; in an architectural scene's big cells a plane that hundreds of
/// triangles meet is overcounted by them and loses, which is why [`super::binned`] always
/// counts exactly (sponza's tree is clearly costlier with this limit).
pub(super) const EXACT_COUNT_LIMIT: usize = 4096;

// The exact counts need every box binned.
const _: () = assert!(EXACT_COUNT_LIMIT <= SAMPLE_ABOVE);

/// Offers to `best` the candidates nearest to the `2^bin_exponent` bin boundaries of the
/// longest axis of `cell` (of the others too when the split is `forced` and that axis has no
/// useful one); cells with no more events than bins use the exact sweep.
pub fn find_split(
    cell: &Aabb,
    boxes: &[Aabb],
    bin_exponent: u32,
    model: &CostModel,
    forced: bool,
    scratch: &mut BinScratch,
    best: &mut Best,
) {
    let bin_count = 1usize << bin_exponent;
    let n = boxes.len();
    if 2 * n <= bin_count {
        return sweep::find_split(cell, boxes, model, &mut scratch.events, best);
    }
    if !splittable(cell) {
        return;
    }
    let stride = if n > SAMPLE_ABOVE { n.div_ceil(SAMPLE_SIZE) } else { 1 };
    let binned = n.div_ceil(stride);
    let longest = cell.longest_axis();
    let mut search = |axis: usize, best: &mut Best| {
        if cell.max[axis] > cell.min[axis] {
            bin_axis(cell, boxes, axis, stride, bin_count, scratch);
            offer_axis(cell, axis, &scratch.bins[..bin_count], (binned, n), model, best);
        }
    };
    search(longest, best);
    if forced && best.useful.is_none() {
        for axis in (0..3).filter(|&a| a != longest) {
            search(axis, best);
        }
    }
}

/// Fills the scratch's bins (`bin_count` of them) with every `stride`-th of `boxes` on `axis`
/// of `cell`, as [`super::binned`]'s first pass does for one axis (and its second pass, for
/// exact counts, in cells of at most [`EXACT_COUNT_LIMIT`] boxes).
fn bin_axis(cell: &Aabb, boxes: &[Aabb], axis: usize, stride: usize, bin_count: usize, scratch: &mut BinScratch) {
    match axis {
        0 => bin_axis_of::<0>(cell, boxes, stride, bin_count, scratch),
        1 => bin_axis_of::<1>(cell, boxes, stride, bin_count, scratch),
        _ => bin_axis_of::<2>(cell, boxes, stride, bin_count, scratch),
    }
}

/// A box's start bin is kept in the low bits of its entry in [`BinScratch::box_bins`], its end
/// bin above this shift.
const END_BIN_SHIFT: u32 = 16;
const START_BIN_MASK: u32 = (1 << END_BIN_SHIFT) - 1;
/// Bins on an axis at most (`bin_exponent` is at most the top of [`BIN_EXPONENT_RANGE`]).
const MAX_BINS: usize = 1 << *BIN_EXPONENT_RANGE.end();
// Every bin index fits below the shift.
const _: () = assert!(MAX_BINS <= 1 << END_BIN_SHIFT);

/// [`bin_axis`] for a constant axis, so that reading a box's coordinate costs no `match`.
#[inline(never)]
fn bin_axis_of<const AXIS: usize>(
    cell: &Aabb,
    boxes: &[Aabb],
    stride: usize,
    bin_count: usize,
    scratch: &mut BinScratch,
) {
    let BinScratch { bins, box_bins, .. } = scratch;
    // The bins as an array of the most there can be, of which the first `bin_count` are used:
    // indices masked to the array's size need no bounds check, which would cost a compare and
    // a branch on every event.
    if bins.len() != MAX_BINS {
        bins.resize(MAX_BINS, Bin::EMPTY);
    }
    bins[..bin_count].fill(Bin::EMPTY);
    let bins: &mut [Bin; MAX_BINS] = (&mut bins[..]).try_into().expect("MAX_BINS bins");
    let slot = |bin: u32| bin as usize & (MAX_BINS - 1);
    // Bin indices as `u32` (clamped to the last used bin) and each
    // event's bin found just before its update: the compiler then keeps both passes scalar.
    // With `usize` indices, or both of a box's bins found at once, it paired the two bin
    // computations in vector registers, where SSE2's lack of a 64-bit minimum made it emulate
    // one and the second pass dearer.
    let last = (bin_count - 1) as u32;
    let scale = bin_count as f32 / (cell.max[AXIS] - cell.min[AXIS]);
    let offset = cell.min[AXIS] * scale + 0.5;
    let magic = ROUNDING_MAGIC.to_bits();
    // The bin of `x`: `floor((x - lower) * scale)` clamped to the bins, with the rounding
    // constant of `super::binned` instead of a float-to-integer conversion.
    let bin_of = |x: f32| {
        let shifted = fast_max(x * scale - offset, 0.0) + ROUNDING_MAGIC;
        shifted.to_bits().wrapping_sub(magic).min(last)
    };
    if boxes.len() > EXACT_COUNT_LIMIT {
        let mut i = 0;
        while i < boxes.len() {
            let b = &boxes[i];
            let (lo, hi) = (b.min[AXIS], b.max[AXIS]);
            bins[slot(bin_of(lo))].record(lo, true);
            bins[slot(bin_of(hi))].record(hi, false);
            i += stride;
        }
        return;
    }
    // Every box (no cell this small is sampled). The first pass keeps each box's two bins for
    // the second, which then only reads them instead of computing them again.
    // Grown, never cleared: the first pass writes every entry the second reads (cleared and
    // zeroed each time, they would cost a `memset` a cell).
    if box_bins.len() < boxes.len() {
        box_bins.resize(boxes.len(), 0);
    }
    let box_bins = &mut box_bins[..boxes.len()];
    for (b, both) in boxes.iter().zip(box_bins.iter_mut()) {
        let (lo, hi) = (b.min[AXIS], b.max[AXIS]);
        let start = bin_of(lo);
        bins[slot(start)].record(lo, true);
        let end = bin_of(hi);
        bins[slot(end)].record(hi, false);
        *both = start | end << END_BIN_SHIFT;
    }
    for (b, &both) in boxes.iter().zip(box_bins.iter()) {
        // As bits, exact as in `super::binned` (no box has a `-0`: `super::context::zero_folded`).
        let (lo, hi) = (b.min[AXIS].to_bits(), b.max[AXIS].to_bits());
        let solid = lo != hi;
        bins[slot(both & START_BIN_MASK)].count_start(lo, solid);
        bins[slot(both >> END_BIN_SHIFT)].count_end(hi, solid);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::builder::BuildConfig;
    use glam::Vec3;

    /// `n` small boxes scattered over the unit cube, denser towards `x = 0`, deterministic.
    fn boxes(n: usize) -> Vec<Aabb> {
        let mut state = 99u32;
        let mut next = move || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1 << 24) as f32
        };
        (0..n)
            .map(|_| {
                let x = next();
                let lo = Vec3::new(x * x, next(), next());
                Aabb::new(lo, lo + Vec3::splat(0.01 * next()))
            })
            .collect()
    }

    /// The cheapest split of `boxes` in the unit cube on `axis`, binning every `stride`-th box.
    fn cheapest(boxes: &[Aabb], axis: usize, stride: usize) -> f32 {
        let cell = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let model = CostModel::new(&BuildConfig::default());
        let mut scratch = BinScratch::default();
        bin_axis(&cell, boxes, axis, stride, 16, &mut scratch);
        let bins = &scratch.bins[..16];
        let mut best = Best::new(boxes.len());
        offer_axis(&cell, axis, bins, (boxes.len().div_ceil(stride), boxes.len()), &model, &mut best);
        best.cheapest.expect("a split").cost
    }

    #[test]
    fn a_sample_estimates_the_cost_of_the_whole_cell() {
        let boxes = boxes(3 * SAMPLE_ABOVE);
        for axis in 0..3 {
            let (all, sampled) = (cheapest(&boxes, axis, 1), cheapest(&boxes, axis, boxes.len().div_ceil(SAMPLE_SIZE)));
            assert!((sampled - all).abs() <= 0.02 * all, "axis {axis}: {sampled} against {all}");
        }
    }

    #[test]
    fn only_the_longest_axis_is_searched_unless_a_forced_split_needs_more() {
        // A cell long in x; the boxes could only be separated along y.
        let cell = Aabb::new(Vec3::ZERO, Vec3::new(4.0, 1.0, 1.0));
        let boxes: Vec<Aabb> = (0..64)
            .map(|i| {
                let y = if i % 2 == 0 { 0.0 } else { 0.6 };
                Aabb::new(Vec3::new(0.0, y, 0.0), Vec3::new(4.0, y + 0.4, 1.0))
            })
            .collect();
        let model = CostModel::new(&BuildConfig::default());
        let mut scratch = BinScratch::default();
        let mut best = Best::new(boxes.len());
        find_split(&cell, &boxes, 4, &model, false, &mut scratch, &mut best);
        assert!(best.useful.is_none(), "no split across x separates the boxes");
        find_split(&cell, &boxes, 4, &model, true, &mut scratch, &mut best);
        assert_eq!(best.useful.map(|s| s.axis), Some(1));
    }
}
