//! `moving-mass sweep`: parameter studies over a grid of scenario keys, in parallel, resumable.
//!
//! # Grid
//! Each `--vary KEY=FROM:TO:STEP` (values FROM + i·STEP, i = 0..=⌊(TO−FROM)/STEP + 10⁻⁹⌋, each
//! rounded to the decimals written in FROM and STEP, so `0:1.5:0.05` gives 0, 0.05, …, 1.5) or
//! `--vary KEY=v1,v2,…` adds one axis. The grid is their product; **the first `--vary` varies
//! fastest**, so each curve of the plots (first key on x, one curve per value of the others) is
//! a contiguous block of rows. Point `i` has coordinates `i % n₀`, `(i / n₀) % n₁`, ….
//! After the varied keys are set, each `--tie KEY=EXPR` is evaluated in the order given (ties
//! may use varied keys, earlier ties and keys the scenario sets), see [`crate::expr`].
//!
//! # Files in DIR
//! - `sweep.json`: the manifest (the command's identity: tool version, scenario text, the
//!   `--vary` and `--tie` arguments). A different command against the same DIR is refused.
//! - `.sweep-journal.csv`: one line per finished point (`index,` then the row), appended and
//!   written through as each point finishes. A re-run of the same command computes only the
//!   points that are not in it.
//! - `results.csv`: every point in grid order, written atomically at the end; the same bytes
//!   whether the sweep ran at once or was interrupted and resumed.
//! - `rms.svg`, `rms.png`: the four rms levels against the first varied key.
//!
//! # Exit codes
//! 0 all points ran; 3 some points failed (their `error` column says why, and they do not stop
//! the others); 2 bad input (the command itself); 1 anything else.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use moving_mass::model::Model;
use moving_mass::{analysis, modal};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::expr::Expr;
use crate::format::{FIGURES, sig};
use crate::input::{self, Source};
use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Marker, Panel, Series};
use crate::{CliError, ScenarioArgs};

/// Largest grid accepted.
pub const MAX_POINTS: usize = 1_000_000;
/// The manifest's file name.
pub const MANIFEST: &str = "sweep.json";
/// The journal's file name.
pub const JOURNAL: &str = ".sweep-journal.csv";
/// The results' file name.
pub const RESULTS: &str = "results.csv";
/// Version of the files' layout.
const FORMAT: u32 = 1;

/// The value type of a scenario key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number.
    Float,
    /// A whole number (`beam.elements`).
    Integer,
    /// A string such as `solver.scheme`.
    Text,
    /// `output.sensor`: a position (m) or `"mid"`/`"stop"`.
    Sensor,
}

/// Every scalar scenario key, its type and unit. The arrays `profile.times`,
/// `profile.positions` and the file name `profile.file` cannot be swept.
pub const KEYS: &[(&str, Kind, &str)] = &[
    ("beam.length", Kind::Float, "m"),
    ("beam.elements", Kind::Integer, ""),
    ("beam.youngs_modulus", Kind::Float, "Pa"),
    ("beam.density", Kind::Float, "kg/m³"),
    ("beam.area", Kind::Float, "m²"),
    ("beam.second_moment", Kind::Float, "m⁴"),
    ("load.mass", Kind::Float, "kg"),
    ("load.start", Kind::Float, "m"),
    ("load.stop", Kind::Float, "m"),
    ("load.gravity", Kind::Float, "m/s²"),
    ("load.model", Kind::Text, ""),
    ("profile.kind", Kind::Text, ""),
    ("profile.move_time", Kind::Float, "s"),
    ("profile.accel_time", Kind::Float, "s"),
    ("profile.decel_time", Kind::Float, "s"),
    ("profile.jerk_time", Kind::Float, "s"),
    ("profile.residual_time", Kind::Float, "s"),
    ("profile.residual_step", Kind::Float, "s"),
    ("profile.base", Kind::Text, ""),
    ("profile.shaper", Kind::Text, ""),
    ("profile.shaper_frequency", Kind::Float, "Hz"),
    ("profile.shaper_damping", Kind::Float, ""),
    ("damping.mass_coefficient", Kind::Float, "1/s"),
    ("damping.stiffness_coefficient", Kind::Float, "s"),
    ("solver.scheme", Kind::Text, ""),
    ("solver.gamma", Kind::Float, ""),
    ("solver.time_step", Kind::Float, "s"),
    ("solver.initial", Kind::Text, ""),
    ("output.sensor", Kind::Sensor, "m"),
];

/// Keys of the schema that exist but cannot be swept.
const NOT_SWEEPABLE: &[&str] = &["profile.times", "profile.positions", "profile.file"];

/// The result columns after the varied and tied keys.
pub const METRIC_COLUMNS: [&str; 6] = [
    "rms_motion_dynamic_deflection_m",
    "rms_motion_acceleration_m_s2",
    "rms_residual_dynamic_deflection_m",
    "rms_residual_acceleration_m_s2",
    "f1_stop_hz",
    "t1_stop_s",
];

