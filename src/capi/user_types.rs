//! The C-facing structs and callback types of user geometry (Embree's
//! `RTCBoundsFunctionArguments`, `RTCIntersectFunctionNArguments`,
//! `RTCOccludedFunctionNArguments` and their functions), with their exact layouts.
//! Field names follow Embree's, hence the lint allowance.
#![allow(non_snake_case, missing_docs)]

use super::types::{KDRTBounds, KDRTIntersectContext, KDRTRayHitN, KDRTRayN};
use std::ffi::c_void;

/// Arguments of a user geometry's bounds callback (Embree's `RTCBoundsFunctionArguments`): the
/// geometry's user pointer, the primitive, the time step (always 0: one time step) and the box
/// to write.
#[repr(C)]
pub struct KDRTBoundsFunctionArguments {
    pub geometryUserPtr: *mut c_void,
    pub primID: u32,
    pub timeStep: u32,
    pub bounds_o: *mut KDRTBounds,
}

/// Arguments of a user geometry's intersect callback (Embree's
/// `RTCIntersectFunctionNArguments`): `N` rays with their hits in SOA layout, lane `i` to be
/// intersected when `valid[i] == -1`. The pointer kdrt passes is the one
/// `kdrtFilterIntersection` must be given.
#[repr(C)]
pub struct KDRTIntersectFunctionNArguments {
    pub valid: *mut i32,
    pub geometryUserPtr: *mut c_void,
    pub primID: u32,
    pub context: *mut KDRTIntersectContext,
    pub rayhit: *mut KDRTRayHitN,
    pub N: u32,
    pub geomID: u32,
}

/// Arguments of a user geometry's occluded callback (Embree's
/// `RTCOccludedFunctionNArguments`): as the intersect callback's, with rays only. The pointer
/// kdrt passes is the one `kdrtFilterOcclusion` must be given.
#[repr(C)]
pub struct KDRTOccludedFunctionNArguments {
    pub valid: *mut i32,
    pub geometryUserPtr: *mut c_void,
    pub primID: u32,
    pub context: *mut KDRTIntersectContext,
    pub ray: *mut KDRTRayN,
    pub N: u32,
    pub geomID: u32,
}

/// A user geometry's bounds callback (Embree's `RTCBoundsFunction`).
pub type KDRTBoundsFunction = Option<unsafe extern "C-unwind" fn(args: *const KDRTBoundsFunctionArguments)>;
/// A user geometry's intersect callback (Embree's `RTCIntersectFunctionN`).
pub type KDRTIntersectFunctionN = Option<unsafe extern "C-unwind" fn(args: *const KDRTIntersectFunctionNArguments)>;
/// A user geometry's occluded callback (Embree's `RTCOccludedFunctionN`).
pub type KDRTOccludedFunctionN = Option<unsafe extern "C-unwind" fn(args: *const KDRTOccludedFunctionNArguments)>;

const _: () = {
    use std::mem::{offset_of, size_of};
    assert!(size_of::<KDRTBoundsFunctionArguments>() == 24);
    assert!(offset_of!(KDRTBoundsFunctionArguments, timeStep) == 12);
    assert!(offset_of!(KDRTBoundsFunctionArguments, bounds_o) == 16);
    assert!(size_of::<KDRTIntersectFunctionNArguments>() == 48);
    assert!(offset_of!(KDRTIntersectFunctionNArguments, context) == 24);
    assert!(offset_of!(KDRTIntersectFunctionNArguments, rayhit) == 32);
    assert!(offset_of!(KDRTIntersectFunctionNArguments, N) == 40);
    assert!(offset_of!(KDRTIntersectFunctionNArguments, geomID) == 44);
    assert!(size_of::<KDRTOccludedFunctionNArguments>() == 48);
    assert!(offset_of!(KDRTOccludedFunctionNArguments, ray) == 32);
    assert!(offset_of!(KDRTOccludedFunctionNArguments, geomID) == 44);
};
