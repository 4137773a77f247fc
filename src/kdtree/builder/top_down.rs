//! The recursive driver of the median, binned and sweep searches ([`TopDown`]), and its forks
//! into parallel tasks.

use super::context::Context;
use super::output::Output;
use super::refs::RefStack;
use super::split::Best;
use super::{SplitMethod, binned, fast_binned, median, sweep};
use crate::Error;
use crate::geometry::Aabb;

/// A node with at least this many references builds its two subtrees as parallel tasks (when
/// the build may): smaller subtrees take too little time to pay for a task and for copying
/// their references out and their nodes back.
const FORK_MIN_REFS: usize = 8 * 1024;

/// Levels of forks beyond the `log2(threads)` that give every thread a task: spare tasks for
/// the threads whose subtrees finish first (the cost model splits cells, not work, evenly).
/// Each level copies the left children's references once more, so no more than needed.
pub(super) const SPARE_FORK_LEVELS: u32 = 5;

/// Scratch space of the searches, reused across nodes.
#[derive(Default)]
pub(super) struct Scratch {
    events: Vec<u64>,
    bins: binned::BinScratch,
}

/// The recursive driver of the median, binned and sweep searches, over one [`RefStack`]:
/// no allocation per node.
pub(super) struct TopDown<'a, 'b> {
    pub(super) context: &'a Context<'b>,
    pub(super) out: &'a mut Output,
    pub(super) refs: RefStack,
    pub(super) scratch: Scratch,
}

impl TopDown<'_, '_> {
    /// Builds node `index` over the references on top of the stack, from `start` on, and
    /// drops them; returns the node's weighted cost.
    pub(super) fn node(&mut self, index: usize, cell: Aabb, start: usize, depth: u32) -> Result<f64, Error> {
        let context = self.context;
        let n = self.refs.len() - start;
        let split = if context.may_split(&cell, n, depth) {
            let mut best = Best::new(n);
            let model = &context.model;
            let boxes = &self.refs.boxes[start..];
            match context.config.method {
                SplitMethod::Median => median::find_split(&cell, boxes, model, &mut best),
                SplitMethod::Binned => {
                    let k = (context.config.bin_exponent, context.config.max_bin_exponent);
                    binned::find_split(&cell, boxes, k, model, &mut self.scratch.bins, &mut best)
                }
                SplitMethod::FastBinned => {
                    let k = context.config.bin_exponent;
                    let forced = context.config.max_leaf_size.is_some_and(|limit| n > limit as usize);
                    fast_binned::find_split(&cell, boxes, k, model, forced, &mut self.scratch.bins, &mut best)
                }
                SplitMethod::Sweep | SplitMethod::SortedEvents => {
                    sweep::find_split(&cell, boxes, model, &mut self.scratch.events, &mut best)
                }
            }
            context.choose(&best, n)
        } else {
            None
        };
        let Some(split) = split else {
            // In-place partitions shuffle the references; sorted, a leaf lists them as the
            // sorted-events builder does (and as any future order of dividing would).
            self.refs.prims[start..].sort_unstable();
            let cost = self.out.leaf(context, index, &cell, &self.refs.prims[start..]);
            self.refs.truncate(start);
            return cost;
        };
        let perfect = context.config.perfect_for(n);
        let (left_cell, right_cell) = split.cells(&cell);
        let left_start = self.refs.divide(context, start, &split, (&left_cell, &right_cell), perfect);
        let mark = self.out.split(index, &split)?;
        let (l, r) = if depth < context.fork_depth && n >= FORK_MIN_REFS {
            self.fork(mark.0, (left_cell, left_start), (right_cell, start), depth + 1)?
        } else {
            let l = self.node(mark.0, left_cell, left_start, depth + 1)?;
            (l, self.node(mark.0 + 1, right_cell, start, depth + 1)?)
        };
        self.out.finish(context, index, &cell, n, mark, l + r)
    }

    /// Builds the children `first_child` (over the references from `left_start`, in
    /// `left_cell`) and `first_child + 1` (from `start` to `left_start`, in `right_cell`) at
    /// `depth` as two tasks of the pool, each into an output of its own; the smaller child's
    /// references are copied to a stack of their own, the larger one is built where it lies on
    /// this stack. Then splices both in, left first, as the serial build writes them. Returns
    /// their weighted costs.
    fn fork(
        &mut self,
        first_child: usize,
        (left_cell, left_start): (Aabb, usize),
        (right_cell, start): (Aabb, usize),
        depth: u32,
    ) -> Result<(f64, f64), Error> {
        let context = self.context;
        let (mut left_out, mut right_out) = (Output::root(), Output::root());
        let (refs, scratch) = (std::mem::take(&mut self.refs), std::mem::take(&mut self.scratch));
        let mut here = TopDown { context, out: &mut left_out, refs, scratch };
        let left_is_smaller = here.refs.len() - left_start <= left_start - start;
        let (l, r) = if left_is_smaller {
            // The left range is the top of the stack: moved out whole.
            let mut left =
                TopDown { context, out: here.out, refs: here.refs.split_off(left_start), scratch: Scratch::default() };
            let mut right = TopDown { context, out: &mut right_out, refs: here.refs, scratch: here.scratch };
            let (l, r) = rayon::join(|| left.node(0, left_cell, 0, depth), || right.node(0, right_cell, start, depth));
            (self.refs, self.scratch) = (right.refs, right.scratch);
            (l, r)
        } else {
            // The right range lies under the left one: copied, and dropped with it afterwards.
            let mut right = TopDown {
                context,
                out: &mut right_out,
                refs: here.refs.copy_range(start..left_start),
                scratch: Scratch::default(),
            };
            let (l, r) =
                rayon::join(|| here.node(0, left_cell, left_start, depth), || right.node(0, right_cell, 0, depth));
            here.refs.truncate(start);
            (self.refs, self.scratch) = (here.refs, here.scratch);
            (l, r)
        };
        let (l, r) = (l?, r?);
        self.out.splice(first_child, left_out)?;
        self.out.splice(first_child + 1, right_out)?;
        Ok((l, r))
    }
}
