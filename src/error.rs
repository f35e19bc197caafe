//! Errors: one kind per C status code, with a message that names the argument, index and value.

use std::fmt;

/// The class of a failure. Each kind maps to exactly one C status code (`PICKCUBE_ERROR_*`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// A required pointer was null (C only), or a slice was missing where a count was given.
    NullArgument,
    /// An argument was out of range, not finite, inconsistent with another argument, or carried
    /// unknown enum values or flag bits.
    InvalidArgument,
    /// A mesh id or object id is stale (removed), foreign (from another scene) or was never valid.
    InvalidHandle,
    /// A caller-owned output buffer is too small; the required count is reported alongside.
    BufferTooSmall,
    /// An allocation failed or a size computation overflowed.
    OutOfMemory,
    /// The object is in use by another thread (a cursor used from two threads at once).
    Busy,
    /// The request is well formed but not supported (for example a newer `struct_size`).
    Unsupported,
    /// A bug inside the library (a caught panic). The call had no effect.
    Internal,
}

/// A failed call: what kind of failure, and a message naming what and where.
///
/// Messages follow one pattern: `"<function>: <argument>[<index>] = <value> <reason>"`, for
/// example `"add_mesh: triangles[3071] = 90211 (triangle 1023, corner 2) >= vertex count 5000"`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    kind: ErrorKind,
    message: String,
}

impl Error {
    /// Creates an error of `kind` with a message.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
        }
    }

    /// Shorthand for [`ErrorKind::InvalidArgument`].
    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidArgument, message)
    }

    /// Shorthand for [`ErrorKind::InvalidHandle`].
    pub fn invalid_handle(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidHandle, message)
    }

    /// The class of the failure.
    pub fn kind(&self) -> ErrorKind {
        self.kind
    }

    /// The human-readable message.
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// Result type of every fallible call in the library.
pub type Result<T> = std::result::Result<T, Error>;
