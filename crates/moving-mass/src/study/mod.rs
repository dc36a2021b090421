//! Parameter studies: a scenario run over a grid of key values.
//!
//! - An [`Axis`] is one key and its values (`KEY=FROM:TO:STEP` or `KEY=v1,v2,...`, exact as
//!   written, see [`axis`]). The grid is the product of the axes; **the first axis varies
//!   fastest**: point `i` has coordinates `i % n₀`, `(i / n₀) % n₁`, ….
//! - A [`Tie`] sets a key from others by an expression ([`expr`]) after the axes are applied;
//!   ties run in the order given and may read varied keys, earlier ties and keys the scenario
//!   sets.
//! - An axis over `profile.kind` is applied first; keys the point's kind does not use (see
//!   [`crate::scenario::keys`]) are left out of that point (their input is `None`).
//! - [`Plan::new`] checks everything that can be checked before running: the keys, the order
//!   of the ties, the grid size, and the full validation of the first grid point for every
//!   value of every text axis (so a bad base scenario fails before anything runs).
//! - [`run`] evaluates points in parallel and hands each typed [`Point`] to the caller's sink,
//!   in the order of `todo`; a cancel flag is checked before each point. A point that fails
//!   (invalid values, a numerical failure, any non-finite result) carries its error and does not
//!   stop the others.
//! - A [`Shard`] `I/N` is one part of a deterministic, work-balancing partition of the grid
//!   ([`shard`]): independent processes run the shards, and a merge puts their rows back in
//!   grid order.
//! - [`Columns`] are the results of the points as the columns of a results table
//!   ([`columns`]); a [`manifest::Manifest`] records what makes two sweeps the same sweep, so
//!   resumed runs, shards and merges can check they belong together ([`manifest`]).

pub mod axis;
pub mod columns;
pub mod expr;
pub mod manifest;
pub mod shard;

use std::sync::atomic::{AtomicBool, Ordering};

use crate::parallel::*;

pub use axis::{Axis, MAX_POINTS};
pub use columns::{Columns, ERROR_COLUMN};
pub use expr::Expr;
pub use shard::{MAX_SHARDS, Shard};

use crate::analysis::{self, Summary};
use crate::error::{Error, InputError};
use crate::model::Model;
use crate::scenario::Scenario;
use crate::scenario::keys::{self, Key, Value, ValueType};

/// One tie: a key set from an expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Tie {
    /// The specification as given (`KEY=EXPR`).
    pub spec: String,
    /// The key set.
    pub key: &'static Key,
    /// The expression.
    pub expr: Expr,
}

fn tie_error(spec: &str, message: impl Into<String>) -> InputError {
    InputError::new(format!("tie {}", axis::quote(spec)), message)
}

impl Tie {
    /// Parses `KEY=EXPR` (the keys EXPR reads are checked by [`Plan::new`]).
    ///
    /// # Errors
    /// No `=`, an unknown, unsweepable or text key, or an expression that does not parse. The
    /// error's field is `tie KEY=EXPR`.
    pub fn parse(spec: &str) -> Result<Tie, InputError> {
        let Some((path, expr)) = spec.split_once('=') else {
            return Err(tie_error(spec, "expected KEY=EXPR"));
        };
        let key = axis::sweepable(path.trim()).map_err(|e| tie_error(spec, e.to_string()))?;
        if key.value_type == ValueType::Text {
            return Err(tie_error(
                spec,
                format!("`{}` is text; a tie sets numbers only", key.path),
            ));
        }
        let expr =
            Expr::parse(expr).map_err(|e| tie_error(spec, format!("in the expression: {e}")))?;
        Ok(Tie {
            spec: spec.to_string(),
            key,
            expr,
        })
    }
}

