//! Embree's subdivision surfaces and curves, which kdrt does not model: each function fails as
//! the table of `unsupported.rs` says.

use super::boundary::entry;
use super::enums::RawSubdivisionMode;
use super::geometry::KDRTGeometry;
use super::unsupported::*;
use super::unsupported::{Unmodelled, unsupported};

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
