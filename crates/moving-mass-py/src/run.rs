//! The analyses: `simulate`, `modal`, `sweep`, `tune`, each one library call.

use moving_mass::analysis;
use moving_mass::design;
use moving_mass::modal as modes;
use moving_mass::scenario::Value;
use moving_mass::study;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::scenario::Scenario;
use crate::{argument_error, input_error, interrupt, to_py};

/// A value as Python objects with the structure and key order of its JSON file, as the
/// command line tool writes it (`serde_json`; read back by Python's `json`, which restores
/// every float exactly from its shortest round-trip text).
fn json_like<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The result of `simulate`: `.summary` (the keys of `summary.json`) and `.timeseries` (the
/// columns of `timeseries.csv`, numpy float64 arrays).
#[pyclass(module = "moving_mass", frozen)]
pub struct Simulation {
    /// The summary, as a dict with the keys of `summary.json`.
    #[pyo3(get)]
    summary: Py<PyDict>,
    /// The time series: column name (unit in the name) → numpy float64 array.
    #[pyo3(get)]
    timeseries: Py<PyDict>,
}

#[pymethods]
impl Simulation {
    fn __repr__(&self, py: Python<'_>) -> String {
        let steps = self
            .summary
            .bind(py)
            .get_item("steps")
            .ok()
            .flatten()
            .map_or_else(|| "?".to_string(), |v| v.to_string());
        format!("Simulation(steps={steps}, summary=..., timeseries=...)")
    }
}

/// Runs one simulation of the scenario (the GIL is released while it runs).
#[pyfunction]
pub fn simulate(py: Python<'_>, scenario: &Scenario) -> PyResult<Simulation> {
    let model = scenario.model()?;
    let sim = py.detach(|| analysis::simulate(&model)).map_err(to_py)?;
    let summary = json_like(py, &sim.summary)?.cast_into::<PyDict>()?.unbind();
    let timeseries = PyDict::new(py);
    for (name, column) in sim.columns() {
        timeseries.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(Simulation {
        summary,
        timeseries: timeseries.unbind(),
    })
}

/// Natural frequencies with the mass at rest along its travel and at the stop (a dict with the
/// structure of `modal --json`). `positions` is a count of positions evenly spread from the
/// start to the stop, or a sequence of positions in m from A; `axial` adds the axial modes.
#[pyfunction]
#[pyo3(signature = (scenario, positions = None, modes = 3, axial = false))]
pub fn modal<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    positions: Option<&Bound<'py, PyAny>>,
    modes: usize,
    axial: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let model = scenario.model()?;
    let xs: Vec<f64> = match positions {
        None => modes::travel_positions(&model, 21).map_err(|e| crate::input_error(&e))?,
        Some(p) if p.is_instance_of::<pyo3::types::PyInt>() => {
            modes::travel_positions(&model, p.extract()?).map_err(|e| crate::input_error(&e))?
        }
        Some(p) => p.extract().map_err(|_| {
            argument_error(
                "positions",
                "must be a whole number in [2, 100000] or a sequence of positions in m",
            )
        })?,
    };
    let table = py
        .detach(|| modes::frequency_table(&model, &xs, modes, axial))
        .map_err(to_py)?;
    json_like(py, &table)
}

/// Runs the scenario over a grid of values: the columns of `results.csv` (the varied and tied
/// keys, the metrics, `error`). Numeric columns are numpy float64 arrays (NaN where a point
/// has no value), text columns lists of str (`""` where empty), in grid order with the first
/// key of `vary` varying fastest. `threads` limits the cores; Ctrl-C stops it.
#[pyfunction]
#[pyo3(signature = (scenario, vary, tie = None, threads = None))]
pub fn sweep<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    vary: &Bound<'py, PyDict>,
    tie: Option<&Bound<'py, PyDict>>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut axes = Vec::with_capacity(vary.len());
    for (key, values) in vary.iter() {
        let key: String = key.extract()?;
        let values = values
            .try_iter()?
            .map(|v| crate::scenario::value_of(&v?, &key))
            .collect::<PyResult<Vec<_>>>()?;
        axes.push(study::Axis::new(&key, values).map_err(|e| input_error(&e))?);
    }
    let mut ties = Vec::new();
    if let Some(tie) = tie {
        for (key, expr) in tie.iter() {
            let spec = format!("{}={}", key.extract::<String>()?, expr.extract::<String>()?);
            ties.push(study::Tie::parse(&spec).map_err(|e| input_error(&e))?);
        }
    }
    let plan = study::Plan::new(scenario.resolved()?, axes, ties).map_err(|e| input_error(&e))?;
    let points = interrupt::run(py, threads, |cancel| study::run_all(&plan, cancel))?;
    results_columns(py, &plan, &points)
}

