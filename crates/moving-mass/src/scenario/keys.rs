//! The one table of scenario keys: every key a scenario file can hold, written `section.name`
//! as in the file, with its value type, unit, allowed range (as text, for messages and the
//! README; the checks themselves are in [`crate::scenario::validate`]) and the profile kinds that use it.
//!
//! [`Scenario::get`] and [`Scenario::set`] read and write one key through the serde value tree
//! (the scenario serialized to a TOML table, the key edited, the table deserialized back), so
//! they follow the schema in [`crate::scenario`] whatever its struct layout. Sweeps, the command
//! line tool and the bindings all address keys this way.

use serde::Deserialize;

use crate::error::InputError;
use crate::scenario::Scenario;

/// The type of the values a key takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    /// A real number.
    Number,
    /// A whole number (`beam.elements`).
    Integer,
    /// Text, such as `solver.scheme`.
    Text,
    /// A number or text (`output.sensor`: a position in m, or `"mid"` / `"stop"`).
    NumberOrText,
    /// A list of numbers (`profile.times`, `profile.positions`): not a single value.
    NumberList,
    /// A list of tables (`beam.point_masses`, `beam.springs`): not a single value. Lists are
    /// not sweepable; edit them in the scenario file.
    TableList,
}

/// One scenario key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Key {
    /// The key path, `section.name`.
    pub path: &'static str,
    /// The type of its values.
    pub value_type: ValueType,
    /// Its SI unit (empty when it has none).
    pub unit: &'static str,
    /// The allowed values, in words.
    pub range: &'static str,
    /// The profile kinds that use it (`None`: every scenario, whatever the kind).
    pub kinds: Option<&'static [&'static str]>,
    /// Whether a sweep can vary or tie it (a single value, not a file name or a list).
    pub sweepable: bool,
}

impl Key {
    /// Whether a scenario of profile kind `kind` uses this key.
    pub fn used_by(&self, kind: &str) -> bool {
        self.kinds.is_none_or(|k| k.contains(&kind))
    }

    /// The section (`beam`) and the name (`length`) of the path.
    pub fn split(&self) -> (&'static str, &'static str) {
        self.path.split_once('.').unwrap_or(("", self.path))
    }

    /// Whether the key is a duration of the motion profile (the keys whose sweeps are read
    /// against T_1m).
    pub fn is_profile_duration(&self) -> bool {
        matches!(
            self.path,
            "profile.move_time" | "profile.accel_time" | "profile.decel_time" | "profile.jerk_time"
        )
    }
}

/// The profile kinds, as written in `profile.kind`.
pub const PROFILE_KINDS: &[&str] = &[
    "trapezoidal",
    "s-curve",
    "cycloidal",
    "shaped",
    "table",
    "limits",
];

const RAMPED: &[&str] = &["trapezoidal", "s-curve", "shaped"];
const TIMED: &[&str] = &["trapezoidal", "s-curve", "cycloidal", "shaped"];
const JERK: &[&str] = &["s-curve", "shaped"];
const SHAPED: &[&str] = &["shaped"];
const TABLE: &[&str] = &["table"];
const LIMITS: &[&str] = &["limits"];
const SHAPED_OR_LIMITS: &[&str] = &["shaped", "limits"];

const fn key(
    path: &'static str,
    value_type: ValueType,
    unit: &'static str,
    range: &'static str,
    kinds: Option<&'static [&'static str]>,
) -> Key {
    Key {
        path,
        value_type,
        unit,
        range,
        kinds,
        sweepable: !matches!(value_type, ValueType::NumberList | ValueType::TableList),
    }
}

use ValueType::{Integer, Number, NumberList, NumberOrText, TableList, Text};

