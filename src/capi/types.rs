//! The C-facing types: Embree 3's structs and enums, renamed, with their exact layouts.
//!
//! Enum parameters arrive from C as plain integers, each enum's its own raw type (`RawFormat`,
//! declared in the header as `enum KDRTFormat`), converted with the one `TryFrom` of
//! [`raw_enum!`](super::raw_enum): a Rust enum receiving a value outside its variants would be
//! undefined behaviour.
//! Field names follow Embree's (`Ng_x`, `primID`), hence the lint allowance.
#![allow(non_snake_case, non_camel_case_types, missing_docs)]

use super::raw_enum::raw_enum;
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

/// Buffer element formats (Embree's `RTCFormat`; kdrt reads `FLOAT3` vertices and `UINT3`
/// indices and refuses the others with an error).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KDRTFormat {
    KDRT_FORMAT_UNDEFINED = 0x0000,
    KDRT_FORMAT_UCHAR = 0x1001,
    KDRT_FORMAT_UCHAR2 = 0x1002,
    KDRT_FORMAT_UCHAR3 = 0x1003,
    KDRT_FORMAT_UCHAR4 = 0x1004,
    KDRT_FORMAT_CHAR = 0x2001,
    KDRT_FORMAT_CHAR2 = 0x2002,
    KDRT_FORMAT_CHAR3 = 0x2003,
    KDRT_FORMAT_CHAR4 = 0x2004,
    KDRT_FORMAT_USHORT = 0x3001,
    KDRT_FORMAT_USHORT2 = 0x3002,
    KDRT_FORMAT_USHORT3 = 0x3003,
    KDRT_FORMAT_USHORT4 = 0x3004,
    KDRT_FORMAT_SHORT = 0x4001,
    KDRT_FORMAT_SHORT2 = 0x4002,
    KDRT_FORMAT_SHORT3 = 0x4003,
    KDRT_FORMAT_SHORT4 = 0x4004,
    KDRT_FORMAT_UINT = 0x5001,
    KDRT_FORMAT_UINT2 = 0x5002,
    KDRT_FORMAT_UINT3 = 0x5003,
    KDRT_FORMAT_UINT4 = 0x5004,
    KDRT_FORMAT_INT = 0x6001,
    KDRT_FORMAT_INT2 = 0x6002,
    KDRT_FORMAT_INT3 = 0x6003,
    KDRT_FORMAT_INT4 = 0x6004,
    KDRT_FORMAT_ULLONG = 0x7001,
    KDRT_FORMAT_ULLONG2 = 0x7002,
    KDRT_FORMAT_ULLONG3 = 0x7003,
    KDRT_FORMAT_ULLONG4 = 0x7004,
    KDRT_FORMAT_LLONG = 0x8001,
    KDRT_FORMAT_LLONG2 = 0x8002,
    KDRT_FORMAT_LLONG3 = 0x8003,
    KDRT_FORMAT_LLONG4 = 0x8004,
    KDRT_FORMAT_FLOAT = 0x9001,
    KDRT_FORMAT_FLOAT2 = 0x9002,
    KDRT_FORMAT_FLOAT3 = 0x9003,
    KDRT_FORMAT_FLOAT4 = 0x9004,
    KDRT_FORMAT_FLOAT5 = 0x9005,
    KDRT_FORMAT_FLOAT6 = 0x9006,
    KDRT_FORMAT_FLOAT7 = 0x9007,
    KDRT_FORMAT_FLOAT8 = 0x9008,
    KDRT_FORMAT_FLOAT9 = 0x9009,
    KDRT_FORMAT_FLOAT10 = 0x900A,
    KDRT_FORMAT_FLOAT11 = 0x900B,
    KDRT_FORMAT_FLOAT12 = 0x900C,
    KDRT_FORMAT_FLOAT13 = 0x900D,
    KDRT_FORMAT_FLOAT14 = 0x900E,
    KDRT_FORMAT_FLOAT15 = 0x900F,
    KDRT_FORMAT_FLOAT16 = 0x9010,
    KDRT_FORMAT_FLOAT2X2_ROW_MAJOR = 0x9122,
    KDRT_FORMAT_FLOAT2X3_ROW_MAJOR = 0x9123,
    KDRT_FORMAT_FLOAT2X4_ROW_MAJOR = 0x9124,
    KDRT_FORMAT_FLOAT3X2_ROW_MAJOR = 0x9132,
    KDRT_FORMAT_FLOAT3X3_ROW_MAJOR = 0x9133,
    KDRT_FORMAT_FLOAT3X4_ROW_MAJOR = 0x9134,
    KDRT_FORMAT_FLOAT4X2_ROW_MAJOR = 0x9142,
    KDRT_FORMAT_FLOAT4X3_ROW_MAJOR = 0x9143,
    KDRT_FORMAT_FLOAT4X4_ROW_MAJOR = 0x9144,
    KDRT_FORMAT_FLOAT2X2_COLUMN_MAJOR = 0x9222,
    KDRT_FORMAT_FLOAT2X3_COLUMN_MAJOR = 0x9223,
    KDRT_FORMAT_FLOAT2X4_COLUMN_MAJOR = 0x9224,
    KDRT_FORMAT_FLOAT3X2_COLUMN_MAJOR = 0x9232,
    KDRT_FORMAT_FLOAT3X3_COLUMN_MAJOR = 0x9233,
    KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR = 0x9234,
    KDRT_FORMAT_FLOAT4X2_COLUMN_MAJOR = 0x9242,
    KDRT_FORMAT_FLOAT4X3_COLUMN_MAJOR = 0x9243,
    KDRT_FORMAT_FLOAT4X4_COLUMN_MAJOR = 0x9244,
    KDRT_FORMAT_GRID = 0xA001,
}