/// A key's type and unit, or a one-line error naming it.
fn key_info(arg_name: &str, key: &str) -> Result<(&'static str, Kind, &'static str), CliError> {
    if let Some(&(k, kind, unit)) = KEYS.iter().find(|(k, _, _)| *k == key) {
        return Ok((k, kind, unit));
    }
    if NOT_SWEEPABLE.contains(&key) {
        return Err(CliError::Input(format!(
            "{arg_name}: `{key}` is not a single value and cannot be swept"
        )));
    }
    Err(CliError::Input(format!(
        "{arg_name}: unknown scenario key `{key}` (keys are written section.name, e.g. profile.decel_time)"
    )))
}

/// One value of a key.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Num(f64),
    Int(i64),
    Text(String),
}

impl Value {
    /// As written in the CSV: Rust's shortest round-trip form for numbers.
    pub fn display(&self) -> String {
        match self {
            Value::Num(v) => v.to_string(),
            Value::Int(v) => v.to_string(),
            Value::Text(s) => s.clone(),
        }
    }

    fn to_toml(&self) -> toml::Value {
        match self {
            Value::Num(v) => toml::Value::Float(*v),
            Value::Int(v) => toml::Value::Integer(*v),
            Value::Text(s) => toml::Value::String(s.clone()),
        }
    }

    /// The numeric value, if any.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Num(v) => Some(*v),
            Value::Int(v) => Some(*v as f64),
            Value::Text(_) => None,
        }
    }
}

/// Number of decimals a number is written with (`0.05` → 2, `1e-3` → 3, `2.5e2` → 0).
fn decimals(s: &str) -> i64 {
    let s = s.trim();
    let (mantissa, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i64>().unwrap_or(0)),
        None => (s, 0),
    };
    let frac = mantissa.split_once('.').map_or(0, |(_, f)| f.len() as i64);
    (frac - exp).max(0)
}

fn integral(arg: &str, key: &str, v: f64) -> Result<i64, CliError> {
    if v.is_finite() && (v - v.round()).abs() <= 1e-9 * v.abs().max(1.0) && v.abs() < 9e15 {
        Ok(v.round() as i64)
    } else {
        Err(CliError::Input(format!(
            "{arg}: `{key}` takes whole numbers (got {v})"
        )))
    }
}

fn parse_number(arg: &str, s: &str) -> Result<f64, CliError> {
    let t = s.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(CliError::Input(format!(
            "{arg}: `{t}` is not a finite number"
        ))),
    }
}

/// One `--vary`: a key and its values.
#[derive(Clone, Debug)]
pub struct Vary {
    /// The argument as given.
    pub arg: String,
    /// The key path.
    pub key: &'static str,
    /// Its unit (may be empty).
    pub unit: &'static str,
    /// The values, in order.
    pub values: Vec<Value>,
}

impl Vary {
    /// Parses `KEY=FROM:TO:STEP` or `KEY=v1,v2,...` (a single value is a list of one).
    pub fn parse(arg: &str) -> Result<Self, CliError> {
        let name = format!("--vary {arg}");
        let Some((key, spec)) = arg.split_once('=') else {
            return Err(CliError::Input(format!(
                "{name}: expected KEY=FROM:TO:STEP or KEY=v1,v2,..."
            )));
        };
        let (key, kind, unit) = key_info(&name, key.trim())?;
        let spec = spec.trim();
        if spec.is_empty() {
            return Err(CliError::Input(format!("{name}: no values after `=`")));
        }
        let values = if spec.contains(':') {
            let parts: Vec<&str> = spec.split(':').collect();
            if parts.len() != 3 {
                return Err(CliError::Input(format!(
                    "{name}: a range is FROM:TO:STEP (three numbers)"
                )));
            }
            if kind == Kind::Text {
                return Err(CliError::Input(format!(
                    "{name}: `{key}` is text; give a list of values"
                )));
            }
            let (from, to, step) = (
                parse_number(&name, parts[0])?,
                parse_number(&name, parts[1])?,
                parse_number(&name, parts[2])?,
            );
            if step == 0.0 {
                return Err(CliError::Input(format!("{name}: STEP must not be 0")));
            }
            let span = (to - from) / step;
            if span < -1e-9 {
                return Err(CliError::Input(format!(
                    "{name}: STEP {step} does not lead from {from} to {to}"
                )));
            }
            let n = (span + 1e-9).floor() + 1.0;
            if n.is_nan() || n > MAX_POINTS as f64 {
                return Err(CliError::Input(format!(
                    "{name}: {n} values, more than the {MAX_POINTS} allowed"
                )));
            }
            let d = decimals(parts[0]).max(decimals(parts[2])).min(17) as usize;
            (0..n as usize)
                .map(|i| {
                    let raw = from + i as f64 * step;
                    let v: f64 = format!("{raw:.d$}").parse().unwrap_or(raw);
                    let v = if v == 0.0 { 0.0 } else { v };
                    match kind {
                        Kind::Integer => integral(&name, key, v).map(Value::Int),
                        _ => Ok(Value::Num(v)),
                    }
                })
                .collect::<Result<Vec<_>, _>>()?
        } else {
            spec.split(',')
                .map(|s| {
                    let s = s.trim();
                    if s.is_empty() {
                        return Err(CliError::Input(format!(
                            "{name}: an empty value in the list"
                        )));
                    }
                    match kind {
                        Kind::Float => parse_number(&name, s).map(Value::Num),
                        Kind::Integer => {
                            integral(&name, key, parse_number(&name, s)?).map(Value::Int)
                        }
                        Kind::Text => Ok(Value::Text(s.to_string())),
                        Kind::Sensor => Ok(match s.parse::<f64>() {
                            Ok(v) if v.is_finite() => Value::Num(v),
                            _ => Value::Text(s.to_string()),
                        }),
                    }
                })
                .collect::<Result<Vec<_>, _>>()?
        };
        Ok(Self {
            arg: arg.to_string(),
            key,
            unit,
            values,
        })
    }

