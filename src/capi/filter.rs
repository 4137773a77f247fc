//! Filter functions (Embree's intersection and occlusion filters): per geometry, set with
//! `kdrtSetGeometryIntersectFilterFunction` and `kdrtSetGeometryOccludedFilterFunction`, and
//! through the context (`KDRTIntersectContext::filter`, called in scenes with
//! `KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION`). A query asks them about every hit it finds; a hit
//! whose `valid` they clear is passed over and the traversal goes on in the same call
//! ([`crate::CommittedScene::intersect_filtered`]). The geometry's filter runs first, then the
//! context's. A scene with neither takes the unfiltered path, which costs nothing more.
//!
//! A commit takes each geometry's filters as they are then, with its user pointer
//! ([`Filters`]), and publishes them with the tree ([`SceneCommit`]). A hit on an instanced
//! scene's triangle is offered to that scene's filters, with the ray in its object space and
//! the instance's ID in the context's `instID[0]` while they run, as Embree offers it. A filter
//! that throws ends its query with `KDRT_ERROR_UNKNOWN`, writing nothing (see `callback.rs`).
//!
//! The same per-query object ([`CFilter`]) calls the user geometries' intersect and occluded
//! callbacks (`user_calls.rs`) with the query's context, so a commit with user geometry takes
//! this path even without filters. The hits of built-in triangles report the context's
//! `instID[0]` (a host that instances scenes itself pushes its instance's ID there before it
//! queries), as Embree's do.

use super::convert::{c_hit, core_ray};
use super::locks::user_callback;
use super::memory::Reservation;
use super::types::{
    KDRTFilterFunctionN, KDRTFilterFunctionNArguments, KDRTHit, KDRTHitN, KDRTIntersectContext, KDRTRay, KDRTRayN,
};
use super::user_calls::{self, CallSite, Lane};
use super::user_geometry::UserFunctions;
use crate::geometry::NO_INSTANCE;
use crate::scene::{IdTable, UserCalls, UserPrimitive, UserPrimitives};
use crate::{CommittedScene, Error, Hit, HitFilter, Ray};
use glam::Vec3;
use std::cell::Cell;
use std::ffi::c_void;
use std::ops::Deref;
use std::sync::Arc;

/// `valid` of a hit a filter keeps; a filter clears it to refuse the hit.
const VALID: i32 = -1;

/// One geometry's filters and the user pointer they receive; for an instance, the filters of
/// the instanced scene's commit.
#[derive(Clone, Debug)]
pub(crate) struct GeometryFilters {
    pub(crate) intersect: KDRTFilterFunctionN,
    pub(crate) occluded: KDRTFilterFunctionN,
    pub(crate) user_ptr: *mut c_void,
    /// The instanced scene's commit, whose filters decide on the hits through the instance.
    pub(crate) instanced: Option<Arc<SceneCommit>>,
    /// A user geometry's callbacks.
    pub(crate) user: Option<UserFunctions>,
}

impl GeometryFilters {
    /// True when a hit through this geometry may be offered to a filter, or a query calls the
    /// host for it.
    fn any(&self) -> bool {
        self.intersect.is_some()
            || self.occluded.is_some()
            || self.user.is_some()
            || self.instanced.as_ref().is_some_and(|c| c.filters.any())
    }
}

/// The filters of one commit.
#[derive(Debug, Default)]
pub(crate) struct Filters {
    /// By geometry ID, only the geometries that have a filter (instances: whose scene has one,
    /// or the context's filter).
    by_geometry: IdTable<GeometryFilters>,
    /// Some geometry has an intersection filter, here or in an instanced scene.
    any_intersect: bool,
    /// Some geometry has an occlusion filter, here or in an instanced scene.
    any_occluded: bool,
    /// The scene has `KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION`: a context's filter is called for
    /// hits on its own triangles.
    context_filters: bool,
    /// This scene or an instanced one has `KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION`.
    any_context_filters: bool,
    /// This scene or an instanced one has user geometry, whose callbacks its queries call.
    any_user: bool,
}

// SAFETY: the user pointers are handed back to the user's own callbacks, never dereferenced by
// kdrt; Embree's contract lets filters run on any thread that queries.
unsafe impl Send for Filters {}
// SAFETY: as above; the table is read only.
unsafe impl Sync for Filters {}

