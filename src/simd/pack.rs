//! Leaf triangles packed at commit into aligned structure-of-arrays groups of `W` lanes.
//!
//! The reference paper (section 4) formats the triangles of a leaf for the 1:4 test during
//! preprocessing; here each leaf's references, in leaf order, fill `ceil(count / W)` groups
//! and the last group's spare lanes are padding that can never be hit (three equal vertices, so
//! zero edge functions and determinant, and mask 0).
//!
//! A group holds what the test reads for every lane (the three vertices, the normal for the
//! plane distance, the mask) and, last, the IDs a hit reports, so a query's answer comes from
//! the group it was found in, already in cache. (Recomputing the normal instead of loading it
//! traced slower; `docs/performance.md`, "Tried and dropped".) Packing rewrites each leaf of
//! the scene's one tree to point straight at its first group, so a leaf costs no lookup on the
//! way to its triangles, the tree keeps its 8-byte nodes, and the references can go.

use super::group_buffer::GroupBuffer;
use super::lanes::Lanes;
use crate::geometry::{Hit, LeafTriangle, NO_INSTANCE, PreparedRay, Ray};
use crate::kdtree::{KdTree, Node, Parallelism};
use glam::Vec3;
use std::ops::Range;

/// The triangles a commit packs, by reference: reference `i` of the tree is `triangle(i)`.
/// The scene implements it over its gathered triangles, so packing reads them in place and no
/// array of [`LeafTriangle`]s is made (48 bytes a reference written and read once).
pub trait TriangleSource: Copy {
    /// The leaf triangle of reference `i`.
    fn triangle(&self, i: usize) -> LeafTriangle;
}

/// `W` triangles in structure-of-arrays layout: for each lane the three vertices, exactly as
/// given, the unnormalised normal `cross(p1 - p0, p2 - p0)` a hit reports (computed by
/// [`crate::geometry::Triangle::normal`], so the same bits), the geometry mask, and the
/// IDs. 60 W bytes, with no padding (packed one after another from a cache line by
/// [`GroupBuffer`], so each row starts at a multiple of its size, `4 W` bytes: no row load
/// crosses a line). Aligned to a line as they were, `Group<8>` took 512 bytes, 32 of them
/// padding: for the dragon's LOW commit 5.4 MB more to write, about 1,300 pages.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Group<const W: usize> {
    /// The vertices: `p[vertex][axis][lane]`.
    pub p: [[[f32; W]; 3]; 3],
    /// `cross(p1 - p0, p2 - p0)`.
    pub ng: [[f32; W]; 3],
    /// Geometry masks; 0 in padding lanes.
    pub mask: [u32; W],
    /// Geometry IDs.
    pub geom_id: [u32; W],
    /// Primitive IDs.
    pub prim_id: [u32; W],
}

// SAFETY: `repr(C)` rows of `f32` and `u32` only, all of alignment 4: no padding, and every
// bit pattern is a valid group.
unsafe impl<const W: usize> bytemuck::Zeroable for Group<W> {}
// SAFETY: as above; `Copy` and `'static`.
unsafe impl<const W: usize> bytemuck::Pod for Group<W> {}

impl<const W: usize> Group<W> {
    /// A group of padding lanes only.
    pub const EMPTY: Group<W> = Group {
        p: [[[0.0; W]; 3]; 3],
        ng: [[0.0; W]; 3],
        mask: [0; W],
        geom_id: [u32::MAX; W],
        prim_id: [u32::MAX; W],
    };

    /// Packs up to `W` triangles; the lanes after them are padding.
    pub fn pack(triangles: &[LeafTriangle]) -> Group<W> {
        let mut group = Group::EMPTY;
        group.write_lanes(triangles.iter().copied());
        group
    }

    /// Writes the references `refs` (at most `W`) of `source` into the first lanes; the lanes
    /// after them are left as they are (padding, in a group that was [`Group::EMPTY`]).
    #[inline(always)]
    pub fn write_refs(&mut self, source: impl TriangleSource, refs: Range<usize>) {
        self.write_lanes(refs.map(|i| source.triangle(i)));
    }

    /// The vertices of `lane`, exactly as given.
    #[inline(always)]
    pub fn vertices(&self, lane: usize) -> [Vec3; 3] {
        self.p.map(|v| Vec3::new(v[0][lane], v[1][lane], v[2][lane]))
    }

