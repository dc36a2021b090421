//! The continuous scheme's moving FORCE (`load.model = "force"`) against Frýba's closed-form
//! modal series (`reference::fryba_moving_force`), and the residual vibration it leaves.
//!
//! Set-up shared by every test: the Example-1 beam, undamped, γ = 0 (average acceleration, no
//! numerical dissipation), a force P = m g entering at the pin at t = 0 and leaving at the
//! roller at t = t_m = L/v (trapezoidal profile with t_a = t_d = 0), initial = "static".
//!
//! What is compared. The library's deflection includes the self-weight sag and is positive
//! UP; Frýba's is the response to P alone, positive ALONG P (down). The model is linear and
//! starts at rest in static equilibrium under self-weight with the force at x = 0, where it
//! does nothing (the pin), so the library's deflection minus its value at t = 0 is exactly the
//! response to the moving force from rest; its negative is Frýba's w.
//!
//! Discretization. Hermite cubic elements with consistent load vectors give nodally exact
//! static deflections for a point load anywhere in an element, and the lowest bending
//! frequencies converge as h⁴ (with 100 elements ω₁..ω₇ are exact to < 1e-6): the mesh error
//! is negligible. The time error of undamped average-acceleration Newmark is a period
//! elongation (ωΔt)²/12 with no amplitude error; at Δt = T₁/2000 that is 8e-7 on mode 1 (a
//! phase error < 4e-5 rad over the ≤ 7 T₁ of these runs), larger on the weakly excited higher
//! modes. Measured: the error is ≈ 1e-4 of the peak at T₁/2000 (50× below the 0.5 %
//! tolerance), independent of the mesh, and falls steadily with Δt
//! (`time_step_error_falls_with_the_step_and_is_far_below_tolerance`).

mod common;
mod reference;

use std::f64::consts::PI;

use common::{EI, L, RHO_A};
use moving_mass::analysis::simulate;
use moving_mass::integrate::Sample;
use reference::{
    dynamic_amplification_midspan, fryba_moving_force, fryba_static_midspan,
    single_mode_residual_amplitude, speed_from_parameter,
};

/// The force is the weight of this mass, N = 70 × 9.81 (Example-1's mass); any value would
/// do, the response is linear in it.
const MASS: f64 = 70.0;
const G: f64 = 9.81;
/// Modes summed in Frýba's series. At mid-span the static part of mode n is ∝ 1/n⁴; with 201
/// modes the truncation is below 1e-8 of the peak (`reference_selfcheck::convergence_in_modes`).
const MODES: usize = 201;
/// T₁ of the bare Example-1 beam, s.
fn t1() -> f64 {
    1.0 / reference::bare_frequency(EI, RHO_A, L, 1) * 2.0 * PI
}

/// A run of the library: (t, w) with w the mid-span deflection due to the force, m, positive
/// along the force (Frýba's convention); also t_m.
struct ForceRun {
    samples: Vec<(f64, f64)>,
    move_time: f64,
    speed: f64,
}

/// Force crossing at speed parameter α, `residual_periods` T₁ of free vibration after, step
/// T₁/`steps_per_t1`, `elements` elements.
fn force_run(alpha: f64, residual_periods: f64, steps_per_t1: f64, elements: u64) -> ForceRun {
    let v = speed_from_parameter(EI, RHO_A, L, alpha);
    let tm = L / v;
    let scenario = common::constant_speed_crossing(
        elements,
        MASS,
        tm,
        residual_periods * t1(),
        "force",
        t1() / steps_per_t1,
    );
    let model = scenario.validate().unwrap();
    let sim = simulate(&model).unwrap();
    let w0 = sim.samples[0].deflection;
    // Self-weight sag at t = 0 (the force at the pin adds nothing).
    let sag = -5.0 * RHO_A * G * L.powi(4) / (384.0 * EI);
    assert!((w0 - sag).abs() < 1e-9 * sag.abs());
    ForceRun {
        samples: sim
            .samples
            .iter()
            .map(|s: &Sample| (s.time, -(s.deflection - w0)))
            .collect(),
        move_time: tm,
        speed: v,
    }
}

/// max |w_lib − w_Frýba| / max |w_Frýba| over the whole run.
fn error_against_fryba(run: &ForceRun) -> (f64, f64) {
    let p = MASS * G;
    let (mut err, mut peak) = (0.0_f64, 0.0_f64);
    for &(t, w) in &run.samples {
        let f = fryba_moving_force(EI, RHO_A, L, p, run.speed, 0.5 * L, t, MODES);
        err = err.max((w - f).abs());
        peak = peak.max(f.abs());
    }
    (err / peak, peak)
}

