//! The panic boundary: no panic unwinds into C.
//!
//! Every exported function runs its body through [`guard`]. A panic inside becomes a
//! `KDRT_ERROR_UNKNOWN` on the device (or the thread's global error when there is none) and
//! the function returns its documented default (NULL, 0, nothing).

use super::error::{ErrorSink, report};
use super::types::KDRTError;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Runs `body`; on a panic reports it to `sink` naming `function`, and returns `default`.
pub(crate) fn guard<T>(sink: ErrorSink<'_>, function: &str, default: T, body: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(value) => value,
        Err(payload) => {
            let detail = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown cause".to_string());
            report(sink, KDRTError::KDRT_ERROR_UNKNOWN, &format!("{function}: internal error: {detail}"));
            default
        }
    }
}
