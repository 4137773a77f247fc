//! Embree's BVH builder API, collision detection and point queries, which kdrt does not model:
//! each function fails as the table of `unsupported.rs` says.

use super::boundary::{entry, entry_global};
use super::device::KDRTDevice;
use super::geometry::KDRTGeometry;
use super::scene::KDRTScene;
use super::unsupported::*;
use super::unsupported::{Unmodelled, unsupported};
use std::ffi::c_void;

/// Embree's `rtcNewBVH`, of the BVH builder API, which kdrt does not model. NULL: a NULL `device`
/// sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other arguments are not
/// read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `device`, always and returns NULL.
/// Thread safety: thread-safe.
///
/// # Safety
/// `device` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtNewBVH(device: KDRTDevice) -> KDRTBVH {
    unsupported!(BvhBuilder, std::ptr::null_mut(), report to device)
}

/// Embree's `rtcRetainBVH`, of the BVH builder API, which kdrt does not model. NULL: any argument
/// may be NULL: none is read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the thread's error
/// (`kdrtGetDeviceError(NULL)`), always. Thread safety: thread-safe.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtRetainBVH(bvh: KDRTBVH) {
    unsupported!(BvhBuilder, (), unread bvh)
}

/// Embree's `rtcReleaseBVH`, of the BVH builder API, which kdrt does not model. NULL: any argument
/// may be NULL: none is read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the thread's error
/// (`kdrtGetDeviceError(NULL)`), always. Thread safety: thread-safe.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtReleaseBVH(bvh: KDRTBVH) {
    unsupported!(BvhBuilder, (), unread bvh)
}

/// Embree's `rtcMakeStaticBVH`, of the BVH builder API, which kdrt does not model. NULL: any
/// argument may be NULL: none is read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the thread's error
/// (`kdrtGetDeviceError(NULL)`), always. Thread safety: thread-safe.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtMakeStaticBVH(bvh: KDRTBVH) {
    unsupported!(BvhBuilder, (), unread bvh)
}

/// Embree's `rtcBuildBVH`, of the BVH builder API, which kdrt does not model. NULL: any argument
/// may be NULL: none is read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the thread's error
/// (`kdrtGetDeviceError(NULL)`), always and returns NULL. Thread safety: thread-safe.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtBuildBVH(args: *const KDRTBuildArguments) -> *mut c_void {
    unsupported!(BvhBuilder, std::ptr::null_mut(), unread args)
}

/// Embree's `rtcThreadLocalAlloc`, of the BVH builder API, which kdrt does not model. NULL: any
/// argument may be NULL: none is read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the thread's error
/// (`kdrtGetDeviceError(NULL)`), always and returns NULL. Thread safety: thread-safe.
///
/// # Safety
/// Any arguments: none is read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtThreadLocalAlloc(
    allocator: KDRTThreadLocalAllocator,
    bytes: usize,
    align: usize,
) -> *mut c_void {
    unsupported!(BvhBuilder, std::ptr::null_mut(), unread allocator, bytes, align)
}

/// Embree's `rtcCollide`, of collision detection, which kdrt does not model. NULL: a NULL `scene0`
/// sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other arguments are not
/// read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `scene0`, always. Thread safety:
/// thread-safe.
///
/// # Safety
/// `scene0` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtCollide(
    scene0: KDRTScene,
    scene1: KDRTScene,
    callback: KDRTCollideFunc,
    userPtr: *mut c_void,
) {
    unsupported!(Collision, (), report to scene0, unread scene1, callback, userPtr)
}

/// Embree's `rtcPointQuery`, of point queries, which kdrt does not model. NULL: a NULL `scene` sets
/// `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other arguments are not read.
/// Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `scene`, always and returns `false`.
/// Thread safety: thread-safe.
///
/// # Safety
/// `scene` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtPointQuery(
    scene: KDRTScene,
    query: *mut KDRTPointQuery,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut c_void,
) -> bool {
    unsupported!(PointQueries, false, report to scene, unread query, context, queryFunc, userPtr)
}

/// Embree's `rtcPointQuery4`, of point queries, which kdrt does not model. NULL: a NULL `scene`
/// sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other arguments are not
/// read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `scene`, always and returns
/// `false`. Thread safety: thread-safe.
///
/// # Safety
/// `scene` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtPointQuery4(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery4,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    unsupported!(PointQueries, false, report to scene, unread valid, query, context, queryFunc, userPtr)
}

/// Embree's `rtcPointQuery8`, of point queries, which kdrt does not model. NULL: a NULL `scene`
/// sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other arguments are not
/// read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `scene`, always and returns
/// `false`. Thread safety: thread-safe.
///
/// # Safety
/// `scene` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtPointQuery8(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery8,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    unsupported!(PointQueries, false, report to scene, unread valid, query, context, queryFunc, userPtr)
}

/// Embree's `rtcPointQuery16`, of point queries, which kdrt does not model. NULL: a NULL `scene`
/// sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other arguments are not
/// read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `scene`, always and returns
/// `false`. Thread safety: thread-safe.
///
/// # Safety
/// `scene` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtPointQuery16(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery16,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    unsupported!(PointQueries, false, report to scene, unread valid, query, context, queryFunc, userPtr)
}

/// Embree's `rtcSetGeometryPointQueryFunction`, of point queries, which kdrt does not model. NULL:
/// a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error instead; the other
/// arguments are not read. Errors: `KDRT_ERROR_INVALID_OPERATION` on the device of `geometry`,
/// always. Thread safety: thread-safe.
///
/// # Safety
/// `geometry` is NULL or a live handle; the other arguments are not read.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryPointQueryFunction(
    geometry: KDRTGeometry,
    pointQuery: KDRTPointQueryFunction,
) {
    unsupported!(PointQueries, (), report to geometry, unread pointQuery)
}
