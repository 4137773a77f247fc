//! The boundary every exported function crosses: its handle borrowed, NULL refused, its body
//! run inside the panic guard, its error sent to the handle's device.
//!
//! Every exported function's body is one of the macros below around a closure that translates
//! its arguments and returns `Result<T, Error>`: [`entry!`] for a function of a handle whose
//! errors go to its device, [`entry_global!`] for one that reports to the thread's global error
//! (no handle, or one that may be NULL), [`refcount!`] for retain and release. The body's
//! error, or a panic inside it (as `KDRT_ERROR_UNKNOWN`), is reported once, after the body has
//! returned and so after every guard it held is dropped: the user's error callback never runs
//! with a kdrt lock held. The function then returns its documented default (NULL, 0, nothing).
//! The function's name in the message comes from the macro ([`here!`]), never from a string
//! written by hand.

use super::error::{ErrorSink, ErrorState, report};
use crate::Error;
use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The name of the exported function a boundary macro is expanded in, found only when there is
/// an error to report.
pub(crate) type Name = fn() -> &'static str;

/// The function an item path names (`type_name` of an item nested in it,
/// `kdrt::capi::scene::kdrtCommitScene::here`): its last segment that is neither the nested
/// item's nor a closure's.
pub(crate) fn enclosing(path: &'static str) -> &'static str {
    path.rsplit("::").find(|segment| *segment != "here" && *segment != "{{closure}}").unwrap_or(path)
}

/// `here!()`: the [`Name`] of the function it is expanded in, from the path of a function item
/// it declares there; the path is read only when the name is asked for.
macro_rules! here {
    () => {{
        fn here() -> &'static str {
            $crate::capi::boundary::enclosing(::std::any::type_name_of_val(&here))
        }
        here as $crate::capi::boundary::Name
    }};
}
pub(crate) use here;

/// Runs `body` inside the panic guard: its value, or, when it fails or panics, `default` after
/// reporting the error to `sink` under `function`'s name. The report comes after `body` has
/// returned, its guards dropped, and outside the panic guard: an exception the user's error
/// callback throws unwinds from the report to the exported function's caller (`catch_unwind`
/// would abort on it; see `callback.rs`). `catch_unwind` costs nothing on the normal path; the
/// reports are kept out of line.
#[inline]
pub(crate) fn run<T>(sink: ErrorSink<'_>, function: Name, default: T, body: impl FnOnce() -> Result<T, Error>) -> T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(value)) => value,
        Ok(Err(error)) => {
            fail(sink, function, error);
            default
        }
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
}

/// Runs `body` on a borrowed handle through [`run`], with errors going to the handle's device;
/// a NULL handle sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's global error
/// ("`function`: scene is NULL") and returns `default`.
#[inline]
pub(crate) fn with_handle<H: DeviceOwned, T>(
    handle: Option<&H>,
    function: Name,
    default: T,
    body: impl FnOnce(&H) -> Result<T, Error>,
) -> T {
    match handle {
        Some(h) => run(Some(h.errors()), function, default, || body(h)),
        None => {
            null_handle(H::ARGUMENT, function);
            default
        }
    }
}

/// `entry!(handle, default, |h| body)`: borrows `handle` (a raw handle argument of an exported
/// function) and runs `body`, which returns `Result<T, Error>`, on it through [`with_handle`]:
/// inside the panic guard, errors to the handle's device under the exported function's name,
/// NULL refused naming the argument.
macro_rules! entry {
    ($handle:expr, $default:expr, $body:expr) => {{
        // SAFETY: every exported function takes its handle arguments NULL or live (the contract
        // in its `# Safety` section), and this borrow ends with the call.
        let handle = unsafe { $crate::capi::handle::borrow($handle) };
        $crate::capi::boundary::with_handle(handle, $crate::capi::boundary::here!(), $default, $body)
    }};
}
pub(crate) use entry;

/// `entry_global!(default, || body)`: runs `body`, which returns `Result<T, Error>`, through
/// [`run`], its error or panic reported to the calling thread's global error (functions with no
/// handle to report to).
macro_rules! entry_global {
    ($default:expr, $body:expr) => {
        $crate::capi::boundary::run(None, $crate::capi::boundary::here!(), $default, $body)
    };
}
pub(crate) use entry_global;

/// `refcount!(retain, handle)` or `refcount!(release, handle)`: adds or drops a reference of a
/// handle argument inside the panic guard; NULL is ignored.
macro_rules! refcount {
    ($operation:ident, $handle:expr) => {
        $crate::capi::boundary::run(None, $crate::capi::boundary::here!(), (), || {
            // SAFETY: the handle argument is NULL or live (the exported function's contract);
            // a release gives up the caller's reference, as that contract says.
            unsafe { $crate::capi::handle::$operation($handle) };
            Ok(())
        })
    };
}
pub(crate) use refcount;

/// Reports a body's error. Out of line: errors are off every hot path.
#[cold]
#[inline(never)]
fn fail(sink: ErrorSink<'_>, function: Name, error: Error) {
    report(sink, function(), &error);
}

/// Reports a NULL handle to the thread's global error.
#[cold]
#[inline(never)]
fn null_handle(argument: &str, function: Name) {
    report(None, function(), &Error::invalid_argument(format!("{argument} is NULL")));
}

/// Reports a caught panic with its message, if it has one.
#[cold]
#[inline(never)]
fn report_panic(sink: ErrorSink<'_>, function: Name, payload: Box<dyn Any + Send>) {
    let detail = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown cause".to_string());
    report(sink, function(), &Error::unknown(format!("internal error: {detail}")));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kdrtSomeExport() -> &'static str {
        let name = here!();
        let in_closure = Some(()).map(|()| here!()).unwrap();
        assert_eq!(in_closure(), name());
        name()
    }

    #[test]
    fn here_names_the_function_it_is_expanded_in() {
        assert_eq!(kdrtSomeExport(), "kdrtSomeExport");
        assert_eq!(enclosing("kdrt::capi::scene::kdrtCommitScene::here"), "kdrtCommitScene");
    }
}