    /// Whether every value is a number (so the key can be an x axis).
    pub fn numeric(&self) -> bool {
        self.values.iter().all(|v| v.as_f64().is_some())
    }
}

/// One `--tie KEY=EXPR`.
#[derive(Clone, Debug)]
pub struct Tie {
    /// The argument as given.
    pub arg: String,
    /// The key path it sets.
    pub key: &'static str,
    /// Its type.
    pub kind: Kind,
    /// The expression.
    pub expr: Expr,
}

impl Tie {
    /// Parses `KEY=EXPR` (keys in EXPR are checked by [`Plan::new`]).
    pub fn parse(arg: &str) -> Result<Self, CliError> {
        let name = format!("--tie {arg}");
        let Some((key, expr)) = arg.split_once('=') else {
            return Err(CliError::Input(format!("{name}: expected KEY=EXPR")));
        };
        let (key, kind, _) = key_info(&name, key.trim())?;
        if kind == Kind::Text {
            return Err(CliError::Input(format!(
                "{name}: `{key}` is text; a tie sets numbers only"
            )));
        }
        let expr = Expr::parse(expr)
            .map_err(|e| CliError::Input(format!("{name}: in the expression: {e}")))?;
        Ok(Self {
            arg: arg.to_string(),
            key,
            kind,
            expr,
        })
    }
}

fn split_key(key: &str) -> (&str, &str) {
    key.split_once('.').unwrap_or(("", key))
}

/// The numeric value of `key` in a scenario table, if it is set to a number.
fn lookup(table: &toml::Table, key: &str) -> Option<f64> {
    let (section, name) = split_key(key);
    match table.get(section)?.as_table()?.get(name)? {
        toml::Value::Float(v) => Some(*v),
        toml::Value::Integer(v) => Some(*v as f64),
        _ => None,
    }
}

/// Sets `key` in a scenario table, creating its section if needed.
fn set(table: &mut toml::Table, key: &str, value: toml::Value) {
    let (section, name) = split_key(key);
    let entry = table
        .entry(section.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if !entry.is_table() {
        *entry = toml::Value::Table(toml::Table::new());
    }
    if let Some(t) = entry.as_table_mut() {
        t.insert(name.to_string(), value);
    }
}

/// A sweep ready to run: the base scenario, the axes and the ties.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The scenario swept.
    pub source: Source,
    base: toml::Table,
    /// The axes, first varying fastest.
    pub varies: Vec<Vary>,
    /// The ties, in evaluation order.
    pub ties: Vec<Tie>,
}

/// One evaluated point: its CSV fields (keys, metrics, error), in column order.
pub type Row = Vec<String>;

