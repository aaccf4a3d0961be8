//! Errors of the `io` module.

use std::path::{Path, PathBuf};

use crate::error::Invalid;

/// Errors of the `io` module.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// Invalid input (exit status 2).
    #[error("{0}")]
    Invalid(#[from] Invalid),
    /// Writing a file failed part-way.
    #[error("{}: write failed: {source}", path.display())]
    Write {
        /// The requested output path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

impl IoError {
    /// True when the error is bad input (exit status 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, IoError::Invalid(_))
    }

    /// A failed write to `path`.
    pub fn write(path: &Path, source: std::io::Error) -> Self {
        IoError::Write {
            path: path.to_path_buf(),
            source,
        }
    }
}