/// The result columns of a study, in the order of [`Point::metrics`].
pub const METRICS: [&str; 9] = [
    "rms_motion_dynamic_deflection_m",
    "rms_motion_acceleration_m_s2",
    "rms_residual_dynamic_deflection_m",
    "rms_residual_acceleration_m_s2",
    "f1_stop_hz",
    "t1_stop_s",
    "peak_velocity_m_s",
    "peak_acceleration_m_s2",
    "peak_dynamic_deflection_m",
];

/// Peak speed and acceleration of the mass over its move.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionPeaks {
    /// max |ṡ|, m/s.
    pub velocity_m_s: f64,
    /// max |s̈|, m/s².
    pub acceleration_m_s2: f64,
}

/// Samples used for the peak velocity and acceleration of a profile (plus its breakpoints).
const PEAK_SAMPLES: usize = 4001;

/// One evaluated grid point.
#[derive(Clone, Debug)]
pub struct Point {
    /// Its index in the grid.
    pub index: usize,
    /// The value of each axis and then each tie (`None`: left out for this point's profile
    /// kind, or not reached because an earlier tie failed).
    pub inputs: Vec<Option<Value>>,
    /// The summary of the run, or why there is none.
    pub result: Result<Summary, Error>,
    /// Peak speed and acceleration of the mass (when the point validated).
    pub motion: Option<MotionPeaks>,
}

impl Point {
    /// The values of [`METRICS`] (all `None` when the point failed). The peak dynamic
    /// deflection is the larger of the summary's Region-1 and Region-2 peaks.
    pub fn metrics(&self) -> [Option<f64>; 9] {
        let Ok(s) = &self.result else {
            return [None; 9];
        };
        let peak = s
            .peak
            .residual_dynamic_deflection_m
            .map_or(s.peak.motion_dynamic_deflection_m, |r| {
                r.max(s.peak.motion_dynamic_deflection_m)
            });
        [
            s.rms.motion.dynamic_deflection_m,
            s.rms.motion.acceleration_m_s2,
            s.rms.residual.dynamic_deflection_m,
            s.rms.residual.acceleration_m_s2,
            s.f1_stop_hz,
            s.t1_stop_s,
            self.motion.map(|m| m.velocity_m_s),
            self.motion.map(|m| m.acceleration_m_s2),
            Some(peak),
        ]
    }
}

/// A study ready to run: the base scenario, the axes and the ties.
#[derive(Clone, Debug)]
pub struct Plan {
    base: Scenario,
    table: toml::Table,
    axes: Vec<Axis>,
    ties: Vec<Tie>,
}

impl Plan {
    /// Checks the axes and ties against the scenario: every key exists, no key is set twice,
    /// every key a tie reads has a number by the time the tie runs, the grid has at most
    /// [`MAX_POINTS`] points, and the first grid point validates fully for every value of every
    /// text axis (e.g. each `profile.kind`).
    ///
    /// # Errors
    /// The first problem, with the axis or tie (`vary KEY=...`, `tie KEY=...`) or the scenario
    /// key as its field.
    pub fn new(base: Scenario, axes: Vec<Axis>, ties: Vec<Tie>) -> Result<Plan, InputError> {
        if axes.is_empty() {
            return Err(InputError::new(
                "vary",
                "give at least one axis KEY=FROM:TO:STEP or KEY=v1,v2,...",
            ));
        }
        let table = keys::table_of(&base)?;
        check_unique(&axes, &ties)?;
        check_ties(&table, &axes, &ties)?;
        let n = axes
            .iter()
            .fold(1_usize, |n, a| n.saturating_mul(a.values.len()));
        if n > MAX_POINTS {
            return Err(InputError::new(
                "vary",
                format!("the grid has {n} points, more than the {MAX_POINTS} allowed"),
            ));
        }
        let plan = Plan {
            base,
            table,
            axes,
            ties,
        };
        plan.check_first_points()?;
        Ok(plan)
    }