impl Plan {
    /// Checks the arguments against the scenario: every key exists, no key is set twice,
    /// every key a tie reads has a number by the time the tie runs, and the grid is not too
    /// large.
    pub fn new(
        source: Source,
        vary_args: &[String],
        tie_args: &[String],
    ) -> Result<Self, CliError> {
        if vary_args.is_empty() {
            return Err(CliError::Input(
                "--vary: give at least one --vary KEY=FROM:TO:STEP or KEY=v1,v2,...".into(),
            ));
        }
        let base = source.table()?;
        // The scenario itself must have the right keys and types (a typo would fail every point).
        input::scenario_from_table(&source.name, base.clone())?;
        let varies = vary_args
            .iter()
            .map(|a| Vary::parse(a))
            .collect::<Result<Vec<_>, _>>()?;
        let ties = tie_args
            .iter()
            .map(|a| Tie::parse(a))
            .collect::<Result<Vec<_>, _>>()?;
        let mut set_by: BTreeMap<&str, String> = BTreeMap::new();
        for (key, arg) in varies
            .iter()
            .map(|v| (v.key, format!("--vary {}", v.arg)))
            .chain(ties.iter().map(|t| (t.key, format!("--tie {}", t.arg))))
        {
            if let Some(first) = set_by.get(key) {
                return Err(CliError::Input(format!(
                    "{arg}: `{key}` is already set by {first}"
                )));
            }
            set_by.insert(key, arg);
        }
        for (i, tie) in ties.iter().enumerate() {
            let name = format!("--tie {}", tie.arg);
            for k in tie.expr.keys() {
                let (k, kind, _) = key_info(&name, k)?;
                if kind == Kind::Text {
                    return Err(CliError::Input(format!(
                        "{name}: `{k}` is text, not a number"
                    )));
                }
                if let Some(v) = varies.iter().find(|v| v.key == k) {
                    if !v.numeric() {
                        return Err(CliError::Input(format!(
                            "{name}: `{k}` takes values that are not numbers in --vary {}",
                            v.arg
                        )));
                    }
                    continue;
                }
                if let Some(j) = ties.iter().position(|t| t.key == k) {
                    if j >= i {
                        return Err(CliError::Input(format!(
                            "{name}: `{k}` is tied {}; a tie may use only earlier ties",
                            if j == i {
                                "by this tie itself"
                            } else {
                                "later"
                            }
                        )));
                    }
                    continue;
                }
                if lookup(&base, k).is_none() {
                    return Err(CliError::Input(format!(
                        "{name}: `{k}` has no numeric value in {} (set it there, or --vary/--tie it)",
                        source.name
                    )));
                }
            }
        }
        let mut n: usize = 1;
        for v in &varies {
            n = n.saturating_mul(v.values.len());
        }
        if n > MAX_POINTS {
            return Err(CliError::Input(format!(
                "--vary: the grid has {n} points, more than the {MAX_POINTS} allowed"
            )));
        }
        Ok(Self {
            source,
            base,
            varies,
            ties,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.varies.iter().map(|v| v.values.len()).product()
    }

    /// Axis indices of point `index` (first axis fastest).
    pub fn coords(&self, index: usize) -> Vec<usize> {
        let mut rest = index;
        self.varies
            .iter()
            .map(|v| {
                let c = rest % v.values.len();
                rest /= v.values.len();
                c
            })
            .collect()
    }

    /// The CSV header.
    pub fn columns(&self) -> Vec<String> {
        self.varies
            .iter()
            .map(|v| v.key.to_string())
            .chain(self.ties.iter().map(|t| t.key.to_string()))
            .chain(METRIC_COLUMNS.iter().map(|c| c.to_string()))
            .chain(std::iter::once("error".to_string()))
            .collect()
    }

    /// The scenario table of a point, its key fields, and the first error setting it up.
    fn point_table(&self, index: usize) -> (toml::Table, Vec<String>, Option<String>) {
        let mut table = self.base.clone();
        let mut fields = Vec::with_capacity(self.varies.len() + self.ties.len());
        for (v, c) in self.varies.iter().zip(self.coords(index)) {
            let value = &v.values[c];
            set(&mut table, v.key, value.to_toml());
            fields.push(value.display());
        }
        let mut error = None;
        for tie in &self.ties {
            if error.is_some() {
                fields.push(String::new());
                continue;
            }
            match tie.expr.eval(&|k| lookup(&table, k)) {
                Err(k) => {
                    error = Some(format!("--tie {}: `{k}` has no numeric value", tie.arg));
                    fields.push(String::new());
                }
                Ok(v) if !v.is_finite() => {
                    error = Some(format!(
                        "--tie {}: the expression evaluates to {v}",
                        tie.arg
                    ));
                    fields.push(v.to_string());
                }
                Ok(v) => {
                    let v = if v == 0.0 { 0.0 } else { v };
                    if tie.kind == Kind::Integer {
                        match integral(&format!("--tie {}", tie.arg), tie.key, v) {
                            Ok(i) => {
                                set(&mut table, tie.key, toml::Value::Integer(i));
                                fields.push(i.to_string());
                            }
                            Err(e) => {
                                error = Some(cli_message(e));
                                fields.push(v.to_string());
                            }
                        }
                    } else {
                        set(&mut table, tie.key, toml::Value::Float(v));
                        fields.push(v.to_string());
                    }
                }
            }
        }
        (table, fields, error)
    }

    /// The validated model of a point (or why it has none).
    pub fn point_model(&self, index: usize) -> Result<Model, String> {
        let (table, _, error) = self.point_table(index);
        if let Some(e) = error {
            return Err(e);
        }
        self.model_of(table).map_err(cli_message)
    }

    fn model_of(&self, table: toml::Table) -> Result<Model, CliError> {
        let mut scenario = input::scenario_from_table(&self.source.name, table)?;
        input::resolve_table_file(&mut scenario, &self.source.dir)?;
        input::validate(&scenario)
    }

    /// Runs point `index` and returns its row. Never fails: a failure is the `error` field.
    pub fn evaluate(&self, index: usize) -> Row {
        let (table, mut fields, error) = self.point_table(index);
        let result = match error {
            Some(e) => Err(e),
            None => std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.metrics(table)))
                .unwrap_or_else(|_| Err("internal error: the simulation panicked".into())),
        };
        match result {
            Ok(m) => {
                fields.extend(m.iter().map(|v| v.map_or(String::new(), |x| x.to_string())));
                fields.push(String::new());
            }
            Err(e) => {
                fields.extend(std::iter::repeat_n(String::new(), METRIC_COLUMNS.len()));
                fields.push(one_line(&e));
            }
        }
        fields
    }

    fn metrics(&self, table: toml::Table) -> Result<[Option<f64>; 6], String> {
        let model = self.model_of(table).map_err(cli_message)?;
        let s = analysis::summarize(&model).map_err(|e| e.to_string())?;
        Ok([
            s.rms.motion.dynamic_deflection_m,
            s.rms.motion.acceleration_m_s2,
            s.rms.residual.dynamic_deflection_m,
            s.rms.residual.acceleration_m_s2,
            s.f1_stop_hz,
            s.t1_stop_s,
        ])
    }

    /// Runs `todo` in parallel; `done(index, row)` is called as each point finishes (from the
    /// worker threads, in no particular order).
    pub fn run(&self, todo: &[usize], progress: &ProgressBar, done: &(dyn Fn(usize, Row) + Sync)) {
        todo.par_iter().for_each(|&i| {
            let row = self.evaluate(i);
            done(i, row);
            progress.inc(1);
        });
    }