/// Every key of the scenario schema, in the order of the README's reference.
pub const KEYS: &[Key] = &[
    key("beam.length", Number, "m", "> 0", None),
    key("beam.elements", Integer, "", "whole number >= 1", None),
    key("beam.youngs_modulus", Number, "Pa", "> 0", None),
    key("beam.density", Number, "kg/m³", "> 0", None),
    key("beam.area", Number, "m²", "> 0", None),
    key("beam.second_moment", Number, "m⁴", "> 0", None),
    key(
        "beam.supports",
        Text,
        "",
        "\"pinned-pinned\" (default), \"clamped-clamped\", \"clamped-pinned\", \"pinned-clamped\", \"clamped-free\" or \"free-clamped\"",
        None,
    ),
    key(
        "beam.intermediate_supports",
        NumberList,
        "m",
        "distinct nodes inside (0, beam.length)",
        None,
    ),
    key(
        "beam.added_mass_per_length",
        Number,
        "kg/m",
        ">= 0 (default 0)",
        None,
    ),
    key(
        "beam.camber",
        Text,
        "",
        "\"none\" (default) or \"self-weight\"",
        None,
    ),
    key(
        "beam.point_masses",
        TableList,
        "",
        "[{ x = m on a node, mass = kg }, ...], each node once",
        None,
    ),
    key(
        "beam.springs",
        TableList,
        "",
        "[{ x = m on a node, stiffness = N/m }, ...], each node once",
        None,
    ),
    key(
        "load.mass",
        Number,
        "kg",
        ">= 0 (required unless load.axles is given)",
        None,
    ),
    key(
        "load.axles",
        TableList,
        "",
        "1 to 8 tables { offset (m, <= 0), mass (kg), suspension (optional, as load.suspension) }, first offset 0; instead of load.mass",
        None,
    ),
    key(
        "load.suspension",
        TableList,
        "",
        "{ stiffness (N/m), damping (N*s/m, default 0), unsprung_mass (kg, default 0) }: load.mass rides on it; continuous scheme, load.model = \"mass\"",
        None,
    ),
    key(
        "load.start",
        Number,
        "m",
        "in [0, beam.length]; continuous scheme: in [-10 L, 11 L]",
        None,
    ),
    key(
        "load.stop",
        Number,
        "m",
        "as load.start, not load.start",
        None,
    ),
    key("load.gravity", Number, "m/s²", ">= 0 (default 9.81)", None),
    key(
        "load.model",
        Text,
        "",
        "\"mass\" (default), \"mass-no-convective\" or \"force\"",
        None,
    ),
    key(
        "profile.kind",
        Text,
        "",
        "\"trapezoidal\", \"s-curve\", \"cycloidal\", \"shaped\", \"table\" or \"limits\"",
        None,
    ),
    key(
        "profile.move_time",
        Number,
        "s",
        "> 0 (a table profile takes it from its last time; limits derive it)",
        Some(TIMED),
    ),
    key(
        "profile.accel_time",
        Number,
        "s",
        ">= 0, t_a + t_d <= t_m (default 0)",
        Some(RAMPED),
    ),
    key(
        "profile.decel_time",
        Number,
        "s",
        ">= 0, t_a + t_d <= t_m (default 0)",
        Some(RAMPED),
    ),
    key(
        "profile.jerk_time",
        Number,
        "s",
        "in (0, min(t_a, t_d)/2]",
        Some(JERK),
    ),
    key(
        "profile.residual_time",
        Number,
        "s",
        ">= 0 (default 0)",
        None,
    ),
    key(
        "profile.residual_step",
        Number,
        "s",
        "> 0, nodal scheme only (default 0.005)",
        None,
    ),
    key(
        "profile.base",
        Text,
        "",
        "\"trapezoidal\" (default) or \"s-curve\"",
        Some(SHAPED),
    ),
    key(
        "profile.shaper",
        Text,
        "",
        "\"zv\", \"zvd\" or \"ei\" (limits: shapes the deceleration only; default none)",
        Some(SHAPED_OR_LIMITS),
    ),
    key(
        "profile.shaper_frequency",
        Number,
        "Hz",
        "in [1e-6, 1e9] (default f_1 with the mass at the stop)",
        Some(SHAPED_OR_LIMITS),
    ),
    key(
        "profile.shaper_damping",
        Number,
        "",
        "in [0, 0.99] (default the modal damping of mode 1 at the stop)",
        Some(SHAPED_OR_LIMITS),
    ),
    key(
        "profile.accel_shaper",
        Text,
        "",
        "\"zv\", \"zvd\" or \"ei\": shapes the acceleration only (default none)",
        Some(LIMITS),
    ),
    key(
        "profile.accel_shaper_frequency",
        Number,
        "Hz",
        "in [1e-6, 1e9] (default f_1 with the mass at the start)",
        Some(LIMITS),
    ),
    key(
        "profile.accel_shaper_damping",
        Number,
        "",
        "in [0, 0.99] (default the modal damping of mode 1 at the start)",
        Some(LIMITS),
    ),
    key(
        "profile.shaper_frequencies",
        NumberList,
        "Hz",
        "1 to 4 entries, each in [1e-6, 1e9]: the shaper at each frequency, convolved (instead of shaper_frequency; e.g. f_1m and a payload's pendulum frequency)",
        Some(SHAPED),
    ),
    key(
        "profile.shaper_dampings",
        NumberList,
        "",
        "one per shaper_frequencies entry, each in [0, 0.99] (instead of shaper_damping; default shaper_damping or the modal damping of mode 1 at the stop)",
        Some(SHAPED),
    ),
    key(
        "profile.times",
        NumberList,
        "s",
        "strictly increasing from 0",
        Some(TABLE),
    ),
    key(
        "profile.positions",
        NumberList,
        "m",
        "monotone, from load.start to load.stop",
        Some(TABLE),
    ),
    Key {
        path: "profile.file",
        value_type: Text,
        unit: "",
        range: "a CSV file of time_s, position_m, relative to the scenario file",
        kinds: Some(TABLE),
        sweepable: false,
    },
    key(
        "profile.max_velocity",
        Number,
        "m/s",
        "in [1e-6, 1e4]",
        Some(LIMITS),
    ),
    key(
        "profile.max_acceleration",
        Number,
        "m/s²",
        "in [1e-6, 1e6]",
        Some(LIMITS),
    ),
    key(
        "profile.max_jerk",
        Number,
        "m/s³",
        "in [1e-6, 1e9] (default: no jerk limit)",
        Some(LIMITS),
    ),
    key(
        "profile.max_deceleration",
        Number,
        "m/s²",
        "in [1e-6, 1e6] (default profile.max_acceleration)",
        Some(LIMITS),
    ),
    Key {
        path: "moves.to",
        value_type: Number,
        unit: "m",
        range: "as load.start, not the previous position (each [[moves]] entry; instead of [profile])",
        kinds: None,
        sweepable: false,
    },
    Key {
        path: "moves.dwell",
        value_type: Number,
        unit: "s",
        range: "in [0, 1e6] (default 0; the last move's is the residual time)",
        kinds: None,
        sweepable: false,
    },
    key(
        "damping.mass_coefficient",
        Number,
        "1/s",
        ">= 0 (default 0)",
        None,
    ),
    key(
        "damping.stiffness_coefficient",
        Number,
        "s",
        ">= 0 (default 0)",
        None,
    ),
    key(
        "damping.ratio",
        Number,
        "",
        "in [0, 1], exclusive with nonzero coefficients",
        None,
    ),
    key(
        "damping.frequencies",
        NumberList,
        "Hz",
        "[f1, f2], f1 < f2 (default: the bare structure's first two bending frequencies)",
        None,
    ),
    key(
        "solver.scheme",
        Text,
        "",
        "\"continuous\" (default), \"nodal\" or \"modal\"",
        None,
    ),
    key(
        "solver.modes",
        Integer,
        "",
        "whole number in [1, 1e4] and at most 2 beam.elements, modal scheme only (default: the modes below 1/solver.time_step Hz, at least 20)",
        None,
    ),
    key(
        "solver.gamma",
        Number,
        "",
        "in [0, 0.5] (default 0.005)",
        None,
    ),
    key(
        "solver.time_step",
        Number,
        "s",
        "> 0, continuous and modal schemes only (default automatic)",
        None,
    ),
    key(
        "solver.initial",
        Text,
        "",
        "\"static\" (default) or \"undeformed\"",
        None,
    ),
    key("drive.max_velocity", Number, "m/s", "in [1e-6, 1e4]", None),
    key(
        "drive.max_acceleration",
        Number,
        "m/s²",
        "in [1e-6, 1e6]",
        None,
    ),
    key(
        "drive.max_deceleration",
        Number,
        "m/s²",
        "in [1e-6, 1e6] (default drive.max_acceleration)",
        None,
    ),
    key(
        "drive.max_jerk",
        Number,
        "m/s³",
        "in [1e-6, 1e9] (default: not limited)",
        None,
    ),
    key(
        "output.sensor",
        NumberOrText,
        "m",
        "\"mid\" (default), \"stop\", \"tip\" (a cantilever's free end) or a position in [0, beam.length]",
        None,
    ),
    key(
        "output.settle_band_m",
        Number,
        "m",
        "in [1e-15, 1000] (default 5 % of each move's peak dynamic deflection), [[moves]] only",
        None,
    ),
    key(
        "payload.mass",
        Number,
        "kg",
        "in [1e-6, 1e7] (required in [payload])",
        None,
    ),
    key(
        "payload.rope_length",
        Number,
        "m",
        "in [0.001, 1000] (required in [payload])",
        None,
    ),
    key(
        "payload.rope_stiffness",
        Number,
        "N/m",
        "in [0.001, 1e13] (default: a rigid rope)",
        None,
    ),
    key(
        "payload.rope_damping",
        Number,
        "N s/m",
        "in [0, 1e9] (default 0; with payload.rope_stiffness only)",
        None,
    ),
    key(
        "payload.initial_angle",
        Number,
        "rad",
        "in [-1.5, 1.5] (default 0)",
        None,
    ),
];

