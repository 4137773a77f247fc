//! The C-facing structs: Embree 3's rays, hits, packets, contexts, point queries and bounds, renamed, with
//! their exact layouts, and the callback types (the enums are in `enums.rs`).
//! Field names follow Embree's (`Ng_x`, `primID`), hence the lint allowance.
#![allow(non_snake_case, non_camel_case_types, missing_docs)]

use super::enums::{KDRTError, RawIntersectContextFlags};
use std::ffi::{c_char, c_void};

/// Embree's `RTC_MAX_INSTANCE_LEVEL_COUNT` in the Debian build: one instance level.
pub const KDRT_MAX_INSTANCE_LEVEL_COUNT: usize = 1;

/// The ID no geometry has (Embree's `RTC_INVALID_GEOMETRY_ID`): `geomID` of a ray that hit
/// nothing, and what a failed attach returns.
pub const KDRT_INVALID_GEOMETRY_ID: u32 = u32::MAX;
const _: () = assert!(KDRT_INVALID_GEOMETRY_ID == crate::scene::INVALID_GEOMETRY_ID, "one invalid ID on both sides");

/// Version of kdrt: major.
pub const KDRT_VERSION_MAJOR: u32 = 0;
/// Version of kdrt: minor.
pub const KDRT_VERSION_MINOR: u32 = 1;
/// Version of kdrt: patch.
pub const KDRT_VERSION_PATCH: u32 = 0;
/// Version of kdrt as `major * 10000 + minor * 100 + patch`, Embree's encoding.
pub const KDRT_VERSION: u32 = KDRT_VERSION_MAJOR * 10000 + KDRT_VERSION_MINOR * 100 + KDRT_VERSION_PATCH;

/// Bounding box (Embree's `RTCBounds`).
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KDRTBounds {
    pub lower_x: f32,
    pub lower_y: f32,
    pub lower_z: f32,
    pub align0: f32,
    pub upper_x: f32,
    pub upper_y: f32,
    pub upper_z: f32,
    pub align1: f32,
}

/// Opaque packet of N rays handed to filter functions (kdrt calls none).
pub struct KDRTRayN {
    _private: [u8; 0],
}

/// Opaque packet of N hits handed to filter functions (kdrt calls none).
pub struct KDRTHitN {
    _private: [u8; 0],
}

/// Arguments of a filter function (Embree's `RTCFilterFunctionNArguments`).
#[repr(C)]
pub struct KDRTFilterFunctionNArguments {
    pub valid: *mut i32,
    pub geometryUserPtr: *mut c_void,
    pub context: *mut KDRTIntersectContext,
    pub ray: *mut KDRTRayN,
    pub hit: *mut KDRTHitN,
    pub N: u32,
}

/// A filter callback (Embree's `RTCFilterFunctionN`), called with each hit a query finds (see
/// `kdrtSetGeometryIntersectFilterFunction`). Declared in the header by `cbindgen.toml`, ahead
/// of the types that use it.
pub type KDRTFilterFunctionN = Option<unsafe extern "C-unwind" fn(args: *const KDRTFilterFunctionNArguments)>;

/// Per-query context (Embree's `RTCIntersectContext`): 24 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct KDRTIntersectContext {
    pub flags: RawIntersectContextFlags,
    pub filter: KDRTFilterFunctionN,
    pub instID: [u32; KDRT_MAX_INSTANCE_LEVEL_COUNT],
}

/// A single ray (Embree's `RTCRay`): 48 bytes, aligned to 16.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct KDRTRay {
    pub org_x: f32,
    pub org_y: f32,
    pub org_z: f32,
    pub tnear: f32,
    pub dir_x: f32,
    pub dir_y: f32,
    pub dir_z: f32,
    pub time: f32,
    pub tfar: f32,
    pub mask: u32,
    pub id: u32,
    pub flags: u32,
}

/// A single hit (Embree's `RTCHit`): 32 bytes, aligned to 16.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KDRTHit {
    pub Ng_x: f32,
    pub Ng_y: f32,
    pub Ng_z: f32,
    pub u: f32,
    pub v: f32,
    pub primID: u32,
    pub geomID: u32,
    pub instID: [u32; KDRT_MAX_INSTANCE_LEVEL_COUNT],
}

