//! The closest hit of a ray and the leaf it was found in ([`WithLeaf`]), for the secondary
//! rays of the hit (the queries from a leaf, `from_leaf.rs`).

use super::Query;
use super::trace::{Own, Trace};
use crate::geometry::{Hit, LeafTriangle, NoFilter, PreparedRay, Ray};
use crate::kdtree::{self, KdTree};
use crate::scene::CommittedScene;
use crate::scene::parts::PartLevel;
use crate::simd::{GroupLeaves, GroupTest, Lanes, Packed, PackedQuery};

/// The closest hit of one ray, with the first group of the leaf it was found in (`u32::MAX`
/// where the leaf path has no groups).
struct WithLeaf<'a> {
    ray: &'a Ray,
}

impl WithLeaf<'_> {
    /// The closest hit without a leaf: what the scalar paths and the parts find.
    #[inline(always)]
    fn closest(&self) -> Trace<'_, NoFilter, false, Own> {
        Trace::new(self.ray, &NoFilter)
    }
}

impl PackedQuery for WithLeaf<'_> {
    type Found = (Option<Hit>, u32);
    #[inline(always)]
    fn run<L: Lanes<W>, G: GroupTest<W>, const W: usize>(
        &self,
        lanes: L,
        tree: &KdTree,
        groups: &Packed<G>,
    ) -> (Option<Hit>, u32) {
        let mut leaves = GroupLeaves::new(lanes, groups, self.ray, &NoFilter);
        kdtree::traverse::<_, false>(tree, self.ray, &mut leaves);
        (leaves.hit, leaves.found_in)
    }
}

impl Query for WithLeaf<'_> {
    type Answer = Option<(Hit, Option<u32>)>;

    #[inline(always)]
    fn is_valid(&self) -> bool {
        self.ray.is_valid()
    }

    #[inline(always)]
    fn miss(&self) -> Self::Answer {
        None
    }

    #[inline(always)]
    fn scalar<R: PreparedRay>(&self, tree: &KdTree, triangles: &[LeafTriangle]) -> (Option<Hit>, u32) {
        (self.closest().scalar::<R>(tree, triangles), u32::MAX)
    }

    #[inline(always)]
    fn parts(&self, tree: &KdTree, level: &PartLevel) -> (Option<Hit>, u32) {
        (self.closest().parts(tree, level), u32::MAX)
    }

    #[inline(always)]
    fn finish(&self, scene: &CommittedScene, (hit, first): (Option<Hit>, u32)) -> Self::Answer {
        if scene.starts_in_leaves() {
            return hit.map(|hit| (hit, scene.ropes().leaf_of_first(first)));
        }
        scene.beside_tree::<false, _>(self.ray, hit, &NoFilter).map(|hit| (hit, None))
    }
}

impl CommittedScene {
    /// [`Self::intersect`], also giving the leaf the hit was found in, for the secondary rays
    /// of the hit ([`Self::occluded_from_leaf`], [`Self::intersect_from_leaf`]), at no cost to
    /// the query: no [`Self::leaf_at`] descent. The leaf is `None` where the scene's queries
    /// do not start in leaves (not packed in the default mode, or with outliers or instances);
    /// the hit may lie outside the leaf's cell (a triangle found in a cell before the one its hit
    /// lies in), and a secondary ray whose origin does then is traced from the root.
    pub fn intersect_with_leaf(&self, ray: &Ray) -> Option<(Hit, Option<u32>)> {
        self.run(&WithLeaf { ray }).map(|(hit, leaf)| (self.reported(hit), leaf))
    }
}
