//! Leaf triangles packed at commit into aligned structure-of-arrays groups of `W` lanes.
//!
//! The reference paper (section 4) formats the triangles of a leaf for the 1:4 test during
//! preprocessing; here each leaf's references, in leaf order, fill `ceil(count / W)` groups
//! and the last group's spare lanes are padding that can never be hit (zero edges, so zero
//! normal and determinant, and mask 0). A leaf's groups are found from the index of its
//! first reference through [`PackedGroups::first_group`], so the tree keeps its 8-byte nodes.

use crate::kdtree::KdTree;
use crate::scene::LeafTriangle;

/// `W` triangles in structure-of-arrays layout: for each lane the first vertex, both edges
/// and the unnormalised normal `cross(e1, e2)` (computed once here with the same operations
/// as [`crate::geometry::PreparedTriangle::normal`], so the same bits), then the IDs and the
/// geometry mask. Aligned to a cache line; 60 W bytes of data.
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Group<const W: usize> {
    /// `p0` by axis, then lane.
    pub p0: [[f32; W]; 3],
    /// `p1 - p0`.
    pub e1: [[f32; W]; 3],
    /// `p2 - p0`.
    pub e2: [[f32; W]; 3],
    /// `cross(e1, e2)`.
    pub ng: [[f32; W]; 3],
    /// Geometry IDs.
    pub geom_id: [u32; W],
    /// Primitive IDs.
    pub prim_id: [u32; W],
    /// Geometry masks; 0 in padding lanes.
    pub mask: [u32; W],
}

impl<const W: usize> Group<W> {
    /// A group of padding lanes only.
    pub const EMPTY: Group<W> = Group {
        p0: [[0.0; W]; 3],
        e1: [[0.0; W]; 3],
        e2: [[0.0; W]; 3],
        ng: [[0.0; W]; 3],
        geom_id: [u32::MAX; W],
        prim_id: [u32::MAX; W],
        mask: [0; W],
    };

    /// Packs up to `W` triangles; the lanes after them are padding.
    pub fn pack(triangles: &[LeafTriangle]) -> Group<W> {
        assert!(triangles.len() <= W, "a group holds at most {W} triangles");
        let mut group = Group::EMPTY;
        for (lane, tri) in triangles.iter().enumerate() {
            let t = &tri.triangle;
            let ng = t.normal();
            for axis in 0..3 {
                group.p0[axis][lane] = t.p0[axis];
                group.e1[axis][lane] = t.e1[axis];
                group.e2[axis][lane] = t.e2[axis];
                group.ng[axis][lane] = ng[axis];
            }
            group.geom_id[lane] = tri.geom_id;
            group.prim_id[lane] = tri.prim_id;
            group.mask[lane] = tri.mask;
        }
        group
    }
}

/// The packed groups of all leaves of one tree.
#[derive(Clone, Debug, Default)]
pub struct PackedGroups<const W: usize> {
    /// Groups, leaf after leaf.
    pub groups: Vec<Group<W>>,
    /// For each reference index that starts a non-empty leaf, the index of the leaf's first
    /// group (other entries are unused).
    pub first_group: Vec<u32>,
}

impl<const W: usize> PackedGroups<W> {
    /// Packs the leaves of `tree`, whose references are `triangles` (in the tree's order).
    pub fn new(tree: &KdTree, triangles: &[LeafTriangle]) -> PackedGroups<W> {
        let mut first_group = vec![0u32; triangles.len()];
        let mut groups = Vec::new();
        for leaf in tree.nodes.iter().filter(|n| n.is_leaf() && n.count() > 0) {
            let (first, count) = (leaf.first_ref(), leaf.count());
            first_group[first] = u32::try_from(groups.len()).expect("fewer than 2^32 groups");
            groups.extend(triangles[first..first + count].chunks(W).map(Group::pack));
        }
        PackedGroups { groups, first_group }
    }

    /// The groups of the leaf whose references start at `first` and number `count`.
    #[inline(always)]
    pub fn leaf(&self, first: usize, count: usize) -> &[Group<W>] {
        let start = self.first_group[first] as usize;
        &self.groups[start..start + count.div_ceil(W)]
    }

    /// Bytes of groups and table.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.groups.as_slice()) + std::mem::size_of_val(self.first_group.as_slice())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PreparedTriangle;
    use glam::Vec3;

    fn triangle(i: u32) -> LeafTriangle {
        let p0 = Vec3::new(i as f32, 0.5, -1.0);
        let triangle = PreparedTriangle::new(p0, p0 + Vec3::X, p0 + Vec3::new(0.25, 2.0, 0.0));
        LeafTriangle { triangle, geom_id: i / 2, prim_id: i, mask: 1 << (i % 32) }
    }

    #[test]
    fn packs_lanes_and_pads_with_triangles_that_cannot_be_hit() {
        let tris: Vec<LeafTriangle> = (0..3).map(triangle).collect();
        let group = Group::<4>::pack(&tris);
        for (lane, tri) in tris.iter().enumerate() {
            assert_eq!(group.p0[1][lane], tri.triangle.p0.y);
            assert_eq!(group.e2[0][lane], tri.triangle.e2.x);
            assert_eq!(group.ng[2][lane], tri.triangle.normal().z);
            assert_eq!(
                (group.geom_id[lane], group.prim_id[lane], group.mask[lane]),
                (tri.geom_id, tri.prim_id, tri.mask)
            );
        }
        assert_eq!(group.mask[3], 0);
        assert_eq!([group.ng[0][3], group.ng[1][3], group.ng[2][3]], [0.0; 3]);
        assert_eq!(std::mem::align_of::<Group<16>>(), 64);
        assert_eq!(std::mem::size_of::<Group<16>>(), 60 * 16);
    }
}
