//! Filter functions (Embree's intersection and occlusion filters): per geometry, set with
//! `kdrtSetGeometryIntersectFilterFunction` and `kdrtSetGeometryOccludedFilterFunction`, and
//! through the context (`KDRTIntersectContext::filter`, called in scenes with
//! `KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION`). A query asks them about every hit it finds; a hit
//! whose `valid` they clear is passed over and the traversal goes on in the same call
//! ([`crate::CommittedScene::intersect_filtered`]). The geometry's filter runs first, then the
//! context's. A scene with neither takes the unfiltered path, which costs nothing more.
//!
//! A commit takes each geometry's filters as they are then, with its user pointer
//! ([`Filters`]), and publishes them with the tree ([`SceneCommit`]).

use super::convert::{c_hit, core_ray};
use super::memory::Reservation;
use super::types::{
    KDRTFilterFunctionN, KDRTFilterFunctionNArguments, KDRTHit, KDRTHitN, KDRTIntersectContext, KDRTRay, KDRTRayN,
};
use crate::scene::IdTable;
use crate::{CommittedScene, Hit, HitFilter};
use glam::Vec3;
use std::ffi::c_void;
use std::ops::Deref;

/// `valid` of a hit a filter keeps; a filter clears it to refuse the hit.
const VALID: i32 = -1;

/// One geometry's filters and the user pointer they receive.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GeometryFilters {
    pub(crate) intersect: KDRTFilterFunctionN,
    pub(crate) occluded: KDRTFilterFunctionN,
    pub(crate) user_ptr: *mut c_void,
}

/// The filters of one commit.
#[derive(Debug, Default)]
pub(crate) struct Filters {
    /// By geometry ID, only the geometries that have a filter.
    by_geometry: IdTable<GeometryFilters>,
    any_intersect: bool,
    any_occluded: bool,
    /// The scene has `KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION`: a context's filter is called.
    context_filters: bool,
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
        let mut filters = Filters { context_filters, ..Filters::default() };
        for (id, f) in geometries.filter(|(_, f)| f.intersect.is_some() || f.occluded.is_some()) {
            filters.any_intersect |= f.intersect.is_some();
            filters.any_occluded |= f.occluded.is_some();
            filters.by_geometry.insert_at(id, f).expect("IDs of one scene are distinct");
        }
        filters
    }

    /// True when a query of this kind with `context` has a filter to call.
    fn apply(&self, occlusion: bool, context: *mut KDRTIntersectContext) -> bool {
        let geometry = if occlusion { self.any_occluded } else { self.any_intersect };
        // SAFETY: NULL or readable, the contract of every query.
        geometry || (self.context_filters && unsafe { context_filter(context) }.is_some())
    }
}

/// The filter of `context`, if it is not NULL and has one.
///
/// # Safety
/// `context` is NULL or readable.
unsafe fn context_filter(context: *mut KDRTIntersectContext) -> KDRTFilterFunctionN {
    // SAFETY: per the contract; `read_unaligned` asks nothing of alignment.
    (!context.is_null()).then(|| unsafe { context.read_unaligned() }.filter).flatten()
}

/// A commit as the queries read it: the tree and the filters taken with it, and the memory
/// monitor's grant of its bytes, given back when the commit is freed.
#[derive(Debug, Default)]
pub(crate) struct SceneCommit {
    pub(crate) scene: CommittedScene,
    pub(crate) filters: Filters,
    pub(crate) _memory: Option<Reservation>,
}

impl Deref for SceneCommit {
    type Target = CommittedScene;

    fn deref(&self) -> &CommittedScene {
        &self.scene
    }
}

impl SceneCommit {
    /// The closest hit of the C ray `ray` with this commit's filters and `context`'s.
    ///
    /// # Safety
    /// `context` is NULL or readable.
    #[inline]
    pub(crate) unsafe fn intersect(&self, context: *mut KDRTIntersectContext, ray: &KDRTRay) -> Option<Hit> {
        let core = core_ray(ray);
        if !self.filters.apply(false, context) {
            return self.scene.intersect(&core);
        }
        self.scene.intersect_filtered(&core, &CFilter { filters: &self.filters, context, ray, occlusion: false })
    }

    /// True when something the filters accept blocks the C ray `ray`.
    ///
    /// # Safety
    /// `context` is NULL or readable.
    #[inline]
    pub(crate) unsafe fn occluded(&self, context: *mut KDRTIntersectContext, ray: &KDRTRay) -> bool {
        let core = core_ray(ray);
        if !self.filters.apply(true, context) {
            return self.scene.occluded(&core);
        }
        self.scene.occluded_filtered(&core, &CFilter { filters: &self.filters, context, ray, occlusion: true })
    }

    /// True when queries of this kind with `context` call filters (packets then go ray by ray).
    pub(crate) fn filtered(&self, occlusion: bool, context: *mut KDRTIntersectContext) -> bool {
        self.filters.apply(occlusion, context)
    }
}

/// The user's filters for one query of the C ray `ray`.
struct CFilter<'a> {
    filters: &'a Filters,
    context: *mut KDRTIntersectContext,
    ray: &'a KDRTRay,
    occlusion: bool,
}

impl HitFilter for CFilter<'_> {
    fn accept(&self, hit: &mut Hit) -> bool {
        let geometry = self.filters.by_geometry.get(hit.geom_id).copied();
        let own = geometry.and_then(|g| if self.occlusion { g.occluded } else { g.intersect });
        // SAFETY: NULL or readable, the contract of every query.
        let context = if self.filters.context_filters { unsafe { context_filter(self.context) } } else { None };
        if own.is_none() && context.is_none() {
            return true;
        }
        // The ray as the filter sees it: the user's, with `tfar` at the hit, as Embree passes it.
        let mut ray = KDRTRay { tfar: hit.t, ..*self.ray };
        let mut c_hit = c_hit(hit);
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
        for filter in [own, context].into_iter().flatten() {
            // SAFETY: the user's callback with Embree's arguments, all live for the call.
            unsafe { filter(&args) };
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
            t: ray.tfar,
        };
        true
    }
}
