//! Building the kd-tree: top-down drivers over a choice of split searches, one cost model.
//!
//! Each node's triangles carry their bounds clipped to the node's cell (box against cell, or
//! the triangle itself against the cell for perfect splits, see [`clip`]). A search offers
//! candidate planes to a [`Best`]; the node becomes a leaf when none beats a leaf (the paper's
//! "no positive Cost_delta") unless it holds more than the maximum leaf size and a split
//! shrinks both children, and always at the depth limit. Children are allocated as adjacent
//! pairs so a node stores one child index.
//!
//! Searches, one file each: [`median`] (spatial median of the longest side), [`binned`]
//! (`2^k` bins), [`sweep`] (every candidate, sorting per node); these share the recursive
//! driver here, which with [`Parallelism::Pool`] builds the two subtrees of each large node as
//! tasks of the rayon pool it runs in (see [`TopDown::fork`]: the tree is the same bit for bit
//! whatever the thread count and the schedule). [`events`] sorts the events once and splits
//! the sorted lists down the tree (Wald and Havran 2006), with a driver of its own over the
//! same [`Context`] and [`Output`], on one thread.

mod binned;
mod clip;
mod config;
mod cost;
mod events;
mod fast_binned;
mod median;
mod refs;
mod split;
mod sweep;

pub use clip::clipped_bounds;
pub use config::{
    BIN_EXPONENT_RANGE, BuildConfig, BuildQuality, Candidates, DEFAULT_AREA_EXPONENT, DEFAULT_BIN_EXPONENT,
    DEFAULT_EMPTY_BONUS, DEFAULT_HYBRID_THRESHOLD, DEFAULT_TRAVERSAL_OVER_INTERSECTION, HIGH_EMPTY_BONUS,
    HIGH_LEAF_GROUP_SIZE, HIGH_TRAVERSAL_OVER_INTERSECTION, MAX_AREA_EXPONENT, MAX_DEPTH_LIMIT,
    PAPER_TRAVERSAL_OVER_INTERSECTION, SplitMethod,
};
pub use cost::CostModel;
pub use split::{Best, Counts, PlanarSide, Side, Split};

use super::KdTree;
use super::node::{MAX_PAYLOAD, Node};
use crate::Error;
use crate::geometry::Aabb;
use glam::Vec3;
use rayon::prelude::*;
use refs::RefStack;

/// The reference stack starts with room for `n + n / REFERENCE_HEADROOM_DIVISOR` references.
const REFERENCE_HEADROOM_DIVISOR: usize = 4;

/// A node with at least this many references builds its two subtrees as parallel tasks (when
/// the build may): smaller subtrees take too little time to pay for a task and for copying
/// their references out and their nodes back.
const FORK_MIN_REFS: usize = 8 * 1024;

/// Levels of forks beyond the `log2(threads)` that give every thread a task: spare tasks for
/// the threads whose subtrees finish first (the cost model splits cells, not work, evenly).
/// Each level copies the left children's references once more, so no more than needed.
const SPARE_FORK_LEVELS: u32 = 5;

/// Whether a build may split its work across threads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parallelism {
    /// On the calling thread only.
    #[default]
    Serial,
    /// As tasks of the rayon pool the build runs in (the global pool outside any), the large
    /// nodes' subtrees in parallel. The tree is the one [`Parallelism::Serial`] builds.
    Pool,
}

/// Primitives by number, as the builder reads them: their bounds, and their bounds inside a
/// cell for perfect splits. Triangles are primitives through [`Triangles`]; a scene's level of
/// instances builds over the instances' boxes.
pub trait Primitives: Sync {
    /// Number of primitives.
    fn count(&self) -> usize;
    /// The bounds of primitive `i` (`i < count()`), finite.
    fn bounds(&self, i: usize) -> Aabb;
    /// The bounds of the part of primitive `i` inside `cell`, or `None` when it does not meet
    /// `cell`.
    fn clipped(&self, i: usize, cell: &Aabb) -> Option<Aabb>;
}

/// Triangles by number, as the builder reads them.
pub trait Triangles: Sync {
    /// Number of triangles.
    fn count(&self) -> usize;
    /// The three vertices of triangle `i` (`i < count()`), all finite.
    fn vertices(&self, i: usize) -> [Vec3; 3];
}

impl<T: Triangles> Primitives for T {
    #[inline(always)]
    fn count(&self) -> usize {
        Triangles::count(self)
    }

