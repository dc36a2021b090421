//! Scenarios in requests: a JSON object with the sections and keys of the TOML file
//! (`{"beam": {"length": 10.0, …}, …}`) or `{"toml": "…"}`, the file's text.
//!
//! Both are read by the library's [`Scenario::from_toml_str`] (the JSON object is written out
//! as TOML first, as the Python package's `Scenario.from_dict` does), so a key is refused with
//! the same field and message as the command line tool prints, and validated by
//! [`Scenario::validate`] into a [`Model`]. The server reads no files: a table profile's
//! `profile.file` is refused (give `times` and `positions` inline).

use moving_mass::model::Model;
use moving_mass::profile::ProfileSpec;
use moving_mass::scenario::{Scenario, line_of_key};
use serde_json::Value;

use crate::error::ApiError;

/// A scenario read from a request, with the TOML text it was read from.
#[derive(Clone, Debug)]
pub struct Parsed {
    /// The scenario, not yet validated.
    pub scenario: Scenario,
    /// The TOML text given (`{"toml": …}`), for locating errors; None for a JSON object.
    pub text: Option<String>,
}

impl Parsed {
    /// Validates the scenario; an error names its line when the scenario came as TOML text.
    pub fn model(&self) -> Result<Model, ApiError> {
        self.scenario.validate().map_err(|mut e| {
            e.line = self.text.as_deref().and_then(|t| line_of_key(t, &e.field));
            ApiError::from(e)
        })
    }
}

/// Reads the scenario `value` (a JSON object, or `{"toml": TEXT}`); `field` names it in errors
/// about its shape (`scenario`).
pub fn scenario(value: &Value, field: &str) -> Result<Parsed, ApiError> {
    let shape = || {
        ApiError::bad(
            field,
            "must be an object with the scenario's sections ({\"beam\": {...}, ...}) or {\"toml\": \"...\"}",
        )
    };
    let object = value.as_object().ok_or_else(shape)?;
    let (scenario, text) = match object.get("toml") {
        Some(t) if object.len() == 1 => {
            let text = t.as_str().ok_or_else(shape)?;
            (Scenario::from_toml_str(text)?, Some(text.to_string()))
        }
        _ => {
            let table: toml::Table = serde::Deserialize::deserialize(value).map_err(|e| {
                ApiError::bad(
                    field,
                    format!("not a scenario table ({e}); null values are not allowed"),
                )
            })?;
            let text = toml::to_string(&table)
                .map_err(|e| ApiError::bad(field, format!("not a scenario table ({e})")))?;
            let scenario = Scenario::from_toml_str(&text).map_err(|mut e| {
                e.line = None;
                ApiError::from(e)
            })?;
            (scenario, None)
        }
    };
    if let ProfileSpec::Table { file: Some(_), .. } = &scenario.profile.spec {
        return Err(ApiError::bad(
            "profile.file",
            "is not read by the server; give profile.times and profile.positions inline",
        ));
    }
    Ok(Parsed { scenario, text })
}

/// The scenario of a request body `{"scenario": …, …}`.
pub fn scenario_of(body: &Value) -> Result<Parsed, ApiError> {
    let value = body
        .get("scenario")
        .ok_or_else(|| ApiError::bad("scenario", "is required: the scenario to run"))?;
    scenario(value, "scenario")
}

/// The optional field `name` of a request body, deserialized; an error names it.
pub fn optional<T: serde::de::DeserializeOwned>(
    body: &Value,
    name: &str,
    what: &str,
) -> Result<Option<T>, ApiError> {
    match body.get(name) {
        None | Some(Value::Null) => Ok(None),
        Some(v) => T::deserialize(v)
            .map(Some)
            .map_err(|e| ApiError::bad(name, format!("must be {what} ({e})"))),
    }
}

/// Refuses request fields other than `allowed`, so a misspelt option is an error.
pub fn only(body: &Value, allowed: &[&str]) -> Result<(), ApiError> {
    let object = body
        .as_object()
        .ok_or_else(|| ApiError::bad("body", "must be a JSON object"))?;
    match object.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(ApiError::bad(
            moving_mass::error::escape(k),
            format!("unknown field (allowed: {})", allowed.join(", ")),
        )),
        None => Ok(()),
    }
}
