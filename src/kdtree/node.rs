//! The packed 8-byte kd-tree node.
//!
//! Two 32-bit words, as in the reference paper (section 3.4) and pbrt:
//! - `data`: the split position (f32 bits) of an interior node, or the index of a leaf's first
//!   triangle reference;
//! - `tag`: the low two bits hold the split axis (0, 1, 2) or [`LEAF_TAG`] (3); the upper 30
//!   bits hold the index of an interior node's first child (its two children are adjacent,
//!   `child` and `child + 1`) or a leaf's triangle count.

/// Bits of `tag` that hold the axis or the leaf tag.
pub const AXIS_MASK: u32 = 0b11;
/// Value of the low bits that marks a leaf.
pub const LEAF_TAG: u32 = 3;
/// How far the child index or the leaf count is shifted in `tag`.
pub const PAYLOAD_SHIFT: u32 = 2;
/// The largest child index or leaf count a node can hold.
pub const MAX_PAYLOAD: u32 = u32::MAX >> PAYLOAD_SHIFT;

/// One node of the tree, interior or leaf.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Node {
    data: u32,
    tag: u32,
}

const _: () = assert!(std::mem::size_of::<Node>() == 8);

impl Node {
    /// An interior node splitting `axis` at `split`, with children at `first_child` and
    /// `first_child + 1`.
    pub fn interior(axis: usize, split: f32, first_child: u32) -> Self {
        debug_assert!(axis < 3 && first_child <= MAX_PAYLOAD);
        Node { data: split.to_bits(), tag: (first_child << PAYLOAD_SHIFT) | axis as u32 }
    }

    /// A leaf over `count` triangles whose data starts at `first` (see [`Node::first_index`]).
    pub fn leaf(first: u32, count: u32) -> Self {
        debug_assert!(count <= MAX_PAYLOAD);
        Node { data: first, tag: (count << PAYLOAD_SHIFT) | LEAF_TAG }
    }

    /// True for a leaf.
    #[inline(always)]
    pub fn is_leaf(&self) -> bool {
        self.tag & AXIS_MASK == LEAF_TAG
    }

    /// Split axis of an interior node.
    #[inline(always)]
    pub fn axis(&self) -> usize {
        (self.tag & AXIS_MASK) as usize
    }

    /// Split position of an interior node.
    #[inline(always)]
    pub fn split(&self) -> f32 {
        f32::from_bits(self.data)
    }

    /// Index of the first child of an interior node; the second is the next one.
    #[inline(always)]
    pub fn first_child(&self) -> usize {
        (self.tag >> PAYLOAD_SHIFT) as usize
    }

    /// Where a leaf's data starts, whatever the data: [`Node::first_ref`] in a tree as built,
    /// [`Node::first_group`] in one whose leaves were pointed at their packed groups. What the
    /// traversals hand the leaf test, which knows which it reads.
    #[inline(always)]
    pub fn first_index(&self) -> usize {
        self.data as usize
    }

    /// Index of a leaf's first triangle reference, in a tree whose leaves index its
    /// references (as built; the scalar paths keep that order).
    #[inline(always)]
    pub fn first_ref(&self) -> usize {
        self.first_index()
    }

    /// Index of a leaf's first packed group, in a tree whose leaves were pointed at their
    /// groups (`crate::simd::Packed::pack`).
    #[inline(always)]
    pub fn first_group(&self) -> usize {
        self.first_index()
    }

    /// Number of triangles in a leaf.
    #[inline(always)]
    pub fn count(&self) -> usize {
        (self.tag >> PAYLOAD_SHIFT) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_interior_and_leaf() {
        let n = Node::interior(2, -1.5, 12345);
        assert!(!n.is_leaf());
        assert_eq!((n.axis(), n.split(), n.first_child()), (2, -1.5, 12345));
        let l = Node::leaf(77, MAX_PAYLOAD);
        assert!(l.is_leaf());
        assert_eq!((l.first_ref(), l.count()), (77, MAX_PAYLOAD as usize));
    }
}
