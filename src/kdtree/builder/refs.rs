//! The triangle references of the nodes still to build, kept in one pair of arrays used as a
//! stack, so that building allocates nothing per node.
//!
//! The node being built owns the top of the stack, `start..len()`: its triangles' IDs in
//! `prims` and their bounds clipped to its cell in `boxes` (parallel arrays, so the split
//! searches read the boxes as one slice). Dividing a node partitions its range in place into
//! the triangles right of the plane, those crossing it and those left of it; the crossing
//! ones are clipped to the right cell where they are, and their copies clipped to the left cell
//! (gathered in a scratch array) go on top:
//!
//! ```text
//! before:  ... | node's triangles, any order            |
//! after:   ... | right only | crossing (right) | left only | crossing (left) |
//!                 `--- right child's range ---'  `---- left child's range ---'
//! ```
//!
//! The left child is built first, on top; when it is done its range is dropped and the right
//! child's range is the top. The arrays only grow to the deepest path's needs, and are reused
//! from node to node and level to level. A parallel build gives the smaller child's task a stack
//! of its own, seeded with its range ([`RefStack::split_off`], [`RefStack::copy_range`]).

use super::context::Context;
use super::split::{PlanarSide, Split};
use crate::geometry::Aabb;

/// The reference stack and the scratch of one build.
#[derive(Default)]
pub(super) struct RefStack {
    /// Triangle IDs (indices into the build's triangles).
    pub prims: Vec<u32>,
    /// Bounds of each reference clipped to its node's cell.
    pub boxes: Vec<Aabb>,
    /// The crossing triangles' left copies while a node is divided.
    straddlers: Vec<(u32, Aabb)>,
}

impl RefStack {
    /// A stack holding the root's references `prims` with their `boxes`.
    pub fn new(prims: Vec<u32>, boxes: Vec<Aabb>) -> Self {
        debug_assert_eq!(prims.len(), boxes.len());
        RefStack { prims, boxes, straddlers: Vec::new() }
    }

    /// Number of references on the stack.
    pub fn len(&self) -> usize {
        self.prims.len()
    }

    /// Moves the references from `start` on into a stack of their own.
    pub fn split_off(&mut self, start: usize) -> RefStack {
        RefStack::new(self.prims.split_off(start), self.boxes.split_off(start))
    }

    /// A stack of its own holding a copy of the references `range`.
    pub fn copy_range(&self, range: std::ops::Range<usize>) -> RefStack {
        RefStack::new(self.prims[range.clone()].to_vec(), self.boxes[range].to_vec())
    }

    /// Drops the references from `start` on (a finished node's range).
    pub fn truncate(&mut self, start: usize) {
        self.prims.truncate(start);
        self.boxes.truncate(start);
    }

    /// Divides the node on top, `start..len()`, by `split` (its children's cells `left` and
    /// `right`, crossing triangles clipped by `context`, perfectly when `perfect`). Returns
    /// where the left child's range starts: the right child's is `start..` that, the left
    /// child's that`..len()`.
    #[inline(never)]
    pub fn divide(
        &mut self,
        context: &Context,
        start: usize,
        split: &Split,
        (left, right): (&Aabb, &Aabb),
        perfect: bool,
    ) -> usize {
        let (right_end, crossing_end) = self.partition(start, split);
        // Crossing triangles: the right copy stays (compacted when a perfect clip drops one),
        // the left copy waits in the scratch.
        self.straddlers.clear();
        let mut write = right_end;
        for i in right_end..crossing_end {
            let (prim, b) = (self.prims[i], self.boxes[i]);
            if let Some(lb) = context.child_box(prim, &b, left, perfect) {
                self.straddlers.push((prim, lb));
            }
            if let Some(rb) = context.child_box(prim, &b, right, perfect) {
                self.prims[write] = prim;
                self.boxes[write] = rb;
                write += 1;
            }
        }
        if write < crossing_end {
            // Close the gap the dropped right copies left (perfect splits only).
            let end = self.len();
            self.prims.copy_within(crossing_end..end, write);
            self.boxes.copy_within(crossing_end..end, write);
            self.truncate(end - (crossing_end - write));
        }
        for &(prim, b) in &self.straddlers {
            self.prims.push(prim);
            self.boxes.push(b);
        }
        write
    }

    /// Partitions `start..len()` in place into right-only, crossing and left-only references
    /// (in that order, by [`Split::side`]); returns the ends of the first two groups.
    fn partition(&mut self, start: usize, split: &Split) -> (usize, usize) {
        match split.axis {
            0 => self.partition_on::<0>(start, split),
            1 => self.partition_on::<1>(start, split),
            _ => self.partition_on::<2>(start, split),
        }
    }

