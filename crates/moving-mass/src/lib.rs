//! moving-mass: finite-element simulation of a simply supported beam carrying a moving mass,
//! after Karagülle & Akdağ (IJPAS, doi:10.29132/ijpas.1172085), and design of the motion
//! profiles that keep the beam from vibrating when the mass stops.
//!
//! The library holds the numerics only: it never prints and never exits. All quantities are SI.
//!
//! Pipeline:
//! 1. A [`scenario::Scenario`] holds the file's keys as written (serde, unknown keys refused),
//!    read from TOML text by [`scenario::Scenario::from_toml_str`] (errors name the key path and
//!    line) or a file by [`scenario::Scenario::load`], which also reads a table profile's CSV
//!    file ([`profile::table::resolve_file`]).
//! 2. [`scenario::Scenario::validate`] checks it section by section (beam, load, profile,
//!    damping, solver, output) against the finite ranges of [`scenario::validate::ranges`],
//!    builds the motion s(t) from the typed `[profile]` ([`profile::ProfileSpec::motion`]; a
//!    shaped profile's default design frequency from a separate modal solve at the stop), checks the time grid against [`model::MAX_STEPS`] in floating
//!    point, and returns a [`model::Model`], whose fields are private: a model is always valid.
//! 3. [`analysis::simulate`] (or [`analysis::summarize`], without the time series) builds the
//!    [`integrate::TimeGrid`], assembles the band matrices ([`assembly`] from [`element`]),
//!    steps Newmark in [`integrate`] with the factorizations of [`banded`], reduces each
//!    [`integrate::Sample`] into an [`analysis::Summary`], adds f_1m from [`modal`] on the same
//!    matrices, and lists the model's units-sanity warnings in the summary.
//! 4. [`design::tune`] searches profile parameters by running 1–3 on typed
//!    [`profile::ProfileSpec`]s, then adds a robustness band and a recommendation.
//!
//! Every failure is an [`Error`]: bad input is [`Error::Input`], naming the key and its allowed
//! range; a singular solve, a failed eigensolve or any non-finite value in a sample or the
//! summary is [`Error::Numerical`], so a returned result is finite throughout.
#![deny(missing_docs)]

pub mod analysis;
pub mod assembly;
pub mod banded;
pub mod calibrate;
pub mod design;
pub mod element;
pub mod error;
pub mod identify;
pub mod integrate;
mod lanes;
pub mod modal;
pub mod modal_scheme;
pub mod model;
mod parallel;
pub mod payload;
pub mod profile;
pub mod scenario;
pub mod study;
pub mod suspension;

pub use error::{Error, InputError, Result};
pub use scenario::validate;
