//! The crate error and the shared "invalid input" record.
//!
//! Every module has its own `thiserror` enum; they are gathered in [`Error`]. Bad input of any
//! kind (a file, a field, an option) is reported through [`Invalid`], which names where the value
//! came from, the field, the value and the rule it breaks. The CLI maps invalid input to exit
//! status 2 and everything else to 1.

use std::fmt;
use std::path::PathBuf;

/// A value that breaks a rule: where it came from, which field, the value, and the rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Where the value came from: a file path, or `command line` for options.
    pub source: String,
    /// The field or option, e.g. `carbody.length_m` or `--speed`.
    pub field: String,
    /// The offending value as written (or a short description of it).
    pub value: String,
    /// The rule it breaks, e.g. `must be > 0`.
    pub rule: String,
}

impl Invalid {
    /// A new invalid-input record.
    pub fn new(
        source: impl Into<String>,
        field: impl Into<String>,
        value: impl fmt::Display,
        rule: impl Into<String>,
    ) -> Self {
        Invalid {
            source: source.into(),
            field: field.into(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// An invalid command-line option.
    pub fn option(
        field: impl Into<String>,
        value: impl fmt::Display,
        rule: impl Into<String>,
    ) -> Self {
        Invalid::new("command line", field, value, rule)
    }
}

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: field `{}` = {}: {}",
            self.source, self.field, self.value, self.rule
        )
    }
}

impl std::error::Error for Invalid {}

/// Any error railride can report.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Invalid input: exit status 2.
    #[error("{0}")]
    Invalid(#[from] Invalid),
    /// Vehicle model construction or analysis.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// Track synthesis or track files.
    #[error(transparent)]
    Track(#[from] crate::track::TrackError),
    /// Signal processing.
    #[error(transparent)]
    Signal(#[from] crate::signal::SignalError),
    /// Comfort evaluation.
    #[error(transparent)]
    Comfort(#[from] crate::comfort::ComfortError),
    /// Simulation runs and sweeps.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// Writing outputs.
    #[error(transparent)]
    Output(#[from] crate::io::IoError),
    /// A file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

impl Error {
    /// True when the error is bad input (the CLI exits with status 2).
    pub fn is_invalid_input(&self) -> bool {
        match self {
            Error::Invalid(_) => true,
            Error::Model(e) => e.is_invalid_input(),
            Error::Track(e) => e.is_invalid_input(),
            Error::Signal(e) => e.is_invalid_input(),
            Error::Comfort(e) => e.is_invalid_input(),
            Error::Sim(e) => e.is_invalid_input(),
            Error::Output(e) => e.is_invalid_input(),
            Error::Read { .. } => true,
        }
    }

    /// Process exit status for this error: 2 for invalid input, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        if self.is_invalid_input() { 2 } else { 1 }
    }
}

/// Result with the crate error.
pub type Result<T, E = Error> = std::result::Result<T, E>;