/// A ray with its hit (Embree's `RTCRayHit`): 80 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KDRTRayHit {
    pub ray: KDRTRay,
    pub hit: KDRTHit,
}

/// A packet of 4 rays in structure-of-arrays layout (Embree's `RTCRay4`).
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTRay4 {
    pub org_x: [f32; 4],
    pub org_y: [f32; 4],
    pub org_z: [f32; 4],
    pub tnear: [f32; 4],
    pub dir_x: [f32; 4],
    pub dir_y: [f32; 4],
    pub dir_z: [f32; 4],
    pub time: [f32; 4],
    pub tfar: [f32; 4],
    pub mask: [u32; 4],
    pub id: [u32; 4],
    pub flags: [u32; 4],
}

/// Hits of a packet of 4 rays (Embree's `RTCHit4`).
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTHit4 {
    pub Ng_x: [f32; 4],
    pub Ng_y: [f32; 4],
    pub Ng_z: [f32; 4],
    pub u: [f32; 4],
    pub v: [f32; 4],
    pub primID: [u32; 4],
    pub geomID: [u32; 4],
    pub instID: [[u32; 4]; KDRT_MAX_INSTANCE_LEVEL_COUNT],
}

/// A packet of 4 rays with their hits (Embree's `RTCRayHit4`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct KDRTRayHit4 {
    pub ray: KDRTRay4,
    pub hit: KDRTHit4,
}

/// A packet of 8 rays in structure-of-arrays layout (Embree's `RTCRay8`).
#[repr(C, align(32))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTRay8 {
    pub org_x: [f32; 8],
    pub org_y: [f32; 8],
    pub org_z: [f32; 8],
    pub tnear: [f32; 8],
    pub dir_x: [f32; 8],
    pub dir_y: [f32; 8],
    pub dir_z: [f32; 8],
    pub time: [f32; 8],
    pub tfar: [f32; 8],
    pub mask: [u32; 8],
    pub id: [u32; 8],
    pub flags: [u32; 8],
}

/// Hits of a packet of 8 rays (Embree's `RTCHit8`).
#[repr(C, align(32))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTHit8 {
    pub Ng_x: [f32; 8],
    pub Ng_y: [f32; 8],
    pub Ng_z: [f32; 8],
    pub u: [f32; 8],
    pub v: [f32; 8],
    pub primID: [u32; 8],
    pub geomID: [u32; 8],
    pub instID: [[u32; 8]; KDRT_MAX_INSTANCE_LEVEL_COUNT],
}

/// A packet of 8 rays with their hits (Embree's `RTCRayHit8`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct KDRTRayHit8 {
    pub ray: KDRTRay8,
    pub hit: KDRTHit8,
}

/// A packet of 16 rays in structure-of-arrays layout (Embree's `RTCRay16`).
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTRay16 {
    pub org_x: [f32; 16],
    pub org_y: [f32; 16],
    pub org_z: [f32; 16],
    pub tnear: [f32; 16],
    pub dir_x: [f32; 16],
    pub dir_y: [f32; 16],
    pub dir_z: [f32; 16],
    pub time: [f32; 16],
    pub tfar: [f32; 16],
    pub mask: [u32; 16],
    pub id: [u32; 16],
    pub flags: [u32; 16],
}

/// Hits of a packet of 16 rays (Embree's `RTCHit16`).
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTHit16 {
    pub Ng_x: [f32; 16],
    pub Ng_y: [f32; 16],
    pub Ng_z: [f32; 16],
    pub u: [f32; 16],
    pub v: [f32; 16],
    pub primID: [u32; 16],
    pub geomID: [u32; 16],
    pub instID: [[u32; 16]; KDRT_MAX_INSTANCE_LEVEL_COUNT],
}

/// A packet of 16 rays with their hits (Embree's `RTCRayHit16`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct KDRTRayHit16 {
    pub ray: KDRTRay16,
    pub hit: KDRTHit16,
}

/// A build progress monitor (Embree's `RTCProgressMonitorFunction`): called with the fraction
/// of the commit done; returning false cancels it.
pub type KDRTProgressMonitorFunction = Option<unsafe extern "C-unwind" fn(ptr: *mut c_void, n: f64) -> bool>;

