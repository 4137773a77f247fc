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
//! driver here. [`events`] sorts the events once and splits the sorted lists down the tree
//! (Wald and Havran 2006), with a driver of its own over the same [`Context`] and [`Output`].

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
use refs::RefStack;

/// The reference stack starts with room for `n + n / REFERENCE_HEADROOM_DIVISOR` references.
const REFERENCE_HEADROOM_DIVISOR: usize = 4;

/// Primitives by number, as the builder reads them: their bounds, and their bounds inside a
/// cell for perfect splits. Triangles are primitives through [`Triangles`]; a scene's level of
/// instances builds over the instances' boxes.
pub trait Primitives {
    /// Number of primitives.
    fn count(&self) -> usize;
    /// The bounds of primitive `i` (`i < count()`), finite.
    fn bounds(&self, i: usize) -> Aabb;
    /// The bounds of the part of primitive `i` inside `cell`, or `None` when it does not meet
    /// `cell`.
    fn clipped(&self, i: usize, cell: &Aabb) -> Option<Aabb>;
}

/// Triangles by number, as the builder reads them.
pub trait Triangles {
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
    config.validate()?;
    let n = triangles.count();
    // Room for the references that crossing triangles add on the reference stack (it stayed
    // within 1.25 n for the dragon, sponza and sibenik, LOW and MEDIUM), so the stack is not
    // copied into one twice as large early on.
    let capacity = n + n / REFERENCE_HEADROOM_DIVISOR;
    let mut boxes = Vec::with_capacity(capacity);
    boxes.extend((0..n).map(|i| zero_folded(triangles.bounds(i))));
    let bounds = boxes.iter().fold(Aabb::EMPTY, |acc, b| acc.union(*b));
    let context = Context {
        triangles,
        config: *config,
        model: CostModel::for_root(config, &bounds),
        depth_limit: config.depth_limit(n),
    };
    let mut out = Output { nodes: vec![Node::leaf(0, 0)], refs: Vec::new() };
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
        let l = self.node(mark.0, left_cell, left_start, depth + 1)?;
        let r = self.node(mark.0 + 1, right_cell, start, depth + 1)?;
        self.out.finish(context, index, &cell, n, mark, l + r)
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
