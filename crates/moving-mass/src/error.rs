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
    /// A computation broke down or produced a non-finite value (exit code 1 in the CLI): a
    /// singular linear system, a failed eigensolve, or NaN/∞ in a result. A result is never
    /// returned with a non-finite value in it.
    #[error("numerical failure: {message}")]
    Numerical {
        /// What failed and, in brackets, its likely cause, on one line.
        message: String,
        /// The row of the band solver where elimination broke down, if that is what failed.
        row: Option<usize>,
        /// The index of the time step (of the time grid) at which it failed, during a run.
        step: Option<usize>,
    },
}

impl Error {
    /// A numerical failure: `what` failed, `likely_cause` says why in the user's terms.
    pub fn numerical(what: impl std::fmt::Display, likely_cause: &str) -> Self {
        Error::Numerical {
            message: format!("{what} (likely cause: {likely_cause})"),
            row: None,
            step: None,
        }
    }

    /// The same error, marked with the time step at which it happened (numerical failures only).
    pub fn at_step(self, index: usize) -> Self {
        match self {
            Error::Numerical { message, row, .. } => Error::Numerical {
                message,
                row,
                step: Some(index),
            },
            other => other,
        }
    }
}

/// The likely cause of a band solver breakdown, in the user's terms.
const SINGULAR_CAUSE: &str = "a singular or ill-conditioned system, from inputs at the extremes \
of their ranges: stiffness, masses, length and time step so far apart that pivots vanish or \
overflow in double precision";

impl From<crate::banded::BandError> for Error {
    fn from(e: crate::banded::BandError) -> Self {
        let row = match e {
            crate::banded::BandError::Singular { row } => Some(row),
            _ => None,
        };
        Error::Numerical {
            message: format!("{e} (likely cause: {SINGULAR_CAUSE})"),
            row,
            step: None,
        }
    }
}

/// Result alias of the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;
