//! Stand-ins for library calls that are being moved into the library (TODO: replace each with
//! the library's function once it lands, and delete this module): reading TOML, the built-in
//! examples, the table profile's CSV file.

use std::path::Path;

use moving_mass::InputError;
use moving_mass::scenario::Scenario;

const EXAMPLES: &[(&str, &str)] = &[
    ("example1", include_str!("../../../scenarios/example1.toml")),
    (
        "table2-unshaped",
        include_str!("../../../scenarios/table2-unshaped.toml"),
    ),
    (
        "table2-shaped",
        include_str!("../../../scenarios/table2-shaped.toml"),
    ),
    (
        "midspan-stop",
        include_str!("../../../scenarios/midspan-stop.toml"),
    ),
];

pub fn example_names() -> Vec<&'static str> {
    EXAMPLES.iter().map(|(n, _)| *n).collect()
}

pub fn example(name: &str) -> Result<Scenario, InputError> {
    let text = EXAMPLES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| {
            InputError::new(
                "example",
                format!(
                    "unknown example \"{name}\" (one of: {})",
                    example_names().join(", ")
                ),
            )
        })?;
    from_toml_str(text)
}

pub fn from_toml_str(text: &str) -> Result<Scenario, InputError> {
    toml::from_str(text)
        .map_err(|e: toml::de::Error| InputError::new("", e.message().replace('\n', " ")))
}

pub fn resolve_table_file(scenario: &Scenario, _dir: &Path) -> Result<Scenario, InputError> {
    if let moving_mass::profile::ProfileSpec::Table { file: Some(_), .. } = &scenario.profile.spec {
        return Err(InputError::new(
            "profile.file",
            "table files are not read by the Python package yet",
        ));
    }
    Ok(scenario.clone())
}