    #[inline(always)]
    fn bounds(&self, i: usize) -> Aabb {
        Aabb::from_points(&self.vertices(i))
    }

    /// The triangle clipped to the cell (see [`clip`]).
    #[inline(always)]
    fn clipped(&self, i: usize, cell: &Aabb) -> Option<Aabb> {
        clip::clipped_bounds(&self.vertices(i), cell)
    }
}

/// Boxes are primitives of their own: an instance's bounds in its scene.
impl Primitives for &[Aabb] {
    fn count(&self) -> usize {
        self.len()
    }

    fn bounds(&self, i: usize) -> Aabb {
        self[i]
    }

    fn clipped(&self, i: usize, cell: &Aabb) -> Option<Aabb> {
        let part = self[i].intersection(*cell);
        (!part.is_empty()).then_some(part)
    }
}

impl Triangles for &[[Vec3; 3]] {
    fn count(&self) -> usize {
        self.len()
    }

    #[inline(always)]
    fn vertices(&self, i: usize) -> [Vec3; 3] {
        self[i]
    }
}

/// Builds a kd-tree over `triangles` (each three finite vertices) as `config` says.
/// References in the leaves are indices into `triangles`. The same input and configuration
/// always give the same tree. Fails on an invalid configuration (naming the field) or when the
/// tree outgrows the node format.
pub fn build(triangles: &[[Vec3; 3]], config: &BuildConfig) -> Result<KdTree, Error> {
    build_from(&triangles, config)
}

/// [`build`] over any [`Primitives`], such as a scene's meshes read through their indices
/// instead of a copy of their vertices.
pub fn build_from<T: Primitives>(triangles: &T, config: &BuildConfig) -> Result<KdTree, Error> {
    build_keeping_scratch(triangles, config).map(|(tree, _)| tree)
}

/// [`build_from`], also returning the build's largest scratch array, emptied: the reference
/// boxes' stack (`1.25 n` boxes of room, 26 MB for the dragon; empty for
/// [`SplitMethod::SortedEvents`], which keeps no such stack). Its pages are written already,
/// so memory the caller writes next is faster there than freshly allocated (a page fault a 4
/// KiB page saved; a commit packs its leaves into it).
pub fn build_keeping_scratch<T: Primitives>(triangles: &T, config: &BuildConfig) -> Result<(KdTree, Vec<Aabb>), Error> {
    build_with(triangles, config, Parallelism::Serial)
}

/// [`build_keeping_scratch`] with the work split across threads as `parallelism` says; the
/// same tree either way (the sorted-events method builds on the calling thread).
pub fn build_with<T: Primitives>(
    triangles: &T,
    config: &BuildConfig,
    parallelism: Parallelism,
) -> Result<(KdTree, Vec<Aabb>), Error> {
    config.validate()?;
    let n = triangles.count();
    // Room for the references that crossing triangles add on the reference stack (it stayed
    // within 1.25 n for the dragon, sponza and sibenik, LOW and MEDIUM), so the stack is not
    // copied into one twice as large early on.
    let capacity = n + n / REFERENCE_HEADROOM_DIVISOR;
    let mut boxes = Vec::with_capacity(capacity);
    let bounds = match parallelism {
        Parallelism::Serial => {
            boxes.extend((0..n).map(|i| zero_folded(triangles.bounds(i))));
            boxes.iter().fold(Aabb::EMPTY, |acc, b| acc.union(*b))
        }
        Parallelism::Pool => {
            // A union of boxes is exact (minima and maxima), so any grouping gives the same.
            boxes.par_extend((0..n).into_par_iter().map(|i| zero_folded(triangles.bounds(i))));
            boxes.par_iter().fold(|| Aabb::EMPTY, |acc, b| acc.union(*b)).reduce(|| Aabb::EMPTY, Aabb::union)
        }
    };
    let context = Context {
        triangles,
        config: *config,
        model: CostModel::for_root(config, &bounds),
        depth_limit: config.depth_limit(n),
        fork_depth: match parallelism {
            Parallelism::Serial => 0,
            Parallelism::Pool => rayon::current_num_threads().max(1).ilog2() + 1 + SPARE_FORK_LEVELS,
        },
    };
    let mut out = Output::root();
    let mut prims = Vec::with_capacity(capacity);
    prims.extend(0..n as u32);
    let spare = if config.method == SplitMethod::SortedEvents {
        events::build(&context, &mut out, bounds, prims, boxes)?;
        Vec::new()
    } else {
        let refs = RefStack::new(prims, boxes);
        let mut driver = TopDown { context: &context, out: &mut out, refs, scratch: Scratch::default() };
        driver.node(0, bounds, 0, 0)?;
        let mut spare = driver.refs.boxes;
        spare.clear();
        spare
    };
    let mut tree = KdTree { nodes: out.nodes, refs: out.refs, bounds, depth: 0 };
    tree.depth = depth_of(&tree);
    Ok((tree, spare))
}

