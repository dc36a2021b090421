//! The API's error answers: one JSON object `{"field", "message", "line"}` with the status
//! that says whose fault it is.
//!
//! - 400: bad input — the library's [`moving_mass::InputError`], `field` its key path
//!   (`profile.decel_time`), `message` what is allowed (the text the command line tool prints
//!   after `field: `), `line` the line of the scenario's TOML text where known.
//! - 404: no such example, job or route; 413: the body is over the cap (tower-http's answer).
//! - 422: a numerical failure ([`moving_mass::Error::Numerical`]): valid input the solver
//!   could not carry through; `field` is null.
//! - 429: too many tune jobs running; 500: a panic inside a computation (the server lives on).

use axum::Json;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use serde::Serialize;

/// An error answer of the API.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ApiError {
    /// The HTTP status.
    #[serde(skip)]
    pub status: StatusCode,
    /// The key path or request field at fault (`load.mass`, `positions`), or null.
    pub field: Option<String>,
    /// What is wrong and what is allowed, on one line.
    pub message: String,
    /// The 1-based line of the scenario's TOML text, where known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<usize>,
}

impl ApiError {
    /// A 400 on `field`.
    pub fn bad(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            status: StatusCode::BAD_REQUEST,
            field: Some(field.into()),
            message: message.into(),
            line: None,
        }
    }

    /// Any status with a message and no field.
    pub fn status(status: StatusCode, message: impl Into<String>) -> Self {
        Self {
            status,
            field: None,
            message: message.into(),
            line: None,
        }
    }

    /// A 404 for `what`.
    pub fn not_found(what: impl Into<String>) -> Self {
        Self::status(StatusCode::NOT_FOUND, what)
    }
}

impl From<moving_mass::InputError> for ApiError {
    fn from(e: moving_mass::InputError) -> Self {
        Self {
            status: StatusCode::BAD_REQUEST,
            field: Some(e.field),
            message: e.message,
            line: e.line,
        }
    }
}

impl From<moving_mass::Error> for ApiError {
    fn from(e: moving_mass::Error) -> Self {
        match e {
            moving_mass::Error::Input(i) => i.into(),
            other => Self::status(StatusCode::UNPROCESSABLE_ENTITY, other.to_string()),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, Json(&self)).into_response()
    }
}