    /// The base scenario.
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    /// The axes, first varying fastest.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The ties, in evaluation order.
    pub fn ties(&self) -> &[Tie] {
        &self.ties
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Whether the grid is empty (never, for a plan that was built).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Axis indices of point `index` (first axis fastest).
    pub fn coords(&self, index: usize) -> Vec<usize> {
        let mut rest = index;
        self.axes
            .iter()
            .map(|a| {
                let c = rest % a.values.len();
                rest /= a.values.len();
                c
            })
            .collect()
    }

    /// The input keys, axes then ties (the first columns of a results table).
    pub fn input_keys(&self) -> Vec<&'static str> {
        self.axes
            .iter()
            .map(|a| a.key.path)
            .chain(self.ties.iter().map(|t| t.key.path))
            .collect()
    }

    /// The inputs and the scenario of point `index`.
    pub fn point(&self, index: usize) -> (Vec<Option<Value>>, Result<Scenario, InputError>) {
        let mut inputs = vec![None; self.axes.len() + self.ties.len()];
        let result = self
            .point_table(index, &mut inputs)
            .and_then(|t| keys::scenario_of(t, "scenario"));
        (inputs, result)
    }

    /// The scenario of point `index`.
    ///
    /// # Errors
    /// A value the key does not take, or a tie that cannot be evaluated.
    pub fn scenario(&self, index: usize) -> Result<Scenario, InputError> {
        self.point(index).1
    }

    /// The validated model of point `index`.
    ///
    /// # Errors
    /// As [`Plan::scenario`], and every validation error.
    pub fn model(&self, index: usize) -> Result<Model, InputError> {
        self.scenario(index)?.validate()
    }

    fn point_table(
        &self,
        index: usize,
        inputs: &mut [Option<Value>],
    ) -> Result<toml::Table, InputError> {
        let mut table = self.table.clone();
        let coords = self.coords(index);
        // The profile kind first: it decides which other keys the point uses.
        let kind_first = |first: bool| {
            self.axes
                .iter()
                .enumerate()
                .filter(move |(_, a)| (a.key.path == "profile.kind") == first)
        };
        for (a, axis) in kind_first(true).chain(kind_first(false)) {
            if !axis.key.used_by(keys::kind_in(&table)) {
                continue;
            }
            let value = axis.values[coords[a]].clone();
            keys::set_in(&mut table, axis.key, value.clone())?;
            inputs[a] = Some(value);
        }
        for (j, tie) in self.ties.iter().enumerate() {
            if !tie.key.used_by(keys::kind_in(&table)) {
                continue;
            }
            let v = tie
                .expr
                .eval(&|k| {
                    keys::find(k)
                        .ok()
                        .and_then(|key| keys::get_in(&table, key).ok().flatten())
                        .and_then(|v| v.as_f64())
                })
                .map_err(|k| {
                    tie_error(
                        &tie.spec,
                        format!("`{k}` has no numeric value at this point"),
                    )
                })?;
            if !v.is_finite() {
                return Err(tie_error(
                    &tie.spec,
                    format!("the expression evaluates to {v}"),
                ));
            }
            let v = if v == 0.0 { 0.0 } else { v };
            let value = match tie.key.value_type {
                ValueType::Integer => Value::Int(keys::whole(v).ok_or_else(|| {
                    tie_error(
                        &tie.spec,
                        format!(
                            "`{}` takes whole numbers (got {})",
                            tie.key.path,
                            keys::shortest(v)
                        ),
                    )
                })?),
                _ => Value::Num(v),
            };
            keys::set_in(&mut table, tie.key, value.clone())?;
            inputs[self.axes.len() + j] = Some(value);
        }
        Ok(table)
    }