raw_enum! {
    /// `enum KDRTFormat` as C passes it.
    RawFormat => KDRTFormat [
    KDRT_FORMAT_UNDEFINED,
    KDRT_FORMAT_UCHAR,
    KDRT_FORMAT_UCHAR2,
    KDRT_FORMAT_UCHAR3,
    KDRT_FORMAT_UCHAR4,
    KDRT_FORMAT_CHAR,
    KDRT_FORMAT_CHAR2,
    KDRT_FORMAT_CHAR3,
    KDRT_FORMAT_CHAR4,
    KDRT_FORMAT_USHORT,
    KDRT_FORMAT_USHORT2,
    KDRT_FORMAT_USHORT3,
    KDRT_FORMAT_USHORT4,
    KDRT_FORMAT_SHORT,
    KDRT_FORMAT_SHORT2,
    KDRT_FORMAT_SHORT3,
    KDRT_FORMAT_SHORT4,
    KDRT_FORMAT_UINT,
    KDRT_FORMAT_UINT2,
    KDRT_FORMAT_UINT3,
    KDRT_FORMAT_UINT4,
    KDRT_FORMAT_INT,
    KDRT_FORMAT_INT2,
    KDRT_FORMAT_INT3,
    KDRT_FORMAT_INT4,
    KDRT_FORMAT_ULLONG,
    KDRT_FORMAT_ULLONG2,
    KDRT_FORMAT_ULLONG3,
    KDRT_FORMAT_ULLONG4,
    KDRT_FORMAT_LLONG,
    KDRT_FORMAT_LLONG2,
    KDRT_FORMAT_LLONG3,
    KDRT_FORMAT_LLONG4,
    KDRT_FORMAT_FLOAT,
    KDRT_FORMAT_FLOAT2,
    KDRT_FORMAT_FLOAT3,
    KDRT_FORMAT_FLOAT4,
    KDRT_FORMAT_FLOAT5,
    KDRT_FORMAT_FLOAT6,
    KDRT_FORMAT_FLOAT7,
    KDRT_FORMAT_FLOAT8,
    KDRT_FORMAT_FLOAT9,
    KDRT_FORMAT_FLOAT10,
    KDRT_FORMAT_FLOAT11,
    KDRT_FORMAT_FLOAT12,
    KDRT_FORMAT_FLOAT13,
    KDRT_FORMAT_FLOAT14,
    KDRT_FORMAT_FLOAT15,
    KDRT_FORMAT_FLOAT16,
    KDRT_FORMAT_FLOAT2X2_ROW_MAJOR,
    KDRT_FORMAT_FLOAT2X3_ROW_MAJOR,
    KDRT_FORMAT_FLOAT2X4_ROW_MAJOR,
    KDRT_FORMAT_FLOAT3X2_ROW_MAJOR,
    KDRT_FORMAT_FLOAT3X3_ROW_MAJOR,
    KDRT_FORMAT_FLOAT3X4_ROW_MAJOR,
    KDRT_FORMAT_FLOAT4X2_ROW_MAJOR,
    KDRT_FORMAT_FLOAT4X3_ROW_MAJOR,
    KDRT_FORMAT_FLOAT4X4_ROW_MAJOR,
    KDRT_FORMAT_FLOAT2X2_COLUMN_MAJOR,
    KDRT_FORMAT_FLOAT2X3_COLUMN_MAJOR,
    KDRT_FORMAT_FLOAT2X4_COLUMN_MAJOR,
    KDRT_FORMAT_FLOAT3X2_COLUMN_MAJOR,
    KDRT_FORMAT_FLOAT3X3_COLUMN_MAJOR,
    KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR,
    KDRT_FORMAT_FLOAT4X2_COLUMN_MAJOR,
    KDRT_FORMAT_FLOAT4X3_COLUMN_MAJOR,
    KDRT_FORMAT_FLOAT4X4_COLUMN_MAJOR,
    KDRT_FORMAT_GRID,
    ]
}

