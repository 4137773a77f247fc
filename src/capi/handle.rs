//! Reference-counted handles: an `Arc<T>` travels to C as a raw pointer.
//!
//! Creating a handle leaks one strong count to the caller; retain adds one, release drops
//! one, and the object is freed when the last count goes. Internal owners (a scene holding its
//! geometries, everything holding its device) keep `Arc`s of their own.

use std::sync::Arc;

/// Hands `value` to C with one reference owned by the caller.
pub(crate) fn into_handle<T>(value: Arc<T>) -> *mut T {
    Arc::into_raw(value).cast_mut()
}

/// Borrows the object behind a handle; `None` for NULL.
///
/// # Safety
/// `handle` is NULL or came from [`into_handle`] and still holds a reference for the duration
/// of the borrow (the C caller's contract: it does not release a handle while using it).
pub(crate) unsafe fn borrow<'a, T>(handle: *mut T) -> Option<&'a T> {
    // SAFETY: per the contract above, a non-NULL handle points to a live `T` inside an `Arc`.
    unsafe { handle.cast_const().as_ref() }
}

/// A new owning `Arc` for the object behind a live, non-NULL handle.
///
/// # Safety
/// As for [`borrow`], and `handle` is not NULL.
pub(crate) unsafe fn share<T>(handle: *mut T) -> Arc<T> {
    // SAFETY: the handle came from `Arc::into_raw` and holds a count, so adding one and
    // rebuilding an `Arc` from it is balanced.
    unsafe {
        Arc::increment_strong_count(handle.cast_const());
        Arc::from_raw(handle.cast_const())
    }
}

/// Adds a reference to a live handle; NULL is ignored (Embree's `rtcRetain*` of NULL is a
/// no-op for kdrt).
///
/// # Safety
/// As for [`borrow`].
pub(crate) unsafe fn retain<T>(handle: *mut T) {
    if !handle.is_null() {
        // SAFETY: a non-NULL handle came from `into_handle` and holds a count (see `share`).
        unsafe { Arc::increment_strong_count(handle.cast_const()) }
    }
}

/// Drops a reference of a live handle, freeing the object with the last one; NULL is ignored.
///
/// # Safety
/// As for [`borrow`]; the caller gives up the reference it releases.
pub(crate) unsafe fn release<T>(handle: *mut T) {
    if !handle.is_null() {
        // SAFETY: the caller owned one count of this `Arc`-backed handle and gives it up.
        unsafe { Arc::decrement_strong_count(handle.cast_const()) }
    }
}
