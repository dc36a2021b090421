//! moving-mass: finite-element simulation of a simply supported beam carrying a moving mass,
//! after Karagülle & Akdağ (IJPAS, doi:10.29132/ijpas.1172085), and design of the motion
//! profiles that keep the beam from vibrating when the mass stops.
//!
//! The library holds the numerics only: it never prints and never exits. All quantities are SI.
#![deny(missing_docs)]

pub mod profile;
