//! The device's memory monitor (Embree's `rtcSetDeviceMemoryMonitorFunction`): told of the
//! memory a commit's tree and leaf data and a buffer object take (before they are kept, with
//! `post` false) and give back (when freed, with a negative count and `post` true). A false
//! answer to a request fails it with `KDRT_ERROR_OUT_OF_MEMORY`, an exception the monitor throws
//! with `KDRT_ERROR_UNKNOWN`, and what was taken is freed; an exception thrown when told of
//! memory given back has no call to fail and is dropped.

use super::locks::{user_callback, when_unlocked};
use super::types::{KDRTMemoryMonitorFunction, SsizeT};
use crate::Error;
use std::ffi::c_void;

/// A monitor function with the user's pointer.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MemoryMonitor {
    function: unsafe extern "C-unwind" fn(ptr: *mut c_void, bytes: SsizeT, post: bool) -> bool,
    user: *mut c_void,
}

// SAFETY: kdrt hands the pointer back to the user's own callback and never dereferences it;
// Embree's contract lets the monitor be called on any thread that calls the library.
unsafe impl Send for MemoryMonitor {}
// SAFETY: as above.
unsafe impl Sync for MemoryMonitor {}

impl MemoryMonitor {
    /// The monitor of `function` (NULL: none) with `user`.
    pub(crate) fn new(function: KDRTMemoryMonitorFunction, user: *mut c_void) -> Option<MemoryMonitor> {
        function.map(|function| MemoryMonitor { function, user })
    }

    /// Asks for `bytes`: the reservation that gives them back when dropped, or an
    /// out-of-memory error when the monitor refuses.
    pub(crate) fn reserve(self, bytes: usize, what: &str) -> Result<Reservation, Error> {
        let signed = SsizeT::try_from(bytes).unwrap_or(SsizeT::MAX);
        // SAFETY: the user's callback with the user's pointer, as they set them.
        if user_callback(|| unsafe { (self.function)(self.user, signed, false) })? {
            Ok(Reservation { monitor: self, bytes: signed })
        } else {
            Err(Error::out_of_memory(format!("the memory monitor refused the {bytes} bytes of {what}")))
        }
    }
}

/// Memory the monitor granted; dropping it tells the monitor it is free again.
#[derive(Debug)]
pub(crate) struct Reservation {
    monitor: MemoryMonitor,
    bytes: SsizeT,
}

impl Drop for Reservation {
    /// Tells the monitor, once this thread holds no kdrt lock: a buffer or a commit may be
    /// freed while one is held (a binding replaced, a commit published over).
    fn drop(&mut self) {
        let (monitor, bytes) = (self.monitor, self.bytes);
        when_unlocked(move || {
            // SAFETY: the user's callback with the user's pointer, as they set them.
            unsafe { (monitor.function)(monitor.user, -bytes, true) };
        });
    }
}
