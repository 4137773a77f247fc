//! The leaves' triangles of a commit by reference, for packing and for the scalar paths'
//! array: [`LeafSource`].

use super::gather::CommitTriangles;
use crate::geometry::LeafTriangle;
use crate::simd::TriangleSource;

/// The triangles of a commit as the leaves see them, without an array of [`LeafTriangle`]:
/// reference `i` of the tree is triangle `refs[i]` of `triangles`. Packing builds its groups
/// straight from this (an intermediate array would be 48 bytes a reference written and read
/// once: 55 MB on the dragon).
#[derive(Clone, Copy, Debug)]
pub struct LeafSource<'a> {
    /// The tree's references, in leaf order.
    pub refs: &'a [u32],
    /// The commit's triangles.
    pub triangles: &'a CommitTriangles<'a>,
}

impl TriangleSource for LeafSource<'_> {
    #[inline(always)]
    fn triangle(&self, i: usize) -> LeafTriangle {
        self.triangles.triangle(self.refs[i] as usize)
    }
}