/// The key of a path, or an error naming it.
pub fn find(path: &str) -> Result<&'static Key, InputError> {
    KEYS.iter().find(|k| k.path == path).ok_or_else(|| {
        InputError::new(
            quoted_path(path),
            "unknown scenario key (keys are written section.name, e.g. profile.decel_time)",
        )
    })
}

/// A key path as echoed in messages: at most 80 characters, control characters escaped.
fn quoted_path(path: &str) -> String {
    let mut s: String = path.chars().take(80).flat_map(char::escape_debug).collect();
    if path.chars().count() > 80 {
        s.push('…');
    }
    s
}

/// One value of a key.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A real number.
    Num(f64),
    /// A whole number.
    Int(i64),
    /// Text.
    Text(String),
}

impl Value {
    /// The numeric value, if any.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Num(v) => Some(*v),
            Value::Int(v) => Some(*v as f64),
            Value::Text(_) => None,
        }
    }

    fn to_toml(&self) -> toml::Value {
        match self {
            Value::Num(v) => toml::Value::Float(*v),
            Value::Int(v) => toml::Value::Integer(*v),
            Value::Text(s) => toml::Value::String(s.clone()),
        }
    }
}

impl std::fmt::Display for Value {
    /// Numbers in their shortest round-trip form ([`shortest`]), text as it is.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Num(v) => f.write_str(&shortest(*v)),
            Value::Int(v) => write!(f, "{v}"),
            Value::Text(s) => f.write_str(s),
        }
    }
}