impl Filters {
    /// The filters of `geometries` (ID, filters); `context_filters` for a scene with
    /// `KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION`.
    pub(crate) fn new(geometries: impl Iterator<Item = (u32, GeometryFilters)>, context_filters: bool) -> Filters {
        let mut filters = Filters { context_filters, any_context_filters: context_filters, ..Filters::default() };
        for (id, f) in geometries.filter(|(_, f)| f.any()) {
            let instanced = f.instanced.as_ref().map(|c| &c.filters);
            filters.any_intersect |= f.intersect.is_some() || instanced.is_some_and(|i| i.any_intersect);
            filters.any_occluded |= f.occluded.is_some() || instanced.is_some_and(|i| i.any_occluded);
            filters.any_context_filters |= instanced.is_some_and(|i| i.any_context_filters);
            filters.any_user |= f.user.is_some() || instanced.is_some_and(|i| i.any_user);
            filters.by_geometry.insert_at(id, f).expect("IDs of one scene are distinct");
        }
        filters
    }

    /// True when a query of some kind may call a filter or a user geometry's callback.
    fn any(&self) -> bool {
        self.any_intersect || self.any_occluded || self.any_context_filters || self.any_user
    }

    /// True when a query of this kind with `context` has a filter to call.
    fn apply(&self, occlusion: bool, context: *mut KDRTIntersectContext) -> bool {
        let geometry = if occlusion { self.any_occluded } else { self.any_intersect };
        // SAFETY: NULL or readable, the contract of every query.
        geometry || (self.any_context_filters && unsafe { context_filter(context) }.is_some())
    }
}

/// The filter of `context`, if it is not NULL and has one.
///
/// # Safety
/// `context` is NULL or readable.
pub(super) unsafe fn context_filter(context: *mut KDRTIntersectContext) -> KDRTFilterFunctionN {
    // SAFETY: per the contract; `read_unaligned` asks nothing of alignment.
    (!context.is_null()).then(|| unsafe { context.read_unaligned() }.filter).flatten()
}

/// A commit as the queries read it: the tree and the filters taken with it, and the memory
/// monitor's grant of its bytes, given back when the commit is freed. Held inline (the query
/// path reaches the tree with no pointer more than the commit's own); the commits of scenes
/// instancing this one share it whole.
#[derive(Debug, Default)]
pub(crate) struct SceneCommit {
    pub(crate) scene: CommittedScene,
    pub(crate) filters: Filters,
    pub(crate) _memory: Option<Reservation>,
}

impl AsRef<CommittedScene> for SceneCommit {
    fn as_ref(&self) -> &CommittedScene {
        &self.scene
    }
}

impl Deref for SceneCommit {
    type Target = CommittedScene;

    fn deref(&self) -> &CommittedScene {
        &self.scene
    }
}

impl SceneCommit {
    /// The closest hit of the C ray `ray` with this commit's filters and `context`'s, its
    /// `inst_id` the context's for a hit on the scene's own triangles; an error when a filter
    /// or a user geometry's callback threw.
    ///
    /// # Safety
    /// `context` is NULL or readable.
    #[inline]
    pub(crate) unsafe fn intersect(
        &self,
        context: *mut KDRTIntersectContext,
        ray: &KDRTRay,
    ) -> Result<Option<Hit>, Error> {
        // SAFETY: per the contract.
        unsafe { self.intersect_lane(context, ray, Lane::SINGLE) }
    }

    /// [`Self::intersect`] of a packet's lane: the user geometries' callbacks are shown the
    /// packet's width with this lane active.
    ///
    /// # Safety
    /// `context` is NULL or readable.
    #[inline]
    pub(crate) unsafe fn intersect_lane(
        &self,
        context: *mut KDRTIntersectContext,
        ray: &KDRTRay,
        lane: Lane,
    ) -> Result<Option<Hit>, Error> {
        let core = core_ray(ray);
        let filtered = self.filters.apply(false, context);
        if !filtered && !self.filters.any_user {
            // SAFETY: per the contract.
            return Ok(self.scene.intersect(&core).map(|hit| unsafe { in_context(hit, context) }));
        }
        let filter = CFilter::new(self, context, ray, false, lane);
        let hit = match filtered {
            true => self.scene.intersect_filtered(&core, &filter),
            false => self.scene.intersect_calling(&core, &filter),
        };
        // SAFETY: per the contract.
        filter.answer(hit).map(|hit| hit.map(|hit| unsafe { in_context(hit, context) }))
    }

    /// True when something the filters accept blocks the C ray `ray`; an error when a filter
    /// or a user geometry's callback threw.
    ///
    /// # Safety
    /// `context` is NULL or readable.
    #[inline]
    pub(crate) unsafe fn occluded(&self, context: *mut KDRTIntersectContext, ray: &KDRTRay) -> Result<bool, Error> {
        // SAFETY: per the contract.
        unsafe { self.occluded_lane(context, ray, Lane::SINGLE) }
    }