/// A memory monitor (Embree's `RTCMemoryMonitorFunction`): told of `bytes` taken (`post`
/// false; returning false refuses them) or given back (negative, `post` true).
pub type KDRTMemoryMonitorFunction =
    Option<unsafe extern "C-unwind" fn(ptr: *mut c_void, bytes: SsizeT, post: bool) -> bool>;

/// The error callback (Embree's `RTCErrorFunction`).
pub type KDRTErrorFunction =
    Option<unsafe extern "C-unwind" fn(userPtr: *mut c_void, code: KDRTError, str: *const c_char)>;

/// Opaque stream of N rays with their hits, in SOA layout (Embree's `RTCRayHitN`): the ray
/// components, `N` of each, then the hit components.
pub struct KDRTRayHitN {
    _private: [u8; 0],
}

/// Rays in pointer SOA layout (Embree's `RTCRayNp`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct KDRTRayNp {
    pub org_x: *mut f32,
    pub org_y: *mut f32,
    pub org_z: *mut f32,
    pub tnear: *mut f32,
    pub dir_x: *mut f32,
    pub dir_y: *mut f32,
    pub dir_z: *mut f32,
    pub time: *mut f32,
    pub tfar: *mut f32,
    pub mask: *mut u32,
    pub id: *mut u32,
    pub flags: *mut u32,
}

/// Hits in pointer SOA layout (Embree's `RTCHitNp`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct KDRTHitNp {
    pub Ng_x: *mut f32,
    pub Ng_y: *mut f32,
    pub Ng_z: *mut f32,
    pub u: *mut f32,
    pub v: *mut f32,
    pub primID: *mut u32,
    pub geomID: *mut u32,
    pub instID: [*mut u32; KDRT_MAX_INSTANCE_LEVEL_COUNT],
}

/// Rays and hits in pointer SOA layout (Embree's `RTCRayHitNp`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct KDRTRayHitNp {
    pub ray: KDRTRayNp,
    pub hit: KDRTHitNp,
}

/// Bounds at the start and the end of the time range (Embree's `RTCLinearBounds`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KDRTLinearBounds {
    pub bounds0: KDRTBounds,
    pub bounds1: KDRTBounds,
}

/// A point query (Embree's `RTCPointQuery`): the point, the time (kdrt has no motion blur and
/// reads none) and the radius, which callbacks shrink. 32 bytes, aligned to 16.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KDRTPointQuery {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub time: f32,
    pub radius: f32,
}

/// Four point queries in structure-of-arrays layout (Embree's `RTCPointQuery4`).
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTPointQuery4 {
    pub x: [f32; 4],
    pub y: [f32; 4],
    pub z: [f32; 4],
    pub time: [f32; 4],
    pub radius: [f32; 4],
}

/// Eight point queries (Embree's `RTCPointQuery8`).
#[repr(C, align(32))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTPointQuery8 {
    pub x: [f32; 8],
    pub y: [f32; 8],
    pub z: [f32; 8],
    pub time: [f32; 8],
    pub radius: [f32; 8],
}

/// Sixteen point queries (Embree's `RTCPointQuery16`).
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTPointQuery16 {
    pub x: [f32; 16],
    pub y: [f32; 16],
    pub z: [f32; 16],
    pub time: [f32; 16],
    pub radius: [f32; 16],
}

/// A point query's instance stack (Embree's `RTCPointQueryContext`): for each level the map
/// from world space into the instance's space and back, as 4 x 4 column-major matrices (the
/// last row 0, 0, 0, 1), and the instance's geometry ID; `instStackSize` levels are in use.
/// 144 bytes, aligned to 16.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTPointQueryContext {
    pub world2inst: [[f32; 16]; KDRT_MAX_INSTANCE_LEVEL_COUNT],
    pub inst2world: [[f32; 16]; KDRT_MAX_INSTANCE_LEVEL_COUNT],
    pub instID: [u32; KDRT_MAX_INSTANCE_LEVEL_COUNT],
    pub instStackSize: u32,
}

