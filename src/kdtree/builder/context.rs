//! What every driver of the build reads: [`Context`], and the folding of `-0` out of every box
//! the searches see ([`zero_folded`]).

use super::primitives::Primitives;
use super::split::{Best, Split};
use super::{BuildConfig, CostModel, cost, sweep};
use crate::geometry::Aabb;
use glam::Vec3;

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
pub(super) fn zero_folded(b: Aabb) -> Aabb {
    Aabb { min: b.min + Vec3::ZERO, max: b.max + Vec3::ZERO }
}

/// What every driver needs to know about the build.
pub(super) struct Context<'a> {
    pub(super) triangles: &'a dyn Primitives,
    pub(super) config: BuildConfig,
    pub(super) model: CostModel,
    pub(super) depth_limit: u32,
    /// Nodes above this depth with [`FORK_MIN_REFS`] references or more build their subtrees
    /// as parallel tasks; 0 for a serial build.
    pub(super) fork_depth: u32,
}

impl Context<'_> {
    /// True when a node at `depth` with `n` triangles may be split at all.
    pub(super) fn may_split(&self, cell: &Aabb, n: usize, depth: u32) -> bool {
        n > 0 && depth < self.depth_limit && sweep::splittable(cell)
    }

    /// The split to make in a cell of `n` triangles, given the search's `best`: the cheapest
    /// when it beats a leaf, else the cheapest useful one above the maximum leaf size.
    pub(super) fn choose(&self, best: &Best, n: usize) -> Option<Split> {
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
    pub(super) fn child_box(&self, prim: u32, b: &Aabb, child: &Aabb, perfect: bool) -> Option<Aabb> {
        if perfect {
            self.triangles.clipped(prim as usize, child).map(zero_folded)
        } else {
            // The intersection of boxes and cells without `-0` has none.
            Some(b.intersection(*child))
        }
    }

    /// The weight `area^p` of the rays through `cell`, in f64 (costs of whole subtrees).
    pub(super) fn weight(&self, cell: &Aabb) -> f64 {
        cost::area_power(cell.surface_area_f64(), self.config.area_exponent)
    }
}