/// `b` with every `-0` coordinate made `+0` (adding `+0` does that and leaves every other
/// value as it is). Every box the searches see is made so, and so is every cell (their bounds
/// come from boxes), as the binned searches compare positions as bits, where the two zeros
/// differ. Folded once here, where each box is made, rather than in the searches' loops, which
/// run over every box of every cell.
///
/// Without it a bin whose extreme came out `-0` missed every box at `+0` (sponza's vertices
/// have both): a plane at z = 0, the exact sweep's choice, was miscounted and lost to a worse
/// one, and sponza's primary rays tested far more triangles (`docs/builders.md`, "How the
/// searches are made fast"; `tests/builders.rs` builds sponza with and without its `-0`s).
#[inline(always)]
fn zero_folded(b: Aabb) -> Aabb {
    Aabb { min: b.min + Vec3::ZERO, max: b.max + Vec3::ZERO }
}

/// What every driver needs to know about the build.
pub(super) struct Context<'a> {
    triangles: &'a dyn Primitives,
    config: BuildConfig,
    model: CostModel,
    depth_limit: u32,
    /// Nodes above this depth with [`FORK_MIN_REFS`] references or more build their subtrees
    /// as parallel tasks; 0 for a serial build.
    fork_depth: u32,
}

impl Context<'_> {
    /// True when a node at `depth` with `n` triangles may be split at all.
    fn may_split(&self, cell: &Aabb, n: usize, depth: u32) -> bool {
        n > 0 && depth < self.depth_limit && sweep::splittable(cell)
    }

    /// The split to make in a cell of `n` triangles, given the search's `best`: the cheapest
    /// when it beats a leaf, else the cheapest useful one above the maximum leaf size.
    fn choose(&self, best: &Best, n: usize) -> Option<Split> {
        if let Some(s) = best.cheapest
            && s.cost < self.model.leaf(n)
        {
            return Some(s);
        }
        match self.config.max_leaf_size {
            Some(limit) if n > limit as usize => best.useful,
            _ => None,
        }
    }

    /// The bounds of triangle `prim` (whose bounds in the parent cell are `b`) in the child
    /// cell `child`; `None` when a perfect clip shows it does not meet the child. Always
    /// inlined: the zero fold made it too big for the compiler to inline on its own, and the
    /// dividing loops then call it per reference.
    #[inline(always)]
    fn child_box(&self, prim: u32, b: &Aabb, child: &Aabb, perfect: bool) -> Option<Aabb> {
        if perfect {
            self.triangles.clipped(prim as usize, child).map(zero_folded)
        } else {
            // The intersection of boxes and cells without `-0` has none.
            Some(b.intersection(*child))
        }
    }

    /// The weight `area^p` of the rays through `cell`, in f64 (costs of whole subtrees).
    fn weight(&self, cell: &Aabb) -> f64 {
        cost::area_power(cell.surface_area_f64(), self.config.area_exponent)
    }
}

/// The tree being written: nodes in depth-first order, leaf references leaf after leaf.
pub(super) struct Output {
    nodes: Vec<Node>,
    refs: Vec<u32>,
}

impl Output {
    /// An output holding only its root, node 0, a leaf to be written.
    fn root() -> Output {
        Output { nodes: vec![Node::leaf(0, 0)], refs: Vec::new() }
    }