    /// Runs point `index`. Never fails: a failure is the point's `result`.
    pub fn evaluate(&self, index: usize) -> Point {
        let (inputs, scenario) = self.point(index);
        let outcome = match scenario {
            Err(e) => Err(Error::Input(e)),
            Ok(s) => std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| evaluate(&s)))
                .unwrap_or_else(|_| {
                    Err(Error::numerical(
                        "the simulation panicked",
                        "an internal error; please report the scenario",
                    ))
                }),
        };
        let (result, motion) = match outcome {
            Ok((s, m)) => (Ok(s), Some(m)),
            Err(e) => (Err(e), None),
        };
        Point {
            index,
            inputs,
            result,
            motion,
        }
    }

    /// Index of the point whose coordinates are all 0 except `coord` on axis `axis`.
    fn index_of(&self, axis: usize, coord: usize) -> usize {
        let stride: usize = self.axes[..axis].iter().map(|a| a.values.len()).product();
        coord * stride
    }

    /// Validates the first grid point, and for each text axis the first point with each of
    /// its values.
    fn check_first_points(&self) -> Result<(), InputError> {
        let mut points = vec![0];
        for (a, axis) in self.axes.iter().enumerate() {
            if !axis.numeric() {
                points.extend((1..axis.values.len()).map(|c| self.index_of(a, c)));
            }
        }
        for index in points {
            let (inputs, scenario) = self.point(index);
            scenario.and_then(|s| s.validate()).map_err(|e| {
                let at = self.describe(&inputs);
                if at.is_empty() {
                    e
                } else {
                    InputError::new(e.field, format!("{} (at the grid point {at})", e.message))
                }
            })?;
        }
        Ok(())
    }

    /// "key = value, ..." of a point's inputs that are set.
    pub fn describe(&self, inputs: &[Option<Value>]) -> String {
        self.input_keys()
            .iter()
            .zip(inputs)
            .filter_map(|(k, v)| v.as_ref().map(|v| format!("{k} = {v}")))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// One-line warnings about the plan: an axis over a profile duration whose step is
    /// coarser than T_1m / 8 (T_1m at the first grid point), which can miss the minima of the
    /// residual vibration near multiples of T_1m.
    pub fn warnings(&self) -> Vec<String> {
        let timed: Vec<(&Axis, f64)> = self
            .axes
            .iter()
            .filter(|a| a.key.is_profile_duration())
            .filter_map(|a| a.coarsest_step().map(|s| (a, s)))
            .collect();
        if timed.is_empty() {
            return Vec::new();
        }
        let Ok(model) = self.model(0) else {
            return Vec::new();
        };
        let Ok(mode) = crate::modal::first_bending_at(&model, model.load().stop) else {
            return Vec::new();
        };
        let t1 = 1.0 / mode.frequency_hz;
        timed
            .into_iter()
            .filter(|(_, step)| *step > t1 / 8.0)
            .map(|(a, step)| {
                format!(
                    "vary {}: steps of up to {} s are coarser than T_1m/8 = {:.4} s (T_1m = {:.4} s at the first point), so minima near multiples of T_1m can be missed",
                    axis::quote(&a.spec),
                    keys::shortest(step),
                    t1 / 8.0,
                    t1
                )
            })
            .collect()
    }
}

/// No key is set by two axes or ties.
fn check_unique(axes: &[Axis], ties: &[Tie]) -> Result<(), InputError> {
    let setters: Vec<(&str, String)> = axes
        .iter()
        .map(|a| (a.key.path, format!("vary {}", axis::quote(&a.spec))))
        .chain(
            ties.iter()
                .map(|t| (t.key.path, format!("tie {}", axis::quote(&t.spec)))),
        )
        .collect();
    for (i, (key, by)) in setters.iter().enumerate() {
        if let Some((_, first)) = setters[..i].iter().find(|(k, _)| k == key) {
            return Err(InputError::new(
                by.clone(),
                format!("`{key}` is already set by {first}"),
            ));
        }
    }
    Ok(())
}

