//! `moving_mass.Scenario`: a scenario file's content, read, edited by key path and written by
//! the library.

use std::path::{Path, PathBuf};

use moving_mass::model::Model;
use moving_mass::profile::table;
use moving_mass::scenario::Scenario as Inner;
use moving_mass::scenario::examples as builtin;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString};

use moving_mass::scenario::Value;

use crate::{argument_error, input_error, to_py};

/// A scenario: the inputs of a scenario file, in SI units.
///
/// Build one with `Scenario.example(name)`, `Scenario.from_toml(text)`, `Scenario.load(path)`
/// or `Scenario.from_dict(d)`; read and set values with the key paths of `sweep --vary`
/// (`s["profile.decel_time"] = 0.5`); write it back with `to_toml()` or `to_dict()`.
#[pyclass(module = "moving_mass", from_py_object)]
#[derive(Clone)]
pub struct Scenario {
    pub(crate) inner: Inner,
}

impl Scenario {
    /// The scenario with a table profile's `profile.file` read (relative to the current
    /// directory; `Scenario.load` has already read it relative to the scenario file).
    pub(crate) fn resolved(&self) -> PyResult<Inner> {
        let mut s = self.inner.clone();
        table::resolve_file(&mut s, Path::new(".")).map_err(|e| input_error(&e))?;
        Ok(s)
    }

    /// Validates into a model.
    pub(crate) fn model(&self) -> PyResult<Model> {
        self.resolved()?.validate().map_err(|e| to_py(e.into()))
    }

    fn wrap(inner: Result<Inner, moving_mass::InputError>) -> PyResult<Self> {
        inner
            .map(|inner| Self { inner })
            .map_err(|e| input_error(&e))
    }
}

/// A scenario as TOML text.
pub(crate) fn toml_text(s: &Inner) -> PyResult<String> {
    toml::to_string(s).map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}

pub(crate) fn value_of(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<Value> {
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        Err(argument_error(
            key,
            "must be a number or a string (got a bool)",
        ))
    } else if obj.is_instance_of::<PyInt>() || obj.hasattr("__index__")? {
        Ok(Value::Int(obj.call_method0("__index__")?.extract()?))
    } else if obj.is_instance_of::<PyFloat>() || obj.hasattr("__float__")? {
        Ok(Value::Num(obj.extract()?))
    } else if obj.is_instance_of::<PyString>() {
        Ok(Value::Text(obj.extract()?))
    } else {
        Err(argument_error(
            key,
            format!(
                "must be a number or a string (got {})",
                obj.get_type().name()?
            ),
        ))
    }
}

#[pymethods]
impl Scenario {
    /// A built-in example by name (see `moving_mass.examples()`).
    #[staticmethod]
    fn example(name: &str) -> PyResult<Self> {
        Self::wrap(builtin::example(name))
    }

    /// A scenario from TOML text; `profile.file` is resolved against the current directory.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Self::wrap(Inner::from_toml_str(text))
    }

    /// A scenario file; `profile.file` is read relative to the file's directory.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Self::wrap(Inner::load(&path))
    }

    /// A scenario from a dict shaped like the TOML file (`{"beam": {"length": 10.0, ...}, ...}`).
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let table: toml::Table = pythonize::depythonize(d.as_any())
            .map_err(|e| argument_error("d", format!("not a scenario table: {e}")))?;
        let text = toml::to_string(&table)
            .map_err(|e| argument_error("d", format!("not a scenario table: {e}")))?;
        Self::from_toml(&text)
    }

    /// The value at a key path (`"beam.length"`): a float, an int or a string.
    fn __getitem__(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        let v = self.inner.get(key).map_err(|e| input_error(&e))?;
        Ok(match v {
            Value::Num(x) => x.into_pyobject(py)?.into_any().unbind(),
            Value::Int(i) => i.into_pyobject(py)?.into_any().unbind(),
            Value::Text(t) => t.into_pyobject(py)?.into_any().unbind(),
        })
    }

    /// Sets the value at a key path, as `sweep --vary KEY=...` does.
    fn __setitem__(&mut self, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = value_of(value, key)?;
        self.inner.set(key, v).map_err(|e| input_error(&e))
    }

    /// The scenario as TOML text (a scenario file).
    fn to_toml(&self) -> PyResult<String> {
        toml_text(&self.inner)
    }

    /// The scenario as a dict shaped like the TOML file (unset optional keys left out).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(pythonize::pythonize(py, &self.inner)?)
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(profile.kind={:?}, beam.length={} m, load.mass={} kg)",
            self.inner.profile.spec.kind().name(),
            self.inner.beam.length,
            self.inner.load.mass.unwrap_or_else(|| self
                .inner
                .load
                .axles
                .iter()
                .flatten()
                .map(|a| a.mass)
                .sum())
        )
    }
}

/// The names of the built-in example scenarios.
#[pyfunction]
pub fn examples() -> Vec<&'static str> {
    builtin::EXAMPLES.iter().map(|e| e.name).collect()
}
