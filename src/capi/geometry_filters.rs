//! Setting a geometry's intersection and occlusion filters (Embree's
//! `rtcSetGeometryIntersectFilterFunction`, `rtcSetGeometryOccludedFilterFunction`), which a
//! scene commit takes with the geometry (`filter.rs` calls them).

use super::boundary::entry;
use super::geometry::KDRTGeometry;
use super::locks::lock;
use super::types::KDRTFilterFunctionN;

/// Sets the filter called with each hit a closest-hit query finds on `geometry` (Embree's
/// `rtcSetGeometryIntersectFilterFunction`; NULL removes it), from the next commit of its
/// scenes on. The filter gets the hit as a packet of one (`N = 1`: the ray with `tfar` at the
/// hit, the hit, the geometry's user pointer, the query's context); clearing `valid[0]` refuses
/// the hit, and the query goes on as if it were not there. A kept hit is reported as the filter
/// left it.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and sets nothing; a NULL `filter` removes the
/// filter. Errors: none besides the NULL case. Thread safety: thread-safe: the geometry's lock
/// orders it with other calls on the geometry; the scene commits after it take the new filter, and
/// queries of earlier commits go on calling the one those took.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `filter` is NULL or a function with the
/// `KDRTFilterFunctionN` signature, callable from any thread that queries.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryIntersectFilterFunction(
    geometry: KDRTGeometry,
    filter: KDRTFilterFunctionN,
) {
    entry!(geometry, (), |g| {
        lock(&g.state).intersect_filter = filter;
        Ok(())
    })
}

/// [`kdrtSetGeometryIntersectFilterFunction`] for occlusion queries (Embree's
/// `rtcSetGeometryOccludedFilterFunction`): a hit the filter keeps blocks the ray.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and sets nothing; a NULL `filter` removes the
/// filter. Errors: none besides the NULL case. Thread safety: thread-safe: the geometry's lock
/// orders it with other calls on the geometry; the scene commits after it take the new filter, and
/// queries of earlier commits go on calling the one those took.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `filter` is NULL or a function with the
/// `KDRTFilterFunctionN` signature, callable from any thread that queries.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryOccludedFilterFunction(
    geometry: KDRTGeometry,
    filter: KDRTFilterFunctionN,
) {
    entry!(geometry, (), |g| {
        lock(&g.state).occluded_filter = filter;
        Ok(())
    })
}