/// The columns of `results.csv` ([`study::Columns`]) as a dict: a column holding text as a
/// list of str (`""` where empty), any other as a numpy float64 array (NaN where empty).
fn results_columns<'py>(
    py: Python<'py>,
    plan: &study::Plan,
    points: &[study::Point],
) -> PyResult<Bound<'py, PyDict>> {
    let table = study::Columns::of(plan, points);
    let out = PyDict::new(py);
    for (key, column) in &table.inputs {
        if column.iter().flatten().any(|v| matches!(v, Value::Text(_))) {
            let text: Vec<String> = column
                .iter()
                .map(|v| v.as_ref().map_or(String::new(), Value::to_string))
                .collect();
            out.set_item(key, text)?;
        } else {
            let nums: Vec<f64> = column
                .iter()
                .map(|v| v.as_ref().and_then(Value::as_f64).unwrap_or(f64::NAN))
                .collect();
            out.set_item(key, PyArray1::from_vec(py, nums))?;
        }
    }
    for (name, column) in &table.metrics {
        let nums: Vec<f64> = column.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
        out.set_item(*name, PyArray1::from_vec(py, nums))?;
    }
    out.set_item(study::ERROR_COLUMN, &table.errors)?;
    Ok(out)
}

/// The library's tune options from keyword arguments; a bad one is an `InputError` whose
/// field is the argument.
fn tune_options(kwargs: &Bound<'_, PyDict>) -> PyResult<design::Options> {
    pythonize::depythonize(kwargs.as_any()).map_err(|e| {
        let field = kwargs
            .iter()
            .find_map(|(k, v)| {
                let one = PyDict::new(kwargs.py());
                one.set_item(&k, v).ok()?;
                pythonize::depythonize::<design::Options>(one.as_any())
                    .is_err()
                    .then(|| k.to_string())
            })
            .unwrap_or_else(|| "options".to_string());
        argument_error(&field, e.to_string().replace('\n', " "))
    })
}

/// Designs a profile: searches each kind's parameters for the least residual vibration (a
/// dict with the structure of `tune.json`, plus `recommended_toml`: the recommended scenario
/// as TOML, or None). `options` are the fields of the library's `design::Options` (`kinds`,
/// `move_time`, `payload_range`, `max_residual`, ...; unset ones take their defaults).
/// `threads` limits the cores; Ctrl-C stops it.
#[pyfunction]
#[pyo3(signature = (scenario, threads = None, **options))]
pub fn tune<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    threads: Option<usize>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = scenario.resolved()?;
    let opts = match options {
        Some(d) => tune_options(d)?,
        None => design::Options::default(),
    };
    let report = interrupt::run(py, threads, |cancel| {
        design::tune_cancellable(&base, &opts, &|_| {}, cancel)
    })?
    .map_err(to_py)?
    .ok_or_else(|| pyo3::exceptions::PyKeyboardInterrupt::new_err("tune was stopped"))?;
    let recommended = match report.recommended {
        Some(i) => Some(crate::scenario::toml_text(&report.rows[i].scenario)?),
        None => None,
    };
    let out = json_like(py, &report)?;
    out.set_item("recommended_toml", recommended)?;
    Ok(out)
}
