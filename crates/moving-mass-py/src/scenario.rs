//! `moving_mass.Scenario`: a scenario file's content, read, edited by key path and written by
//! the library.

use std::path::PathBuf;

use moving_mass::model::Model;
use moving_mass::scenario::Scenario as Inner;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString};

use moving_mass::scenario::Value;

use crate::compat;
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
    /// The directory that `profile.file` is resolved against.
    dir: PathBuf,
}

impl Scenario {
    fn new(inner: Inner, dir: PathBuf) -> Self {
        Self { inner, dir }
    }

    /// Validates into a model (reading a table profile's CSV file first, if it names one).
    pub(crate) fn model(&self) -> PyResult<Model> {
        let resolved =
            compat::resolve_table_file(&self.inner, &self.dir).map_err(|e| input_error(&e))?;
        resolved.validate().map_err(|e| to_py(e.into()))
    }

    /// The scenario with its table profile's file read, for library calls that take a scenario.
    pub(crate) fn resolved(&self) -> PyResult<Inner> {
        compat::resolve_table_file(&self.inner, &self.dir).map_err(|e| input_error(&e))
    }

    pub(crate) fn from_inner(inner: Inner) -> Self {
        Self::new(inner, PathBuf::from("."))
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
        let inner = compat::example(name).map_err(|e| input_error(&e))?;
        Ok(Self::from_inner(inner))
    }

    /// A scenario from TOML text; `profile.file` is resolved against the current directory.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let inner = compat::from_toml_str(text).map_err(|e| input_error(&e))?;
        Ok(Self::from_inner(inner))
    }

    /// A scenario file; `profile.file` is resolved against the file's directory.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            argument_error(
                "path",
                format!("{}: cannot read the scenario file: {e}", path.display()),
            )
        })?;
        let inner = compat::from_toml_str(&text).map_err(|e| input_error(&e))?;
        let dir = path
            .parent()
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("."));
        Ok(Self::new(inner, dir))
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
            self.inner.load.mass
        )
    }
}

/// The names of the built-in example scenarios.
#[pyfunction]
pub fn examples() -> Vec<&'static str> {
    compat::example_names()
}
