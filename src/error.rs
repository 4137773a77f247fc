//! The core's error type. Only the C layer maps it to `KDRT_ERROR_*` codes.

use std::fmt;

/// What went wrong, in the categories of Embree's error codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// An argument is out of range or inconsistent.
    InvalidArgument,
    /// The call is not allowed in the object's current state.
    InvalidOperation,
    /// An allocation or a format limit was exceeded.
    OutOfMemory,
    /// This CPU lacks the instruction set asked for.
    UnsupportedCpu,
    /// The caller's progress monitor stopped the work.
    Cancelled,
    /// A failure of kdrt itself.
    Unknown,
}

/// An error with a message naming what was wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// The category.
    pub kind: ErrorKind,
    /// A sentence for a person, naming the argument or state at fault.
    pub message: String,
}

impl Error {
    /// An [`ErrorKind::InvalidArgument`] error.
    pub fn invalid_argument(message: impl Into<String>) -> Self {
        Error { kind: ErrorKind::InvalidArgument, message: message.into() }
    }

    /// An [`ErrorKind::InvalidOperation`] error.
    pub fn invalid_operation(message: impl Into<String>) -> Self {
        Error { kind: ErrorKind::InvalidOperation, message: message.into() }
    }

    /// An [`ErrorKind::Cancelled`] error.
    pub fn cancelled(message: impl Into<String>) -> Self {
        Error { kind: ErrorKind::Cancelled, message: message.into() }
    }

    /// An [`ErrorKind::OutOfMemory`] error.
    pub fn out_of_memory(message: impl Into<String>) -> Self {
        Error { kind: ErrorKind::OutOfMemory, message: message.into() }
    }

    /// An [`ErrorKind::UnsupportedCpu`] error.
    pub fn unsupported_cpu(message: impl Into<String>) -> Self {
        Error { kind: ErrorKind::UnsupportedCpu, message: message.into() }
    }

    /// An [`ErrorKind::Unknown`] error: a failure of kdrt itself.
    pub fn unknown(message: impl Into<String>) -> Self {
        Error { kind: ErrorKind::Unknown, message: message.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}
