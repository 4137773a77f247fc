//! Queries of a ray whose origin lies in a known leaf ([`FromLeaf`]): traced from that leaf
//! along the tree's ropes (`ropes.rs`) where the answer is sure to be the one from the root,
//! else from the root.

use super::Query;
use super::trace::{Own, Trace};
use crate::geometry::{Hit, LeafTriangle, NoFilter, PreparedRay, Ray};
use crate::kdtree::KdTree;
use crate::scene::CommittedScene;
use crate::scene::parts::PartLevel;
use crate::simd::{GroupLeaves, GroupTest, Lanes, Packed, PackedQuery};

/// The closest hit (with `ANY_HIT`, any hit) of a ray from `leaf` of `scene`.
struct FromLeaf<'a, const ANY_HIT: bool> {
    scene: &'a CommittedScene,
    ray: &'a Ray,
    leaf: u32,
}

impl<const ANY_HIT: bool> FromLeaf<'_, ANY_HIT> {
    /// The same query from the root.
    #[inline(always)]
    fn at_root(&self) -> Trace<'_, NoFilter, ANY_HIT, Own> {
        Trace::new(self.ray, &NoFilter)
    }
}

impl<const ANY_HIT: bool> PackedQuery for FromLeaf<'_, ANY_HIT> {
    type Found = Option<Hit>;
    #[inline(always)]
    fn run<L: Lanes<W>, G: GroupTest<W>, const W: usize>(
        &self,
        lanes: L,
        tree: &KdTree,
        groups: &Packed<G>,
    ) -> Option<Hit> {
        if let Some(ropes) = self.scene.ropes_from(self.leaf, self.ray.origin) {
            let mut leaves = GroupLeaves::new(lanes, groups, self.ray, &NoFilter);
            if ropes.traverse::<_, ANY_HIT>(tree, self.leaf, self.ray, &mut leaves).is_some() {
                return leaves.hit;
            }
        }
        self.at_root().run::<L, G, W>(lanes, tree, groups)
    }
}

impl<const ANY_HIT: bool> Query for FromLeaf<'_, ANY_HIT> {
    type Answer = Option<Hit>;

    #[inline(always)]
    fn is_valid(&self) -> bool {
        self.ray.is_valid()
    }

    #[inline(always)]
    fn miss(&self) -> Option<Hit> {
        None
    }

    #[inline(always)]
    fn scalar<R: PreparedRay>(&self, tree: &KdTree, triangles: &[LeafTriangle]) -> Option<Hit> {
        self.at_root().scalar::<R>(tree, triangles)
    }

    #[inline(always)]
    fn parts(&self, tree: &KdTree, level: &PartLevel) -> Option<Hit> {
        self.at_root().parts(tree, level)
    }

    #[inline(always)]
    fn finish(&self, scene: &CommittedScene, found: Option<Hit>) -> Option<Hit> {
        scene.beside_tree::<ANY_HIT, _>(self.ray, found, &NoFilter)
    }
}

impl CommittedScene {
    /// [`Self::occluded`] of a ray whose origin lies in the cell of `leaf` ([`Self::leaf_at`]
    /// of the point it starts from, or of the hit it leaves): traced from that leaf along the
    /// tree's ropes (Havran's neighbour links, made on first use) instead of from the root,
    /// which saves the descent a secondary ray spends reaching its own cell. The answer is
    /// [`Self::occluded`]'s: where the ray does not start in the leaf's cell, the scene has
    /// outliers or instances or is not packed in the default mode, or the walk meets a step
    /// that rounding leaves in doubt, the ray is traced from the root.
    pub fn occluded_from_leaf(&self, ray: &Ray, leaf: u32) -> bool {
        self.run(&FromLeaf::<true> { scene: self, ray, leaf }).is_some()
    }

    /// [`Self::intersect`] of a ray whose origin lies in the cell of `leaf`, as
    /// [`Self::occluded_from_leaf`].
    pub fn intersect_from_leaf(&self, ray: &Ray, leaf: u32) -> Option<Hit> {
        self.run(&FromLeaf::<false> { scene: self, ray, leaf }).map(|hit| self.reported(hit))
    }
}
