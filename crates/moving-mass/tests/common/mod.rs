//! Helpers shared by the integration tests: the worked scenarios of `scenarios/`.
#![allow(dead_code)]

use moving_mass::model::Model;
use moving_mass::scenario::Scenario;

/// Parses a scenario file of the repository's `scenarios/` directory.
pub fn scenario(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    toml::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Parses and validates a scenario file.
pub fn model(name: &str) -> Model {
    scenario(name).validate().unwrap()
}
