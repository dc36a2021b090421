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
    /// The 1-based line of the scenario text the error is about, where known (set by
    /// [`crate::scenario::Scenario::from_toml_str`]).
    pub line: Option<usize>,
}

impl InputError {
    /// An error for `field` with a message stating the allowed range.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
            line: None,
        }
    }

    /// The same error, located at `line` (1-based) of the scenario text.
    pub fn at_line(mut self, line: usize) -> Self {
        self.line = Some(line);
        self
    }

    /// One line for a user: `SOURCE:LINE: field: message` (or `SOURCE: field: message` when
    /// the line is unknown), where `source` names the scenario, e.g. its file path.
    pub fn located(&self, source: &str) -> String {
        match self.line {
            Some(line) => format!("{source}:{line}: {self}"),
            None => format!("{source}: {self}"),
        }
    }
}

/// At most this many characters of user text are echoed in a message.
pub const ECHO_CHARS: usize = 80;

/// `text` made safe to echo inside a one-line message: control characters (CR, LF, tab, …),
/// line and paragraph separators (U+2028, U+2029), other invisible characters and `"` and `\`
/// are written as Rust-style escapes (`\r`, `\u{2028}`), and text longer than
/// [`ECHO_CHARS`] characters is cut there and ends in `… (N characters)`, N its full length,
/// so an echo never spans lines and never grows with the input.
pub fn escape(text: &str) -> String {
    match escape_cut(text) {
        (s, None) => s,
        (s, Some(n)) => format!("{s}… ({n} characters)"),
    }
}

/// `text` escaped as by [`escape`] and wrapped in double quotes: `"abc"`, or for long text
/// `"abc…" (N characters)`.
pub fn quote(text: &str) -> String {
    match escape_cut(text) {
        (s, None) => format!("\"{s}\""),
        (s, Some(n)) => format!("\"{s}…\" ({n} characters)"),
    }
}

/// The escaped first [`ECHO_CHARS`] characters of `text`, and its length in characters if
/// it was cut.
fn escape_cut(text: &str) -> (String, Option<usize>) {
    let mut out = String::new();
    for (count, c) in text.chars().enumerate() {
        if count == ECHO_CHARS {
            return (out, Some(text.chars().count()));
        }
        match c {
            '\u{2028}' | '\u{2029}' | '\u{85}' => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.extend(c.escape_debug()),
        }
    }
    (out, None)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echoes_are_escaped_and_cut() {
        assert_eq!(quote("mid"), "\"mid\"");
        assert_eq!(
            quote("a\rb\nc\u{2028}d\u{2029}\"\\\t\u{7}"),
            "\"a\\rb\\nc\\u{2028}d\\u{2029}\\\"\\\\\\t\\u{7}\""
        );
        let long = "é".repeat(1000);
        assert_eq!(
            quote(&long),
            format!("\"{}…\" (1000 characters)", "é".repeat(80))
        );
        assert_eq!(
            escape(&long),
            format!("{}… (1000 characters)", "é".repeat(80))
        );
        assert_eq!(quote(&"x".repeat(80)), format!("\"{}\"", "x".repeat(80)));
    }

    #[test]
    fn located_errors_name_source_and_line() {
        let e = InputError::new("load.mass", "is required in [load]");
        assert_eq!(
            e.located("a.toml"),
            "a.toml: load.mass: is required in [load]"
        );
        assert_eq!(
            e.at_line(9).located("a.toml"),
            "a.toml:9: load.mass: is required in [load]"
        );
    }
}