/// The shortest text that reads back as exactly `v`: plain decimals for 1e-4 <= |v| < 1e16
/// (`0.05`, `2.5`, `1500`), exponent notation otherwise (`1e-20`, `2.5e-5`), `0` for ±0.
pub fn shortest(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return v.to_string();
    }
    let e = format!("{v:e}");
    let exp: i32 = e
        .rsplit_once('e')
        .and_then(|(_, x)| x.parse().ok())
        .unwrap_or(0);
    if (-4..16).contains(&exp) {
        v.to_string()
    } else {
        e
    }
}

/// Converts `value` to the TOML value of `key`, or says why it does not fit the key's type.
fn typed(key: &Key, value: Value) -> Result<toml::Value, InputError> {
    let wrong = |what: &str| {
        InputError::new(
            key.path,
            format!("takes {what} ({}; got {value})", key.range),
        )
    };
    Ok(match (key.value_type, &value) {
        (Number | NumberOrText, Value::Num(_)) => value.to_toml(),
        (Number | NumberOrText, Value::Int(i)) => toml::Value::Float(*i as f64),
        (Number, Value::Text(_)) => return Err(wrong("a number")),
        (Integer, Value::Int(_)) => value.to_toml(),
        (Integer, Value::Num(v)) => match whole(*v) {
            Some(i) => toml::Value::Integer(i),
            None => return Err(wrong("a whole number")),
        },
        (Integer, Value::Text(_)) => return Err(wrong("a whole number")),
        (Text | NumberOrText, Value::Text(_)) => value.to_toml(),
        (Text, _) => return Err(wrong("text")),
        (NumberList, _) => {
            return Err(InputError::new(
                key.path,
                "is a list of numbers, not a single value",
            ));
        }
        (TableList, _) => {
            return Err(InputError::new(
                key.path,
                "is a list of tables, not a single value (edit it in the scenario file)",
            ));
        }
    })
}