    /// [`RefStack::partition`] for a split on `AXIS`.
    fn partition_on<const AXIS: usize>(&mut self, start: usize, split: &Split) -> (usize, usize) {
        match split.planar {
            PlanarSide::Left => self.partition_planar::<AXIS, true>(start, split),
            PlanarSide::Right => self.partition_planar::<AXIS, false>(start, split),
        }
    }

    /// [`RefStack::partition`] for a split on `AXIS` that sends the boxes lying in its plane
    /// left (`PLANAR_LEFT`) or right: [`Split::side_on`]'s tests with the planar side known,
    /// so that most boxes cost one or two comparisons ([`sides_for`]).
    fn partition_planar<const AXIS: usize, const PLANAR_LEFT: bool>(
        &mut self,
        start: usize,
        split: &Split,
    ) -> (usize, usize) {
        let end = self.len();
        let (not_left, right) = sides_for::<AXIS, PLANAR_LEFT>(split.position);
        let not_left_end = self.partition_by(start, end, not_left);
        let right_end = self.partition_by(start, not_left_end, right);
        (right_end, not_left_end)
    }

    /// Hoare's partition of `start..end`: those for which `first` holds come first, the others
    /// after; returns where the others start. Swaps only pairs that are both out of place.
    #[inline(always)]
    fn partition_by(&mut self, start: usize, end: usize, first: impl Fn(&Aabb) -> bool) -> usize {
        // On slices of the range, of one length, so the compiler can drop most bounds checks.
        let boxes = &mut self.boxes[start..end];
        let prims = &mut self.prims[start..end][..boxes.len()];
        let (mut lo, mut hi) = (0, boxes.len());
        loop {
            while lo < hi && first(&boxes[lo]) {
                lo += 1;
            }
            while lo < hi && !first(&boxes[hi - 1]) {
                hi -= 1;
            }
            if lo >= hi {
                return start + lo;
            }
            hi -= 1;
            boxes.swap(lo, hi);
            prims.swap(lo, hi);
            lo += 1;
        }
    }
}

/// `side_on::<AXIS>(b) != Side::Left` and `side_on::<AXIS>(b) == Side::Right` of
/// [`Split::side_on`] for a split at `p` whose planar boxes go left (`PLANAR_LEFT`) or right,
/// simplified by that knowledge, exactly for the boxes a build holds (no NaN: the triangles are
/// finite). Planar left: a box lying in the plane has `hi <= p` anyway, so it is left exactly
/// when `hi <= p`, and right exactly when `hi > p` (then it does not lie in the plane) and
/// `lo >= p`. Planar right: as `side_on`, with the lying box's test last. Most boxes then take
/// one or two comparisons instead of `side_on`'s four, in the loop that divides every node's
/// references (`docs/builders.md`, "The LOW commit").
#[inline(always)]
fn sides_for<const AXIS: usize, const PLANAR_LEFT: bool>(p: f32) -> (impl Fn(&Aabb) -> bool, impl Fn(&Aabb) -> bool) {
    let lying = move |b: &Aabb| b.min[AXIS] == p && b.max[AXIS] == p;
    let not_left = move |b: &Aabb| b.max[AXIS] > p || (!PLANAR_LEFT && lying(b));
    let right = move |b: &Aabb| (b.max[AXIS] > p && b.min[AXIS] >= p) || (!PLANAR_LEFT && lying(b));
    (not_left, right)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::builder::Side;
    use glam::Vec3;

    #[test]
    fn the_simplified_sides_are_side_on_for_every_kind_of_box() {
        let p = 0.5;
        // Below, at and above the plane, for either end (a build's boxes hold no NaN).
        let values = [f32::NEG_INFINITY, -1.0, 0.0, p, 0.75, 2.0, f32::INFINITY];
        for planar in [PlanarSide::Left, PlanarSide::Right] {
            let split = Split { axis: 1, position: p, planar, cost: 0.0, n_left: 0, n_right: 0 };
            for lo in values {
                for hi in values {
                    let b = Aabb::new(Vec3::new(9.0, lo, -9.0), Vec3::new(9.5, hi, 9.0));
                    let side = split.side_on::<1>(&b);
                    let (not_left, right) = match planar {
                        PlanarSide::Left => {
                            let (a, b2) = sides_for::<1, true>(p);
                            (a(&b), b2(&b))
                        }
                        PlanarSide::Right => {
                            let (a, b2) = sides_for::<1, false>(p);
                            (a(&b), b2(&b))
                        }
                    };
                    assert_eq!(not_left, side != Side::Left, "{planar:?} [{lo}, {hi}]");
                    assert_eq!(right, side == Side::Right, "{planar:?} [{lo}, {hi}]");
                }
            }
        }
    }
}
