//! The caller's intersection context as kdrt reads and writes it during a query: its filter,
//! its instance stack (`instID[0]`, set while an instanced scene's filters and callbacks run,
//! as Embree sets it) and the instance ID the hits of built-in triangles take from it.

use super::types::{KDRTFilterFunctionN, KDRTIntersectContext};
use crate::Hit;
use crate::geometry::NO_INSTANCE;

/// The filter of `context`, if it is not NULL and has one.
///
/// # Safety
/// `context` is NULL or readable.
pub(crate) unsafe fn context_filter(context: *mut KDRTIntersectContext) -> KDRTFilterFunctionN {
    // SAFETY: per the contract; `read_unaligned` asks nothing of alignment.
    (!context.is_null()).then(|| unsafe { context.read_unaligned() }.filter).flatten()
}

/// `hit` as the C API reports it: a hit on the scene's own triangles gets `context`'s
/// `instID[0]` (the instance a host that instances scenes itself is tracing, or
/// `KDRT_INVALID_GEOMETRY_ID`), as Embree copies the context's instance stack into its hits.
///
/// # Safety
/// `context` is NULL or readable.
#[inline]
pub(crate) unsafe fn in_context(hit: Hit, context: *const KDRTIntersectContext) -> Hit {
    if hit.inst_id != NO_INSTANCE || context.is_null() {
        return hit;
    }
    // SAFETY: non-NULL and readable, per the contract; unaligned reads ask nothing of it.
    let [inst_id] = unsafe { std::ptr::addr_of!((*context).instID).read_unaligned() };
    Hit { inst_id, ..hit }
}

/// The context's `instID[0]` set to an instance's ID while its scene's filters or callbacks run,
/// as Embree's instance stack sets it, and set back to `KDRT_INVALID_GEOMETRY_ID` on drop.
pub(crate) struct InstanceStack(*mut KDRTIntersectContext);

impl InstanceStack {
    /// Pushes `inst_id` onto `context`'s stack; nothing for [`NO_INSTANCE`] or a NULL context.
    ///
    /// # Safety
    /// `context` is NULL or writable until the guard drops.
    pub(crate) unsafe fn push(context: *mut KDRTIntersectContext, inst_id: u32) -> Option<InstanceStack> {
        if context.is_null() || inst_id == NO_INSTANCE {
            return None;
        }
        // SAFETY: non-NULL and writable, per the contract; unaligned writes ask nothing of it.
        unsafe { std::ptr::addr_of_mut!((*context).instID).write_unaligned([inst_id]) };
        Some(InstanceStack(context))
    }
}

impl Drop for InstanceStack {
    fn drop(&mut self) {
        // SAFETY: writable until now, per the contract of `push`.
        unsafe { std::ptr::addr_of_mut!((*self.0).instID).write_unaligned([NO_INSTANCE]) };
    }
}
