//! The query of one ray: its closest hit, or whether anything blocks it ([`Trace`]), and what
//! every kind adds beside the tree ([`CommittedScene::beside_tree`]).

use super::Query;
use crate::geometry::{Hit, HitFilter, LeafTriangle, NoFilter, PreparedRay, Ray};
use crate::kdtree::{self, KdTree};
use crate::scene::CommittedScene;
use crate::scene::UserCalls;
use crate::scene::parts::PartLevel;
use crate::simd::{GroupLeaves, GroupTest, Lanes, PackedQuery, ScalarLeaves};

/// The hit of one ray among those `filter` accepts: the closest, or with `ANY_HIT` any hit,
/// over what the [`Scope`] `S` takes in.
pub(in crate::scene) struct Trace<'a, F, const ANY_HIT: bool, S = Whole> {
    ray: &'a Ray,
    filter: &'a F,
    scope: std::marker::PhantomData<S>,
}

/// What a [`Trace`] takes in beside the tree: [`Whole`] or [`Own`]. A type, not a flag, so
/// that a scene's own trace does not even name the instances' (whose leaves trace their
/// scenes' own triangles: a flag would instantiate instances of instances without end).
pub(in crate::scene) trait Scope {
    /// True when the ray's validity is still to be checked.
    const CHECKS: bool;

    /// `found`, what the tree gave `ray`, or a nearer hit (for `ANY_HIT`, any hit) among
    /// those `filter` accepts of what the scope takes in beside the tree.
    fn beside_tree<const ANY_HIT: bool, F: HitFilter + UserCalls>(
        scene: &CommittedScene,
        ray: &Ray,
        found: Option<Hit>,
        filter: &F,
    ) -> Option<Hit>;
}

/// The whole scene, for a query of its own: the ray to be checked, then the outliers, the
/// instances and the user primitives.
pub(in crate::scene) struct Whole;

/// A scene's own primitives (the tree, the outliers and the user primitives) traced for another
/// scene, an instance's or a part's ray: valid already, and no instances (one level of
/// instancing).
pub(in crate::scene) struct Own;

impl Scope for Whole {
    const CHECKS: bool = true;
    #[inline(always)]
    fn beside_tree<const ANY_HIT: bool, F: HitFilter + UserCalls>(
        scene: &CommittedScene,
        ray: &Ray,
        found: Option<Hit>,
        filter: &F,
    ) -> Option<Hit> {
        scene.beside_tree::<ANY_HIT, F>(ray, found, filter)
    }
}

impl Scope for Own {
    const CHECKS: bool = false;
    #[inline(always)]
    fn beside_tree<const ANY_HIT: bool, F: HitFilter + UserCalls>(
        scene: &CommittedScene,
        ray: &Ray,
        found: Option<Hit>,
        filter: &F,
    ) -> Option<Hit> {
        scene.own_beside_tree::<ANY_HIT, F>(ray, found, filter)
    }
}

impl<'a, F: HitFilter + UserCalls, const ANY_HIT: bool, S: Scope> Trace<'a, F, ANY_HIT, S> {
    /// The query of `ray`, keeping the hits `filter` accepts.
    #[inline(always)]
    pub(in crate::scene) fn new(ray: &'a Ray, filter: &'a F) -> Self {
        Trace { ray, filter, scope: std::marker::PhantomData }
    }
}

impl<F: HitFilter + UserCalls, const ANY_HIT: bool, S: Scope> PackedQuery for Trace<'_, F, ANY_HIT, S> {
    type Found = Option<Hit>;
    #[inline(always)]
    fn run<L: Lanes<W>, G: GroupTest<W>, const W: usize>(
        &self,
        lanes: L,
        tree: &KdTree,
        groups: &crate::simd::Packed<G>,
    ) -> Option<Hit> {
        let mut leaves = GroupLeaves::new(lanes, groups, self.ray, self.filter);
        kdtree::traverse::<_, ANY_HIT>(tree, self.ray, &mut leaves);
        leaves.hit
    }
}

impl<F: HitFilter + UserCalls, const ANY_HIT: bool, S: Scope> Query for Trace<'_, F, ANY_HIT, S> {
    type Answer = Option<Hit>;

    #[inline(always)]
    fn is_valid(&self) -> bool {
        !S::CHECKS || self.ray.is_valid()
    }

    #[inline(always)]
    fn miss(&self) -> Option<Hit> {
        None
    }

    #[inline(always)]
    fn scalar<R: PreparedRay>(&self, tree: &KdTree, triangles: &[LeafTriangle]) -> Option<Hit> {
        let mut leaves = ScalarLeaves::<R, F>::filtered(triangles, self.ray, self.filter);
        kdtree::traverse::<_, ANY_HIT>(tree, self.ray, &mut leaves);
        leaves.hit
    }

    #[inline(always)]
    fn parts(&self, tree: &KdTree, level: &PartLevel) -> Option<Hit> {
        level.trace::<ANY_HIT, F>(tree, self.ray, self.filter)
    }

    #[inline(always)]
    fn finish(&self, scene: &CommittedScene, found: Option<Hit>) -> Option<Hit> {
        S::beside_tree::<ANY_HIT, F>(scene, self.ray, found, self.filter)
    }
}

impl CommittedScene {
    /// The closest hit of `ray` over `(tnear, tfar]`, or `None`. Invalid rays (see
    /// [`Ray::is_valid`]) miss. A hit on a quad mesh is reported on its quad (see [`Hit`]).
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.run(&Trace::<_, false>::new(ray, &NoFilter)).map(|hit| self.reported(hit))
    }

    /// True when anything blocks `ray` over `(tnear, tfar]`. Invalid rays are not blocked.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.run(&Trace::<_, true>::new(ray, &NoFilter)).is_some()
    }

    /// The hit recorded on the scene's own primitives (the tree, the outliers and the user
    /// primitives), if any,
    /// among those `filter` accepts, of a valid `ray`: what an instance of the scene, or a
    /// dynamic scene's part, traces.
    #[inline(always)]
    pub(in crate::scene) fn trace_own<const ANY_HIT: bool, F: HitFilter + UserCalls>(
        &self,
        ray: &Ray,
        filter: &F,
    ) -> Option<Hit> {
        self.run(&Trace::<F, ANY_HIT, Own>::new(ray, filter))
    }

    /// `found`, what the tree gave a valid `ray`, or a nearer hit (for `ANY_HIT`, any hit)
    /// among the outliers, the user primitives and then through the instances, among those
    /// `filter` accepts (and, on user primitives, as `filter`'s [`UserCalls`] find them).
    #[inline(always)]
    pub(super) fn beside_tree<const ANY_HIT: bool, F: HitFilter + UserCalls>(
        &self,
        ray: &Ray,
        found: Option<Hit>,
        filter: &F,
    ) -> Option<Hit> {
        let own = self.own_beside_tree::<ANY_HIT, F>(ray, found, filter);
        if self.instances.is_empty() { own } else { self.instances.trace::<ANY_HIT, F>(ray, own, filter) }
    }

    /// [`Self::beside_tree`] without the instances: the outliers and the user primitives.
    #[inline(always)]
    fn own_beside_tree<const ANY_HIT: bool, F: HitFilter + UserCalls>(
        &self,
        ray: &Ray,
        found: Option<Hit>,
        filter: &F,
    ) -> Option<Hit> {
        let own = self.outliers.trace::<ANY_HIT, F>(ray, found, filter);
        if self.user.is_empty() { own } else { self.user.trace::<ANY_HIT, F>(ray, own, filter) }
    }
}
