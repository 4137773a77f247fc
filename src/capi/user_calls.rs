//! Calling a user geometry's intersect and occluded callbacks for one primitive of one query,
//! and the filters those callbacks may ask (`kdrtFilterIntersection`, `kdrtFilterOcclusion`).
//!
//! The callback gets the query's ray as lane `i` of a packet of `N` in Embree's SOA layout (a
//! single ray or a stream's ray: `N = 1`; a packet's lane: the packet's width, the other lanes
//! inactive), in a copy the query reads back: the callback's hit is its `tfar` and hit fields
//! (Embree's documentation does not promise the caller's own memory). The context is the
//! caller's own pointer, with the instance's ID in `instID[0]` while the callback runs for a
//! primitive of an instanced scene.
//!
//! As in Embree, the arguments kdrt passes are followed by a field of its own: where
//! `kdrtFilterIntersection` finds the geometry's filters and the query's error slot. A filter
//! that throws there ends the query with `KDRT_ERROR_UNKNOWN`, as a throwing callback does.

use super::boundary::entry_global;
use super::filter::{GeometryFilters, InstanceStack, context_filter};
use super::locks::user_callback;
use super::types::{KDRTFilterFunctionN, KDRTFilterFunctionNArguments, KDRTIntersectContext, KDRTRayHitN, KDRTRayN};
use super::user_types::{KDRTIntersectFunctionNArguments, KDRTOccludedFunctionNArguments};
use crate::scene::{INVALID_GEOMETRY_ID, UserPrimitive};
use crate::{Error, Hit, Ray};
use glam::Vec3;
use std::cell::Cell;

/// Components of a ray in Embree's SOA layout (`RTCRayN`): origin x, y, z, `tnear`, direction
/// x, y, z, time, `tfar`, mask, id, flags, each `N` wide.
const RAY_COMPONENTS: usize = 12;
/// Components of a hit after them (`RTCHitN` with one instance level): `Ng` x, y, z, `u`, `v`,
/// `primID`, `geomID`, `instID`.
const HIT_COMPONENTS: usize = 8;
/// Where the ray's components are.
const ORG: usize = 0;
const TNEAR: usize = 3;
const DIR: usize = 4;
const TIME: usize = 7;
const TFAR: usize = 8;
const MASK: usize = 9;
const ID: usize = 10;
const FLAGS: usize = 11;
/// Where the hit's components are, counted from the first after the ray's.
const NG: usize = 0;
const U: usize = 3;
const V: usize = 4;
const PRIM_ID: usize = 5;
const GEOM_ID: usize = 6;
const INST_ID: usize = 7;
/// The widest packet a callback is shown.
const MAX_WIDTH: usize = 16;
/// `valid` of an active lane.
const ACTIVE: i32 = -1;

/// Where a query's ray sits in the packet its callbacks are shown: lane `lane` of `width`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lane {
    pub(crate) width: u32,
    pub(crate) lane: u32,
}

impl Lane {
    /// A packet of one: single rays and the rays of streams.
    pub(crate) const SINGLE: Lane = Lane { width: 1, lane: 0 };
}

/// One query's side of its calls: the caller's context, the C ray's `id` and `flags` (the core
/// ray has the rest), its lane, and where the error of a callback that threw goes.
pub(crate) struct CallSite<'a> {
    pub(crate) context: *mut KDRTIntersectContext,
    pub(crate) id: u32,
    pub(crate) flags: u32,
    pub(crate) lane: Lane,
    pub(crate) thrown: &'a Cell<Option<Error>>,
}

/// A packet of rays with their hits in SOA layout, aligned as Embree's widest packet is.
#[repr(C, align(64))]
struct Soa {
    words: [u32; (RAY_COMPONENTS + HIT_COMPONENTS) * MAX_WIDTH],
    lane: Lane,
}

impl Soa {
    /// The packet of `site`'s shape with `ray` in its lane, its hit fields those of no hit.
    fn new(site: &CallSite<'_>, ray: &Ray) -> Soa {
        let mut soa = Soa { words: [0; (RAY_COMPONENTS + HIT_COMPONENTS) * MAX_WIDTH], lane: site.lane };
        let (o, d) = (ray.origin, ray.direction);
        let floats = [(ORG, o.x), (ORG + 1, o.y), (ORG + 2, o.z), (TNEAR, ray.tnear), (DIR, d.x), (DIR + 1, d.y)];
        let floats = floats.into_iter().chain([(DIR + 2, d.z), (TIME, ray.reserved), (TFAR, ray.tfar)]);
        for (component, value) in floats {
            soa.set(component, value.to_bits());
        }
        for (component, value) in [(MASK, ray.mask), (ID, site.id), (FLAGS, site.flags)] {
            soa.set(component, value);
        }
        for component in [PRIM_ID, GEOM_ID, INST_ID] {
            soa.set(RAY_COMPONENTS + component, INVALID_GEOMETRY_ID);
        }
        soa
    }

    fn at(&self, component: usize) -> usize {
        component * self.lane.width as usize + self.lane.lane as usize
    }