/// Issue 5: the mid-span history within 0.5 % of its peak for α = 0.1, 0.5, 1.0, through the
/// passage and two periods of free vibration after it.
#[test]
fn midspan_history_matches_fryba_within_half_a_percent() {
    println!("  α     t_m (s)   peak w (mm)   max|lib − Frýba|/peak");
    for alpha in [0.1, 0.5, 1.0] {
        let run = force_run(alpha, 2.0, 2000.0, 100);
        let (rel, peak) = error_against_fryba(&run);
        println!(
            "  {alpha:<4}  {:.5}   {:.5}       {rel:.2e}",
            run.move_time,
            peak * 1e3
        );
        // The tolerance; the expected discretization error is < 1e-4 (module doc).
        assert!(rel < 5e-3, "α = {alpha}: {rel:.3e}");
    }
}

/// The error left is the time discretization's (the mesh does not matter: 50, 100 and 200
/// elements give the same error to 3 digits), it falls steadily with Δt, and at the step used
/// above it is far below the tolerance.
#[test]
fn time_step_error_falls_with_the_step_and_is_far_below_tolerance() {
    let steps = [250.0, 500.0, 1000.0, 2000.0];
    let errs: Vec<f64> = steps
        .iter()
        .map(|&n| error_against_fryba(&force_run(0.5, 2.0, n, 100)).0)
        .collect();
    println!("α = 0.5, max|lib − Frýba|/peak over passage + 2 T₁:");
    for (n, e) in steps.iter().zip(&errs) {
        println!("  Δt = T₁/{n:<5} {e:.3e}");
    }
    let mesh: Vec<f64> = [50, 200]
        .iter()
        .map(|&el| error_against_fryba(&force_run(0.5, 2.0, 1000.0, el)).0)
        .collect();
    println!("  Δt = T₁/1000 with 50 and 200 elements: {mesh:?}");
    for m in &mesh {
        assert!(
            (m / errs[2] - 1.0).abs() < 0.01,
            "mesh-dependent error {m} vs {}",
            errs[2]
        );
    }
    // Not the clean factor 4 of a single mode: the force excites every mode n with a free
    // amplitude ∝ n⁻⁵ at mid-span, and Newmark's phase error in mode n grows ∝ ω_n³Δt² t until
    // it saturates where ω_nΔt ~ 1; summed over the modes that are still in the asymptotic
    // range this gives an observed order between 1 and 2 (the clean second-order test, on a
    // low-mode quantity, is in `convergence.rs`). Here we only require a steady fall, by more
    // than 2 per halving, and that the error at Δt = T₁/1000 is < 1/10 of the tolerance.
    for w in errs.windows(2) {
        assert!(w[0] / w[1] > 2.0, "{errs:?}");
    }
    assert!(errs[2] < 5e-4, "{errs:?}");
}

/// Peak dynamic amplification max_t w(L/2, t)/w₀, w₀ = PL³/(48EI), during the passage: the
/// library against the series at α = 0.5 … 0.7, and its maximum near α ≈ 0.6 at ≈ 1.73.
#[test]
fn peak_dynamic_amplification_near_alpha_0_6() {
    let w0 = fryba_static_midspan(EI, L, MASS * G);
    let mut best = (0.0, 0.0);
    println!("  α      DAF library   DAF Frýba (50 modes)");
    for alpha in [0.5, 0.55, 0.6, 0.65, 0.7] {
        let run = force_run(alpha, 0.0, 2000.0, 100);
        let daf = run
            .samples
            .iter()
            .filter(|(t, _)| *t <= run.move_time)
            .map(|(_, w)| w / w0)
            .fold(f64::NEG_INFINITY, f64::max);
        let fryba = dynamic_amplification_midspan(alpha, 50, true);
        println!("  {alpha:<5}  {daf:.5}       {fryba:.5}");
        // Same discretization argument as above; the sampled maximum of the library also
        // misses the true one by at most (ω₁Δt)²/8 ≈ 1.2e-6 relative.
        assert!((daf - fryba).abs() < 5e-3 * fryba, "α = {alpha}");
        if daf > best.1 {
            best = (alpha, daf);
        }
    }
    println!("largest: α = {}, DAF = {:.4}", best.0, best.1);
    // Frýba: the maximum over α of the passage DAF is ≈ 1.73-1.74 near α ≈ 0.6
    // (single mode 1.743 at α = 0.617, reference_selfcheck::dynamic_amplification_values).
    assert!((0.55..=0.65).contains(&best.0));
    assert!((1.70..1.78).contains(&best.1), "{}", best.1);
}

