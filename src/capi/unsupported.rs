//! The functions of Embree 3 that kdrt does not model (the BVH builder, point queries,
//! collision, subdivision surfaces, curves): each has its `kdrt` twin with
//! Embree's signature (in `unsupported_builder.rs` and `unsupported_geometry.rs`), whose body
//! is one line of [`unsupported!`]: it fails with `KDRT_ERROR_INVALID_OPERATION` and the
//! message of its area in the table [`Unmodelled`], reported to the device of its handle
//! argument (or, with none, the thread's error), and returns its default. A program written for
//! Embree links and runs up to the first such call, and learns there exactly why it cannot go
//! on. The signatures are written out, not made by a macro: cbindgen reads them.
//!
//! The argument types these functions name but kdrt never reads are declared opaque here.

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
    Option<unsafe extern "C-unwind" fn(userPtr: *mut c_void, collisions: *mut KDRTCollision, num_collisions: u32)>;
/// A point-query callback (Embree's `RTCPointQueryFunction`).
pub type KDRTPointQueryFunction =
    Option<unsafe extern "C-unwind" fn(args: *mut KDRTPointQueryFunctionArguments) -> bool>;
/// A displacement callback (Embree's `RTCDisplacementFunctionN`).
pub type KDRTDisplacementFunctionN =
    Option<unsafe extern "C-unwind" fn(args: *const KDRTDisplacementFunctionNArguments)>;

/// What kdrt does not model, by area of Embree's API: the table of the message each function
/// below fails with.
#[derive(Clone, Copy, Debug)]
pub(super) enum Unmodelled {
    /// the BVH builder API.
    BvhBuilder,
    /// collision detection.
    Collision,
    /// point queries.
    PointQueries,
    /// subdivision surfaces.
    Subdivision,
    /// subdivision surfaces and curves.
    Tessellation,
    /// subdivision surfaces (half edges).
    HalfEdges,
    /// curves and points.
    CurvesAndPoints,
}

impl Unmodelled {
    /// The error every function of the area sets.
    #[cold]
    pub(super) fn error(self) -> Error {
        let what = match self {
            Unmodelled::BvhBuilder => "the BVH builder API",
            Unmodelled::Collision => "collision detection",
            Unmodelled::PointQueries => "point queries",
            Unmodelled::Subdivision => "subdivision surfaces",
            Unmodelled::Tessellation => "subdivision surfaces and curves",
            Unmodelled::HalfEdges => "subdivision surfaces (half edges)",
            Unmodelled::CurvesAndPoints => "curves and points",
        };
        Error::invalid_operation(format!("kdrt does not model {what}"))
    }
}

/// `unsupported!(Area, default, report to handle, unread args...)`: fails with the area's
/// `KDRT_ERROR_INVALID_OPERATION` on the device of `handle` (a NULL handle is refused as every
/// function refuses it) and returns `default`; without `report to`, on the thread's error.
/// The other arguments are not read.
macro_rules! unsupported {
    ($area:ident, $default:expr, report to $handle:ident $(, unread $($arg:ident),+)?) => {{
        $(let _ = ($($arg,)+);)?
        entry!($handle, $default, |_| Err(Unmodelled::$area.error()))
    }};
    ($area:ident, $default:expr $(, unread $($arg:ident),+)?) => {{
        $(let _ = ($($arg,)+);)?
        entry_global!($default, || Err(Unmodelled::$area.error()))
    }};
}
pub(super) use unsupported;