    /// Runs every point in parallel and returns the rows in grid order (no files).
    pub fn run_all(&self, progress: &ProgressBar) -> Vec<Row> {
        let rows: Vec<Mutex<Option<Row>>> = (0..self.len()).map(|_| Mutex::new(None)).collect();
        let todo: Vec<usize> = (0..self.len()).collect();
        self.run(&todo, progress, &|i, row| {
            *rows[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(row);
        });
        rows.into_iter()
            .map(|m| {
                m.into_inner()
                    .unwrap_or_else(|e| e.into_inner())
                    .unwrap_or_default()
            })
            .collect()
    }
}

/// The FE model's first bending frequency with the mass at rest at `x` (m from A), Hz, placed
/// as the model's scheme places it ([`moving_mass::modal::first_bending_at`]).
pub fn frequency_at(model: &Model, x: f64) -> Result<Option<f64>, String> {
    modal::first_bending_at(model, x)
        .map(|m| Some(m.frequency_hz))
        .map_err(|e| e.to_string())
}

fn one_line(s: &str) -> String {
    s.replace(['\r', '\n'], " ")
}

fn cli_message(e: CliError) -> String {
    match e {
        CliError::Input(m) | CliError::Partial(m) => m,
        CliError::Other(e) => format!("{e:#}"),
    }
}

/// CSV bytes of one record.
fn csv_record(fields: &[String]) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(fields)?;
    Ok(w.into_inner()?)
}

/// The whole results CSV: header and rows in grid order.
pub fn results_csv(columns: &[String], rows: &[Row]) -> anyhow::Result<Vec<u8>> {
    let mut out = csv_record(columns)?;
    for r in rows {
        out.extend(csv_record(r)?);
    }
    Ok(out)
}

/// Number of rows whose `error` field is set.
pub fn failures(rows: &[Row]) -> usize {
    rows.iter()
        .filter(|r| r.last().is_some_and(|e| !e.is_empty()))
        .count()
}

// ---------------------------------------------------------------------------------------------
// Manifest and journal.

/// What makes two sweeps the same: if any of it differs, the results differ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Identity {
    tool: String,
    version: String,
    format: u32,
    /// FNV-1a 64 of the scenario text (for a quick look; the text itself is compared).
    scenario_hash: String,
    scenario_text: String,
    /// FNV-1a 64 of the table profile's CSV file, if the scenario names one.
    profile_file_hash: Option<String>,
    vary: Vec<String>,
    tie: Vec<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Manifest {
    identity: Identity,
    /// Informational, not compared.
    scenario_name: String,
    grid_order: String,
    points: usize,
    columns: Vec<String>,
}

fn fnv1a64(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

fn identity(plan: &Plan) -> Identity {
    let profile_file_hash = plan
        .base
        .get("profile")
        .and_then(|p| p.get("file"))
        .and_then(|f| f.as_str())
        .map(|f| match std::fs::read(plan.source.dir.join(f)) {
            Ok(b) => fnv1a64(&b),
            Err(_) => "unreadable".to_string(),
        });
    Identity {
        tool: "moving-mass".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        format: FORMAT,
        scenario_hash: fnv1a64(plan.source.text.as_bytes()),
        scenario_text: plan.source.text.clone(),
        profile_file_hash,
        vary: plan.varies.iter().map(|v| v.arg.clone()).collect(),
        tie: plan.ties.iter().map(|t| t.arg.clone()).collect(),
    }
}

fn differences(a: &Identity, b: &Identity) -> Vec<&'static str> {
    let mut d = Vec::new();
    if (a.tool.as_str(), a.version.as_str(), a.format)
        != (b.tool.as_str(), b.version.as_str(), b.format)
    {
        d.push("tool version");
    }
    if a.scenario_text != b.scenario_text || a.profile_file_hash != b.profile_file_hash {
        d.push("scenario");
    }
    if a.vary != b.vary {
        d.push("--vary");
    }
    if a.tie != b.tie {
        d.push("--tie");
    }
    d
}

/// Checks DIR against the plan: a new DIR gets a manifest; an existing one must hold the same
/// sweep.
fn claim_dir(plan: &Plan, dir: &Path) -> Result<(), CliError> {
    let ident = identity(plan);
    let manifest_path = dir.join(MANIFEST);
    if manifest_path.exists() {
        let text = std::fs::read_to_string(&manifest_path)
            .with_context(|| format!("cannot read {}", manifest_path.display()))?;
        let old: Manifest = serde_json::from_str(&text).map_err(|e| {
            CliError::Input(format!(
                "--out {}: {MANIFEST} is not a sweep manifest ({e}); use another directory",
                dir.display()
            ))
        })?;
        let diff = differences(&old.identity, &ident);
        if !diff.is_empty() {
            return Err(CliError::Input(format!(
                "--out {}: holds a different sweep (its {} differ{}); use another --out or delete the directory",
                dir.display(),
                diff.join(", "),
                if diff.len() == 1 { "s" } else { "" }
            )));
        }
        return Ok(());
    }
    for f in [JOURNAL, RESULTS] {
        if dir.join(f).exists() {
            return Err(CliError::Input(format!(
                "--out {}: has a {f} but no {MANIFEST}, so it cannot be checked; use another --out",
                dir.display()
            )));
        }
    }
    output::ensure_dir(dir)?;
    let manifest = Manifest {
        identity: ident,
        scenario_name: plan.source.name.clone(),
        grid_order: "row-major with the first --vary varying fastest".into(),
        points: plan.len(),
        columns: plan.columns(),
    };
    write_atomic(&manifest_path, &output::json_bytes(&manifest)?)?;
    Ok(())
}

