//! The rays of a packet traced together ([`Packet`]): on the packed paths through the packet
//! kernel (`crate::kdtree::traverse_packet`), each lane getting its single ray's answer bit
//! for bit; elsewhere lane by lane.

use super::Query;
use super::trace::{Own, Trace};
use crate::geometry::{Hit, LeafTriangle, NoFilter, PreparedRay, Ray};
use crate::kdtree::KdTree;
use crate::scene::CommittedScene;
use crate::scene::parts::PartLevel;
use crate::simd::{GroupTest, Lanes, Packed, PackedQuery};

/// The closest hits (with `ANY_HIT`, any hits) of the rays of a packet of `P` (at most 32)
/// whose bits are set in `active`.
struct Packet<'a, const P: usize, const ANY_HIT: bool> {
    rays: &'a [Ray; P],
    active: u32,
}

impl<const P: usize, const ANY_HIT: bool> Packet<'_, P, ANY_HIT> {
    /// The lanes of `active` whose rays are valid.
    #[inline(always)]
    fn valid(&self) -> u32 {
        self.active & (0..P).fold(0, |bits, i| bits | (u32::from(self.rays[i].is_valid()) << i))
    }

    /// `trace(lane)` of each valid active lane, `None` for the others: the packet traced ray
    /// by ray, where there is no packet kernel.
    #[inline(always)]
    fn lane_by_lane(&self, trace: impl Fn(Trace<'_, NoFilter, ANY_HIT, Own>) -> Option<Hit>) -> [Option<Hit>; P] {
        let valid = self.valid();
        std::array::from_fn(|i| if valid & (1 << i) != 0 { trace(Trace::new(&self.rays[i], &NoFilter)) } else { None })
    }
}

impl<const P: usize, const ANY_HIT: bool> PackedQuery for Packet<'_, P, ANY_HIT> {
    type Found = [Option<Hit>; P];
    #[inline(always)]
    fn run<L: Lanes<W>, G: GroupTest<W>, const W: usize>(
        &self,
        lanes: L,
        tree: &KdTree,
        groups: &Packed<G>,
    ) -> [Option<Hit>; P] {
        G::trace_packet::<L, P, ANY_HIT>(lanes, tree, groups, self.rays, self.active)
    }
}

impl<const P: usize, const ANY_HIT: bool> Query for Packet<'_, P, ANY_HIT> {
    type Answer = [Option<Hit>; P];

    /// True: the packet kernel checks the rays' validity itself, in vectors, and the other
    /// paths lane by lane.
    #[inline(always)]
    fn is_valid(&self) -> bool {
        true
    }

    #[inline(always)]
    fn miss(&self) -> [Option<Hit>; P] {
        [None; P]
    }

    // The scalar paths have no packet kernel, nor has a dynamic scene's top level (whose parts
    // each have one).
    #[inline(always)]
    fn scalar<R: PreparedRay>(&self, tree: &KdTree, triangles: &[LeafTriangle]) -> [Option<Hit>; P] {
        self.lane_by_lane(|lane| lane.scalar::<R>(tree, triangles))
    }

    #[inline(always)]
    fn parts(&self, tree: &KdTree, level: &PartLevel) -> [Option<Hit>; P] {
        self.lane_by_lane(|lane| lane.parts(tree, level))
    }

    #[inline(always)]
    fn finish(&self, scene: &CommittedScene, found: [Option<Hit>; P]) -> [Option<Hit>; P] {
        if scene.outliers.is_empty() && scene.instances.is_empty() && scene.user.is_empty() {
            // Lanes outside `active` and invalid rays were never traced, so they are `None`.
            return found;
        }
        let valid = self.valid();
        std::array::from_fn(|i| {
            if valid & (1 << i) == 0 {
                return None;
            }
            scene.beside_tree::<ANY_HIT, _>(&self.rays[i], found[i], &NoFilter)
        })
    }
}

impl CommittedScene {
    /// The closest hits of the rays of a packet of `P` (at most 32) whose bits are set in
    /// `active`, traced together through the tree on the packed paths
    /// ([`crate::kdtree::traverse_packet`]): exactly [`Self::intersect`] of each ray. Other
    /// lanes and invalid rays get `None`.
    pub fn intersect_packet<const P: usize>(&self, rays: &[Ray; P], active: u32) -> [Option<Hit>; P] {
        let hits = self.run(&Packet::<P, false> { rays, active });
        hits.map(|hit| hit.map(|hit| self.reported(hit)))
    }

    /// The lanes among `active` of a packet of `P` (at most 32) whose rays are blocked, traced
    /// together: exactly [`Self::occluded`] of each ray.
    pub fn occluded_packet<const P: usize>(&self, rays: &[Ray; P], active: u32) -> u32 {
        let found = self.run(&Packet::<P, true> { rays, active });
        (0..P).fold(0, |bits, i| bits | (u32::from(found[i].is_some()) << i))
    }
}
