//! The functions of Embree 3 that kdrt does not model (the BVH builder, point queries,
//! collision, user geometry, subdivision surfaces, curves): each has its `kdrt` twin with
//! Embree's signature, which
//! fails with `KDRT_ERROR_INVALID_OPERATION` and a message naming what is not supported,
//! reported to the device of its handle argument (or, with none, the thread's error), and
//! returns its default. A program written for Embree links and runs up to the first such call,
//! and learns there exactly why it cannot go on.
//!
//! The argument types these functions name but kdrt never reads are declared opaque.

use super::boundary::{entry, entry_global};
use super::device::KDRTDevice;
use super::enums::RawSubdivisionMode;
use super::geometry::KDRTGeometry;
use super::scene::KDRTScene;
use super::types::KDRTFilterFunctionNArguments;
use crate::Error;
use std::ffi::c_void;

/// A BVH of the builder API (Embree's `RTCBVHTy`).
pub struct KDRTBVHTy {
    _private: [u8; 0],
}

/// The builder API's per-thread allocator (Embree's `RTCThreadLocalAllocatorTy`).
pub struct KDRTThreadLocalAllocatorTy {
    _private: [u8; 0],
}

/// Arguments of the builder API (Embree's `RTCBuildArguments`).
pub struct KDRTBuildArguments {
    _private: [u8; 0],
}

/// Arguments of a user geometry's intersect callback (Embree's `RTCIntersectFunctionNArguments`).
pub struct KDRTIntersectFunctionNArguments {
    _private: [u8; 0],
}

/// Arguments of a user geometry's occluded callback (Embree's `RTCOccludedFunctionNArguments`).
pub struct KDRTOccludedFunctionNArguments {
    _private: [u8; 0],
}

/// Arguments of a user geometry's bounds callback (Embree's `RTCBoundsFunctionArguments`).
pub struct KDRTBoundsFunctionArguments {
    _private: [u8; 0],
}

/// Arguments of a displacement callback (Embree's `RTCDisplacementFunctionNArguments`).
pub struct KDRTDisplacementFunctionNArguments {
    _private: [u8; 0],
}

/// A point query (Embree's `RTCPointQuery`).
pub struct KDRTPointQuery {
    _private: [u8; 0],
}

/// Four point queries (Embree's `RTCPointQuery4`).
pub struct KDRTPointQuery4 {
    _private: [u8; 0],
}

/// Eight point queries (Embree's `RTCPointQuery8`).
pub struct KDRTPointQuery8 {
    _private: [u8; 0],
}

/// Sixteen point queries (Embree's `RTCPointQuery16`).
pub struct KDRTPointQuery16 {
    _private: [u8; 0],
}

/// A point query's context (Embree's `RTCPointQueryContext`).
pub struct KDRTPointQueryContext {
    _private: [u8; 0],
}

/// Arguments of a point-query callback (Embree's `RTCPointQueryFunctionArguments`).
pub struct KDRTPointQueryFunctionArguments {
    _private: [u8; 0],
}

/// One collision (Embree's `RTCCollision`).
pub struct KDRTCollision {
    _private: [u8; 0],
}

/// Handle to a BVH of the builder API (Embree's `RTCBVH`); kdrt never makes one.
pub type KDRTBVH = *mut KDRTBVHTy;
/// The builder API's allocator handle (Embree's `RTCThreadLocalAllocator`).
pub type KDRTThreadLocalAllocator = *mut KDRTThreadLocalAllocatorTy;
/// A collision callback (Embree's `RTCCollideFunc`).
pub type KDRTCollideFunc =
    Option<unsafe extern "C" fn(userPtr: *mut c_void, collisions: *mut KDRTCollision, num_collisions: u32)>;
/// A point-query callback (Embree's `RTCPointQueryFunction`).
pub type KDRTPointQueryFunction = Option<unsafe extern "C" fn(args: *mut KDRTPointQueryFunctionArguments) -> bool>;
/// A user geometry's bounds callback (Embree's `RTCBoundsFunction`).
pub type KDRTBoundsFunction = Option<unsafe extern "C" fn(args: *const KDRTBoundsFunctionArguments)>;
/// A user geometry's intersect callback (Embree's `RTCIntersectFunctionN`).
pub type KDRTIntersectFunctionN = Option<unsafe extern "C" fn(args: *const KDRTIntersectFunctionNArguments)>;
/// A user geometry's occluded callback (Embree's `RTCOccludedFunctionN`).
pub type KDRTOccludedFunctionN = Option<unsafe extern "C" fn(args: *const KDRTOccludedFunctionNArguments)>;
/// A displacement callback (Embree's `RTCDisplacementFunctionN`).
pub type KDRTDisplacementFunctionN = Option<unsafe extern "C" fn(args: *const KDRTDisplacementFunctionNArguments)>;

