//! Errors of the `sim` module.

use crate::error::Invalid;

/// Errors of the `sim` module.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// Invalid input (exit status 2).
    #[error("{0}")]
    Invalid(#[from] Invalid),
}

impl SimError {
    /// True when the error is bad input (exit status 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, SimError::Invalid(_))
    }
}