/// Build quality (Embree's `RTCBuildQuality`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KDRTBuildQuality {
    KDRT_BUILD_QUALITY_LOW = 0,
    KDRT_BUILD_QUALITY_MEDIUM = 1,
    KDRT_BUILD_QUALITY_HIGH = 2,
    KDRT_BUILD_QUALITY_REFIT = 3,
}

raw_enum! {
    /// `enum KDRTBuildQuality` as C passes it.
    RawBuildQuality => KDRTBuildQuality [
    KDRT_BUILD_QUALITY_LOW,
    KDRT_BUILD_QUALITY_MEDIUM,
    KDRT_BUILD_QUALITY_HIGH,
    KDRT_BUILD_QUALITY_REFIT,
    ]
}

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

/// Intersection context flags (Embree's `RTCIntersectContextFlags`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KDRTIntersectContextFlags {
    KDRT_INTERSECT_CONTEXT_FLAG_NONE = 0,
    KDRT_INTERSECT_CONTEXT_FLAG_COHERENT = 1,
}

raw_enum! {
    /// `enum KDRTIntersectContextFlags` as a context holds it.
    RawIntersectContextFlags => KDRTIntersectContextFlags [
    KDRT_INTERSECT_CONTEXT_FLAG_NONE,
    KDRT_INTERSECT_CONTEXT_FLAG_COHERENT,
    ]
}

/// `KDRT_INTERSECT_CONTEXT_FLAG_INCOHERENT` equals `..._NONE` in Embree; a C enum may repeat a
/// value but a Rust one may not, so it is a constant.
pub const KDRT_INTERSECT_CONTEXT_FLAG_INCOHERENT: u32 = 0;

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
pub type KDRTFilterFunctionN = Option<unsafe extern "C" fn(args: *const KDRTFilterFunctionNArguments)>;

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

