//! The Python module `moving_mass._native`, re-exported by the package `moving_mass`.
//!
//! A thin layer: arguments in, one call into the `moving-mass` library, Python objects out. It
//! holds no parsing, validation, loops over points or numerics; the numbers are the library's,
//! so they equal the command line tool's to the last bit.
//!
//! - Library errors map to `InputError` (a `ValueError` whose `.field` is the key path and whose
//!   message is the CLI's one line, without the CLI's file location) and `NumericalError`
//!   (a `RuntimeError`).
//! - Every call that runs the model releases the GIL; sweeps and tunes run on a worker thread
//!   while the calling thread polls for signals, so Ctrl-C stops them within a second
//!   ([`interrupt`]).

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

mod interrupt;
mod run;
mod scenario;

create_exception!(
    moving_mass,
    InputError,
    PyValueError,
    "Bad input: `.field` is the key path (e.g. `profile.decel_time`) or the argument name, and \
     the message is one line naming it and the allowed range."
);
create_exception!(
    moving_mass,
    NumericalError,
    PyRuntimeError,
    "A numerical failure of the analysis (a singular or non-finite system)."
);

/// An `InputError` with `.field` set.
pub(crate) fn input_error(e: &moving_mass::InputError) -> PyErr {
    Python::attach(|py| {
        let err = InputError::new_err(e.to_string());
        match err.value(py).setattr("field", &e.field) {
            Ok(()) => err,
            Err(set) => set,
        }
    })
}

/// The Python exception of a library error.
pub(crate) fn to_py(e: moving_mass::Error) -> PyErr {
    match e {
        moving_mass::Error::Input(i) => input_error(&i),
        other => NumericalError::new_err(other.to_string()),
    }
}

/// A Python `InputError` for an argument of a binding (`field` is the argument's name).
pub(crate) fn argument_error(field: &str, message: impl Into<String>) -> PyErr {
    input_error(&moving_mass::InputError::new(field, message))
}

#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("NumericalError", py.get_type::<NumericalError>())?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<run::Simulation>()?;
    m.add_function(wrap_pyfunction!(scenario::examples, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::modal, m)?)?;
    m.add_function(wrap_pyfunction!(run::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(run::tune, m)?)?;
    Ok(())
}
