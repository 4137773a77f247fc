//! Packets of point queries (Embree's `rtcPointQuery4/8/16`): each valid lane run as one
//! `kdrtPointQuery` (`point_query.rs`), in lane order with the same context, on a copy of the
//! lane that is written back after it, as Embree unrolls them.

use super::boundary::entry;
use super::filter::SceneCommit;
use super::point_query::point_query;
use super::scene::KDRTScene;
use super::types::*;
use crate::Error;
use std::ffi::c_void;
use std::ptr::{addr_of, addr_of_mut};

/// A packet of point queries in structure-of-arrays layout, read and written lane by lane.
trait PointPacket {
    /// Lanes.
    const LANES: usize;

    /// Lane `i` as one query.
    ///
    /// # Safety
    /// `packet` is readable; `i < LANES`.
    unsafe fn lane(packet: *const Self, i: usize) -> KDRTPointQuery;

    /// Writes `lane` back into lane `i`.
    ///
    /// # Safety
    /// `packet` is writable; `i < LANES`.
    unsafe fn set_lane(packet: *mut Self, i: usize, lane: &KDRTPointQuery);
}

/// Implements [`PointPacket`] for the packet type `$packet` of `$lanes` lanes.
macro_rules! point_packet {
    ($packet:ty, $lanes:expr) => {
        impl PointPacket for $packet {
            const LANES: usize = $lanes;

            unsafe fn lane(packet: *const Self, i: usize) -> KDRTPointQuery {
                // SAFETY: readable and `i` in range, per the contract.
                let read = |field: *const [f32; $lanes]| unsafe { field.read_unaligned()[i] };
                // SAFETY: the fields of a readable packet.
                unsafe {
                    KDRTPointQuery {
                        x: read(addr_of!((*packet).x)),
                        y: read(addr_of!((*packet).y)),
                        z: read(addr_of!((*packet).z)),
                        time: read(addr_of!((*packet).time)),
                        radius: read(addr_of!((*packet).radius)),
                    }
                }
            }

            unsafe fn set_lane(packet: *mut Self, i: usize, lane: &KDRTPointQuery) {
                // SAFETY: writable and `i` in range, per the contract.
                let write = |field: *mut [f32; $lanes], value: f32| unsafe {
                    field.cast::<f32>().add(i).write_unaligned(value)
                };
                // SAFETY: the fields of a writable packet.
                unsafe {
                    write(addr_of_mut!((*packet).x), lane.x);
                    write(addr_of_mut!((*packet).y), lane.y);
                    write(addr_of_mut!((*packet).z), lane.z);
                    write(addr_of_mut!((*packet).time), lane.time);
                    write(addr_of_mut!((*packet).radius), lane.radius);
                }
            }
        }
    };
}
point_packet!(KDRTPointQuery4, 4);
point_packet!(KDRTPointQuery8, 8);
point_packet!(KDRTPointQuery16, 16);

/// `kdrtPointQuery4/8/16` on `commit`: each lane `valid` marks run as one query, in lane order,
/// with the same `context`, its lane written back.
///
/// # Safety
/// `valid` is NULL or holds `P::LANES` ints; `packet` is NULL or writable; `user_ptrs` is NULL or
/// holds `P::LANES` pointers; the rest as [`point_query`].
unsafe fn point_query_packet<P: PointPacket>(
    commit: &SceneCommit,
    valid: *const i32,
    packet: *mut P,
    context: *mut KDRTPointQueryContext,
    function: KDRTPointQueryFunction,
    user_ptrs: *mut *mut c_void,
) -> Result<bool, Error> {
    if valid.is_null() || packet.is_null() {
        return Err(Error::invalid_argument(if valid.is_null() { "valid is NULL" } else { "query is NULL" }));
    }
    let mut changed = false;
    for i in 0..P::LANES {
        // SAFETY: `valid` holds `P::LANES` ints, per the contract.
        if unsafe { valid.add(i).read_unaligned() } == 0 {
            continue;
        }
        let user_ptr = match user_ptrs.is_null() {
            true => std::ptr::null_mut(),
            // SAFETY: `user_ptrs` holds `P::LANES` pointers, per the contract.
            false => unsafe { user_ptrs.add(i).read_unaligned() },
        };
        // SAFETY: readable, `i` in range.
        let mut lane = unsafe { P::lane(packet, i) };
        // SAFETY: `lane` is a live query, the rest per the contract.
        changed |= unsafe { point_query(commit, &mut lane, context, function, user_ptr) }?;
        // SAFETY: writable, `i` in range.
        unsafe { P::set_lane(packet, i, &lane) };
    }
    Ok(changed)
}

/// [`kdrtPointQuery`] for the lanes of a packet of 4 whose `valid` entry is not 0, one after
/// another in lane order with the same `context`, lane `i` with `userPtr[i]` (NULL when
/// `userPtr` is NULL); each function is given a copy of its lane as `query`, which is written
/// back into the packet after the lane's query (its shrunk radius with it). Returns true when
/// some function returned true for some lane.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `valid`, `query` or `context` sets
/// it on the scene's device, returning false; `queryFunc` and `userPtr` may be NULL. Errors: as
/// `kdrtPointQuery`, on the scene's device (`KDRT_ERROR_INVALID_ARGUMENT` for a NULL `valid`
/// too), the lanes after a failing one not queried. Thread safety: thread-safe, as
/// `kdrtPointQuery`.
///
/// # Safety
/// As `kdrtPointQuery`; `valid` is NULL or holds 4 ints, `query` is NULL or a writable packet of
/// 4, `userPtr` is NULL or holds 4 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtPointQuery4(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery4,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    entry!(scene, false, |s| {
        // SAFETY: per the contract.
        s.with_committed(|c| unsafe { point_query_packet(c, valid, query, context, queryFunc, userPtr) })?
    })
}

/// [`kdrtPointQuery4`] for a packet of 8.
///
/// NULL: as `kdrtPointQuery4`. Errors: as `kdrtPointQuery4`, on the scene's device:
/// `KDRT_ERROR_INVALID_ARGUMENT`, `KDRT_ERROR_INVALID_OPERATION`, `KDRT_ERROR_UNKNOWN`, false
/// returned. Thread safety: thread-safe, as `kdrtPointQuery`.
///
/// # Safety
/// As `kdrtPointQuery4`, with 8 lanes.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtPointQuery8(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery8,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    entry!(scene, false, |s| {
        // SAFETY: per the contract.
        s.with_committed(|c| unsafe { point_query_packet(c, valid, query, context, queryFunc, userPtr) })?
    })
}

/// [`kdrtPointQuery4`] for a packet of 16.
///
/// NULL: as `kdrtPointQuery4`. Errors: as `kdrtPointQuery4`, on the scene's device:
/// `KDRT_ERROR_INVALID_ARGUMENT`, `KDRT_ERROR_INVALID_OPERATION`, `KDRT_ERROR_UNKNOWN`, false
/// returned. Thread safety: thread-safe, as `kdrtPointQuery`.
///
/// # Safety
/// As `kdrtPointQuery4`, with 16 lanes.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtPointQuery16(
    valid: *const i32,
    scene: KDRTScene,
    query: *mut KDRTPointQuery16,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut *mut c_void,
) -> bool {
    entry!(scene, false, |s| {
        // SAFETY: per the contract.
        s.with_committed(|c| unsafe { point_query_packet(c, valid, query, context, queryFunc, userPtr) })?
    })
}