/// Every key a tie reads is a number set by an axis, an earlier tie or the scenario.
fn check_ties(table: &toml::Table, axes: &[Axis], ties: &[Tie]) -> Result<(), InputError> {
    for (i, tie) in ties.iter().enumerate() {
        for k in tie.expr.keys() {
            let key = keys::find(k).map_err(|e| tie_error(&tie.spec, e.to_string()))?;
            if matches!(
                key.value_type,
                ValueType::Text | ValueType::NumberList | ValueType::TableList
            ) {
                return Err(tie_error(&tie.spec, format!("`{k}` is not a number")));
            }
            if let Some(a) = axes.iter().find(|a| a.key.path == key.path) {
                if !a.numeric() {
                    return Err(tie_error(
                        &tie.spec,
                        format!(
                            "`{k}` takes values that are not numbers in vary {}",
                            axis::quote(&a.spec)
                        ),
                    ));
                }
                continue;
            }
            if let Some(j) = ties.iter().position(|t| t.key.path == key.path) {
                if j >= i {
                    return Err(tie_error(
                        &tie.spec,
                        format!(
                            "`{k}` is tied {}; a tie may use only earlier ties",
                            if j == i {
                                "by this tie itself"
                            } else {
                                "later"
                            }
                        ),
                    ));
                }
                continue;
            }
            let value = keys::get_in(table, key).ok().flatten();
            if value.as_ref().and_then(Value::as_f64).is_none() {
                return Err(tie_error(
                    &tie.spec,
                    format!(
                        "`{k}` has no numeric value in the scenario (set it there, or vary or tie it)"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Validates and simulates one scenario: its summary (every value finite) and the mass's peak
/// speed and acceleration.
fn evaluate(scenario: &Scenario) -> Result<(Summary, MotionPeaks), Error> {
    let model = scenario.validate()?;
    let summary = analysis::summarize(&model)?;
    if let Some(field) = non_finite(&summary) {
        return Err(Error::numerical(
            format!("the result's {field} is not a finite number"),
            "inputs far outside their physical range, or a time step too coarse for the stiffness",
        ));
    }
    let motion = model.motion();
    let (v, a) = unit_peaks(motion.shape());
    let d = motion.travel().abs();
    Ok((
        summary,
        MotionPeaks {
            velocity_m_s: v * d,
            acceleration_m_s2: a * d,
        },
    ))
}

/// How many unit shapes' peaks a thread remembers ([`unit_peaks`]).
const PEAK_CACHE_SIZE: usize = 256;

std::thread_local! {
    /// The peaks of the unit shapes this thread evaluated last, keyed by the shape's `Debug`
    /// text (every field of every shape, floats to their shortest round-trip digits).
    static PEAK_CACHE: std::cell::RefCell<Vec<(String, (f64, f64))>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// [`crate::profile::peak_velocity_and_acceleration`] of a unit shape with [`PEAK_SAMPLES`],
/// remembered per thread: a grid repeats each profile across the other axes (a t_d × mass grid
/// has as many shapes as t_d values), and the 4 000-sample scan costs more than a short modal
/// run's steps. The same function on the same shape, so the same bits.
fn unit_peaks(shape: &dyn crate::profile::UnitMotion) -> (f64, f64) {
    let key = format!("{shape:?}");
    if let Some(p) = PEAK_CACHE.with_borrow(|c| c.iter().find(|(k, _)| *k == key).map(|e| e.1)) {
        return p;
    }
    let peaks = crate::profile::peak_velocity_and_acceleration(shape, PEAK_SAMPLES);
    PEAK_CACHE.with_borrow_mut(|c| {
        if c.len() == PEAK_CACHE_SIZE {
            c.remove(0);
        }
        c.push((key, peaks));
    });
    peaks
}

/// The name of the first value of a summary that is not finite, if any.
pub fn non_finite(s: &Summary) -> Option<&'static str> {
    let values: [(&'static str, Option<f64>); 16] = [
        ("sensor_position_m", Some(s.sensor_position_m)),
        ("time_step_s", s.time_step_s),
        ("move_time_s", Some(s.move_time_s)),
        ("end_time_s", Some(s.end_time_s)),
        ("initial_deflection_m", Some(s.initial_deflection_m)),
        ("min_deflection_m", Some(s.min_deflection_m)),
        ("min_deflection_time_s", Some(s.min_deflection_time_s)),
        (
            "rms.motion.dynamic_deflection_m",
            s.rms.motion.dynamic_deflection_m,
        ),
        (
            "rms.motion.acceleration_m_s2",
            s.rms.motion.acceleration_m_s2,
        ),
        (
            "rms.residual.dynamic_deflection_m",
            s.rms.residual.dynamic_deflection_m,
        ),
        (
            "rms.residual.acceleration_m_s2",
            s.rms.residual.acceleration_m_s2,
        ),
        (
            "peak.residual_dynamic_deflection_m",
            s.peak.residual_dynamic_deflection_m,
        ),
        (
            "peak.residual_acceleration_m_s2",
            s.peak.residual_acceleration_m_s2,
        ),
        (
            "peak.motion_dynamic_deflection_m",
            Some(s.peak.motion_dynamic_deflection_m),
        ),
        ("f1_stop_hz", s.f1_stop_hz),
        ("t1_stop_s", s.t1_stop_s),
    ];
    values
        .into_iter()
        .find(|(_, v)| v.is_some_and(|v| !v.is_finite()))
        .map(|(name, _)| name)
}

/// Evaluates the points `todo` of `plan` in parallel (on the current rayon pool) and hands
/// each to `sink` on the calling thread, in the order of `todo`. Points are evaluated a few per
/// worker at a time; `cancel` is checked before each point, and once it is set no further
/// point is started or handed over. Returns the number of points handed to `sink`.
pub fn run(plan: &Plan, todo: &[usize], cancel: &AtomicBool, mut sink: impl FnMut(Point)) -> usize {
    let chunk = (4 * crate::parallel::threads()).max(1);
    let mut done = 0;
    for part in todo.chunks(chunk) {
        if cancel.load(Ordering::Relaxed) {
            break;
        }
        let points: Vec<Option<Point>> = part
            .par_iter()
            .map(|&i| (!cancel.load(Ordering::Relaxed)).then(|| plan.evaluate(i)))
            .collect();
        for p in points.into_iter().flatten() {
            if cancel.load(Ordering::Relaxed) {
                return done;
            }
            sink(p);
            done += 1;
        }
    }
    done
}

/// Every point of `plan`, in grid order.
pub fn run_all(plan: &Plan, cancel: &AtomicBool) -> Vec<Point> {
    let todo: Vec<usize> = (0..plan.len()).collect();
    let mut out = Vec::with_capacity(todo.len());
    run(plan, &todo, cancel, |p| out.push(p));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"
[beam]
length = 10.0
elements = 10
youngs_modulus = 206.8e9
density = 7820.0
area = 9.0024e-4
second_moment = 1.04e-6
[load]
mass = 70.0
start = 0.0
stop = 5.0
[profile]
kind = "trapezoidal"
move_time = 1.0
accel_time = 0.2
decel_time = 0.2
residual_time = 0.2
[solver]
time_step = 0.01
"#;

    fn base() -> Scenario {
        toml::from_str(BASE).unwrap()
    }

    fn plan(axes: &[&str], ties: &[&str]) -> Result<Plan, InputError> {
        Plan::new(
            base(),
            axes.iter().map(|a| Axis::parse(a).unwrap()).collect(),
            ties.iter().map(|t| Tie::parse(t).unwrap()).collect(),
        )
    }

    #[test]
    fn the_first_axis_varies_fastest_and_ties_follow() {
        let p = plan(
            &["profile.decel_time=0.1,0.3", "load.mass=50:70:20"],
            &[
                "profile.accel_time=profile.decel_time",
                "profile.move_time=2*(profile.accel_time+1)",
            ],
        )
        .unwrap();
        assert_eq!(p.len(), 4);
        assert_eq!(p.coords(3), [1, 1]);
        let (inputs, s) = p.point(1);
        let s = s.unwrap();
        assert_eq!(
            inputs,
            [
                Some(Value::Num(0.3)),
                Some(Value::Num(50.0)),
                Some(Value::Num(0.3)),
                Some(Value::Num(2.6)),
            ]
        );
        assert_eq!(s.get("profile.accel_time").unwrap(), Value::Num(0.3));
        assert_eq!(s.load.mass, Some(50.0));
    }

    #[test]
    fn a_kind_axis_leaves_out_unused_keys_and_checks_each_kind() {
        let p = plan(
            &[
                "profile.decel_time=0.2",
                "profile.kind=trapezoidal,cycloidal",
            ],
            &[],
        )
        .unwrap();
        let (inputs, s) = p.point(1);
        assert_eq!(inputs, [None, Some(Value::Text("cycloidal".into()))]);
        let s = s.unwrap();
        assert!(s.get("profile.accel_time").is_err() && s.get("profile.decel_time").is_err());
        s.validate().unwrap();
        let e = plan(&["profile.kind=trapezoidal,s-curve"], &[]).unwrap_err();
        assert_eq!(e.field, "profile.jerk_time");
        assert!(e.message.contains("profile.kind = s-curve"), "{e}");
    }

    #[test]
    fn an_invalid_first_point_is_refused_up_front() {
        let mut b = base();
        b.beam.length = -1.0;
        let e = Plan::new(b, vec![Axis::parse("load.mass=60,70").unwrap()], vec![]).unwrap_err();
        assert_eq!(e.field, "beam.length");
        // Later points may fail; they do so in their own result.
        let p = plan(&["profile.decel_time=0.2,0.9"], &[]).unwrap();
        assert!(matches!(p.evaluate(1).result, Err(Error::Input(_))));
    }

    #[test]
    fn plan_errors_name_the_argument() {
        for (axes, ties, field, needle) in [
            (
                &["profile.decel_time=0.1"][..],
                &["profile.decel_time=1"][..],
                "tie profile.decel_time=1",
                "already set",
            ),
            (
                &["profile.decel_time=0.1"],
                &["profile.accel_time=beam.lenght"],
                "tie profile.accel_time=beam.lenght",
                "unknown",
            ),
            (
                &["profile.decel_time=0.1"],
                &[
                    "profile.accel_time=profile.move_time",
                    "profile.move_time=2",
                ],
                "tie profile.accel_time=profile.move_time",
                "later",
            ),
            (
                &["profile.decel_time=0.1"],
                &["profile.accel_time=load.gravity"],
                "tie profile.accel_time=load.gravity",
                "no numeric value",
            ),
        ] {
            let e = plan(axes, ties).unwrap_err();
            assert_eq!(e.field, field, "{e}");
            assert!(e.message.contains(needle), "{e}");
        }
    }

    #[test]
    fn run_hands_points_in_order_and_stops_when_cancelled() {
        let p = plan(
            &["profile.decel_time=0:0.4:0.1"],
            &["profile.accel_time=profile.decel_time"],
        )
        .unwrap();
        let cancel = AtomicBool::new(false);
        let all = run_all(&p, &cancel);
        assert_eq!(
            all.iter().map(|p| p.index).collect::<Vec<_>>(),
            [0, 1, 2, 3, 4]
        );
        for point in &all {
            let s = point.result.as_ref().unwrap();
            assert!(non_finite(s).is_none());
            assert!(
                point
                    .metrics()
                    .iter()
                    .all(|m| m.is_some_and(f64::is_finite))
            );
        }
        // The same point evaluated alone gives the same bits.
        assert_eq!(p.evaluate(3).metrics(), all[3].metrics());
        let mut seen = Vec::new();
        run(&p, &[4, 2, 0], &cancel, |pt| {
            seen.push(pt.index);
            cancel.store(true, Ordering::Relaxed);
        });
        assert_eq!(seen, [4]);
    }
}