/// Reads the journal's complete, well-formed lines (a line cut short by a kill is dropped),
/// and rewrites it with exactly those.
fn load_journal(plan: &Plan, dir: &Path) -> anyhow::Result<Vec<Option<Row>>> {
    let n = plan.len();
    let ncols = plan.columns().len();
    let mut rows: Vec<Option<Row>> = vec![None; n];
    let path = dir.join(JOURNAL);
    let mut header = vec!["index".to_string()];
    header.extend(plan.columns());
    if let Ok(bytes) = std::fs::read(&path) {
        let complete = match bytes.iter().rposition(|&b| b == b'\n') {
            Some(p) => &bytes[..=p],
            None => &[][..],
        };
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(complete);
        for rec in rdr.records() {
            let Ok(rec) = rec else { continue };
            if rec.len() != ncols + 1 {
                continue;
            }
            let Ok(i) = rec[0].parse::<usize>() else {
                continue;
            };
            if i < n && rows[i].is_none() {
                rows[i] = Some(rec.iter().skip(1).map(str::to_string).collect());
            }
        }
    }
    let mut text = csv_record(&header)?;
    for (i, r) in rows.iter().enumerate() {
        if let Some(r) = r {
            let mut rec = vec![i.to_string()];
            rec.extend(r.iter().cloned());
            text.extend(csv_record(&rec)?);
        }
    }
    write_atomic(&path, &text)?;
    Ok(rows)
}

/// What a sweep did.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub points: usize,
    pub computed: usize,
    pub reused: usize,
    pub failed: usize,
    pub seconds: f64,
    pub files: Vec<PathBuf>,
}

/// A progress bar on stderr (hidden when `quiet` or stderr is not a terminal).
pub fn progress_bar(len: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() || len == 0 {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} points  {rate}  {elapsed} elapsed, {eta} left",
    ) {
        pb.set_style(style.with_key(
            "rate",
            |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{} points/s", sig(state.per_sec(), 3));
            },
        ));
    }
    pb
}

/// Runs a sweep into DIR (manifest, journal, results, plots) and reports what it did.
pub fn execute(plan: &Plan, dir: &Path, quiet: bool) -> Result<Report, CliError> {
    claim_dir(plan, dir)?;
    let start = Instant::now();
    let mut rows = load_journal(plan, dir)?;
    let todo: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].is_none()).collect();
    let reused = rows.len() - todo.len();
    let journal_path = dir.join(JOURNAL);
    let journal = OpenOptions::new()
        .append(true)
        .open(&journal_path)
        .with_context(|| format!("cannot open {}", journal_path.display()))?;
    struct Sink {
        journal: File,
        rows: Vec<Option<Row>>,
        error: Option<anyhow::Error>,
    }
    let sink = Mutex::new(Sink {
        journal,
        rows: std::mem::take(&mut rows),
        error: None,
    });
    let progress = progress_bar(todo.len(), quiet);
    plan.run(&todo, &progress, &|i, row| {
        let mut rec = vec![i.to_string()];
        rec.extend(row.iter().cloned());
        let mut s = sink.lock().unwrap_or_else(|e| e.into_inner());
        if s.error.is_none() {
            // One write per line, straight to the file: a kill leaves whole lines (and at
            // most one cut line at the end, which the next run drops).
            let r = csv_record(&rec).and_then(|line| {
                s.journal.write_all(&line)?;
                s.journal.flush()?;
                Ok(())
            });
            if let Err(e) = r {
                s.error = Some(e.context(format!("cannot append to {}", journal_path.display())));
            }
        }
        s.rows[i] = Some(row);
    });
    progress.finish_and_clear();
    let sink = sink.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = sink.error {
        return Err(e.into());
    }
    let _ = sink.journal.sync_all();
    let rows: Vec<Row> = sink
        .rows
        .into_iter()
        .map(Option::unwrap_or_default)
        .collect();
    let columns = plan.columns();
    let results = dir.join(RESULTS);
    write_atomic(&results, &results_csv(&columns, &rows)?)?;
    let mut files = vec![results];
    files.extend(rms_plot(plan, &rows, &dir.join("rms"))?);
    Ok(Report {
        points: rows.len(),
        computed: todo.len(),
        reused,
        failed: failures(&rows),
        seconds: start.elapsed().as_secs_f64(),
        files,
    })
}

// ---------------------------------------------------------------------------------------------
// Plots.

/// A curve of the plots: the rows sharing the values of every key but the first.
pub struct Curve {
    /// "key = value, ..." of the other keys (empty with one key).
    pub label: String,
    /// Row indices, in order of the first key.
    pub rows: Vec<usize>,
}

/// The rows grouped into curves along the first key (contiguous, since it varies fastest).
pub fn curves(plan: &Plan) -> Vec<Curve> {
    let n0 = plan.varies[0].values.len();
    (0..plan.len() / n0)
        .map(|c| {
            let first = c * n0;
            let coords = plan.coords(first);
            let label = plan
                .varies
                .iter()
                .zip(&coords)
                .skip(1)
                .map(|(v, &k)| format!("{} = {}", v.key, v.values[k].display()))
                .collect::<Vec<_>>()
                .join(", ");
            Curve {
                label,
                rows: (first..first + n0).collect(),
            }
        })
        .collect()
}