/// `v` as a whole number, if it is one (and fits in an i64 exactly).
pub fn whole(v: f64) -> Option<i64> {
    (v.is_finite() && v.fract() == 0.0 && v.abs() < 9.0e15).then_some(v as i64)
}

/// The scenario's TOML table (every key it sets; unset optional keys are absent).
pub(crate) fn table_of(scenario: &Scenario) -> Result<toml::Table, InputError> {
    toml::Table::try_from(scenario)
        .map_err(|e| InputError::new("scenario", format!("cannot be written as TOML: {e}")))
}

/// The scenario of a TOML table. `edited` names the key last set (for the message).
pub(crate) fn scenario_of(table: toml::Table, edited: &str) -> Result<Scenario, InputError> {
    Scenario::deserialize(toml::Value::Table(table)).map_err(|e| {
        let message = e.message().replace(['\r', '\n'], " ");
        // A message that already names its key (`profile.base: must be ...`) keeps that key.
        match message.split_once(": ") {
            Some((path, rest)) if KEYS.iter().any(|k| k.path == path) => {
                InputError::new(path, rest)
            }
            _ => InputError::new(edited, message),
        }
    })
}

/// The value of `key` in a scenario table (`None` when the scenario does not set it).
pub(crate) fn get_in(table: &toml::Table, key: &Key) -> Result<Option<Value>, InputError> {
    let (section, name) = key.split();
    let Some(v) = table.get(section).and_then(|s| s.get(name)) else {
        return Ok(None);
    };
    Ok(Some(match v {
        toml::Value::Float(x) => Value::Num(*x),
        toml::Value::Integer(i) => Value::Int(*i),
        toml::Value::String(s) => Value::Text(s.clone()),
        _ => {
            return Err(InputError::new(
                key.path,
                match key.value_type {
                    TableList => "is a list of tables, not a single value",
                    _ => "is a list of numbers, not a single value",
                },
            ));
        }
    }))
}

/// The profile kind a scenario table names (empty if none).
pub(crate) fn kind_in(table: &toml::Table) -> &str {
    table
        .get("profile")
        .and_then(|p| p.get("kind"))
        .and_then(toml::Value::as_str)
        .unwrap_or("")
}

