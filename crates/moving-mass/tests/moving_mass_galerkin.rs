//! The continuous scheme's full moving MASS (`load.model = "mass"`) and the mass without its
//! convective terms (`"mass-no-convective"`) against the independent modal Galerkin oracle
//! (`reference::galerkin_moving_mass`: sine modes, the same convective acceleration
//! w_tt + 2v w_xt + v² w_xx + a w_x of the mass, RK4).
//!
//! Matching the physics. The library's FE model carries the beam's self-weight in K d = f and
//! the mass rides on the total deflection d, sag included: its convective terms act on the
//! sag too, i.e. the mass path is accelerated by v² w_sw″ + a w_sw′. That is the oracle's
//! `self_weight = true` (without it, the heavy fast case below differs by several per cent:
//! v² w_sw″ ≈ 3 m/s² at v = 27 m/s). The oracle returns the deflection relative to the
//! bare-beam self-weight sag; the library's total minus its t = 0 value is the same thing,
//! because the run starts at rest in static equilibrium with the mass at the pin, where it
//! does nothing, so d(0) is exactly the (nodally exact) self-weight sag. Both are +y up.
//!
//! Tolerance: the 0.5 % of the peak |dynamic mid-span deflection|, over the passage
//! and some free vibration after it. Expected errors, each well below it: the library with
//! 100 elements and Δt ≈ T₁/2000 (its force-only counterpart is within 1e-4 of Frýba's series,
//! `moving_force.rs`); the oracle's mode truncation (16 modes for Example-1, 24 for the heavy
//! case; the change from 12 → 16 or 16 → 24 modes is printed and asserted below 1e-3); RK4 at
//! T_N/50 with Hermite interpolation between its steps, negligible.

mod common;
mod reference;

use std::f64::consts::PI;

use common::{EI, L, RHO_A};
use moving_mass::analysis::simulate;
use reference::galerkin::{GalerkinState, deflection_at};
use reference::{GalerkinParams, TrapezoidalProfile, galerkin_moving_mass_states};

const G: f64 = 9.81;

/// The library's mid-span dynamic deflection (total minus the self-weight sag), m, +y up.
fn library_run(
    elements: u64,
    mass: f64,
    move_time: f64,
    residual: f64,
    model: &str,
    time_step: f64,
) -> Vec<(f64, f64)> {
    let s = common::constant_speed_crossing(elements, mass, move_time, residual, model, time_step);
    let sim = simulate(&s.validate().unwrap()).unwrap();
    let w0 = sim.samples[0].deflection;
    let sag = reference::galerkin::self_weight_sag(EI, RHO_A, L, G, 0.5 * L);
    assert!((w0 - sag).abs() < 1e-6 * sag.abs());
    sim.samples
        .iter()
        .map(|s| (s.time, s.deflection - w0))
        .collect()
}

/// The oracle's mid-span history, evaluated at any t by cubic Hermite interpolation between
/// its RK4 steps (w and ẇ at both ends, error O(dt⁴) with dt = T_N/50).
struct Oracle {
    states: Vec<GalerkinState>,
}

impl Oracle {
    fn new(mass: f64, move_time: f64, t_end: f64, convective: bool, modes: usize) -> Self {
        let profile = TrapezoidalProfile::constant_speed(0.0, L, move_time);
        let mut p = GalerkinParams::new(EI, RHO_A, L, mass, profile, t_end);
        p.g = G;
        p.modes = modes;
        p.convective = convective;
        p.self_weight = true;
        Self {
            states: galerkin_moving_mass_states(&p),
        }
    }

    fn at(&self, t: f64) -> f64 {
        deflection_at(&self.states, L, 0.5 * L, t)
    }
}

/// max |lib − oracle| / max |oracle| over the library's samples, and that peak.
fn compare(lib: &[(f64, f64)], oracle: &Oracle) -> (f64, f64) {
    let (mut err, mut peak) = (0.0_f64, 0.0_f64);
    for &(t, w) in lib {
        let o = oracle.at(t);
        err = err.max((w - o).abs());
        peak = peak.max(o.abs());
    }
    (err / peak, peak)
}

fn t1() -> f64 {
    2.0 * PI / reference::bare_frequency(EI, RHO_A, L, 1)
}

struct Case {
    name: &'static str,
    mass: f64,
    move_time: f64,
    residual: f64,
    /// Oracle modes: the comparison's, and a coarser count to show it is converged.
    modes: (usize, usize),
}

fn example1() -> Case {
    // Example-1: 70 kg crossing in 3 s (α = 0.061), 0.5 s of free vibration after.
    Case {
        name: "Example-1",
        mass: 70.0,
        move_time: 3.0,
        residual: 0.5,
        modes: (16, 12),
    }
}

fn heavy_fast() -> Case {
    // Heavy and fast: m = ρAL = 70.4 kg, α = 0.5 (crossing time L/v = T₁), 2 T₁ after.
    Case {
        name: "heavy fast",
        mass: RHO_A * L,
        move_time: L / reference::speed_from_parameter(EI, RHO_A, L, 0.5),
        residual: 2.0 * t1(),
        modes: (24, 16),
    }
}

