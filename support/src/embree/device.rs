//! A device of either library through [`Rtc`], released when dropped.

use super::Rtc;
use crate::constants::rtc::{RTC_DEVICE_PROPERTY_VERSION, RTC_ERROR_NONE, RTC_INVALID_GEOMETRY_ID};
use kdrt::capi::{KDRTDevice, KDRTIntersectContext, RawDeviceProperty, RawIntersectContextFlags};
use std::ffi::CString;

/// A device of one library, released when dropped.
pub struct Device {
    pub rtc: Rtc,
    pub handle: KDRTDevice,
}

// SAFETY: both libraries' devices may be used from any thread (Embree's API contract, which
// kdrt's repeats).
unsafe impl Sync for Device {}

impl Device {
    /// A device made with `config` (for example `threads=2`); an error when the library refuses.
    pub fn new(rtc: Rtc, config: &str) -> Result<Self, String> {
        let text = CString::new(config).map_err(|_| "a device configuration holds no NUL".to_string())?;
        // SAFETY: a NUL-terminated string.
        let handle = unsafe { (rtc.new_device)(text.as_ptr()) };
        if handle.is_null() {
            return Err(format!("the device `{config}` could not be made"));
        }
        Ok(Device { rtc, handle })
    }

    /// The library's version as `major.minor.patch`.
    pub fn version(&self) -> String {
        // SAFETY: a live device.
        let v = unsafe { (self.rtc.get_device_property)(self.handle, RawDeviceProperty(RTC_DEVICE_PROPERTY_VERSION)) };
        format!("{}.{}.{}", v / 10000, v / 100 % 100, v % 100)
    }

    /// The error the device recorded since the last call, as Embree's `u32` (0 for none).
    pub fn error(&self) -> u32 {
        // SAFETY: a live device.
        unsafe { (self.rtc.get_device_error)(self.handle) }
    }

    /// An error when the device recorded one since the last call; `what` says what was done.
    pub fn check(&self, what: &str) -> Result<(), String> {
        match self.error() {
            RTC_ERROR_NONE => Ok(()),
            code => Err(format!("{what}: error {code}")),
        }
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: the device is live, and its scenes were released before (they borrow it).
        unsafe { (self.rtc.release_device)(self.handle) }
    }
}

/// What Embree's inline `rtcInitIntersectContext` writes (it is inline in Embree's header, so it
/// is written out here), with context flags `flags` (an `RTC_INTERSECT_CONTEXT_FLAG_*` value):
/// no filter, no instance.
pub fn context(flags: u32) -> KDRTIntersectContext {
    KDRTIntersectContext {
        flags: RawIntersectContextFlags(flags),
        filter: None,
        instID: [RTC_INVALID_GEOMETRY_ID; kdrt::capi::KDRT_MAX_INSTANCE_LEVEL_COUNT],
    }
}
