//! moving-mass: finite-element simulation of a simply supported beam carrying a moving mass,
//! after Karagülle & Akdağ (IJPAS, doi:10.29132/ijpas.1172085), and design of the motion
//! profiles that keep the beam from vibrating when the mass stops.
//!
//! The library holds the numerics only: it never prints and never exits. All quantities are SI.
//!
//! Pipeline: [`scenario::Scenario`] (the file) → [`scenario::Scenario::validate`] →
//! [`model::Model`] → [`analysis::simulate`] (matrices from [`assembly`], stepping in
//! [`integrate`], band solves in [`banded`]) → samples and [`analysis::Summary`].
#![deny(missing_docs)]

pub mod analysis;
pub mod assembly;
pub mod banded;
pub mod design;
pub mod element;
pub mod error;
pub mod integrate;
pub mod modal;
pub mod model;
pub mod profile;
pub mod scenario;

pub use error::{Error, InputError, Result};
pub use scenario::validate;
