//! Errors as Embree reports them: a code per thread and device, where the first error sticks
//! until `kdrtGetDeviceError` reads it, plus an optional callback that hears every error.
//! Errors with no device (a NULL handle, a failed `kdrtNewDevice`) go to a per-thread global
//! code, read with `kdrtGetDeviceError(NULL)`.

use super::enums::KDRTError;
use super::locks::{error_callback, lock};
use super::types::KDRTErrorFunction;
use crate::{Error, ErrorKind};
use std::cell::Cell;
use std::collections::HashMap;
use std::ffi::{CString, c_void};
use std::sync::Mutex;
use std::thread::ThreadId;

thread_local! {
    static GLOBAL_ERROR: Cell<KDRTError> = const { Cell::new(KDRTError::KDRT_ERROR_NONE) };
}

/// Where an error goes: a device's error state, or the thread's global code.
pub(crate) type ErrorSink<'a> = Option<&'a ErrorState>;

/// The user's callback and its opaque pointer.
#[derive(Clone, Copy)]
pub(crate) struct Callback {
    function: KDRTErrorFunction,
    user_ptr: *mut c_void,
}

// SAFETY: kdrt never dereferences `user_ptr`; it only hands it back to the user's callback,
// which the user promised may be called from any thread that reports an error.
unsafe impl Send for Callback {}

/// A device's error state.
#[derive(Default)]
pub(crate) struct ErrorState {
    codes: Mutex<HashMap<ThreadId, KDRTError>>,
    callback: Mutex<Option<Callback>>,
}

impl ErrorState {
    /// Sets (or with a NULL function, clears) the callback.
    pub(crate) fn set_callback(&self, function: KDRTErrorFunction, user_ptr: *mut c_void) {
        let callback = function.map(|_| Callback { function, user_ptr });
        *lock(&self.callback) = callback;
    }

    /// Returns this thread's code and resets it to `NONE`.
    pub(crate) fn take(&self) -> KDRTError {
        lock(&self.codes).remove(&std::thread::current().id()).unwrap_or(KDRTError::KDRT_ERROR_NONE)
    }

    fn record(&self, code: KDRTError) {
        lock(&self.codes).entry(std::thread::current().id()).or_insert(code);
    }
}

/// Takes the calling thread's global error code.
pub(crate) fn take_global() -> KDRTError {
    GLOBAL_ERROR.with(|e| e.replace(KDRTError::KDRT_ERROR_NONE))
}

/// Reports `error`, raised by `function`, to `sink`: the one way an error reaches C. Records
/// its code for the calling thread (unless an earlier one is unread) and calls the device's
/// callback with `function: message`.
pub(crate) fn report(sink: ErrorSink<'_>, function: &str, error: &Error) {
    record(sink, code_of(error.kind), &format!("{function}: {}", error.message));
}

/// Records `code` (unless an earlier one is unread) and calls the callback with `message`.
fn record(sink: ErrorSink<'_>, code: KDRTError, message: &str) {
    let Some(errors) = sink else {
        GLOBAL_ERROR.with(|e| {
            if e.get() == KDRTError::KDRT_ERROR_NONE {
                e.set(code);
            }
        });
        return;
    };
    errors.record(code);
    let callback = *lock(&errors.callback);
    if let Some(Callback { function: Some(function), user_ptr }) = callback {
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the user registered `function` for this device and promised it accepts
        // (userPtr, code, message); `text` outlives the call. What it throws unwinds from here
        // to the exported function's caller (see `callback.rs`).
        error_callback(|| unsafe { function(user_ptr, code, text.as_ptr()) });
    }
}

/// The C code of a core error kind: the one mapping of the core's errors to Embree's codes.
fn code_of(kind: ErrorKind) -> KDRTError {
    match kind {
        ErrorKind::InvalidArgument => KDRTError::KDRT_ERROR_INVALID_ARGUMENT,
        ErrorKind::InvalidOperation => KDRTError::KDRT_ERROR_INVALID_OPERATION,
        ErrorKind::OutOfMemory => KDRTError::KDRT_ERROR_OUT_OF_MEMORY,
        ErrorKind::UnsupportedCpu => KDRTError::KDRT_ERROR_UNSUPPORTED_CPU,
        ErrorKind::Cancelled => KDRTError::KDRT_ERROR_CANCELLED,
        ErrorKind::Unknown => KDRTError::KDRT_ERROR_UNKNOWN,
    }
}
