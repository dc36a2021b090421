//! Several axles (`load.axles`) and travel that starts and ends off the beam, in the
//! continuous scheme, against independent references in the test tree.
//!
//! Set-up shared by the tests: the Example-1 beam (100 elements), undamped, γ = 0, a two-axle
//! vehicle (leading axle at offset 0, the second `SPACING` m behind) at constant speed from
//! x = 0 (the leading axle at the pin, the rear one off the beam) to x = L + SPACING (the
//! rear axle at the roller, the leading one gone), then free vibration of the empty beam.
//! The step is T₁/2000 of the bare beam, as in `moving_force.rs` and
//! `moving_mass_galerkin.rs`, whose single-load comparisons at that step are within 1e-4 and
//! 1.5e-3 of the peak: the tolerances below are the 0.5 % of the peak.
//!
//! References. With `load.model = "force"` Frýba's series (`reference::fryba_modal_state`)
//! summed over the axles, each entering at t_k = −offset_k / v and in free vibration after it
//! leaves (the beam is linear). With the full moving mass, the modal Galerkin oracle
//! (`reference::galerkin`) with the second axle as an extra mass on the same path.

mod common;
mod reference;

use std::f64::consts::PI;

use common::{EI, L, RHO_A};
use moving_mass::analysis::simulate;
use moving_mass::scenario::{AxleSection, Scenario};
use reference::galerkin::{GalerkinState, deflection_at};
use reference::{
    GalerkinParams, TrapezoidalProfile, fryba_modal_state, galerkin_moving_mass_states,
    speed_from_parameter,
};

const G: f64 = 9.81;
/// Axle spacing, m.
const SPACING: f64 = 3.0;
/// Axle masses, kg: unequal, so that swapping them would show.
const MASSES: [f64; 2] = [70.0, 45.0];

fn t1() -> f64 {
    2.0 * PI / reference::bare_frequency(EI, RHO_A, L, 1)
}

/// The two-axle crossing at speed parameter α with masses `masses`, `model` the load model,
/// `residual` s of free vibration after the rear axle has left.
fn crossing(alpha: f64, masses: [f64; 2], model: &str, residual: f64) -> (Scenario, f64) {
    crossing_on(100, 2000.0, alpha, masses, model, residual)
}

/// [`crossing`] on `elements` elements with a step of T₁/`steps_per_t1`.
fn crossing_on(
    elements: u64,
    steps_per_t1: f64,
    alpha: f64,
    masses: [f64; 2],
    model: &str,
    residual: f64,
) -> (Scenario, f64) {
    let v = speed_from_parameter(EI, RHO_A, L, alpha);
    let tm = (L + SPACING) / v;
    let mut s =
        common::constant_speed_crossing(elements, 1.0, tm, residual, model, t1() / steps_per_t1);
    s.load.mass = None;
    s.load.stop = Some(L + SPACING);
    s.load.axles = Some(vec![
        AxleSection {
            offset: 0.0,
            mass: masses[0],
            suspension: None,
        },
        AxleSection {
            offset: -SPACING,
            mass: masses[1],
            suspension: None,
        },
    ]);
    (s, v)
}

/// (t, mid-span deflection minus its value at t = 0), m, +y up.
fn run(s: &Scenario) -> Vec<(f64, f64)> {
    let sim = simulate(&s.validate().unwrap()).unwrap();
    let w0 = sim.samples[0].deflection;
    sim.samples
        .iter()
        .map(|x| (x.time, x.deflection - w0))
        .collect()
}

fn peak(w: &[(f64, f64)]) -> f64 {
    w.iter().fold(0.0_f64, |m, x| m.max(x.1.abs()))
}

/// Linearity of the force model: the two-axle response equals the sum of the responses to
/// each axle alone (the other's mass set to 0, so the same grid), to 1e-9 of the peak. The
/// only difference is rounding, which the stiff high modes amplify: the effective matrix's
/// condition grows as ω_max²Δt² ∝ n_fe⁴Δt², so on 40 elements at T₁/500 it is ~1e-11 of the
/// peak (measured 1.8e-9 on 100 elements at T₁/2000 over 1.3e4 steps: rounding, not physics).
#[test]
fn two_force_axles_are_the_sum_of_one_axle_each() {
    let case = |m| run(&crossing_on(40, 500.0, 0.5, m, "force", 0.5 * t1()).0);
    let both = case(MASSES);
    let first = case([MASSES[0], 0.0]);
    let second = case([0.0, MASSES[1]]);
    let p = peak(&both);
    let err = both
        .iter()
        .zip(first.iter().zip(&second))
        .map(|(b, (f, s))| {
            assert_eq!(b.0, f.0);
            (b.1 - f.1 - s.1).abs()
        })
        .fold(0.0, f64::max);
    println!(
        "two force axles: peak {:.4} mm, max |both − first − second| / peak = {:.2e}",
        p * 1e3,
        err / p
    );
    assert!(err < 1e-9 * p, "{:.3e}", err / p);
    // and each axle alone really loads the beam
    assert!(peak(&first) > 0.3 * p && peak(&second) > 0.3 * p);
}