/// Parses a numeric field (NaN when empty or not a number, which breaks the plotted line).
pub fn num(field: &str) -> f64 {
    field.parse().unwrap_or(f64::NAN)
}

/// Most curves drawn in one plot.
const MAX_CURVES: usize = 40;

/// The rms panels: (title, y label, metric index, scale to the plotted unit).
pub const RMS_PANELS: [(&str, &str, usize, f64); 4] = [
    (
        "Region-1 (moving): rms dynamic deflection",
        "rms (mm)",
        0,
        1e3,
    ),
    ("Region-1 (moving): rms acceleration", "rms (m/s²)", 1, 1.0),
    (
        "Region-2 (residual): rms dynamic deflection",
        "rms (mm)",
        2,
        1e3,
    ),
    (
        "Region-2 (residual): rms acceleration",
        "rms (m/s²)",
        3,
        1.0,
    ),
];

/// Whether T_1m belongs on the x axis of a key (a duration of the profile).
fn time_axis(key: &str) -> bool {
    matches!(
        key,
        "profile.decel_time" | "profile.accel_time" | "profile.jerk_time"
    )
}

/// T_1m markers from the rows' `t1_stop_s` column, when the x axis is a profile duration.
pub fn default_markers(plan: &Plan, rows: &[Row]) -> Vec<Marker> {
    let x_key = &plan.varies[0];
    if !time_axis(x_key.key) || !x_key.numeric() {
        return Vec::new();
    }
    let t1 = plan.varies.len() + plan.ties.len() + 5;
    let t1_of = |r: &Row| r.get(t1).map_or(f64::NAN, |v| num(v));
    t1_markers(&curves(plan), rows, &t1_of, x_key)
}

/// A figure of the chosen rms panels (indices into [`RMS_PANELS`]) against the first varied
/// key, one curve per combination of the other keys; None when the first key is not numeric
/// or there are too many curves to tell apart.
pub fn rms_figure(
    plan: &Plan,
    rows: &[Row],
    title: String,
    panels: &[usize],
    markers: Vec<Marker>,
) -> Option<Figure> {
    let x_key = &plan.varies[0];
    let curves = curves(plan);
    if !x_key.numeric() || curves.len() > MAX_CURVES || rows.len() != plan.len() {
        return None;
    }
    let nkeys = plan.varies.len() + plan.ties.len();
    let x_of = |r: usize| x_key.values[plan.coords(r)[0]].as_f64().unwrap_or(f64::NAN);
    let x_label = if x_key.unit.is_empty() {
        x_key.key.to_string()
    } else {
        format!("{} ({})", x_key.key, x_key.unit)
    };
    let panels = panels
        .iter()
        .map(|&p| {
            let (title, y_label, m, scale) = RMS_PANELS[p];
            Panel {
                title: title.into(),
                x_label: x_label.clone(),
                y_label: y_label.into(),
                series: curves
                    .iter()
                    .enumerate()
                    .map(|(k, c)| {
                        Series::new(
                            if c.label.is_empty() {
                                "rms".to_string()
                            } else {
                                c.label.clone()
                            },
                            c.rows.iter().map(|&r| x_of(r)).collect(),
                            c.rows
                                .iter()
                                .map(|&r| num(&rows[r][nkeys + m]) * scale)
                                .collect(),
                            LineStyle::solid(k),
                        )
                    })
                    .collect(),
                spans: Vec::new(),
                markers: markers.clone(),
                log_y: false,
            }
        })
        .collect();
    Some(Figure::new(title, panels))
}

/// `rms.svg`/`rms.png`: the four rms levels against the first varied key, one curve per
/// combination of the other keys, T_1m marked when the x axis is a duration of the profile.
pub fn rms_plot(plan: &Plan, rows: &[Row], stem: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let title = format!("Sweep of {} over {}", plan.source.name, plan.varies[0].key);
    match rms_figure(
        plan,
        rows,
        title,
        &[0, 1, 2, 3],
        default_markers(plan, rows),
    ) {
        Some(fig) => crate::plot::write_figure(&fig, stem),
        None => Ok(Vec::new()),
    }
}

/// T_1m markers: one if every curve has the same T_1m, else one per curve.
pub fn t1_markers(
    curves: &[Curve],
    rows: &[Row],
    t1_of: &dyn Fn(&Row) -> f64,
    x_key: &Vary,
) -> Vec<Marker> {
    let xs: Vec<f64> = x_key.values.iter().filter_map(Value::as_f64).collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let t1: Vec<(String, f64)> = curves
        .iter()
        .filter_map(|c| {
            c.rows
                .iter()
                .map(|&r| t1_of(&rows[r]))
                .find(|t| t.is_finite())
                .map(|t| (c.label.clone(), t))
        })
        .collect();
    let Some(&(_, first)) = t1.first() else {
        return Vec::new();
    };
    let all_equal = t1
        .iter()
        .all(|(_, t)| (t - first).abs() <= 1e-9 * first.abs());
    let list: Vec<(String, f64)> = if all_equal {
        vec![(format!("T_1m = {} s", sig(first, FIGURES)), first)]
    } else {
        t1.into_iter()
            .map(|(l, t)| (format!("T_1m = {} s ({l})", sig(t, FIGURES)), t))
            .collect()
    };
    list.into_iter()
        .filter(|(_, t)| *t >= lo && *t <= hi)
        .map(|(label, x)| Marker { x, label })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// The command.

/// Arguments of `sweep`.
pub struct SweepArgs<'a> {
    pub scenario: &'a ScenarioArgs,
    pub vary: &'a [String],
    pub tie: &'a [String],
    pub out: &'a Path,
    pub json: bool,
    pub quiet: bool,
}