/// Device properties (Embree's `RTCDeviceProperty`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KDRTDeviceProperty {
    KDRT_DEVICE_PROPERTY_VERSION = 0,
    KDRT_DEVICE_PROPERTY_VERSION_MAJOR = 1,
    KDRT_DEVICE_PROPERTY_VERSION_MINOR = 2,
    KDRT_DEVICE_PROPERTY_VERSION_PATCH = 3,
    KDRT_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED = 32,
    KDRT_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED = 33,
    KDRT_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED = 34,
    KDRT_DEVICE_PROPERTY_RAY_STREAM_SUPPORTED = 35,
    KDRT_DEVICE_PROPERTY_BACKFACE_CULLING_CURVES_ENABLED = 63,
    KDRT_DEVICE_PROPERTY_RAY_MASK_SUPPORTED = 64,
    KDRT_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED = 65,
    KDRT_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED = 66,
    KDRT_DEVICE_PROPERTY_IGNORE_INVALID_RAYS_ENABLED = 67,
    KDRT_DEVICE_PROPERTY_COMPACT_POLYS_ENABLED = 68,
    KDRT_DEVICE_PROPERTY_TRIANGLE_GEOMETRY_SUPPORTED = 96,
    KDRT_DEVICE_PROPERTY_QUAD_GEOMETRY_SUPPORTED = 97,
    KDRT_DEVICE_PROPERTY_SUBDIVISION_GEOMETRY_SUPPORTED = 98,
    KDRT_DEVICE_PROPERTY_CURVE_GEOMETRY_SUPPORTED = 99,
    KDRT_DEVICE_PROPERTY_USER_GEOMETRY_SUPPORTED = 100,
    KDRT_DEVICE_PROPERTY_POINT_GEOMETRY_SUPPORTED = 101,
    KDRT_DEVICE_PROPERTY_TASKING_SYSTEM = 128,
    KDRT_DEVICE_PROPERTY_JOIN_COMMIT_SUPPORTED = 129,
    KDRT_DEVICE_PROPERTY_PARALLEL_COMMIT_SUPPORTED = 130,
}

raw_enum! {
    /// `enum KDRTDeviceProperty` as C passes it.
    RawDeviceProperty => KDRTDeviceProperty [
    KDRT_DEVICE_PROPERTY_VERSION,
    KDRT_DEVICE_PROPERTY_VERSION_MAJOR,
    KDRT_DEVICE_PROPERTY_VERSION_MINOR,
    KDRT_DEVICE_PROPERTY_VERSION_PATCH,
    KDRT_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED,
    KDRT_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED,
    KDRT_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED,
    KDRT_DEVICE_PROPERTY_RAY_STREAM_SUPPORTED,
    KDRT_DEVICE_PROPERTY_BACKFACE_CULLING_CURVES_ENABLED,
    KDRT_DEVICE_PROPERTY_RAY_MASK_SUPPORTED,
    KDRT_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED,
    KDRT_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED,
    KDRT_DEVICE_PROPERTY_IGNORE_INVALID_RAYS_ENABLED,
    KDRT_DEVICE_PROPERTY_COMPACT_POLYS_ENABLED,
    KDRT_DEVICE_PROPERTY_TRIANGLE_GEOMETRY_SUPPORTED,
    KDRT_DEVICE_PROPERTY_QUAD_GEOMETRY_SUPPORTED,
    KDRT_DEVICE_PROPERTY_SUBDIVISION_GEOMETRY_SUPPORTED,
    KDRT_DEVICE_PROPERTY_CURVE_GEOMETRY_SUPPORTED,
    KDRT_DEVICE_PROPERTY_USER_GEOMETRY_SUPPORTED,
    KDRT_DEVICE_PROPERTY_POINT_GEOMETRY_SUPPORTED,
    KDRT_DEVICE_PROPERTY_TASKING_SYSTEM,
    KDRT_DEVICE_PROPERTY_JOIN_COMMIT_SUPPORTED,
    KDRT_DEVICE_PROPERTY_PARALLEL_COMMIT_SUPPORTED,
    ]
}

/// Error codes (Embree's `RTCError`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KDRTError {
    KDRT_ERROR_NONE = 0,
    KDRT_ERROR_UNKNOWN = 1,
    KDRT_ERROR_INVALID_ARGUMENT = 2,
    KDRT_ERROR_INVALID_OPERATION = 3,
    KDRT_ERROR_OUT_OF_MEMORY = 4,
    KDRT_ERROR_UNSUPPORTED_CPU = 5,
    KDRT_ERROR_CANCELLED = 6,
}

/// A build progress monitor (Embree's `RTCProgressMonitorFunction`): called with the fraction
/// of the commit done; returning false cancels it.
pub type KDRTProgressMonitorFunction = Option<unsafe extern "C" fn(ptr: *mut c_void, n: f64) -> bool>;