    /// Appends `subtree` (built as an output of its own, its root at 0) as the subtree of
    /// node `slot`: its root goes to `slot`, the rest after the nodes so far, with child and
    /// reference indices moved along, exactly where building it in place would have put them
    /// (depth-first, children in adjacent pairs, references leaf after leaf).
    fn splice(&mut self, slot: usize, subtree: Output) -> Result<(), Error> {
        // Local node k >= 1 lands at base + k - 1; local reference r at ref_base + r.
        let (base, ref_base) = (self.nodes.len() as u32 - 1, self.refs.len() as u32);
        if base as usize + subtree.nodes.len() > MAX_PAYLOAD as usize
            || ref_base as usize + subtree.refs.len() > u32::MAX as usize
        {
            return Err(Error::out_of_memory("kd-tree node count exceeds the node format's limit"));
        }
        let mut moved = subtree.nodes.iter().map(|node| {
            if node.is_leaf() {
                Node::leaf(ref_base + node.first_ref() as u32, node.count() as u32)
            } else {
                Node::interior(node.axis(), node.split(), base + node.first_child() as u32)
            }
        });
        self.nodes[slot] = moved.next().expect("a subtree has its root");
        self.nodes.extend(moved);
        self.refs.extend_from_slice(&subtree.refs);
        Ok(())
    }

    /// Makes node `index` a leaf over `prims`; returns its weighted cost.
    fn leaf(&mut self, context: &Context, index: usize, cell: &Aabb, prims: &[u32]) -> Result<f64, Error> {
        let first = self.refs.len();
        if prims.len() > MAX_PAYLOAD as usize || first + prims.len() > u32::MAX as usize {
            return Err(Error::out_of_memory("kd-tree reference count exceeds the node format's limit"));
        }
        self.refs.extend_from_slice(prims);
        self.nodes[index] = Node::leaf(first as u32, prims.len() as u32);
        Ok(context.weight(cell) * context.model.leaf(prims.len()) as f64)
    }

    /// Makes node `index` an interior node for `split` with two fresh children; returns the
    /// index of the first and the reference count so far (for [`Output::finish`]).
    fn split(&mut self, index: usize, split: &Split) -> Result<(usize, usize), Error> {
        let first_child = self.nodes.len();
        if first_child + 1 > MAX_PAYLOAD as usize {
            return Err(Error::out_of_memory("kd-tree node count exceeds the node format's limit"));
        }
        self.nodes.push(Node::leaf(0, 0));
        self.nodes.push(Node::leaf(0, 0));
        self.nodes[index] = Node::interior(split.axis, split.position, first_child as u32);
        Ok((first_child, self.refs.len()))
    }

    /// Completes the interior node `index` whose subtree (nodes from `first_child`, references
    /// from `refs_mark`) costs `children` (weighted); with retraction on, collapses it into a
    /// leaf when a leaf of its `n` triangles would be cheaper (but never above the maximum
    /// leaf size, whose forced splits would all be undone). Returns the node's cost.
    fn finish(
        &mut self,
        context: &Context,
        index: usize,
        cell: &Aabb,
        n: usize,
        (first_child, refs_mark): (usize, usize),
        children: f64,
    ) -> Result<f64, Error> {
        let weight = context.weight(cell);
        let cost = weight * context.model.traversal() as f64 + children;
        let forced = context.config.max_leaf_size.is_some_and(|limit| n > limit as usize);
        if !context.config.retract || forced || cost <= weight * context.model.leaf(n) as f64 {
            return Ok(cost);
        }
        // The subtree's nodes and references are the last ones written (depth-first order).
        let mut prims = self.refs.split_off(refs_mark);
        prims.sort_unstable();
        prims.dedup();
        self.nodes.truncate(first_child);
        self.leaf(context, index, cell, &prims)
    }
}

/// Scratch space of the searches, reused across nodes.
#[derive(Default)]
struct Scratch {
    events: Vec<u64>,
    bins: binned::BinScratch,
}

/// The recursive driver of the median, binned and sweep searches, over one [`RefStack`]:
/// no allocation per node.
struct TopDown<'a, 'b> {
    context: &'a Context<'b>,
    out: &'a mut Output,
    refs: RefStack,
    scratch: Scratch,
}

impl TopDown<'_, '_> {
    /// Builds node `index` over the references on top of the stack, from `start` on, and
    /// drops them; returns the node's weighted cost.
    fn node(&mut self, index: usize, cell: Aabb, start: usize, depth: u32) -> Result<f64, Error> {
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

/// Depth of the deepest node of `tree`.
fn depth_of(tree: &KdTree) -> u32 {
    let mut deepest = 0;
    let mut pending = vec![(0usize, 0u32)];
    while let Some((index, depth)) = pending.pop() {
        deepest = deepest.max(depth);
        let node = tree.nodes[index];
        if !node.is_leaf() {
            pending.push((node.first_child(), depth + 1));
            pending.push((node.first_child() + 1, depth + 1));
        }
    }
    deepest
}
