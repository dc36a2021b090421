//! `beam.camber = "self-weight"`: the moving mass rolls on the beam's self-weight equilibrium
//! shape, so its convective terms act on d − d_sw, against the modal Galerkin oracle
//! (`reference::galerkin`) WITHOUT the self-weight term in the mass path (`self_weight =
//! false`: the mass's vertical acceleration is D²w of the deflection measured from the sag).
//! The default `"none"` matches the oracle WITH it (`moving_mass_galerkin.rs`).
//!
//! Set-up: the Example-1 beam (100 elements), 70 kg crossing the span at constant speed,
//! undamped, γ = 0, step T₁/2000, as in `moving_mass_galerkin.rs` (whose comparisons at this
//! step are within 1.5e-3 of the peak); tolerance: the 0.5 % of the peak.

mod common;
mod reference;

use std::f64::consts::PI;

use common::{EI, L, RHO_A};
use moving_mass::analysis::simulate;
use reference::galerkin::{GalerkinState, deflection_at};
use reference::{GalerkinParams, TrapezoidalProfile, galerkin_moving_mass_states};

const G: f64 = 9.81;
const MASS: f64 = 70.0;

fn t1() -> f64 {
    2.0 * PI / reference::bare_frequency(EI, RHO_A, L, 1)
}

/// (t, mid-span deflection minus its t = 0 value) of the library, m, +y up, and the Region-2
/// rms of the dynamic deflection.
fn library(move_time: f64, residual: f64, camber: &str) -> (Vec<(f64, f64)>, f64) {
    let mut s =
        common::constant_speed_crossing(100, MASS, move_time, residual, "mass", t1() / 2000.0);
    s.beam.camber = Some(camber.into());
    let sim = simulate(&s.validate().unwrap()).unwrap();
    let w0 = sim.samples[0].deflection;
    let w = sim
        .samples
        .iter()
        .map(|x| (x.time, x.deflection - w0))
        .collect();
    (w, sim.summary.rms.residual.dynamic_deflection_m.unwrap())
}

fn oracle(move_time: f64, t_end: f64, self_weight: bool, modes: usize) -> Vec<GalerkinState> {
    let profile = TrapezoidalProfile::constant_speed(0.0, L, move_time);
    let mut p = GalerkinParams::new(EI, RHO_A, L, MASS, profile, t_end);
    p.g = G;
    p.modes = modes;
    p.self_weight = self_weight;
    galerkin_moving_mass_states(&p)
}

/// The oracle's mid-span history at t by cubic Hermite interpolation between its RK4 steps.
fn at(states: &[GalerkinState], t: f64) -> f64 {
    deflection_at(states, L, 0.5 * L, t)
}

/// max |lib − oracle| / max |oracle|, and the oracle's peak.
fn compare(lib: &[(f64, f64)], o: &[GalerkinState]) -> (f64, f64) {
    let (mut err, mut peak) = (0.0_f64, 0.0_f64);
    for &(t, w) in lib {
        let r = at(o, t);
        err = err.max((w - r).abs());
        peak = peak.max(r.abs());
    }
    (err / peak, peak)
}

/// Example-1 as in the paper (3 s crossing, α = 0.061) and the same 70 kg at α = 0.5: the
/// cambered beam matches the oracle without the sag in the mass path, within 0.5 % of the
/// peak, for 0.5 s / 2 T₁ of free vibration after the crossing. The difference between the two
/// cambers is printed (the README's figure) and must exceed the tolerance at α = 0.5, or the
/// test could not tell them apart.
#[test]
fn self_weight_camber_matches_the_oracle_without_the_sag_in_the_mass_path() {
    let fast = L / reference::speed_from_parameter(EI, RHO_A, L, 0.5);
    for (name, tm, residual) in [
        ("Example-1, α = 0.061", 3.0, 0.5),
        ("Example-1 mass, α = 0.5", fast, 2.0 * t1()),
    ] {
        let (cambered, rms_cambered) = library(tm, residual, "self-weight");
        let (straight, rms_straight) = library(tm, residual, "none");
        let o = oracle(tm, tm + residual, false, 24);
        let (rel, peak) = compare(&cambered, &o);
        let coarse = oracle(tm, tm + residual, false, 16);
        let change = cambered
            .iter()
            .map(|&(t, _)| (at(&coarse, t) - at(&o, t)).abs())
            .fold(0.0, f64::max)
            / peak;
        let diff = cambered
            .iter()
            .zip(&straight)
            .map(|(a, b)| (a.1 - b.1).abs())
            .fold(0.0, f64::max)
            / peak;
        println!(
            "  {name}: peak {:.4} mm, max |lib − oracle|/peak {rel:.2e} (oracle 16 → 24 modes \
             {change:.1e}); camber none vs self-weight: max difference {:.2} % of the peak, \
             Region-2 rms {:.4} vs {:.4} mm",
            peak * 1e3,
            diff * 100.0,
            rms_straight * 1e3,
            rms_cambered * 1e3
        );
        assert!(change < 1e-3);
        assert!(rel < 5e-3, "{name}: {rel:.3e}");
        if tm < 1.0 {
            assert!(diff > 5e-3, "{name}: the cambers differ by only {diff:.2e}");
        }
    }
}