    fn set(&mut self, component: usize, value: u32) {
        let at = self.at(component);
        self.words[at] = value;
    }

    fn get(&self, component: usize) -> u32 {
        self.words[self.at(component)]
    }

    fn float(&self, component: usize) -> f32 {
        f32::from_bits(self.get(component))
    }

    /// The hit the callback wrote, when it recorded one nearer than `tfar` (or at `tfar`,
    /// writing a geometry ID).
    fn hit(&self, tfar: f32) -> Option<Hit> {
        let (t, hit) = (self.float(TFAR), |component| self.get(RAY_COMPONENTS + component));
        let recorded = t < tfar || (t == tfar && hit(GEOM_ID) != INVALID_GEOMETRY_ID);
        let ng = Vec3::from_array([NG, NG + 1, NG + 2].map(|c| f32::from_bits(hit(c))));
        let (u, v) = (f32::from_bits(hit(U)), f32::from_bits(hit(V)));
        recorded.then(|| Hit { ng, u, v, prim_id: hit(PRIM_ID), geom_id: hit(GEOM_ID), inst_id: hit(INST_ID), t })
    }
}

/// The `valid` array of a packet whose only active lane is `lane`'s.
#[repr(C, align(64))]
struct Valid([i32; MAX_WIDTH]);

impl Valid {
    fn of(lane: Lane) -> Valid {
        let mut valid = Valid([0; MAX_WIDTH]);
        valid.0[lane.lane as usize] = ACTIVE;
        valid
    }
}

/// What kdrt passes a callback: Embree's arguments `A`, then what `kdrtFilterIntersection`
/// and `kdrtFilterOcclusion` read (where Embree keeps the geometry).
#[repr(C)]
struct WithTail<'a, A> {
    args: A,
    tail: *const Tail<'a>,
}

/// The geometry whose callback runs, and the query's error slot.
struct Tail<'a> {
    geometry: &'a GeometryFilters,
    thrown: &'a Cell<Option<Error>>,
}

/// Calls `call` (a call of the host's function with `tail` behind its arguments) while the
/// context shows instance `inst_id`; false when it threw (its error then in the slot) or a
/// filter it asked threw.
fn call_host(site: &CallSite<'_>, inst_id: u32, call: impl FnOnce()) -> bool {
    // SAFETY: the context is NULL or writable, the contract of every query.
    let _instance = unsafe { InstanceStack::push(site.context, inst_id) };
    if let Err(thrown) = user_callback(call) {
        site.thrown.set(Some(thrown));
        return false;
    }
    let thrown = site.thrown.take();
    let clean = thrown.is_none();
    site.thrown.set(thrown);
    clean
}

/// The hit of `ray` on the user primitive `at` of `geometry` through its intersect callback,
/// called as `site` says; `None` for no hit, no callback, or a callback that threw.
pub(crate) fn intersect(site: &CallSite<'_>, geometry: &GeometryFilters, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
    let function = geometry.user?.intersect?;
    let (mut soa, mut valid) = (Soa::new(site, ray), Valid::of(site.lane));
    let tail = Tail { geometry, thrown: site.thrown };
    let call = WithTail {
        args: KDRTIntersectFunctionNArguments {
            valid: valid.0.as_mut_ptr(),
            geometryUserPtr: geometry.user_ptr,
            primID: at.prim_id,
            context: site.context,
            rayhit: soa.words.as_mut_ptr().cast::<KDRTRayHitN>(),
            N: site.lane.width,
            geomID: at.geom_id,
        },
        tail: &tail,
    };
    let args = std::ptr::addr_of!(call).cast::<KDRTIntersectFunctionNArguments>();
    // SAFETY: the host's callback with Embree's arguments (and kdrt's tail), all live for the call.
    let clean = call_host(site, at.inst_id, || unsafe { function(args) });
    clean.then(|| soa.hit(ray.tfar)).flatten()
}

/// True when the occluded callback of `geometry` says its user primitive `at` blocks `ray`
/// (a negative `tfar` after the call, as Embree reads it); false for no callback, or one that
/// threw.
pub(crate) fn occluded(site: &CallSite<'_>, geometry: &GeometryFilters, at: UserPrimitive, ray: &Ray) -> bool {
    let Some(function) = geometry.user.and_then(|u| u.occluded) else { return false };
    let (mut soa, mut valid) = (Soa::new(site, ray), Valid::of(site.lane));
    let tail = Tail { geometry, thrown: site.thrown };
    let call = WithTail {
        args: KDRTOccludedFunctionNArguments {
            valid: valid.0.as_mut_ptr(),
            geometryUserPtr: geometry.user_ptr,
            primID: at.prim_id,
            context: site.context,
            ray: soa.words.as_mut_ptr().cast::<KDRTRayN>(),
            N: site.lane.width,
            geomID: at.geom_id,
        },
        tail: &tail,
    };
    let args = std::ptr::addr_of!(call).cast::<KDRTOccludedFunctionNArguments>();
    // SAFETY: the host's callback with Embree's arguments (and kdrt's tail), all live for the call.
    call_host(site, at.inst_id, || unsafe { function(args) }) && soa.float(TFAR) < 0.0
}