/// Frýba's series summed over the two axles, each entering at the pin and leaving at the
/// roller, through the passage and 2 T₁ of free vibration after the rear axle has left.
#[test]
fn two_force_axles_entering_and_leaving_match_fryba() {
    let (s, v) = crossing(0.5, MASSES, "force", 2.0 * t1());
    let lib = run(&s);
    let fryba = |t: f64| -> f64 {
        let mut w = 0.0;
        for (k, m) in MASSES.iter().enumerate() {
            let entry = k as f64 * SPACING / v;
            for n in 1..=201 {
                let (q, _) = fryba_modal_state(EI, RHO_A, L, m * G, v, n, t - entry);
                w += q * (n as f64 * PI * 0.5).sin();
            }
        }
        -w // Frýba's w is along the force (down); the library's +y is up
    };
    let (mut err, mut peak, mut residual_peak) = (0.0_f64, 0.0_f64, 0.0_f64);
    let left = (L + SPACING) / v;
    for &(t, w) in &lib {
        let f = fryba(t);
        err = err.max((w - f).abs());
        peak = peak.max(f.abs());
        if t > left {
            residual_peak = residual_peak.max(f.abs());
        }
    }
    println!(
        "two force axles vs Frýba (α = 0.5): peak {:.4} mm, free-vibration peak {:.4} mm, \
         max |lib − Frýba| / peak = {:.2e}",
        peak * 1e3,
        residual_peak * 1e3,
        err / peak
    );
    assert!(err < 5e-3 * peak, "{:.3e}", err / peak);
    // the free vibration after the vehicle has left is a real part of the comparison
    assert!(residual_peak > 0.1 * peak);
}

/// The oracle's mid-span history at t by cubic Hermite interpolation between its RK4 steps.
fn oracle_at(states: &[GalerkinState], t: f64) -> f64 {
    deflection_at(states, L, 0.5 * L, t)
}

/// The full moving-mass model with two heavy axles (each ρAL/2, so the pair weighs as much
/// as the beam) at α = 0.5 against the Galerkin oracle with the second axle as an extra mass
/// (24 modes; the change from 16 modes is printed and asserted below 1e-3 of the peak).
#[test]
fn two_moving_masses_match_the_galerkin_oracle() {
    let masses = [0.5 * RHO_A * L, 0.5 * RHO_A * L];
    let residual = 1.0 * t1();
    let (s, v) = crossing(0.5, masses, "mass", residual);
    let lib = run(&s);
    let tm = (L + SPACING) / v;
    let oracle = |modes: usize| {
        let profile = TrapezoidalProfile::constant_speed(0.0, L + SPACING, tm);
        let mut p = GalerkinParams::new(EI, RHO_A, L, masses[0], profile, tm + residual);
        p.g = G;
        p.modes = modes;
        p.self_weight = true; // camber "none": the masses ride on the sag too
        p.extra_axles = vec![(-SPACING, masses[1])];
        galerkin_moving_mass_states(&p)
    };
    let (fine, coarse) = (oracle(24), oracle(16));
    let (mut err, mut peak, mut change) = (0.0_f64, 0.0_f64, 0.0_f64);
    for &(t, w) in &lib {
        let o = oracle_at(&fine, t);
        err = err.max((w - o).abs());
        peak = peak.max(o.abs());
        change = change.max((oracle_at(&coarse, t) - o).abs());
    }
    println!(
        "two moving masses vs Galerkin (α = 0.5, 2 × {:.1} kg): peak {:.4} mm, \
         max |lib − oracle| / peak = {:.2e}, oracle 16 → 24 modes {:.2e}",
        masses[0],
        peak * 1e3,
        err / peak,
        change / peak
    );
    assert!(change < 1e-3 * peak);
    assert!(err < 5e-3 * peak, "{:.3e}", err / peak);
}