/// `reject!(handle, why, default)`: reports `why` as `KDRT_ERROR_INVALID_OPERATION` to the
/// device of `handle` (a NULL handle is refused as every function refuses it) and returns
/// `default`.
macro_rules! reject {
    ($handle:expr, $why:expr, $default:expr) => {
        entry!($handle, $default, |_| Err(Error::invalid_operation($why)))
    };
}

/// `reject_global!(why, default)`: [`reject!`] for a function with no handle: the report goes
/// to the thread's error.
macro_rules! reject_global {
    ($why:expr, $default:expr $(,)?) => {
        entry_global!($default, || Err(Error::invalid_operation($why)))
    };
}

/// Embree's `rtcNewBVH`: kdrt does not model the BVH builder API, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that and returns `NULL`.
///
/// # Safety
/// `device` is NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtNewBVH(device: KDRTDevice) -> KDRTBVH {
    reject!(device, "kdrt does not model the BVH builder API", std::ptr::null_mut())
}

/// Embree's `rtcRetainBVH`: kdrt does not model the BVH builder API, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtRetainBVH(bvh: KDRTBVH) {
    let _ = (bvh,);
    reject_global!("kdrt does not model the BVH builder API", ())
}

/// Embree's `rtcReleaseBVH`: kdrt does not model the BVH builder API, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtReleaseBVH(bvh: KDRTBVH) {
    let _ = (bvh,);
    reject_global!("kdrt does not model the BVH builder API", ())
}

/// Embree's `rtcMakeStaticBVH`: kdrt does not model the BVH builder API, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtMakeStaticBVH(bvh: KDRTBVH) {
    let _ = (bvh,);
    reject_global!("kdrt does not model the BVH builder API", ())
}

/// Embree's `rtcBuildBVH`: kdrt does not model the BVH builder API, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that and returns `NULL`.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtBuildBVH(args: *const KDRTBuildArguments) -> *mut c_void {
    let _ = (args,);
    reject_global!("kdrt does not model the BVH builder API", std::ptr::null_mut())
}

/// Embree's `rtcThreadLocalAlloc`: kdrt does not model the BVH builder API, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that and returns `NULL`.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtThreadLocalAlloc(
    allocator: KDRTThreadLocalAllocator,
    bytes: usize,
    align: usize,
) -> *mut c_void {
    let _ = (allocator, bytes, align);
    reject_global!("kdrt does not model the BVH builder API", std::ptr::null_mut())
}

/// Embree's `rtcCollide`: kdrt does not model collision detection, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `scene0` is NULL or a live handle; `scene1`, `callback`, `userPtr` are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtCollide(
    scene0: KDRTScene,
    scene1: KDRTScene,
    callback: KDRTCollideFunc,
    userPtr: *mut c_void,
) {
    let _ = (scene1, callback, userPtr);
    reject!(scene0, "kdrt does not model collision detection", ())
}

/// Embree's `rtcPointQuery`: kdrt does not model point queries, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that and returns `false`.
///
/// # Safety
/// `scene` is NULL or a live handle; `query`, `context`, `queryFunc`, `userPtr` are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtPointQuery(
    scene: KDRTScene,
    query: *mut KDRTPointQuery,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut c_void,
) -> bool {
    let _ = (query, context, queryFunc, userPtr);
    reject!(scene, "kdrt does not model point queries", false)
}

/// Embree's `rtcPointQuery4`: kdrt does not model point queries, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that and returns `false`.
///
/// # Safety
/// `scene` is NULL or a live handle; `valid`, `query`, `context`, `queryFunc`, `userPtr` are not
/// read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtPointQuery4(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery4,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    let _ = (valid, query, context, queryFunc, userPtr);
    reject!(scene, "kdrt does not model point queries", false)
}

