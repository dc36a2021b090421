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

/// The metric columns of a sweep, after the varied and tied keys.
pub const METRICS: [&str; 6] = [
    "rms_motion_dynamic_deflection_m",
    "rms_motion_acceleration_m_s2",
    "rms_residual_dynamic_deflection_m",
    "rms_residual_acceleration_m_s2",
    "f1_stop_hz",
    "t1_stop_s",
];

/// One evaluated grid point of [`sweep`].
pub struct Point {
    /// The value of each axis, then each tie.
    pub inputs: Vec<Option<Value>>,
    /// The values of [`METRICS`], or why the point failed.
    pub result: Result<[Option<f64>; 6], String>,
}

/// A grid sweep stand-in (TODO: `moving_mass::study` once it lands on main): the product of
/// the axes, the first varying fastest; each tie copies another key's value (`KEY=OTHER`) or
/// sets a number; the points run in parallel and stop early once `cancel` is set.
pub fn sweep(
    base: &Scenario,
    axes: &[(String, Vec<Value>)],
    ties: &[(String, String)],
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<Vec<Point>, InputError> {
    use rayon::prelude::*;
    let len = axes.iter().map(|(_, v)| v.len()).product::<usize>();
    let first = point_inputs(base, axes, ties, 0)?;
    first.1?;
    Ok((0..len)
        .into_par_iter()
        .filter_map(|i| {
            if cancel.load(std::sync::atomic::Ordering::Relaxed) {
                return None;
            }
            let (inputs, scenario) = point_inputs(base, axes, ties, i).ok()?;
            let result = scenario.map_err(|e| e.to_string()).and_then(|s| {
                let model = s.validate().map_err(|e| e.to_string())?;
                let s = moving_mass::analysis::summarize(&model).map_err(|e| e.to_string())?;
                Ok([
                    s.rms.motion.dynamic_deflection_m,
                    s.rms.motion.acceleration_m_s2,
                    s.rms.residual.dynamic_deflection_m,
                    s.rms.residual.acceleration_m_s2,
                    s.f1_stop_hz,
                    s.t1_stop_s,
                ])
            });
            Some(Point { inputs, result })
        })
        .collect())
}

type PointInputs = (Vec<Option<Value>>, Result<Scenario, InputError>);

fn point_inputs(
    base: &Scenario,
    axes: &[(String, Vec<Value>)],
    ties: &[(String, String)],
    index: usize,
) -> Result<PointInputs, InputError> {
    let mut s = base.clone();
    let mut inputs = Vec::new();
    let mut rest = index;
    for (key, values) in axes {
        let v = values[rest % values.len()].clone();
        rest /= values.len();
        if let Err(e) = set(&mut s, key, v.clone()) {
            return Ok((inputs, Err(e)));
        }
        inputs.push(Some(v));
    }
    for (key, expr) in ties {
        let v = match expr.trim().parse::<f64>() {
            Ok(x) => Value::Num(x),
            Err(_) => get(&s, expr.trim()).map_err(|_| {
                InputError::new(
                    format!("tie {key}={expr}"),
                    "only a number or another key is supported until the study module lands",
                )
            })?,
        };
        if let Err(e) = set(&mut s, key, v.clone()) {
            return Ok((inputs, Err(e)));
        }
        inputs.push(Some(v));
    }
    Ok((inputs, Ok(s)))
}