    /// [`Self::occluded`] of a packet's lane, as [`Self::intersect_lane`].
    ///
    /// # Safety
    /// `context` is NULL or readable.
    #[inline]
    pub(crate) unsafe fn occluded_lane(
        &self,
        context: *mut KDRTIntersectContext,
        ray: &KDRTRay,
        lane: Lane,
    ) -> Result<bool, Error> {
        let core = core_ray(ray);
        let filtered = self.filters.apply(true, context);
        if !filtered && !self.filters.any_user {
            return Ok(self.scene.occluded(&core));
        }
        let filter = CFilter::new(self, context, ray, true, lane);
        let blocked = match filtered {
            true => self.scene.occluded_filtered(&core, &filter),
            false => self.scene.occluded_calling(&core, &filter),
        };
        filter.answer(blocked)
    }

    /// True when queries of this kind with `context` call filters or user geometries'
    /// callbacks (packets then go ray by ray).
    pub(crate) fn filtered(&self, occlusion: bool, context: *mut KDRTIntersectContext) -> bool {
        self.filters.any_user || self.filters.apply(occlusion, context)
    }
}

/// `hit` as the C API reports it: a hit on the scene's own triangles gets `context`'s
/// `instID[0]` (the instance a host that instances scenes itself is tracing, or
/// `KDRT_INVALID_GEOMETRY_ID`), as Embree copies the context's instance stack into its hits.
///
/// # Safety
/// `context` is NULL or readable.
#[inline]
pub(crate) unsafe fn in_context(hit: Hit, context: *const KDRTIntersectContext) -> Hit {
    if hit.inst_id != NO_INSTANCE || context.is_null() {
        return hit;
    }
    // SAFETY: non-NULL and readable, per the contract; unaligned reads ask nothing of it.
    let [inst_id] = unsafe { std::ptr::addr_of!((*context).instID).read_unaligned() };
    Hit { inst_id, ..hit }
}

/// The user's filters for one query of the C ray `ray` in `commit`, and the error of the first
/// exception one threw: from then on the query calls no filter and refuses every hit, and its
/// answer is that error.
struct CFilter<'a> {
    commit: &'a SceneCommit,
    context: *mut KDRTIntersectContext,
    ray: &'a KDRTRay,
    occlusion: bool,
    /// The lane of a packet the ray is, as user geometries' callbacks are shown it.
    lane: Lane,
    thrown: Cell<Option<Error>>,
}

impl<'a> CFilter<'a> {
    fn new(
        commit: &'a SceneCommit,
        context: *mut KDRTIntersectContext,
        ray: &'a KDRTRay,
        occlusion: bool,
        lane: Lane,
    ) -> Self {
        CFilter { commit, context, ray, occlusion, lane, thrown: Cell::new(None) }
    }

    /// True once a filter threw.
    fn threw(&self) -> bool {
        let thrown = self.thrown.take();
        let threw = thrown.is_some();
        self.thrown.set(thrown);
        threw
    }

    /// The filters of the scene holding a geometry reached through instance `inst_id`: this
    /// commit's for [`NO_INSTANCE`], else the instanced scene's.
    fn filters_of(&self, inst_id: u32) -> Option<&Filters> {
        if inst_id == NO_INSTANCE {
            return Some(&self.commit.filters);
        }
        let instanced = self.commit.filters.by_geometry.get(inst_id)?.instanced.as_ref()?;
        Some(&instanced.filters)
    }

    /// The user geometry of the primitive `at`, and how its callbacks are called; `None` once a
    /// callback threw, or for a geometry without callbacks.
    fn user_call(&self, at: UserPrimitive) -> Option<(&GeometryFilters, CallSite<'_>)> {
        if self.threw() {
            return None;
        }
        let geometry = self.filters_of(at.inst_id)?.by_geometry.get(at.geom_id)?;
        let (context, lane, thrown) = (self.context, self.lane, &self.thrown);
        Some((geometry, CallSite { context, id: self.ray.id, flags: self.ray.flags, lane, thrown }))
    }

    /// `answer`, or the error of the exception a filter threw meanwhile.
    fn answer<T>(self, answer: T) -> Result<T, Error> {
        self.thrown.into_inner().map_or(Ok(answer), Err)
    }