/// Embree's `rtcPointQuery8`: kdrt does not model point queries, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that and returns `false`.
///
/// # Safety
/// `scene` is NULL or a live handle; `valid`, `query`, `context`, `queryFunc`, `userPtr` are not
/// read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtPointQuery8(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery8,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    let _ = (valid, query, context, queryFunc, userPtr);
    reject!(scene, "kdrt does not model point queries", false)
}

/// Embree's `rtcPointQuery16`: kdrt does not model point queries, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that and returns `false`.
///
/// # Safety
/// `scene` is NULL or a live handle; `valid`, `query`, `context`, `queryFunc`, `userPtr` are not
/// read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtPointQuery16(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery16,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    let _ = (valid, query, context, queryFunc, userPtr);
    reject!(scene, "kdrt does not model point queries", false)
}

/// Embree's `rtcSetGeometryPointQueryFunction`: kdrt does not model point queries, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `pointQuery` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryPointQueryFunction(geometry: KDRTGeometry, pointQuery: KDRTPointQueryFunction) {
    let _ = (pointQuery,);
    reject!(geometry, "kdrt does not model point queries", ())
}

/// Embree's `rtcFilterIntersection`: kdrt does not model user geometry (no intersect callback to
/// call this from), so it fails with `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtFilterIntersection(
    args: *const KDRTIntersectFunctionNArguments,
    filterArgs: *const KDRTFilterFunctionNArguments,
) {
    let _ = (args, filterArgs);
    reject_global!("kdrt does not model user geometry (no intersect callback to call this from)", (),)
}

/// Embree's `rtcFilterOcclusion`: kdrt does not model user geometry (no occluded callback to call
/// this from), so it fails with `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtFilterOcclusion(
    args: *const KDRTOccludedFunctionNArguments,
    filterArgs: *const KDRTFilterFunctionNArguments,
) {
    let _ = (args, filterArgs);
    reject_global!("kdrt does not model user geometry (no occluded callback to call this from)", (),)
}

/// Embree's `rtcSetGeometryUserPrimitiveCount`: kdrt does not model user geometry, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `userPrimitiveCount` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryUserPrimitiveCount(geometry: KDRTGeometry, userPrimitiveCount: u32) {
    let _ = (userPrimitiveCount,);
    reject!(geometry, "kdrt does not model user geometry", ())
}

/// Embree's `rtcSetGeometryBoundsFunction`: kdrt does not model user geometry, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `bounds`, `userPtr` are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryBoundsFunction(
    geometry: KDRTGeometry,
    bounds: KDRTBoundsFunction,
    userPtr: *mut c_void,
) {
    let _ = (bounds, userPtr);
    reject!(geometry, "kdrt does not model user geometry", ())
}

/// Embree's `rtcSetGeometryIntersectFunction`: kdrt does not model user geometry, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `intersect` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryIntersectFunction(geometry: KDRTGeometry, intersect: KDRTIntersectFunctionN) {
    let _ = (intersect,);
    reject!(geometry, "kdrt does not model user geometry", ())
}

/// Embree's `rtcSetGeometryOccludedFunction`: kdrt does not model user geometry, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `occluded` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryOccludedFunction(geometry: KDRTGeometry, occluded: KDRTOccludedFunctionN) {
    let _ = (occluded,);
    reject!(geometry, "kdrt does not model user geometry", ())
}

/// Embree's `rtcSetGeometryDisplacementFunction`: kdrt does not model subdivision surfaces, so it
/// fails with `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `displacement` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryDisplacementFunction(
    geometry: KDRTGeometry,
    displacement: KDRTDisplacementFunctionN,
) {
    let _ = (displacement,);
    reject!(geometry, "kdrt does not model subdivision surfaces", ())
}

/// Embree's `rtcSetGeometryTessellationRate`: kdrt does not model subdivision surfaces and curves,
/// so it fails with `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `tessellationRate` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryTessellationRate(geometry: KDRTGeometry, tessellationRate: f32) {
    let _ = (tessellationRate,);
    reject!(geometry, "kdrt does not model subdivision surfaces and curves", ())
}

/// Embree's `rtcSetGeometryTopologyCount`: kdrt does not model subdivision surfaces, so it fails
/// with `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `topologyCount` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryTopologyCount(geometry: KDRTGeometry, topologyCount: u32) {
    let _ = (topologyCount,);
    reject!(geometry, "kdrt does not model subdivision surfaces", ())
}

