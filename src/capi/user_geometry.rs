//! User geometry (`KDRT_GEOMETRY_TYPE_USER`, Embree's `RTC_GEOMETRY_TYPE_USER`): primitives
//! the host defines by a count and three callbacks. The count is taken by
//! `kdrtCommitGeometry`; the callbacks and the geometry's user pointer by each scene commit,
//! which calls the bounds callback for every primitive ([`HostPrimitives`], the core's
//! [`UserPrimitives`]) and builds the user level's tree over the boxes. Queries call the
//! intersect and occluded callbacks (`user_calls.rs`).

use super::boundary::entry;
use super::geometry::{KDRTGeometry, KDRTGeometryTy};
use super::locks::{lock, user_callback};
use super::types::KDRTBounds;
use super::user_types::*;
use crate::scene::UserPrimitives;
use crate::{Aabb, Error};
use glam::Vec3;
use std::ffi::c_void;

/// A user geometry's callbacks, as a scene commit takes them.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct UserFunctions {
    pub(crate) bounds: KDRTBoundsFunction,
    pub(crate) intersect: KDRTIntersectFunctionN,
    pub(crate) occluded: KDRTOccludedFunctionN,
}

/// A user geometry's primitive count and callbacks, as last set.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct UserSettings {
    pub(crate) count: u32,
    pub(crate) functions: UserFunctions,
}

/// A user geometry as one scene commit reads it: its count, bounds callback and user pointer.
pub(crate) struct HostPrimitives {
    count: u32,
    bounds: KDRTBoundsFunction,
    user_ptr: *mut c_void,
}

// SAFETY: the user pointer is handed back to the host's own bounds callback, never dereferenced
// by kdrt; Embree's contract lets that callback run on any thread that commits.
unsafe impl Send for HostPrimitives {}
// SAFETY: as above; nothing here changes after it is made.
unsafe impl Sync for HostPrimitives {}

impl HostPrimitives {
    /// `count` primitives whose boxes `bounds` gives, with `user_ptr` passed to it.
    pub(crate) fn new(count: u32, bounds: KDRTBoundsFunction, user_ptr: *mut c_void) -> Self {
        HostPrimitives { count, bounds, user_ptr }
    }
}

impl UserPrimitives for HostPrimitives {
    /// The count; none without a bounds callback (no box, no primitive).
    fn count(&self) -> u32 {
        if self.bounds.is_some() { self.count } else { 0 }
    }

    /// The box the host's callback writes: a box it leaves unwritten is empty, and left out.
    fn bounds(&self, prim_id: u32) -> Result<Aabb, Error> {
        let Some(bounds) = self.bounds else { return Ok(Aabb::EMPTY) };
        let (inf, neg_inf) = (f32::INFINITY, f32::NEG_INFINITY);
        let mut b = KDRTBounds { lower_x: inf, lower_y: inf, lower_z: inf, upper_x: neg_inf, ..KDRTBounds::default() };
        (b.upper_y, b.upper_z) = (neg_inf, neg_inf);
        let args = KDRTBoundsFunctionArguments {
            geometryUserPtr: self.user_ptr,
            primID: prim_id,
            timeStep: 0,
            bounds_o: &mut b,
        };
        // SAFETY: the host's callback with Embree's arguments, live for the call.
        user_callback(|| unsafe { bounds(&args) })?;
        Ok(Aabb::new(Vec3::new(b.lower_x, b.lower_y, b.lower_z), Vec3::new(b.upper_x, b.upper_y, b.upper_z)))
    }
}

/// Runs `change` on the settings of the user geometry `g`; an invalid-operation error when it
/// is of another type.
fn with_user(g: &KDRTGeometryTy, change: impl FnOnce(&mut UserSettings)) -> Result<(), Error> {
    let mut state = lock(&g.state);
    let settings =
        state.user.as_mut().ok_or_else(|| Error::invalid_operation("the geometry is not a user geometry"))?;
    change(settings);
    Ok(())
}

