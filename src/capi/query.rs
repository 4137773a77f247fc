//! Ray queries: `kdrtInitIntersectContext`, `kdrtIntersect1`, `kdrtOccluded1`.

use super::boundary::{entry, entry_global};
use super::convert::write_hit;
use super::enums::*;
use super::scene::KDRTScene;
use super::types::*;
use crate::Error;
use crate::scene::INVALID_GEOMETRY_ID;

/// Resets `context` as Embree's inline function does: incoherent flags, no filter, no
/// instance. NULL is ignored.
///
/// NULL: a NULL `context` is ignored, with no error. Errors: none. Thread safety: thread-safe: it
/// writes only `*context`.
///
/// # Safety
/// `context` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtInitIntersectContext(context: *mut KDRTIntersectContext) {
    let fresh = KDRTIntersectContext {
        flags: RawIntersectContextFlags(KDRT_INTERSECT_CONTEXT_FLAG_INCOHERENT),
        filter: None,
        instID: [INVALID_GEOMETRY_ID; KDRT_MAX_INSTANCE_LEVEL_COUNT],
    };
    entry_global!((), || {
        if !context.is_null() {
            // SAFETY: non-NULL and writable, per the contract.
            unsafe { context.write_unaligned(fresh) }
        }
        Ok(())
    })
}

/// Finds the closest hit of `rayhit->ray` in the committed `scene` over `(tnear, tfar]`. On a
/// hit writes `ray.tfar`, `Ng` (unnormalised `cross(p1 - p0, p2 - p0)`), `u`, `v`, `primID`,
/// `geomID` and `instID[0] = KDRT_INVALID_GEOMETRY_ID`; on a miss writes nothing. Rays with
/// NaN or infinite components, a zero direction, `tnear < 0` or `tnear > tfar` miss. Only
/// geometries with `mask & ray.mask != 0` are hit, and only hits the geometries' intersection
/// filters and, in a scene with `KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION`, `context`'s filter
/// keep. `context` may be NULL. NULL `scene` or `rayhit`, or an uncommitted scene, set an error. Thread-safe
/// for a committed scene.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `rayhit` sets it on the scene's
/// device, writing nothing; a NULL `context` is allowed (no context filter). Errors: on the scene's
/// device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `rayhit`, `KDRT_ERROR_INVALID_OPERATION` for a
/// scene never committed. Thread safety: thread-safe: threads may query one scene at once, also
/// while another thread commits it again (a query sees the previous commit or the new one, whole);
/// filters run on the querying thread, and threads do not share a `context` a filter may see (kdrt
/// writes its `instID[0]` while an instanced scene's filters run).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `context` is NULL or readable; `rayhit` is NULL or
/// points to a writable `KDRTRayHit` (16-byte aligned, as Embree requires).
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersect1(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut KDRTRayHit,
) {
    entry!(scene, (), |s| {
        // SAFETY: NULL or valid and writable, per the contract.
        let rayhit = unsafe { rayhit.as_mut() }.ok_or_else(|| Error::invalid_argument("rayhit is NULL"))?;
        s.with_committed(|c| {
            // SAFETY: `context` is NULL or readable, per the contract.
            if let Some(hit) = unsafe { c.intersect(context, &rayhit.ray) }? {
                write_hit(rayhit, &hit);
            }
            Ok(())
        })?
    })
}

/// Tests whether anything blocks `ray` in the committed `scene` over `(tnear, tfar]`; if so
/// sets `ray->tfar = -inf` and touches nothing else, otherwise writes nothing. Same rules for
/// invalid rays, masks, NULL arguments and threads as [`kdrtIntersect1`].
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `ray` sets it on the scene's device,
/// writing nothing; a NULL `context` is allowed (no context filter). Errors: on the scene's device,
/// `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `ray`, `KDRT_ERROR_INVALID_OPERATION` for a scene never
/// committed. Thread safety: thread-safe, as `kdrtIntersect1` (threads may query one scene at once,
/// also while it is committed again; they do not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `context` is NULL or readable; `ray` is NULL or
/// points to a writable `KDRTRay`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccluded1(scene: KDRTScene, context: *mut KDRTIntersectContext, ray: *mut KDRTRay) {
    entry!(scene, (), |s| {
        // SAFETY: NULL or valid and writable, per the contract.
        let ray = unsafe { ray.as_mut() }.ok_or_else(|| Error::invalid_argument("ray is NULL"))?;
        // SAFETY: `context` is NULL or readable, per the contract.
        if s.with_committed(|c| unsafe { c.occluded(context, ray) })?? {
            ray.tfar = f32::NEG_INFINITY;
        }
        Ok(())
    })
}