/// Embree's `rtcSetGeometrySubdivisionMode`: kdrt does not model subdivision surfaces, so it fails
/// with `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `topologyID`, `mode` are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometrySubdivisionMode(
    geometry: KDRTGeometry,
    topologyID: u32,
    mode: RawSubdivisionMode,
) {
    let _ = (topologyID, mode);
    reject!(geometry, "kdrt does not model subdivision surfaces", ())
}

/// Embree's `rtcSetGeometryVertexAttributeTopology`: kdrt does not model subdivision surfaces, so
/// it fails with `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `vertexAttributeID`, `topologyID` are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryVertexAttributeTopology(
    geometry: KDRTGeometry,
    vertexAttributeID: u32,
    topologyID: u32,
) {
    let _ = (vertexAttributeID, topologyID);
    reject!(geometry, "kdrt does not model subdivision surfaces", ())
}

/// Embree's `rtcGetGeometryFirstHalfEdge`: kdrt does not model subdivision surfaces (half edges),
/// so it fails with `KDRT_ERROR_INVALID_OPERATION` naming that and returns `u32::MAX`.
///
/// # Safety
/// `geometry` is NULL or a live handle; `faceID` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetGeometryFirstHalfEdge(geometry: KDRTGeometry, faceID: u32) -> u32 {
    let _ = (faceID,);
    reject!(geometry, "kdrt does not model subdivision surfaces (half edges)", u32::MAX)
}

/// Embree's `rtcGetGeometryFace`: kdrt does not model subdivision surfaces (half edges), so it
/// fails with `KDRT_ERROR_INVALID_OPERATION` naming that and returns `u32::MAX`.
///
/// # Safety
/// `geometry` is NULL or a live handle; `edgeID` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetGeometryFace(geometry: KDRTGeometry, edgeID: u32) -> u32 {
    let _ = (edgeID,);
    reject!(geometry, "kdrt does not model subdivision surfaces (half edges)", u32::MAX)
}

/// Embree's `rtcGetGeometryNextHalfEdge`: kdrt does not model subdivision surfaces (half edges), so
/// it fails with `KDRT_ERROR_INVALID_OPERATION` naming that and returns `u32::MAX`.
///
/// # Safety
/// `geometry` is NULL or a live handle; `edgeID` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetGeometryNextHalfEdge(geometry: KDRTGeometry, edgeID: u32) -> u32 {
    let _ = (edgeID,);
    reject!(geometry, "kdrt does not model subdivision surfaces (half edges)", u32::MAX)
}

/// Embree's `rtcGetGeometryPreviousHalfEdge`: kdrt does not model subdivision surfaces (half
/// edges), so it fails with `KDRT_ERROR_INVALID_OPERATION` naming that and returns `u32::MAX`.
///
/// # Safety
/// `geometry` is NULL or a live handle; `edgeID` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetGeometryPreviousHalfEdge(geometry: KDRTGeometry, edgeID: u32) -> u32 {
    let _ = (edgeID,);
    reject!(geometry, "kdrt does not model subdivision surfaces (half edges)", u32::MAX)
}

/// Embree's `rtcGetGeometryOppositeHalfEdge`: kdrt does not model subdivision surfaces (half
/// edges), so it fails with `KDRT_ERROR_INVALID_OPERATION` naming that and returns `u32::MAX`.
///
/// # Safety
/// `geometry` is NULL or a live handle; `topologyID`, `edgeID` are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetGeometryOppositeHalfEdge(geometry: KDRTGeometry, topologyID: u32, edgeID: u32) -> u32 {
    let _ = (topologyID, edgeID);
    reject!(geometry, "kdrt does not model subdivision surfaces (half edges)", u32::MAX)
}

/// Embree's `rtcSetGeometryMaxRadiusScale`: kdrt does not model curves and points, so it fails with
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// # Safety
/// `geometry` is NULL or a live handle; `maxRadiusScale` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetGeometryMaxRadiusScale(geometry: KDRTGeometry, maxRadiusScale: f32) {
    let _ = (maxRadiusScale,);
    reject!(geometry, "kdrt does not model curves and points", ())
}