    /// The filters that decide on `hit` and the ray they are shown: this commit's and the
    /// user's ray, or for a hit through an instance its scene's and the ray in its object space.
    fn for_hit(&self, hit: &Hit) -> (Option<&Filters>, KDRTRay) {
        if hit.inst_id == NO_INSTANCE {
            return (Some(&self.commit.filters), *self.ray);
        }
        let filters =
            self.commit.filters.by_geometry.get(hit.inst_id).and_then(|g| g.instanced.as_ref()).map(|c| &c.filters);
        let ray = match self.commit.scene.instance(hit.inst_id) {
            Some(instance) => {
                let local = instance.object_ray(&core_ray(self.ray));
                let ([org_x, org_y, org_z], [dir_x, dir_y, dir_z]) =
                    (local.origin.to_array(), local.direction.to_array());
                KDRTRay { org_x, org_y, org_z, dir_x, dir_y, dir_z, ..*self.ray }
            }
            None => *self.ray,
        };
        (filters, ray)
    }
}

impl HitFilter for CFilter<'_> {
    fn accept(&self, hit: &mut Hit) -> bool {
        if self.threw() {
            return false;
        }
        let (filters, ray) = self.for_hit(hit);
        let Some(filters) = filters else { return true };
        let geometry = filters.by_geometry.get(hit.geom_id);
        let own = geometry.and_then(|g| if self.occlusion { g.occluded } else { g.intersect });
        // SAFETY: NULL or readable, the contract of every query.
        let context = if filters.context_filters { unsafe { context_filter(self.context) } } else { None };
        if own.is_none() && context.is_none() {
            return true;
        }
        // The ray as the filter sees it, with `tfar` at the hit, as Embree passes it.
        let mut ray = KDRTRay { tfar: hit.t, ..ray };
        // SAFETY: NULL or readable, the contract of every query.
        let mut c_hit = c_hit(&unsafe { in_context(*hit, self.context) });
        let mut valid = VALID;
        let args = KDRTFilterFunctionNArguments {
            valid: &mut valid,
            geometryUserPtr: geometry.map_or(std::ptr::null_mut(), |g| g.user_ptr),
            context: self.context,
            // A packet of one: `RTCRayN` and `RTCHitN` of N = 1 are laid out as a ray and a hit.
            ray: (&mut ray as *mut KDRTRay).cast::<KDRTRayN>(),
            hit: (&mut c_hit as *mut KDRTHit).cast::<KDRTHitN>(),
            N: 1,
        };
        // SAFETY: NULL or writable, the contract of every query.
        let _instance = unsafe { InstanceStack::push(self.context, hit.inst_id) };
        for filter in [own, context].into_iter().flatten() {
            // SAFETY: the user's callback with Embree's arguments, all live for the call.
            if let Err(thrown) = user_callback(|| unsafe { filter(&args) }) {
                self.thrown.set(Some(thrown));
                return false;
            }
            if valid == 0 {
                return false;
            }
        }
        // A filter may change the hit it keeps.
        *hit = Hit {
            ng: Vec3::new(c_hit.Ng_x, c_hit.Ng_y, c_hit.Ng_z),
            u: c_hit.u,
            v: c_hit.v,
            prim_id: c_hit.primID,
            geom_id: c_hit.geomID,
            inst_id: c_hit.instID[0],
            t: ray.tfar,
        };
        true
    }
}

/// The user primitives a query meets are intersected by their geometries' callbacks.
impl UserCalls for CFilter<'_> {
    fn intersect(&self, _: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
        let (geometry, site) = self.user_call(at)?;
        user_calls::intersect(&site, geometry, at, ray)
    }

    fn occluded(&self, _: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> bool {
        self.user_call(at).is_some_and(|(geometry, site)| user_calls::occluded(&site, geometry, at, ray))
    }
}

/// The context's `instID[0]` set to an instance's ID while its scene's filters or callbacks run,
/// as Embree's instance stack sets it, and set back to `KDRT_INVALID_GEOMETRY_ID` on drop.
pub(super) struct InstanceStack(*mut KDRTIntersectContext);

impl InstanceStack {
    /// Pushes `inst_id` onto `context`'s stack; nothing for [`NO_INSTANCE`] or a NULL context.
    ///
    /// # Safety
    /// `context` is NULL or writable until the guard drops.
    pub(super) unsafe fn push(context: *mut KDRTIntersectContext, inst_id: u32) -> Option<InstanceStack> {
        if context.is_null() || inst_id == NO_INSTANCE {
            return None;
        }
        // SAFETY: non-NULL and writable, per the contract; unaligned writes ask nothing of it.
        unsafe { std::ptr::addr_of_mut!((*context).instID).write_unaligned([inst_id]) };
        Some(InstanceStack(context))
    }
}

impl Drop for InstanceStack {
    fn drop(&mut self) {
        // SAFETY: writable until now, per the contract of `push`.
        unsafe { std::ptr::addr_of_mut!((*self.0).instID).write_unaligned([NO_INSTANCE]) };
    }
}
