//! Stand-ins for library calls that are being moved into the library (TODO: replace each with
//! the library's function once it lands, and delete this module): reading TOML, the built-in
//! examples, key paths, the table profile's CSV file.

use std::path::Path;

use moving_mass::InputError;
use moving_mass::scenario::Scenario;
use serde::Deserialize;

/// A scenario value at a key path.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A real number.
    Num(f64),
    /// A whole number.
    Int(i64),
    /// A string.
    Text(String),
}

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

fn tree(s: &Scenario) -> toml::Table {
    toml::Table::try_from(s).expect("a scenario serializes")
}

pub fn get(s: &Scenario, path: &str) -> Result<Value, InputError> {
    let (section, key) = path
        .split_once('.')
        .ok_or_else(|| InputError::new(path, "unknown key"))?;
    let t = tree(s);
    match t.get(section).and_then(|v| v.get(key)) {
        Some(toml::Value::Float(x)) => Ok(Value::Num(*x)),
        Some(toml::Value::Integer(i)) => Ok(Value::Int(*i)),
        Some(toml::Value::String(t)) => Ok(Value::Text(t.clone())),
        _ => Err(InputError::new(path, "unknown or unset key")),
    }
}

pub fn set(s: &mut Scenario, path: &str, value: Value) -> Result<(), InputError> {
    let (section, key) = path
        .split_once('.')
        .ok_or_else(|| InputError::new(path, "unknown key"))?;
    let mut t = tree(s);
    let v = match value {
        Value::Num(x) => toml::Value::Float(x),
        Value::Int(i) if key != "elements" => toml::Value::Float(i as f64),
        Value::Int(i) => toml::Value::Integer(i),
        Value::Text(x) => toml::Value::String(x),
    };
    t.entry(section)
        .or_insert_with(|| toml::Value::Table(Default::default()))
        .as_table_mut()
        .ok_or_else(|| InputError::new(path, "unknown key"))?
        .insert(key.to_string(), v);
    *s = Scenario::deserialize(toml::Value::Table(t))
        .map_err(|e| InputError::new(path, e.message().replace('\n', " ")))?;
    Ok(())
}