/// Mode-1 amplitude (m, mid-span) of the free vibration after the force has left: a linear
/// least-squares fit of w(τ) = Σ_n a_n cos ω̃_n τ + b_n sin ω̃_n τ, τ = t − t_m, over
/// `window` s of the residual response, with the odd modes n = 1, 3, …, 11 (the even ones
/// have a node at mid-span). ω̃_n is the frequency at which undamped average-acceleration
/// Newmark carries mode n, tan(ω̃_nΔt/2) = ω_nΔt/2, with ω_n the bare beam's (the FE error of
/// ω₁…ω₁₁ is < 1e-6 with 100 elements). The modes above 11 left out of the fit carry < 1e-6
/// of the scale at mid-span, and are near-orthogonal to the fitted ones over the window.
fn fitted_mode1_amplitude(run: &ForceRun, dt: f64, window: f64) -> f64 {
    let modes: Vec<usize> = (1..=11).step_by(2).collect();
    let omega: Vec<f64> = modes
        .iter()
        .map(|&n| {
            let w = reference::bare_frequency(EI, RHO_A, L, n);
            2.0 / dt * (0.5 * w * dt).atan()
        })
        .collect();
    let k = 2 * modes.len();
    let mut ata = vec![vec![0.0; k]; k];
    let mut atb = vec![0.0; k];
    for &(t, w) in &run.samples {
        let tau = t - run.move_time;
        if tau < -1e-9 || tau > window {
            continue;
        }
        let row: Vec<f64> = omega
            .iter()
            .flat_map(|&o| [(o * tau).cos(), (o * tau).sin()])
            .collect();
        for i in 0..k {
            atb[i] += row[i] * w;
            for j in 0..k {
                ata[i][j] += row[i] * row[j];
            }
        }
    }
    let x = reference::linalg::solve(ata, atb);
    x[0].hypot(x[1])
}

/// Issue 5: the free amplitude of mode 1 after a constant-speed crossing.
///
/// Derivation. Mode 1 from rest, q̈ + ω²q = c sin Ωt (c = 2P/(ρAL), Ω = πv/L = αω), has
/// q = c/(ω² − Ω²) [sin Ωt − α sin ωt]. At t_L = L/v, Ωt_L = π and ωt_L = π/α, so
/// q(t_L) = −cα sin(π/α)/(ω² − Ω²) and q̇(t_L) = −cΩ(1 + cos(π/α))/(ω² − Ω²); then
/// A₁² = q² + (q̇/ω)² = c²α² · 2(1 + cos(π/α)) / (ω⁴(1 − α²)²), i.e.
/// A₁ = (2PL³/(π⁴EI)) · 2α|cos(π/(2α))|/|1 − α²| (c/ω² = 2PL³/(π⁴EI); the limit at α = 1 is
/// finite). A₁ = 0 iff 1/α is an odd integer ≥ 3: crossing times 1.5 T₁ (α = 1/3), 2.5 T₁
/// (α = 0.2), … . This is `reference::single_mode_residual_amplitude`.
///
/// Tolerance: |A₁,lib − A₁,formula| < 1e-4 · 2PL³/(π⁴EI) (the formula's scale, 65.6 mm
/// here; 0.006-0.02 % of the non-zero amplitudes). The formula is exact for mode 1 of the
/// beam (the modes of the bare beam under a moving force are uncoupled), so what is left is
/// the time discretization: with Δt = T₁/2000 mode 1's phase error over a crossing of
/// ≤ 2.5 T₁ is ≈ 1.3e-5 rad, and the fit's leakage from the unfitted modes is < 1e-5 of the
/// scale; the tolerance leaves a margin of about 10 over that estimate (measured: < 5e-6).
#[test]
fn residual_mode1_amplitude_matches_the_one_mode_formula() {
    let p = MASS * G;
    let scale = 2.0 * p * L.powi(3) / (PI.powi(4) * EI);
    let steps_per_t1 = 2000.0;
    println!("  α      L/v / T₁   A₁ library (mm)   A₁ formula (mm)   |diff|/scale");
    for alpha in [1.0 / 3.0, 0.2, 0.25, 0.4, 0.5, 1.0, 2.0] {
        let run = force_run(alpha, 3.0, steps_per_t1, 100);
        // the step actually used: T₁/steps_per_t1 rounded down to divide t_m
        let dt = run.move_time / (run.move_time / (t1() / steps_per_t1)).ceil();
        let a1 = fitted_mode1_amplitude(&run, dt, 3.0 * t1());
        let formula = single_mode_residual_amplitude(EI, RHO_A, L, p, run.speed);
        let diff = (a1 - formula).abs() / scale;
        println!(
            "  {alpha:.4}   {:.3}      {:.6}          {:.6}          {diff:.2e}",
            run.move_time / t1(),
            a1 * 1e3,
            formula * 1e3
        );
        assert!(diff < 1e-4, "α = {alpha}: {a1} vs {formula}");
    }
}
