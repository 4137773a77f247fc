//! Embree's BVH builder API and collision detection, which kdrt does not model: each
//! function fails as the table of `unsupported.rs` says.

use super::boundary::{entry, entry_global};
use super::device::KDRTDevice;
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