/// Runs `sweep`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let source = args.scenario.source()?;
    let plan = Plan::new(source, args.vary, args.tie)?;
    let report = execute(&plan, args.out, args.quiet)?;
    if args.json {
        print!("{}", String::from_utf8_lossy(&output::json_bytes(&report)?));
    } else {
        println!(
            "{}: {} points ({} computed, {} from the journal), {} failed, {} s",
            plan.source.name,
            report.points,
            report.computed,
            report.reused,
            report.failed,
            sig(report.seconds, 3)
        );
        let names: Vec<String> = report
            .files
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        println!("wrote {}", names.join(", "));
    }
    if !args.quiet {
        eprintln!(
            "computed {} of {} points ({} already in {})",
            report.computed,
            report.points,
            report.reused,
            args.out.join(JOURNAL).display()
        );
    }
    if report.failed > 0 {
        return Err(CliError::Partial(format!(
            "{} of {} points failed; see the error column of {}",
            report.failed,
            report.points,
            args.out.join(RESULTS).display()
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_inclusive_and_clean() {
        let v = Vary::parse("profile.decel_time=0:1.5:0.05").unwrap();
        assert_eq!(v.values.len(), 31);
        assert_eq!(v.values[3], Value::Num(0.15));
        assert_eq!(v.values[30], Value::Num(1.5));
        let shown: Vec<String> = v.values.iter().map(Value::display).collect();
        assert!(shown.iter().all(|s| s.len() <= 4), "{shown:?}");
        let v = Vary::parse("profile.decel_time=0:1:0.3").unwrap();
        assert_eq!(v.values.len(), 4);
        let v = Vary::parse("beam.length=10:5:-2.5").unwrap();
        assert_eq!(
            v.values,
            vec![Value::Num(10.0), Value::Num(7.5), Value::Num(5.0)]
        );
        let v = Vary::parse("beam.elements=20:100:20").unwrap();
        assert_eq!(v.values[4], Value::Int(100));
        let v = Vary::parse("solver.time_step=1e-3:3e-3:1e-3").unwrap();
        assert_eq!(v.values[2], Value::Num(0.003));
        let v = Vary::parse("output.sensor=mid,2.5").unwrap();
        assert_eq!(v.values, vec![Value::Text("mid".into()), Value::Num(2.5)]);
    }

    #[test]
    fn bad_vary_arguments_name_themselves() {
        for a in [
            "profile.decel_time",
            "profile.decel_tme=0:1:0.1",
            "profile.decel_time=0:1",
            "profile.decel_time=0:1:0",
            "profile.decel_time=1:0:0.1",
            "profile.decel_time=0:x:0.1",
            "beam.elements=10:20:2.5",
            "profile.kind=0:1:1",
            "profile.times=1,2",
            "profile.decel_time=1,,2",
            "load.mass=0:1e9:1e-3",
        ] {
            match Vary::parse(a) {
                Err(CliError::Input(m)) => assert!(m.starts_with(&format!("--vary {a}")), "{m}"),
                other => panic!("{a}: {other:?}"),
            }
        }
    }

    #[test]
    fn decimals_follow_the_text() {
        assert_eq!(decimals("0.05"), 2);
        assert_eq!(decimals("1e-3"), 3);
        assert_eq!(decimals("2.5e2"), 0);
        assert_eq!(decimals("10"), 0);
        assert_eq!(decimals("1.25E-1"), 3);
    }

    /// The key list must be exactly the scalar keys of the `Scenario` schema: serde's
    /// unknown-field error lists each section's fields.
    #[test]
    fn key_list_matches_the_schema() {
        let text = crate::input::example_text("table2-unshaped").unwrap();
        let base: toml::Table = text.parse().unwrap();
        let mut schema = Vec::new();
        for section in ["beam", "load", "profile", "damping", "solver", "output"] {
            let mut t = base.clone();
            set(
                &mut t,
                &format!("{section}.zzz_not_a_key"),
                toml::Value::Integer(1),
            );
            let Err(CliError::Input(msg)) = crate::input::scenario_from_table("x", t) else {
                panic!("{section}: accepted an unknown key");
            };
            let list = msg
                .split("expected")
                .nth(1)
                .unwrap_or_else(|| panic!("{msg}"));
            for name in list.split('`').skip(1).step_by(2) {
                schema.push(format!("{section}.{name}"));
            }
        }
        let mut ours: Vec<String> = KEYS
            .iter()
            .map(|(k, _, _)| k.to_string())
            .chain(NOT_SWEEPABLE.iter().map(|k| k.to_string()))
            .collect();
        schema.sort();
        ours.sort();
        assert_eq!(schema, ours);
    }
}