/// A memory monitor (Embree's `RTCMemoryMonitorFunction`): told of `bytes` taken (`post`
/// false; returning false refuses them) or given back (negative, `post` true).
pub type KDRTMemoryMonitorFunction = Option<unsafe extern "C" fn(ptr: *mut c_void, bytes: SsizeT, post: bool) -> bool>;

/// The error callback (Embree's `RTCErrorFunction`).
pub type KDRTErrorFunction = Option<unsafe extern "C" fn(userPtr: *mut c_void, code: KDRTError, str: *const c_char)>;

/// Geometry buffer types (Embree's `RTCBufferType`; kdrt uses `INDEX` and `VERTEX`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KDRTBufferType {
    KDRT_BUFFER_TYPE_INDEX = 0,
    KDRT_BUFFER_TYPE_VERTEX = 1,
    KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE = 2,
    KDRT_BUFFER_TYPE_NORMAL = 3,
    KDRT_BUFFER_TYPE_TANGENT = 4,
    KDRT_BUFFER_TYPE_NORMAL_DERIVATIVE = 5,
    KDRT_BUFFER_TYPE_GRID = 8,
    KDRT_BUFFER_TYPE_FACE = 16,
    KDRT_BUFFER_TYPE_LEVEL = 17,
    KDRT_BUFFER_TYPE_EDGE_CREASE_INDEX = 18,
    KDRT_BUFFER_TYPE_EDGE_CREASE_WEIGHT = 19,
    KDRT_BUFFER_TYPE_VERTEX_CREASE_INDEX = 20,
    KDRT_BUFFER_TYPE_VERTEX_CREASE_WEIGHT = 21,
    KDRT_BUFFER_TYPE_HOLE = 22,
    KDRT_BUFFER_TYPE_FLAGS = 32,
}

raw_enum! {
    /// `enum KDRTBufferType` as C passes it.
    RawBufferType => KDRTBufferType [
    KDRT_BUFFER_TYPE_INDEX,
    KDRT_BUFFER_TYPE_VERTEX,
    KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE,
    KDRT_BUFFER_TYPE_NORMAL,
    KDRT_BUFFER_TYPE_TANGENT,
    KDRT_BUFFER_TYPE_NORMAL_DERIVATIVE,
    KDRT_BUFFER_TYPE_GRID,
    KDRT_BUFFER_TYPE_FACE,
    KDRT_BUFFER_TYPE_LEVEL,
    KDRT_BUFFER_TYPE_EDGE_CREASE_INDEX,
    KDRT_BUFFER_TYPE_EDGE_CREASE_WEIGHT,
    KDRT_BUFFER_TYPE_VERTEX_CREASE_INDEX,
    KDRT_BUFFER_TYPE_VERTEX_CREASE_WEIGHT,
    KDRT_BUFFER_TYPE_HOLE,
    KDRT_BUFFER_TYPE_FLAGS,
    ]
}

/// Geometry types (Embree's `RTCGeometryType`; kdrt supports `TRIANGLE` only).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KDRTGeometryType {
    KDRT_GEOMETRY_TYPE_TRIANGLE = 0,
    KDRT_GEOMETRY_TYPE_QUAD = 1,
    KDRT_GEOMETRY_TYPE_GRID = 2,
    KDRT_GEOMETRY_TYPE_SUBDIVISION = 8,
    KDRT_GEOMETRY_TYPE_CONE_LINEAR_CURVE = 15,
    KDRT_GEOMETRY_TYPE_ROUND_LINEAR_CURVE = 16,
    KDRT_GEOMETRY_TYPE_FLAT_LINEAR_CURVE = 17,
    KDRT_GEOMETRY_TYPE_ROUND_BEZIER_CURVE = 24,
    KDRT_GEOMETRY_TYPE_FLAT_BEZIER_CURVE = 25,
    KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_BEZIER_CURVE = 26,
    KDRT_GEOMETRY_TYPE_ROUND_BSPLINE_CURVE = 32,
    KDRT_GEOMETRY_TYPE_FLAT_BSPLINE_CURVE = 33,
    KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_BSPLINE_CURVE = 34,
    KDRT_GEOMETRY_TYPE_ROUND_HERMITE_CURVE = 40,
    KDRT_GEOMETRY_TYPE_FLAT_HERMITE_CURVE = 41,
    KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_HERMITE_CURVE = 42,
    KDRT_GEOMETRY_TYPE_SPHERE_POINT = 50,
    KDRT_GEOMETRY_TYPE_DISC_POINT = 51,
    KDRT_GEOMETRY_TYPE_ORIENTED_DISC_POINT = 52,
    KDRT_GEOMETRY_TYPE_ROUND_CATMULL_ROM_CURVE = 58,
    KDRT_GEOMETRY_TYPE_FLAT_CATMULL_ROM_CURVE = 59,
    KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_CATMULL_ROM_CURVE = 60,
    KDRT_GEOMETRY_TYPE_USER = 120,
    KDRT_GEOMETRY_TYPE_INSTANCE = 121,
}