    /// Writes the up to `W` triangles of `triangles` into the first lanes; the lanes after them
    /// are left as they are.
    #[inline(always)]
    pub fn write_lanes(&mut self, triangles: impl ExactSizeIterator<Item = LeafTriangle>) {
        assert!(triangles.len() <= W, "a group holds at most {W} triangles");
        let group = self;
        for (lane, tri) in triangles.enumerate() {
            let t = &tri.triangle;
            let ng = t.normal();
            for axis in 0..3 {
                group.ng[axis][lane] = ng[axis];
                for (vertex, p) in [t.p0, t.p1, t.p2].iter().enumerate() {
                    group.p[vertex][axis][lane] = p[axis];
                }
            }
            group.mask[lane] = tri.mask;
            group.geom_id[lane] = tri.geom_id;
            group.prim_id[lane] = tri.prim_id;
        }
    }
}

/// A group of lanes as [`Packed`] stores it: [`Group`] for the default test,
/// `crate::robust::RobustGroup` (the same layout) for robust mode's.
pub trait LaneGroup: bytemuck::Pod + Sync {
    /// Lanes in a group.
    const WIDTH: usize;

    /// A group of padding lanes only.
    const EMPTY: Self;

    /// Makes this group, [`LaneGroup::EMPTY`] so far, the group of references `refs` (at most
    /// [`LaneGroup::WIDTH`]) of `source`; the lanes after them stay padding. Filled where it
    /// is stored (a group made on the stack and then copied in cost a 480-byte copy a group).
    fn fill(&mut self, source: impl TriangleSource, refs: Range<usize>);

    /// The answer a query reports for hit `h` of one of this group's lanes.
    fn hit(&self, h: LaneHit) -> Hit;
}

/// A hit in one lane of a group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneHit {
    /// The lane.
    pub lane: usize,
    /// Ray parameter.
    pub t: f32,
    /// Barycentric `u`.
    pub u: f32,
    /// Barycentric `v`.
    pub v: f32,
}

/// A group layout of width `W` with its 1:W test.
pub trait GroupTest<const W: usize>: LaneGroup {
    /// The ray as the test reads it, made once per query (the scalar test's prepared ray: one
    /// type per test).
    type Ray: PreparedRay;

    /// The lanes as stored, for the queries that read the triangles rather than test a ray
    /// against them (a point query).
    fn group(&self) -> &Group<W>;

    /// Tests the prepared `ray` against this group's `W` triangles over `(tnear, tfar]`, the
    /// lanes of `exclude` left out: the closest hit (the last lane among equal distances) or,
    /// with `ANY_HIT`, the first lane hit.
    fn intersect<L: Lanes<W>, const ANY_HIT: bool>(
        &self,
        lanes: L,
        ray: &Self::Ray,
        tfar: f32,
        exclude: u32,
    ) -> Option<LaneHit>;

    /// Traces the lanes `active` of a packet of `P` rays (at most 32) through `tree`, whose
    /// leaves point at `groups`, together: the hit of each lane, exactly as a single ray's
    /// ([`crate::kdtree::traverse_packet`] skips invalid rays). By default each lane's leaves
    /// are tested 1:W, one lane after another ([`super::trace_packet_with`]); a layout with a
    /// test of many rays against one triangle plugs it in here.
    #[inline(always)]
    fn trace_packet<L: Lanes<W>, const P: usize, const ANY_HIT: bool>(
        lanes: L,
        tree: &KdTree,
        groups: &Packed<Self>,
        rays: &[Ray; P],
        active: u32,
    ) -> [Option<Hit>; P] {
        super::trace_packet_with::<L, Self, W, P, ANY_HIT>(lanes, tree, groups, rays, active)
    }
}

/// The answer for hit `h` in `lane` of a group with normals `ng` and IDs `geom_id`, `prim_id`.
#[inline(always)]
pub fn lane_hit<const W: usize>(h: LaneHit, ng: &[[f32; W]; 3], geom_id: &[u32; W], prim_id: &[u32; W]) -> Hit {
    let lane = h.lane;
    let ng = Vec3::new(ng[0][lane], ng[1][lane], ng[2][lane]);
    Hit { t: h.t, u: h.u, v: h.v, ng, geom_id: geom_id[lane], prim_id: prim_id[lane], inst_id: NO_INSTANCE }
}

impl<const W: usize> LaneGroup for Group<W> {
    const WIDTH: usize = W;
    const EMPTY: Group<W> = Group::EMPTY;

    #[inline]
    fn fill(&mut self, source: impl TriangleSource, refs: Range<usize>) {
        self.write_refs(source, refs);
    }

