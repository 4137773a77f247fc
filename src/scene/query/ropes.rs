//! The tree's ropes as the queries that start in a leaf use them: where a scene's queries can
//! start in leaves, the ropes made on first use, and the leaf of a point.

use crate::kdtree::Ropes;
use crate::scene::CommittedScene;
use crate::scene::leaf_path::LeafPath;

impl CommittedScene {
    /// The leaf whose cell holds `point` (a hit point, say), for the queries from a leaf
    /// ([`Self::occluded_from_leaf`], [`Self::intersect_from_leaf`]); `None` outside the tree.
    pub fn leaf_at(&self, point: glam::Vec3) -> Option<u32> {
        Ropes::leaf_at(&self.tree, point)
    }

    /// True when the scene's queries may start in leaves: packed in the default mode, with no
    /// outliers, instances or user primitives (whose hits a walk along the ropes would miss).
    #[inline(always)]
    pub(super) fn starts_in_leaves(&self) -> bool {
        matches!(self.leaves, LeafPath::Packed(_))
            && self.outliers.is_empty()
            && self.instances.is_empty()
            && self.user.is_empty()
    }

    /// The ropes of the tree, made on first use.
    pub(super) fn ropes(&self) -> &Ropes {
        self.ropes.get_or_init(|| Ropes::new(&self.tree))
    }

    /// The ropes to walk for a ray from `origin` in `leaf`, where that walk is sure to give the
    /// answer from the root: the scene starts queries in leaves ([`Self::starts_in_leaves`])
    /// and `origin` lies in the leaf's cell; else `None`.
    #[inline(always)]
    pub(super) fn ropes_from(&self, leaf: u32, origin: glam::Vec3) -> Option<&Ropes> {
        if !self.starts_in_leaves() {
            return None;
        }
        let ropes = self.ropes();
        ropes.contains(leaf, origin).then_some(ropes)
    }
}