/// Sets `key` in a scenario table, creating its section if needed. Setting `profile.kind` to a
/// known kind removes the profile keys that kind does not use.
pub(crate) fn set_in(table: &mut toml::Table, key: &Key, value: Value) -> Result<(), InputError> {
    let v = typed(key, value)?;
    let (section, name) = key.split();
    let entry = table
        .entry(section.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let Some(t) = entry.as_table_mut() else {
        return Err(InputError::new(section, "is not a section"));
    };
    t.insert(name.to_string(), v);
    if key.path == "profile.kind" {
        let kind = kind_in(table).to_string();
        if PROFILE_KINDS.contains(&kind.as_str()) {
            for k in KEYS.iter().filter(|k| !k.used_by(&kind)) {
                remove_in(table, k);
            }
        }
    }
    Ok(())
}

/// Removes `key` from a scenario table.
pub(crate) fn remove_in(table: &mut toml::Table, key: &Key) {
    let (section, name) = key.split();
    if let Some(t) = table.get_mut(section).and_then(toml::Value::as_table_mut) {
        t.remove(name);
    }
}

impl Scenario {
    /// The value of the key `path` (e.g. `"profile.decel_time"`).
    ///
    /// # Errors
    /// An unknown key, a key the scenario does not set (an optional key left to its default),
    /// or a list (`profile.times`).
    pub fn get(&self, path: &str) -> Result<Value, InputError> {
        let key = find(path)?;
        get_in(&table_of(self)?, key)?
            .ok_or_else(|| InputError::new(key.path, "is not set in the scenario"))
    }

    /// Sets the key `path` to `value`. Numbers are accepted for whole-number keys when they
    /// are whole; setting `profile.kind` removes the profile keys the new kind does not use.
    /// Ranges are not checked here (see [`Scenario::validate`]).
    ///
    /// # Errors
    /// An unknown key, a value of the wrong type, or a scenario the schema rejects; the
    /// scenario is then unchanged.
    pub fn set(&mut self, path: &str, value: Value) -> Result<(), InputError> {
        let key = find(path)?;
        let mut table = table_of(self)?;
        set_in(&mut table, key, value)?;
        *self = scenario_of(table, key.path)?;
        Ok(())
    }

    /// Removes the optional key `path`, so that its default applies.
    ///
    /// # Errors
    /// An unknown key, or a key the schema requires.
    pub fn unset(&mut self, path: &str) -> Result<(), InputError> {
        let key = find(path)?;
        let mut table = table_of(self)?;
        remove_in(&mut table, key);
        *self = scenario_of(table, key.path)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::{self, IntoDeserializer, value::MapDeserializer, value::SeqDeserializer};

    /// A deserializer error that keeps the field list serde reports for an unknown field.
    #[derive(Debug)]
    struct Probe(Option<Vec<&'static str>>, String);

    impl std::fmt::Display for Probe {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(&self.1)
        }
    }
    impl std::error::Error for Probe {}
    impl de::Error for Probe {
        fn custom<T: std::fmt::Display>(msg: T) -> Self {
            Probe(None, msg.to_string())
        }
        fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
            Probe(Some(expected.to_vec()), field.to_string())
        }
    }

    /// A TOML value deserialized with the [`Probe`] error type.
    struct V(toml::Value);

    impl<'de> IntoDeserializer<'de, Probe> for V {
        type Deserializer = V;
        fn into_deserializer(self) -> V {
            self
        }
    }

    impl<'de> de::Deserializer<'de> for V {
        type Error = Probe;
        fn deserialize_any<W: de::Visitor<'de>>(self, v: W) -> Result<W::Value, Probe> {
            match self.0 {
                toml::Value::Float(x) => v.visit_f64(x),
                toml::Value::Integer(i) => v.visit_i64(i),
                toml::Value::String(s) => v.visit_string(s),
                toml::Value::Boolean(b) => v.visit_bool(b),
                toml::Value::Array(a) => v.visit_seq(SeqDeserializer::new(a.into_iter().map(V))),
                toml::Value::Table(t) => {
                    v.visit_map(MapDeserializer::new(t.into_iter().map(|(k, x)| (k, V(x)))))
                }
                toml::Value::Datetime(d) => v.visit_string(d.to_string()),
            }
        }
        fn deserialize_option<W: de::Visitor<'de>>(self, v: W) -> Result<W::Value, Probe> {
            v.visit_some(self)
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
            unit unit_struct newtype_struct seq tuple tuple_struct map struct enum identifier
            ignored_any
        }
    }

    /// The fields the schema expects where `table` has the unknown key `zzz_not_a_key`.
    fn expected(table: toml::Table) -> Vec<&'static str> {
        match Scenario::deserialize(V(toml::Value::Table(table))) {
            Err(Probe(Some(list), _)) => list,
            other => panic!("no unknown-field error: {other:?}"),
        }
    }

    fn example(kind: &str) -> toml::Table {
        let mut s = Scenario {
            beam: crate::scenario::BeamSection {
                length: 10.0,
                elements: 20,
                youngs_modulus: 2.1e11,
                density: 7850.0,
                area: 1e-3,
                second_moment: 1e-6,
                ..Default::default()
            },
            ..Scenario::default()
        };
        s.load.stop = Some(5.0);
        s.set("profile.kind", Value::Text(kind.into())).unwrap();
        table_of(&s).unwrap()
    }

    /// The table holds exactly the schema's keys: for each section (and each profile kind) the
    /// schema's own list of fields, which serde hands to `unknown_field`, equals the table's.
    #[test]
    fn the_key_table_is_the_schema() {
        let mut schema: Vec<String> = Vec::new();
        for kind in PROFILE_KINDS {
            for section in [
                "beam", "load", "profile", "damping", "solver", "output", "drive", "payload",
            ] {
                let mut t = example(kind);
                let s = t
                    .entry(section)
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                s.as_table_mut()
                    .unwrap()
                    .insert("zzz_not_a_key".into(), toml::Value::Integer(1));
                let fields = expected(t);
                for f in fields {
                    let path = format!("{section}.{f}");
                    if section == "profile" && f != "kind" {
                        let key = find(&path).unwrap_or_else(|e| panic!("{e}"));
                        // A tagged profile enum lists only the kind's fields; a flat struct
                        // lists them all.
                        let _ = key;
                    }
                    if !schema.contains(&path) {
                        schema.push(path);
                    }
                }
            }
        }
        let mut top = example("cycloidal");
        top.insert("zzz_not_a_key".into(), toml::Value::Integer(1));
        let sections = expected(top);
        assert_eq!(
            sections,
            [
                "beam", "load", "profile", "moves", "damping", "solver", "output", "drive",
                "payload"
            ]
        );
        // Each [[moves]] entry: `to` and `dwell` beside the profile keys of its kind.
        schema.extend(["moves.to".to_string(), "moves.dwell".to_string()]);
        let mut ours: Vec<String> = KEYS.iter().map(|k| k.path.to_string()).collect();
        if !schema.contains(&"profile.kind".to_string()) {
            // An internally tagged enum does not list its tag among the fields.
            schema.push("profile.kind".into());
        }
        schema.sort();
        ours.sort();
        assert_eq!(schema, ours);
    }

    /// Every sweepable key of every kind can be set and read back through the schema.
    #[test]
    fn every_key_sets_and_reads_back() {
        for kind in PROFILE_KINDS {
            for key in KEYS.iter().filter(|k| k.sweepable && k.used_by(kind)) {
                let mut s = Scenario::default();
                s.set("profile.kind", Value::Text((*kind).into())).unwrap();
                let v = match key.value_type {
                    Number | NumberOrText => Value::Num(0.25),
                    Integer => Value::Int(7),
                    // The first value the range names, e.g. "trapezoidal".
                    Text => Value::Text(key.range.split('"').nth(1).unwrap_or("x").into()),
                    NumberList | TableList => unreachable!(),
                };
                if key.path == "profile.kind" {
                    continue;
                }
                s.set(key.path, v.clone())
                    .unwrap_or_else(|e| panic!("{kind}: {e}"));
                assert_eq!(s.get(key.path).unwrap(), v, "{kind}: {}", key.path);
            }
        }
    }

    #[test]
    fn set_checks_types_and_switching_kind_drops_unused_keys() {
        let mut s = Scenario::default();
        s.set("profile.kind", Value::Text("trapezoidal".into()))
            .unwrap();
        s.set("profile.decel_time", Value::Num(0.3)).unwrap();
        s.set("profile.move_time", Value::Int(3)).unwrap();
        assert_eq!(s.get("profile.move_time").unwrap(), Value::Num(3.0));
        s.set("beam.elements", Value::Num(40.0)).unwrap();
        assert_eq!(s.get("beam.elements").unwrap(), Value::Int(40));
        assert!(s.set("beam.elements", Value::Num(40.5)).is_err());
        assert!(s.set("beam.length", Value::Text("long".into())).is_err());
        assert!(s.set("solver.scheme", Value::Num(1.0)).is_err());
        assert!(s.set("profile.times", Value::Num(1.0)).is_err());
        let e = s.set("beam.lenght", Value::Num(1.0)).unwrap_err();
        assert_eq!(e.field, "beam.lenght");
        assert!(
            s.get("load.gravity")
                .unwrap_err()
                .message
                .contains("not set")
        );
        s.set("profile.kind", Value::Text("cycloidal".into()))
            .unwrap();
        assert!(s.get("profile.decel_time").is_err());
        assert_eq!(s.get("profile.move_time").unwrap(), Value::Num(3.0));
        s.unset("profile.move_time").unwrap();
        assert!(s.get("profile.move_time").is_err());
    }

    #[test]
    fn numbers_print_in_shortest_round_trip_form() {
        for (v, text) in [
            (0.0, "0"),
            (-0.0, "0"),
            (0.05, "0.05"),
            (1500.0, "1500"),
            (1e-20, "1e-20"),
            (2.5e-5, "2.5e-5"),
            (0.0001, "0.0001"),
            (1e16, "1e16"),
            (0.1 + 0.2, "0.30000000000000004"),
        ] {
            assert_eq!(shortest(v), text);
            if v != 0.0 {
                assert_eq!(text.parse::<f64>().unwrap(), v);
            }
        }
    }
}