/// Arguments of a point-query callback (Embree's `RTCPointQueryFunctionArguments`): the query
/// as the caller passed it (world space), the caller's pointer, the primitive, the context
/// with its instance stack, and the scale of the map into the primitive's space when it is a
/// similarity (1 with no instance), else 0. 48 bytes, aligned to 16.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug)]
pub struct KDRTPointQueryFunctionArguments {
    pub query: *mut KDRTPointQuery,
    pub userPtr: *mut c_void,
    pub primID: u32,
    pub geomID: u32,
    pub context: *mut KDRTPointQueryContext,
    pub similarityScale: f32,
}

/// A point-query callback (Embree's `RTCPointQueryFunction`), called with each primitive a
/// point query offers (see `kdrtPointQuery`); true when it shrank `args->query->radius`.
pub type KDRTPointQueryFunction =
    Option<unsafe extern "C-unwind" fn(args: *mut KDRTPointQueryFunctionArguments) -> bool>;

const _: () = {
    use std::mem::{align_of, offset_of, size_of};
    assert!(size_of::<KDRTPointQuery>() == 32 && align_of::<KDRTPointQuery>() == 16);
    assert!(offset_of!(KDRTPointQuery, time) == 12 && offset_of!(KDRTPointQuery, radius) == 16);
    assert!(size_of::<KDRTPointQuery4>() == 80 && align_of::<KDRTPointQuery4>() == 16);
    assert!(size_of::<KDRTPointQuery8>() == 160 && align_of::<KDRTPointQuery8>() == 32);
    assert!(size_of::<KDRTPointQuery16>() == 320 && align_of::<KDRTPointQuery16>() == 64);
    assert!(offset_of!(KDRTPointQuery16, radius) == 256);
    assert!(size_of::<KDRTPointQueryContext>() == 144 && align_of::<KDRTPointQueryContext>() == 16);
    assert!(offset_of!(KDRTPointQueryContext, inst2world) == 64);
    assert!(
        offset_of!(KDRTPointQueryContext, instID) == 128 && offset_of!(KDRTPointQueryContext, instStackSize) == 132
    );
    assert!(size_of::<KDRTPointQueryFunctionArguments>() == 48);
    assert!(align_of::<KDRTPointQueryFunctionArguments>() == 16);
    assert!(offset_of!(KDRTPointQueryFunctionArguments, primID) == 16);
    assert!(offset_of!(KDRTPointQueryFunctionArguments, context) == 24);
    assert!(offset_of!(KDRTPointQueryFunctionArguments, similarityScale) == 32);
};

const _: () = {
    use std::mem::{align_of, size_of};
    assert!(size_of::<KDRTRay>() == 48 && align_of::<KDRTRay>() == 16);
    assert!(size_of::<KDRTHit>() == 32 && align_of::<KDRTHit>() == 16);
    assert!(size_of::<KDRTRayHit>() == 80 && align_of::<KDRTRayHit>() == 16);
    assert!(size_of::<KDRTIntersectContext>() == 24);
    assert!(size_of::<KDRTBounds>() == 32 && align_of::<KDRTBounds>() == 16);
    assert!(size_of::<KDRTLinearBounds>() == 64 && align_of::<KDRTLinearBounds>() == 16);
    assert!(size_of::<KDRTRayHitNp>() == 160);
    assert!(size_of::<KDRTRay4>() == 192 && align_of::<KDRTRay4>() == 16);
    assert!(size_of::<KDRTHit4>() == 128 && align_of::<KDRTHit4>() == 16);
    assert!(size_of::<KDRTRayHit4>() == 320);
    assert!(size_of::<KDRTRay8>() == 384 && align_of::<KDRTRay8>() == 32);
    assert!(size_of::<KDRTHit8>() == 256 && align_of::<KDRTHit8>() == 32);
    assert!(size_of::<KDRTRayHit8>() == 640);
    assert!(size_of::<KDRTRay16>() == 768 && align_of::<KDRTRay16>() == 64);
    assert!(size_of::<KDRTHit16>() == 512 && align_of::<KDRTHit16>() == 64);
    assert!(size_of::<KDRTRayHit16>() == 1280);
    assert!(size_of::<KDRTError>() == 4 && size_of::<RawIntersectContextFlags>() == 4);
};

/// `ssize_t` of the C signatures (the header spells it `ssize_t`, see `cbindgen.toml`).
pub type SsizeT = isize;
