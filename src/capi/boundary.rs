//! The panic boundary: no panic unwinds into C.
//!
//! Every exported function runs its body through [`guard`]. A panic inside becomes a
//! `KDRT_ERROR_UNKNOWN` on the device (or the thread's global error when there is none) and
//! the function returns its documented default (NULL, 0, nothing).

use super::device::KDRTDeviceTy;
use super::error::{ErrorSink, report};
use super::types::KDRTError;
use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Runs `body`; on a panic reports it to `sink` naming `function`, and returns `default`.
/// `catch_unwind` costs nothing on the normal path; the report is kept out of line.
#[inline]
pub(crate) fn guard<T>(sink: ErrorSink<'_>, function: &str, default: T, body: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(value) => value,
        Err(payload) => {
            report_panic(sink, function, payload);
            default
        }
    }
}

/// A handle whose errors go to the device that made it (scenes, geometries).
pub(crate) trait DeviceOwned {
    /// The argument's name in the message for a NULL handle ("scene is NULL").
    const ARGUMENT: &'static str;
    /// The device errors go to.
    fn device(&self) -> &KDRTDeviceTy;
}

/// Runs `body` on a borrowed handle inside the panic boundary, with errors going to the
/// handle's device; a NULL handle sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's global error
/// ("`function`: scene is NULL") and returns `default`.
#[inline]
pub(crate) fn with_handle<H: DeviceOwned, T>(
    handle: Option<&H>,
    function: &str,
    default: T,
    body: impl FnOnce(&H) -> T,
) -> T {
    match handle {
        Some(h) => guard(Some(h.device()), function, default, || body(h)),
        None => {
            report(None, KDRTError::KDRT_ERROR_INVALID_ARGUMENT, &format!("{function}: {} is NULL", H::ARGUMENT));
            default
        }
    }
}

/// Reports a caught panic with its message, if it has one.
#[cold]
#[inline(never)]
fn report_panic(sink: ErrorSink<'_>, function: &str, payload: Box<dyn Any + Send>) {
    let detail = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown cause".to_string());
    report(sink, KDRTError::KDRT_ERROR_UNKNOWN, &format!("{function}: internal error: {detail}"));
}
