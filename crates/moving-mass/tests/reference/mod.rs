//! Reference solutions (test oracles) for the `moving-mass` library.
//!
//! Everything in this module is written from the governing equations of a simply supported
//! Euler–Bernoulli beam (length L m, bending stiffness EI N·m², mass per length ρA kg/m,
//! w = w'' = 0 at both ends) WITHOUT using the library: it has its own motion profile, its own
//! dense linear algebra and its own time integrator, so that agreement between the library
//! and these functions is evidence rather than tautology. SI units, f64, `std` only.
//!
//! * [`frequencies`]: exact natural frequencies with a point mass (segment-wise frequency
//!   equation, 4×4 determinant, interlacing-bracketed root finding) and a Rayleigh–Ritz
//!   counterpart.
//! * [`moving_force`]: Frýba's closed-form modal series for a constant force crossing the
//!   beam at constant speed (forced and free phases), static / quasi-static deflections,
//!   the speed parameter α, the dynamic amplification, and the closed-form residual amplitude
//!   of mode 1. Deflection positive ALONG THE FORCE.
//! * [`galerkin`]: a moving MASS by N-mode Galerkin with the full convective acceleration
//!   w_tt + 2v w_xt + v² w_xx + a w_x, trapezoidal profile, RK4. Deflection positive UPWARD
//!   (library convention; sag negative).
//! * [`linalg`]: small dense helpers (Gaussian elimination, determinant, Jacobi eigenvalues,
//!   Cholesky, generalized symmetric eigenvalues).
//!
//! Include from an integration test with `mod reference;`.
#![allow(dead_code, unused_imports)]

pub mod frequencies;
pub mod galerkin;
pub mod linalg;
pub mod moving_force;

pub use frequencies::{bare_frequency, point_mass_frequencies, point_mass_frequencies_ritz};
pub use galerkin::{
    GalerkinParams, GalerkinState, InitialState, TrapezoidalProfile, galerkin_moving_mass,
    galerkin_moving_mass_states,
};
pub use moving_force::{
    dynamic_amplification_midspan, fryba_modal_state, fryba_moving_force, fryba_static_midspan,
    quasi_static_deflection, single_mode_residual_amplitude, speed_from_parameter, speed_parameter,
    static_point_load_deflection,
};
