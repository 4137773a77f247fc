//! Embree's user geometry, subdivision surfaces and curves, which kdrt does not model: each
//! function fails as the table of `unsupported.rs` says.

use super::boundary::{entry, entry_global};
use super::enums::RawSubdivisionMode;
use super::geometry::KDRTGeometry;
use super::types::KDRTFilterFunctionNArguments;
use super::unsupported::*;
use super::unsupported::{Unmodelled, unsupported};
use std::ffi::c_void;

/// Embree's `rtcFilterIntersection`, of user geometry (no intersect callback to call this from),
/// which kdrt does not model. NULL: any argument may be NULL: none is read. Errors:
/// `KDRT_ERROR_INVALID_OPERATION` on the thread's error (`kdrtGetDeviceError(NULL)`), always.
/// Thread safety: thread-safe.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtFilterIntersection(
    args: *const KDRTIntersectFunctionNArguments,
    filterArgs: *const KDRTFilterFunctionNArguments,
) {
    unsupported!(IntersectCallback, (), unread args, filterArgs)
}

/// Embree's `rtcFilterOcclusion`, of user geometry (no occluded callback to call this from), which
/// kdrt does not model. NULL: any argument may be NULL: none is read. Errors:
/// `KDRT_ERROR_INVALID_OPERATION` on the thread's error (`kdrtGetDeviceError(NULL)`), always.
/// Thread safety: thread-safe.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtFilterOcclusion(
    args: *const KDRTOccludedFunctionNArguments,
    filterArgs: *const KDRTFilterFunctionNArguments,
) {
    unsupported!(OccludedCallback, (), unread args, filterArgs)
}

/// Embree's `rtcSetGeometryUserPrimitiveCount`, of user geometry, which kdrt does not model. NULL:
/// a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other
/// arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `geometry`,
/// always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryUserPrimitiveCount(geometry: KDRTGeometry, userPrimitiveCount: u32) {
    unsupported!(UserGeometry, (), report to geometry, unread userPrimitiveCount)
}

/// Embree's `rtcSetGeometryBoundsFunction`, of user geometry, which kdrt does not model. NULL: a
/// NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other
/// arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `geometry`,
/// always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryBoundsFunction(
    geometry: KDRTGeometry,
    bounds: KDRTBoundsFunction,
    userPtr: *mut c_void,
) {
    unsupported!(UserGeometry, (), report to geometry, unread bounds, userPtr)
}

/// Embree's `rtcSetGeometryIntersectFunction`, of user geometry, which kdrt does not model. NULL: a
/// NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other
/// arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `geometry`,
/// always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryIntersectFunction(
    geometry: KDRTGeometry,
    intersect: KDRTIntersectFunctionN,
) {
    unsupported!(UserGeometry, (), report to geometry, unread intersect)
}

/// Embree's `rtcSetGeometryOccludedFunction`, of user geometry, which kdrt does not model. NULL: a
/// NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other
/// arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `geometry`,
/// always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryOccludedFunction(
    geometry: KDRTGeometry,
    occluded: KDRTOccludedFunctionN,
) {
    unsupported!(UserGeometry, (), report to geometry, unread occluded)
}

/// Embree's `rtcSetGeometryDisplacementFunction`, of subdivision surfaces, which kdrt does not
/// model. NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead;
/// the other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of
/// `geometry`, always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryDisplacementFunction(
    geometry: KDRTGeometry,
    displacement: KDRTDisplacementFunctionN,
) {
    unsupported!(Subdivision, (), report to geometry, unread displacement)
}

/// Embree's `rtcSetGeometryTessellationRate`, of subdivision surfaces and curves, which kdrt does
/// not model. NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// instead; the other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device
/// of `geometry`, always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryTessellationRate(geometry: KDRTGeometry, tessellationRate: f32) {
    unsupported!(Tessellation, (), report to geometry, unread tessellationRate)
}

/// Embree's `rtcSetGeometryTopologyCount`, of subdivision surfaces, which kdrt does not model.
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the
/// other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of
/// `geometry`, always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryTopologyCount(geometry: KDRTGeometry, topologyCount: u32) {
    unsupported!(Subdivision, (), report to geometry, unread topologyCount)
}

/// Embree's `rtcSetGeometrySubdivisionMode`, of subdivision surfaces, which kdrt does not model.
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the
/// other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of
/// `geometry`, always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometrySubdivisionMode(
    geometry: KDRTGeometry,
    topologyID: u32,
    mode: RawSubdivisionMode,
) {
    unsupported!(Subdivision, (), report to geometry, unread topologyID, mode)
}

/// Embree's `rtcSetGeometryVertexAttributeTopology`, of subdivision surfaces, which kdrt does not
/// model. NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead;
/// the other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of
/// `geometry`, always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryVertexAttributeTopology(
    geometry: KDRTGeometry,
    vertexAttributeID: u32,
    topologyID: u32,
) {
    unsupported!(Subdivision, (), report to geometry, unread vertexAttributeID, topologyID)
}

/// Embree's `rtcGetGeometryFirstHalfEdge`, of subdivision surfaces (half edges), which kdrt does
/// not model. NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// instead; the other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device
/// of `geometry`, always and returns `UINT32_MAX`. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryFirstHalfEdge(geometry: KDRTGeometry, faceID: u32) -> u32 {
    unsupported!(HalfEdges, u32::MAX, report to geometry, unread faceID)
}

/// Embree's `rtcGetGeometryFace`, of subdivision surfaces (half edges), which kdrt does not model.
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the
/// other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of
/// `geometry`, always and returns `UINT32_MAX`. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryFace(geometry: KDRTGeometry, edgeID: u32) -> u32 {
    unsupported!(HalfEdges, u32::MAX, report to geometry, unread edgeID)
}

/// Embree's `rtcGetGeometryNextHalfEdge`, of subdivision surfaces (half edges), which kdrt does not
/// model. NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead;
/// the other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of
/// `geometry`, always and returns `UINT32_MAX`. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryNextHalfEdge(geometry: KDRTGeometry, edgeID: u32) -> u32 {
    unsupported!(HalfEdges, u32::MAX, report to geometry, unread edgeID)
}

/// Embree's `rtcGetGeometryPreviousHalfEdge`, of subdivision surfaces (half edges), which kdrt does
/// not model. NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// instead; the other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device
/// of `geometry`, always and returns `UINT32_MAX`. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryPreviousHalfEdge(geometry: KDRTGeometry, edgeID: u32) -> u32 {
    unsupported!(HalfEdges, u32::MAX, report to geometry, unread edgeID)
}

/// Embree's `rtcGetGeometryOppositeHalfEdge`, of subdivision surfaces (half edges), which kdrt does
/// not model. NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// instead; the other arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device
/// of `geometry`, always and returns `UINT32_MAX`. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryOppositeHalfEdge(
    geometry: KDRTGeometry,
    topologyID: u32,
    edgeID: u32,
) -> u32 {
    unsupported!(HalfEdges, u32::MAX, report to geometry, unread topologyID, edgeID)
}

/// Embree's `rtcSetGeometryMaxRadiusScale`, of curves and points, which kdrt does not model. NULL:
/// a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other
/// arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `geometry`,
/// always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryMaxRadiusScale(geometry: KDRTGeometry, maxRadiusScale: f32) {
    unsupported!(CurvesAndPoints, (), report to geometry, unread maxRadiusScale)
}
