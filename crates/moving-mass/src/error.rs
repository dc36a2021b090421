//! Error types of the library.

/// A scenario value outside its allowed range. The message names the field (as its scenario
/// key, e.g. `beam.length`) and the allowed range, on one line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct InputError {
    /// Scenario key, e.g. `profile.decel_time`.
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl InputError {
    /// An error for `field` with a message stating the allowed range.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Any failure of an analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The input is invalid (exit code 2 in the CLI).
    #[error(transparent)]
    Input(#[from] InputError),
    /// A linear solve failed (a singular or non-finite system).
    #[error("numerical failure: {0}")]
    Numerical(String),
}

impl From<crate::banded::BandError> for Error {
    fn from(e: crate::banded::BandError) -> Self {
        Error::Numerical(e.to_string())
    }
}

/// Result alias of the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;