/// Calls the geometry's filter `own`, then the context's, with `filter_args`, as Embree's
/// `rtcFilterIntersection` does (the second even when the first refused; the answer is what
/// they leave in `valid`). A filter that throws refuses every lane and ends the query.
///
/// # Safety
/// `tail` is kdrt's tail of a live call; `context` is NULL or readable; `filter_args` is NULL
/// or points to live filter arguments.
unsafe fn run_filters(
    tail: &Tail<'_>,
    own: KDRTFilterFunctionN,
    context: *mut KDRTIntersectContext,
    filter_args: *const KDRTFilterFunctionNArguments,
) -> Result<(), Error> {
    if filter_args.is_null() {
        return Err(Error::invalid_argument("filterArgs is NULL"));
    }
    // SAFETY: per the contract.
    let filters = [own, unsafe { context_filter(context) }];
    for filter in filters.into_iter().flatten() {
        // SAFETY: the host's filter with the arguments its callback made, per the contract.
        if let Err(thrown) = user_callback(|| unsafe { filter(filter_args) }) {
            // SAFETY: the arguments are live, and `valid` holds `N` ints (Embree's contract).
            unsafe {
                let args = &*filter_args;
                (0..args.N as usize).for_each(|i| args.valid.add(i).write(0));
            }
            tail.thrown.set(Some(thrown));
            return Ok(());
        }
    }
    Ok(())
}

/// kdrt's tail behind the arguments at `args`, which must be what kdrt passed a callback.
///
/// # Safety
/// `args` is NULL or the arguments pointer of a callback kdrt is running.
unsafe fn tail_of<'a, A>(args: *const A) -> Result<&'a Tail<'a>, Error> {
    if args.is_null() {
        return Err(Error::invalid_argument("args is NULL"));
    }
    // SAFETY: per the contract, `args` is the start of a live `WithTail<A>`, whose tail lives
    // as long as the call.
    Ok(unsafe { &*(*args.cast::<WithTail<'a, A>>()).tail })
}

/// Asks the geometry's intersection filter and then the context's about the hit a user
/// geometry's intersect callback found (Embree's `rtcFilterIntersection`), from inside that
/// callback: `filterArgs` as the callback made them (its `valid`, the ray with `tfar` at the
/// hit, the candidate hit, `N`); the answer is what the filters leave in `valid` (-1: kept).
/// The context's filter runs whenever the context has one, whatever the scene's flags, and
/// after the geometry's even when that refused, as in Embree; no hit is copied and no `tfar`
/// changed: the callback records a kept hit itself.
///
/// NULL: a NULL `args` or `filterArgs` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and calls nothing. Errors: none besides the
/// NULL case; a filter that throws refuses every lane and ends the query with
/// `KDRT_ERROR_UNKNOWN` on the scene's device. Thread safety: thread-safe: it runs on the querying
/// thread, inside the callback, with no kdrt lock held.
///
/// # Safety
/// `args` is NULL or the very pointer kdrt passed the running intersect callback (kdrt keeps
/// its own field behind the arguments, as Embree does); `filterArgs` is NULL or points to live
/// filter arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtFilterIntersection(
    args: *const KDRTIntersectFunctionNArguments,
    filterArgs: *const KDRTFilterFunctionNArguments,
) {
    entry_global!((), || {
        // SAFETY: per the contract.
        let tail = unsafe { tail_of(args) }?;
        // SAFETY: `args` is live (per the contract), its context NULL or readable.
        unsafe { run_filters(tail, tail.geometry.intersect, (*args).context, filterArgs) }
    })
}

/// [`kdrtFilterIntersection`] from inside an occluded callback (Embree's
/// `rtcFilterOcclusion`): the geometry's occlusion filter, then the context's; a lane they
/// leave at -1 is a blocking hit, which the callback marks with `tfar = -inf`.
///
/// NULL: a NULL `args` or `filterArgs` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and calls nothing. Errors: none besides the
/// NULL case; a filter that throws refuses every lane and ends the query with
/// `KDRT_ERROR_UNKNOWN` on the scene's device. Thread safety: thread-safe: it runs on the querying
/// thread, inside the callback, with no kdrt lock held.
///
/// # Safety
/// `args` is NULL or the very pointer kdrt passed the running occluded callback; `filterArgs` is
/// NULL or points to live filter arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtFilterOcclusion(
    args: *const KDRTOccludedFunctionNArguments,
    filterArgs: *const KDRTFilterFunctionNArguments,
) {
    entry_global!((), || {
        // SAFETY: per the contract.
        let tail = unsafe { tail_of(args) }?;
        // SAFETY: `args` is live (per the contract), its context NULL or readable.
        unsafe { run_filters(tail, tail.geometry.occluded, (*args).context, filterArgs) }
    })
}
