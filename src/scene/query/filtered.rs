//! Queries whose hits a filter decides on (Embree's intersection and occlusion filters):
//! [`super::trace::Trace`] with a filter asked about each triangle once ([`Once`]).

use super::super::quads::Reported;
use super::trace::Trace;
use crate::geometry::{Hit, HitFilter, Ray};
use crate::scene::user::Unfiltered;
use crate::scene::{CommittedScene, UserCalls, UserPrimitive, UserPrimitives};
use std::cell::RefCell;

impl CommittedScene {
    /// [`Self::intersect`] keeping only the hits `filter` accepts (Embree's intersection
    /// filters): every hit the traversal finds nearer than the closest accepted so far is
    /// offered to it, and a refused one is passed over, the traversal going on in the same
    /// call. Each triangle is offered once per query (a kd-tree references a triangle from
    /// every leaf it crosses; a repeat gets the first answer). The answer is the closest
    /// accepted hit, as the filter left it. A hit on a quad mesh is offered as a hit on its
    /// quad (each half of the quad once).
    pub fn intersect_filtered(&self, ray: &Ray, filter: &(impl HitFilter + UserCalls)) -> Option<Hit> {
        self.run(&Trace::<_, false>::new(ray, &Once::new(&Reported { scene: self, filter })))
    }

    /// [`Self::occluded`] counting only the hits `filter` accepts (Embree's occlusion filters):
    /// the hits found are offered to it in traversal order until it accepts one, each triangle
    /// once.
    pub fn occluded_filtered(&self, ray: &Ray, filter: &(impl HitFilter + UserCalls)) -> bool {
        self.run(&Trace::<_, true>::new(ray, &Once::new(&Reported { scene: self, filter }))).is_some()
    }

    /// [`Self::intersect`] with the user primitives intersected by `calls` (the C layer's
    /// calls of the host's functions) instead of by the primitives themselves; no hit is
    /// filtered. A hit on a quad mesh is reported on its quad, as by [`Self::intersect`].
    pub fn intersect_calling(&self, ray: &Ray, calls: &impl UserCalls) -> Option<Hit> {
        self.run(&Trace::<_, false>::new(ray, &Unfiltered(calls))).map(|hit| self.reported(hit))
    }

    /// [`Self::occluded`] with the user primitives tested by `calls`, as
    /// [`Self::intersect_calling`].
    pub fn occluded_calling(&self, ray: &Ray, calls: &impl UserCalls) -> bool {
        self.run(&Trace::<_, true>::new(ray, &Unfiltered(calls))).is_some()
    }
}

/// A triangle's `(instID, geomID, primID)` and the hit it was kept as (`None` when refused).
type Answer = ((u32, u32, u32), Option<Hit>);

/// A filter that is asked about each triangle once per query: a triangle met again (from
/// another leaf that references it) gets the answer, and the hit, of the first time. It is
/// asked before the hit is mapped to its quad ([`Reported`]), so the two halves of a quad are
/// two triangles here.
struct Once<'a, F> {
    filter: &'a F,
    /// The answer about each triangle offered so far.
    answers: RefCell<Vec<Answer>>,
}

impl<'a, F: HitFilter + UserCalls> Once<'a, F> {
    fn new(filter: &'a F) -> Self {
        Once { filter, answers: RefCell::new(Vec::new()) }
    }
}

impl<F: HitFilter + UserCalls> HitFilter for Once<'_, F> {
    fn accept(&self, hit: &mut Hit) -> bool {
        let key = (hit.inst_id, hit.geom_id, hit.prim_id);
        if let Some((_, answer)) = self.answers.borrow().iter().find(|(k, _)| *k == key) {
            return match answer {
                Some(kept) => {
                    *hit = *kept;
                    true
                }
                None => false,
            };
        }
        let kept = self.filter.accept(hit);
        self.answers.borrow_mut().push((key, kept.then_some(*hit)));
        kept
    }
}

/// User primitives are asked through the filter's own calls, once per query already (the user
/// level's own rule).
impl<F: UserCalls> UserCalls for Once<'_, F> {
    fn intersect(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
        self.filter.intersect(primitives, at, ray)
    }

    fn occluded(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> bool {
        self.filter.occluded(primitives, at, ray)
    }
}