raw_enum! {
    /// `enum KDRTGeometryType` as C passes it.
    RawGeometryType => KDRTGeometryType [
    KDRT_GEOMETRY_TYPE_TRIANGLE,
    KDRT_GEOMETRY_TYPE_QUAD,
    KDRT_GEOMETRY_TYPE_GRID,
    KDRT_GEOMETRY_TYPE_SUBDIVISION,
    KDRT_GEOMETRY_TYPE_CONE_LINEAR_CURVE,
    KDRT_GEOMETRY_TYPE_ROUND_LINEAR_CURVE,
    KDRT_GEOMETRY_TYPE_FLAT_LINEAR_CURVE,
    KDRT_GEOMETRY_TYPE_ROUND_BEZIER_CURVE,
    KDRT_GEOMETRY_TYPE_FLAT_BEZIER_CURVE,
    KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_BEZIER_CURVE,
    KDRT_GEOMETRY_TYPE_ROUND_BSPLINE_CURVE,
    KDRT_GEOMETRY_TYPE_FLAT_BSPLINE_CURVE,
    KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_BSPLINE_CURVE,
    KDRT_GEOMETRY_TYPE_ROUND_HERMITE_CURVE,
    KDRT_GEOMETRY_TYPE_FLAT_HERMITE_CURVE,
    KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_HERMITE_CURVE,
    KDRT_GEOMETRY_TYPE_SPHERE_POINT,
    KDRT_GEOMETRY_TYPE_DISC_POINT,
    KDRT_GEOMETRY_TYPE_ORIENTED_DISC_POINT,
    KDRT_GEOMETRY_TYPE_ROUND_CATMULL_ROM_CURVE,
    KDRT_GEOMETRY_TYPE_FLAT_CATMULL_ROM_CURVE,
    KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_CATMULL_ROM_CURVE,
    KDRT_GEOMETRY_TYPE_USER,
    KDRT_GEOMETRY_TYPE_INSTANCE,
    ]
}

/// Scene flags (Embree's `RTCSceneFlags`), a bit set.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KDRTSceneFlags {
    KDRT_SCENE_FLAG_NONE = 0,
    KDRT_SCENE_FLAG_DYNAMIC = 1,
    KDRT_SCENE_FLAG_COMPACT = 2,
    KDRT_SCENE_FLAG_ROBUST = 4,
    KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION = 8,
}

raw_enum! {
    /// `enum KDRTSceneFlags` as C passes it: a combination of the flags.
    RawSceneFlags => KDRTSceneFlags bits [
    KDRT_SCENE_FLAG_NONE,
    KDRT_SCENE_FLAG_DYNAMIC,
    KDRT_SCENE_FLAG_COMPACT,
    KDRT_SCENE_FLAG_ROBUST,
    KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION,
    ]
}

/// Every scene flag bit Embree defines.
pub const KDRT_SCENE_FLAGS_ALL: u32 = 0xF;
const _: () = assert!(KDRT_SCENE_FLAGS_ALL == RawSceneFlags::ALL, "the C constant names every flag");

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
    assert!(size_of::<KDRTError>() == 4 && size_of::<RawFormat>() == 4 && size_of::<RawSceneFlags>() == 4);
};

/// `ssize_t` of the C signatures (the header spells it `ssize_t`, see `cbindgen.toml`).
pub type SsizeT = isize;
