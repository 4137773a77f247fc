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
//! tasks of the rayon pool it runs in (see `top_down.rs`: the tree is the same bit for bit
//! whatever the thread count and the schedule). [`events`] sorts the events once and splits
//! the sorted lists down the tree (Wald and Havran 2006), with a driver of its own over the
//! same context (`context.rs`) and output (`output.rs`), on one thread. The primitives a build
//! reads are in `primitives.rs`.

mod binned;
mod clip;
mod config;
mod context;
mod cost;
mod events;
mod fast_binned;
mod median;
mod output;
mod primitives;
mod refs;
mod split;
mod sweep;
mod top_down;

pub use clip::clipped_bounds;
pub use config::{
    BIN_EXPONENT_RANGE, BuildConfig, BuildQuality, Candidates, DEFAULT_AREA_EXPONENT, DEFAULT_BIN_EXPONENT,
    DEFAULT_EMPTY_BONUS, DEFAULT_HYBRID_THRESHOLD, DEFAULT_TRAVERSAL_OVER_INTERSECTION, HIGH_EMPTY_BONUS,
    HIGH_LEAF_GROUP_SIZE, HIGH_TRAVERSAL_OVER_INTERSECTION, MAX_AREA_EXPONENT, MAX_DEPTH_LIMIT,
    PAPER_TRAVERSAL_OVER_INTERSECTION, SplitMethod,
};
pub use cost::CostModel;
pub use primitives::{Primitives, Triangles};
pub use split::{Best, Counts, PlanarSide, Side, Split};

use super::KdTree;
use crate::Error;
use crate::geometry::Aabb;
use context::{Context, zero_folded};
use glam::Vec3;
use output::Output;
use rayon::prelude::*;
use refs::RefStack;
use top_down::{Scratch, TopDown};

/// The reference stack starts with room for `n + n / REFERENCE_HEADROOM_DIVISOR` references.
const REFERENCE_HEADROOM_DIVISOR: usize = 4;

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

/// Builds a kd-tree over `triangles` (each three finite vertices) as `config` says.
/// References in the leaves are indices into `triangles`. The same input and configuration
/// always give the same tree. Fails on an invalid configuration (naming the field) or when the
/// tree outgrows the node format.
pub fn build(triangles: &[[Vec3; 3]], config: &BuildConfig) -> Result<KdTree, Error> {
    build_with(&triangles, config, Parallelism::Serial).map(|(tree, _)| tree)
}

/// [`build`] over any [`Primitives`] (such as a scene's meshes read through their indices
/// instead of a copy of their vertices), with the work split across threads as `parallelism`
/// says (the same tree either way; the sorted-events method builds on the calling thread).
/// Also returns the build's largest scratch array, emptied: the reference boxes' stack
/// (`1.25 n` boxes of room, 26 MB for the dragon; empty for [`SplitMethod::SortedEvents`],
/// which keeps no such stack). Its pages are written already, so memory the caller writes
/// next is faster there than freshly allocated (a page fault a 4 KiB page saved; a commit
/// packs its leaves into it).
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
            Parallelism::Pool => rayon::current_num_threads().max(1).ilog2() + 1 + top_down::SPARE_FORK_LEVELS,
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
