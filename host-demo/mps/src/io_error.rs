//! An I/O error that the crate's errors can carry and still be `Clone` and `PartialEq`.
//!
//! [`std::io::Error`] is neither, but the run and scene errors are compared in tests and
//! cloned into reports; sharing the error behind an [`Arc`] keeps it whole for
//! [`std::error::Error::source`] chains.

use std::fmt;
use std::sync::Arc;

/// A shared [`std::io::Error`]. Two are equal when their kind and message are.
#[derive(Debug, Clone)]
pub struct IoError(Arc<std::io::Error>);

impl IoError {
    /// The OS error.
    #[must_use]
    pub fn get(&self) -> &std::io::Error {
        &self.0
    }
}

impl From<std::io::Error> for IoError {
    fn from(e: std::io::Error) -> Self {
        IoError(Arc::new(e))
    }
}

impl PartialEq for IoError {
    fn eq(&self, other: &Self) -> bool {
        self.0.kind() == other.0.kind() && self.0.to_string() == other.0.to_string()
    }
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

// Transparent: the Display is the OS error's own, so the chain continues below it.
impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}
