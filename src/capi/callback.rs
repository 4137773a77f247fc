//! Calling the host's callbacks, and what an exception thrown from one does.
//!
//! A host written in C++ may throw from a callback: Embree catches what a filter or a monitor
//! throws and reports it as `RTC_ERROR_UNKNOWN` with the exception's message, and an exception
//! the error callback throws reaches the caller of the function that failed (the way C++ hosts
//! turn Embree's errors into their own exceptions). kdrt does the same:
//!
//! - filters and the progress and memory monitors are called through [`catching`], whose frame
//!   is C++ (`callback.cpp`): what they throw is caught there, the query or commit stops, and the
//!   function reports `KDRT_ERROR_UNKNOWN` with the message. Rust cannot catch a C++ exception,
//!   and one that unwound through a traversal or a commit would leave it halfway.
//! - the error callback is called by the boundary after the function's body has returned, its
//!   locks released and its panic guard left (`boundary.rs`), through an `extern "C-unwind"`
//!   pointer: what it throws unwinds through the exported function (`extern "C-unwind"` too) to
//!   its caller, dropping what kdrt held on the way, and leaves kdrt as the error left it.
//!
//! Built without a C++ compiler (`cfg(kdrt_no_cxx)`, see `build.rs`) the callbacks are called
//! directly, and an exception thrown from a filter or monitor ends the process.

use crate::Error;
#[cfg(not(kdrt_no_cxx))]
use std::ffi::c_void;

/// Bytes kept of a thrown exception's message, its NUL included.
#[cfg(not(kdrt_no_cxx))]
const MESSAGE_CAPACITY: usize = 512;

#[cfg(not(kdrt_no_cxx))]
unsafe extern "C" {
    /// `callback.cpp`: calls `call(data)`, 0 when it returns, 1 when it throws (its message in
    /// `message`). Never unwinds.
    fn kdrt_call_catching(
        call: unsafe extern "C-unwind" fn(*mut c_void),
        data: *mut c_void,
        message: *mut std::ffi::c_char,
        capacity: usize,
    ) -> std::ffi::c_int;
}

/// Calls `callback`, a call of the host's function and nothing else: its value, or the error
/// to report when it threw (`KDRT_ERROR_UNKNOWN` with the exception's message).
///
/// `callback` must not panic: between the host's function and the C++ frame that catches, a
/// Rust panic would be caught by C++, which aborts.
pub(crate) fn catching<F: FnOnce() -> R, R>(callback: F) -> Result<R, Error> {
    #[cfg(not(kdrt_no_cxx))]
    {
        let mut call = Call { callback: Some(callback), result: None };
        let mut message = [0u8; MESSAGE_CAPACITY];
        // SAFETY: `call` outlives the call and is what `trampoline::<F, R>` reads; `message`
        // holds `MESSAGE_CAPACITY` bytes.
        let threw = unsafe {
            kdrt_call_catching(
                trampoline::<F, R>,
                (&mut call as *mut Call<F, R>).cast(),
                message.as_mut_ptr().cast(),
                MESSAGE_CAPACITY,
            )
        };
        match (threw, call.result) {
            (0, Some(value)) => Ok(value),
            _ => Err(thrown(&message)),
        }
    }
    #[cfg(kdrt_no_cxx)]
    {
        Ok(callback())
    }
}

/// A callback and its value, passed through C++ as one pointer.
#[cfg(not(kdrt_no_cxx))]
struct Call<F, R> {
    callback: Option<F>,
    result: Option<R>,
}

/// Runs the callback of the [`Call`] at `data`. Its ABI lets the host's exception unwind
/// through it to `kdrt_call_catching`; it holds nothing to drop.
///
/// # Safety
/// `data` points to a live `Call<F, R>`.
#[cfg(not(kdrt_no_cxx))]
unsafe extern "C-unwind" fn trampoline<F: FnOnce() -> R, R>(data: *mut c_void) {
    // SAFETY: per the contract.
    let call = unsafe { &mut *data.cast::<Call<F, R>>() };
    if let Some(callback) = call.callback.take() {
        call.result = Some(callback());
    }
}

/// The error of an exception a host's callback threw, with its message (NUL-terminated in
/// `message`).
#[cfg(not(kdrt_no_cxx))]
#[cold]
#[inline(never)]
fn thrown(message: &[u8]) -> Error {
    let end = message.iter().position(|&b| b == 0).unwrap_or(message.len());
    let text = String::from_utf8_lossy(&message[..end]);
    Error::unknown(format!("a callback threw: {text}"))
}

#[cfg(all(test, not(kdrt_no_cxx)))]
mod tests {
    use super::*;

    #[test]
    fn a_returning_callback_gives_its_value() {
        assert_eq!(catching(|| 7).unwrap(), 7);
    }
}
