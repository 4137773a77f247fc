//! The boundary every exported function crosses: its handle borrowed, NULL refused, its body
//! run inside the panic guard, its errors sent to the handle's device.
//!
//! Every exported function's body is one of the macros below around the code that translates
//! its arguments: [`entry!`] for a function of a handle whose errors go to its device,
//! [`entry_global!`] for one that reports to the thread's global error (no handle, or one that
//! may be NULL), [`refcount!`] for retain and release. A panic inside becomes a
//! `KDRT_ERROR_UNKNOWN` on the device (or the thread's global error when there is none) and
//! the function returns its documented default (NULL, 0, nothing).

use super::error::{ErrorSink, ErrorState, report};
use crate::Error;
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

/// A handle whose errors go to a device: the device that made it (scenes, geometries), or the
/// device itself.
pub(crate) trait DeviceOwned {
    /// The argument's name in the message for a NULL handle ("scene is NULL").
    const ARGUMENT: &'static str;
    /// The error state of the device errors go to.
    fn errors(&self) -> &ErrorState;

    /// Reports `error`, raised by `function`, to this handle's device. Out of line: errors are
    /// off every hot path.
    #[cold]
    #[inline(never)]
    fn fail(&self, function: &str, error: Error) {
        report(Some(self.errors()), function, &error);
    }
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
        Some(h) => guard(Some(h.errors()), function, default, || body(h)),
        None => {
            report(None, function, &Error::invalid_argument(format!("{} is NULL", H::ARGUMENT)));
            default
        }
    }
}

/// `entry!(handle, function, default, |h| body)`: borrows `handle` (a raw handle argument of
/// an exported function) and runs `body` on it through [`with_handle`]: inside the panic guard,
/// errors to the handle's device, NULL refused naming the argument.
macro_rules! entry {
    ($handle:expr, $function:expr, $default:expr, $body:expr) => {{
        // SAFETY: every exported function takes its handle arguments NULL or live (the contract
        // in its `# Safety` section), and this borrow ends with the call.
        let handle = unsafe { $crate::capi::handle::borrow($handle) };
        $crate::capi::boundary::with_handle(handle, $function, $default, $body)
    }};
}
pub(crate) use entry;

/// `entry_global!(function, default, || body)`: runs `body` inside the panic guard, a panic
/// reported to the calling thread's global error (functions with no handle to report to).
macro_rules! entry_global {
    ($function:expr, $default:expr, $body:expr) => {
        $crate::capi::boundary::guard(None, $function, $default, $body)
    };
}
pub(crate) use entry_global;

/// `refcount!(retain, handle, function)` or `refcount!(release, ...)`: adds or drops a
/// reference of a handle argument inside the panic guard; NULL is ignored.
macro_rules! refcount {
    ($operation:ident, $handle:expr, $function:expr) => {
        $crate::capi::boundary::guard(None, $function, (), || {
            // SAFETY: the handle argument is NULL or live (the exported function's contract);
            // a release gives up the caller's reference, as that contract says.
            unsafe { $crate::capi::handle::$operation($handle) }
        })
    };
}
pub(crate) use refcount;

/// Reports a caught panic with its message, if it has one.
#[cold]
#[inline(never)]
fn report_panic(sink: ErrorSink<'_>, function: &str, payload: Box<dyn Any + Send>) {
    let detail = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown cause".to_string());
    report(sink, function, &Error::unknown(format!("internal error: {detail}")));
}