/// Library step: T₁/2000 of the bare beam (1.8e-4 s).
fn time_step() -> f64 {
    t1() / 2000.0
}

/// Compares one case at the tolerance and returns the relative error.
fn check(c: &Case, model: &str, convective: bool) -> f64 {
    let t_end = c.move_time + c.residual;
    let lib = library_run(100, c.mass, c.move_time, c.residual, model, time_step());
    let oracle = Oracle::new(c.mass, c.move_time, t_end, convective, c.modes.0);
    let (rel, peak) = compare(&lib, &oracle);
    let coarse = Oracle::new(c.mass, c.move_time, t_end, convective, c.modes.1);
    let modes_change = lib
        .iter()
        .map(|&(t, _)| (coarse.at(t) - oracle.at(t)).abs())
        .fold(0.0, f64::max)
        / peak;
    println!(
        "  {:<11} {model:<19} peak |w_dyn| {:.4} mm   max|lib − oracle|/peak {rel:.2e}   \
         oracle {} → {} modes changes by {modes_change:.2e}",
        c.name,
        peak * 1e3,
        c.modes.1,
        c.modes.0
    );
    // The oracle must be converged well below the tolerance for the comparison to mean
    // anything (module doc).
    assert!(modes_change < 1e-3, "{}: oracle not converged", c.name);
    assert!(rel < 5e-3, "{} {model}: {rel:.3e}", c.name);
    rel
}

/// Issue 5: the full moving mass within 0.5 % of the peak for Example-1 and the heavy fast
/// case. The error that is left (≈ 1.5e-3 for the heavy case, 5e-5 for Example-1) is Newmark's
/// period error on the higher modes that the mass leaves ringing as it exits: it is < 1e-4
/// during the passage, grows linearly with time in the free vibration, does not change with
/// the mesh (100 → 200 elements) and falls with Δt.
#[test]
fn moving_mass_matches_modal_galerkin_with_convective_terms() {
    check(&example1(), "mass", true);
    check(&heavy_fast(), "mass", true);
}

/// And the mass without its convective terms against the oracle without them, Example-1.
#[test]
fn mass_without_convective_terms_matches_galerkin_without_them() {
    check(&example1(), "mass-no-convective", false);
}

/// The heavy fast case without convective terms converges only at FIRST order, in both
/// methods, so that 100 elements and 24 modes are 1 % apart; their extrapolated limits agree.
///
/// Why: near the mass the deflection carries the point load's shear jump, a term
/// ∝ P |x − s(t)|³/(12EI). Differentiated twice in time at fixed x it gives
/// ∝ v² P |x − s|/(2EI): w_tt has a KINK at the mass. The model without convective terms feeds
/// back exactly m w_tt(s, t), the value at the kink, where a sine series (coefficients ∝ n⁻²)
/// or piecewise cubics converge only as 1/N or h. With the convective terms the kink cancels
/// (w_tt + 2v w_xt + v² w_xx of |x − s|³ is 0), which is why the full model converges fast.
///
/// Test: the gap at (100 elements, 16 modes) is about twice that at (200, 32) (first order);
/// one Richardson step on each, 2 w_fine − w_coarse, removes the first-order term, and the
/// extrapolated histories must agree to the 0.5 % of the peak (the second-order
/// remainder is estimated from the peaks at 16/32/64 modes and 50/100/200 elements as < 4e-4).
#[test]
fn fast_mass_without_convective_terms_converges_at_first_order_to_the_oracle() {
    let c = heavy_fast();
    let t_end = c.move_time + c.residual;
    let run = |el| {
        library_run(
            el,
            c.mass,
            c.move_time,
            c.residual,
            "mass-no-convective",
            time_step(),
        )
    };
    let (l1, l2) = (run(100), run(200));
    let (o1, o2) = (
        Oracle::new(c.mass, c.move_time, t_end, false, 16),
        Oracle::new(c.mass, c.move_time, t_end, false, 32),
    );
    let (mut g1, mut g2, mut ge, mut peak) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for (a, b) in l1.iter().zip(&l2) {
        assert_eq!(a.0, b.0);
        let (p, q) = (o1.at(a.0), o2.at(a.0));
        g1 = g1.max((a.1 - p).abs());
        g2 = g2.max((b.1 - q).abs());
        ge = ge.max(((2.0 * b.1 - a.1) - (2.0 * q - p)).abs());
        peak = peak.max((2.0 * q - p).abs());
    }
    let (g1, g2, ge) = (g1 / peak, g2 / peak, ge / peak);
    println!(
        "  heavy fast, mass-no-convective: max gap/peak (100 el, 16 modes) {g1:.2e}, \
         (200 el, 32 modes) {g2:.2e}, extrapolated {ge:.2e}"
    );
    // first order: halving h and 1/N about halves the gap (1.6 … 2.5 allows the mixture)
    assert!((1.6..2.5).contains(&(g1 / g2)), "{}", g1 / g2);
    assert!(ge < 5e-3, "{ge:.3e}");
}