    #[inline(always)]
    fn hit(&self, h: LaneHit) -> Hit {
        lane_hit(h, &self.ng, &self.geom_id, &self.prim_id)
    }
}

/// The packed groups of all leaves of one tree, leaf after leaf.
#[derive(Clone, Debug, Default)]
pub struct Packed<G> {
    /// Groups, leaf after leaf.
    pub groups: GroupBuffer<G>,
}

/// The default test's groups of `W` lanes.
pub type PackedGroups<const W: usize> = Packed<Group<W>>;

impl<G: LaneGroup> Packed<G> {
    /// Packs the leaves of the tree `nodes`, whose references index `source` (in the tree's
    /// order), into the memory of `spare` (see [`GroupBuffer::new`]; the tree build's spare
    /// memory), and points each leaf at its first group instead of its first reference (its
    /// count stays the number of triangles): the tree then finds the groups, and its
    /// references are no longer needed. Each leaf's references, in leaf order, are cut into
    /// runs of at most [`LaneGroup::WIDTH`], one group each.
    ///
    /// With [`Parallelism::Pool`] the groups are made as tasks of the pool (the same groups).
    pub fn pack(
        nodes: &mut [Node],
        source: impl TriangleSource + Sync,
        spare: Vec<f32>,
        parallelism: Parallelism,
    ) -> Packed<G> {
        let width = G::WIDTH;
        // The references of each group, leaf after leaf, each leaf pointed at its first group.
        let count = nodes.iter().filter(|n| n.is_leaf()).map(|n| n.count().div_ceil(width)).sum();
        let mut runs: Vec<(u32, u32)> = Vec::with_capacity(count);
        for node in nodes.iter_mut() {
            if !node.is_leaf() || node.count() == 0 {
                continue;
            }
            let (first, count) = (node.first_ref(), node.count());
            let first_group = u32::try_from(runs.len()).expect("fewer than 2^32 groups");
            runs.extend(
                (first..first + count).step_by(width).map(|s| (s as u32, (s + width).min(first + count) as u32)),
            );
            *node = Node::leaf(first_group, count as u32);
        }
        // Sized once: grown by doubling, the dragon's 100 MB of groups were copied and faulted
        // in about twice.
        let mut groups = GroupBuffer::new(spare, count);
        groups.extend_with(&G::EMPTY, count, parallelism, |k, group| {
            let (start, end) = runs[k];
            group.fill(source, start as usize..end as usize);
        });
        Packed { groups }
    }

    /// The groups of the leaf whose first group is `first` and that holds `count` triangles,
    /// among `groups` (this scene's, [`GroupBuffer::as_slice`] taken once per query).
    #[inline(always)]
    pub fn leaf(groups: &[G], first: usize, count: usize) -> &[G] {
        &groups[first..first + count.div_ceil(G::WIDTH)]
    }

    /// Bytes of the groups.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.groups.as_slice())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Triangle;
    use glam::Vec3;

    fn triangle(i: u32) -> LeafTriangle {
        let p0 = Vec3::new(i as f32, 0.5, -1.0);
        let triangle = Triangle::new(p0, p0 + Vec3::X, p0 + Vec3::new(0.25, 2.0, 0.0));
        LeafTriangle { triangle, geom_id: i / 2, prim_id: i, mask: 1 << (i % 32) }
    }

    #[test]
    fn packs_lanes_and_pads_with_triangles_that_cannot_be_hit() {
        let tris: Vec<LeafTriangle> = (0..3).map(triangle).collect();
        let group = Group::<4>::pack(&tris);
        for (lane, tri) in tris.iter().enumerate() {
            assert_eq!(group.p[0][1][lane], tri.triangle.p0.y);
            assert_eq!(group.p[2][0][lane], tri.triangle.p2.x);
            assert_eq!(group.ng[2][lane], tri.triangle.normal().z);
            assert_eq!(
                (group.geom_id[lane], group.prim_id[lane], group.mask[lane]),
                (tri.geom_id, tri.prim_id, tri.mask)
            );
        }
        assert_eq!(group.mask[3], 0);
        assert_eq!([group.p[1][0][3], group.p[2][1][3], group.ng[0][3], group.ng[2][3]], [0.0; 4]);
        assert_eq!(std::mem::size_of::<Group<16>>(), 60 * 16);
        assert_eq!(std::mem::size_of::<Group<8>>(), 60 * 8);
        assert_eq!(std::mem::size_of::<Group<4>>(), 60 * 4);
    }
}