/// Sets the number of primitives of the user geometry `geometry` (Embree's
/// `rtcSetGeometryUserPrimitiveCount`; 0 at first), taken by the next `kdrtCommitGeometry`.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: `KDRT_ERROR_INVALID_OPERATION` on
/// the geometry's device when it is not a user geometry. Thread safety: thread-safe: the
/// geometry's lock orders it with other calls on the geometry.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryUserPrimitiveCount(geometry: KDRTGeometry, userPrimitiveCount: u32) {
    entry!(geometry, (), |g| with_user(g, |u| u.count = userPrimitiveCount))
}

/// Sets the bounds callback of the user geometry `geometry` (Embree's
/// `rtcSetGeometryBoundsFunction`). Every scene commit calls it for each primitive, on the
/// committing thread, with the geometry's user pointer (`userPtr` is not used, as in Embree); a
/// primitive whose box is not finite (a coordinate at 1.844e18 or beyond, or NaN) or not
/// ordered (a lower coordinate above the upper) is left out, and a flat or point-like box is
/// kept. Without one the geometry has no primitives.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `bounds` removes the callback, and
/// `userPtr` is never read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the geometry's device when
/// it is not a user geometry. Thread safety: thread-safe: the geometry's lock orders it with other
/// calls on the geometry; the scene commits after it call the new callback, with no kdrt lock held.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `bounds` is NULL or a function with the
/// `KDRTBoundsFunction` signature, callable from any thread that commits.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryBoundsFunction(
    geometry: KDRTGeometry,
    bounds: KDRTBoundsFunction,
    userPtr: *mut c_void,
) {
    let _ = userPtr;
    entry!(geometry, (), |g| with_user(g, |u| u.functions.bounds = bounds))
}

/// Sets the intersect callback of the user geometry `geometry` (Embree's
/// `rtcSetGeometryIntersectFunction`), from the next commit of its scenes on. A closest-hit
/// query calls it once per primitive whose box its ray meets (and whose geometry's mask meets
/// the ray's), with one active lane: `N = 1` for single rays and streams, the packet's width
/// for `kdrtIntersect4/8/16`. The ray is in the space of the scene holding the geometry (an
/// instanced scene's object space, with the instance's ID in `context->instID[0]`), its `tfar`
/// at the nearest hit found so far; the callback records a hit by lowering `tfar` and writing
/// the whole hit (`Ng`, `u`, `v`, `primID`, `geomID`, `instID`), and may ask the geometry's and
/// the context's filters with `kdrtFilterIntersection`. A NULL callback hits nothing.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `intersect` removes the callback.
/// Errors: `KDRT_ERROR_INVALID_OPERATION` on the geometry's device when it is not a user geometry.
/// Thread safety: thread-safe: the geometry's lock orders it with other calls on the geometry; the
/// callback runs on the querying threads with no kdrt lock held, and may query again.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `intersect` is NULL or a function with the
/// `KDRTIntersectFunctionN` signature, callable from any thread that queries.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryIntersectFunction(
    geometry: KDRTGeometry,
    intersect: KDRTIntersectFunctionN,
) {
    entry!(geometry, (), |g| with_user(g, |u| u.functions.intersect = intersect))
}

/// Sets the occluded callback of the user geometry `geometry` (Embree's
/// `rtcSetGeometryOccludedFunction`), called by occlusion queries as
/// [`kdrtSetGeometryIntersectFunction`]'s callback is by closest-hit ones; the callback marks
/// its ray blocked by setting `tfar = -inf` (any negative `tfar` counts), and may ask the
/// filters with `kdrtFilterOcclusion`. A NULL callback blocks nothing.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `occluded` removes the callback.
/// Errors: `KDRT_ERROR_INVALID_OPERATION` on the geometry's device when it is not a user geometry.
/// Thread safety: thread-safe: the geometry's lock orders it with other calls on the geometry; the
/// callback runs on the querying threads with no kdrt lock held, and may query again.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `occluded` is NULL or a function with the
/// `KDRTOccludedFunctionN` signature, callable from any thread that queries.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryOccludedFunction(
    geometry: KDRTGeometry,
    occluded: KDRTOccludedFunctionN,
) {
    entry!(geometry, (), |g| with_user(g, |u| u.functions.occluded = occluded))
}
