//! Convergence of the continuous scheme in the time step and in the mesh, on the paper's
//! residual-vibration case (`scenarios/midspan-stop.toml`: L = 10 m, 70 kg from the pin to
//! mid-span in t_m = 3 s with t_a = t_d = 0.3 s, then t_r = 2 s), and the nodal scheme's lack of
//! it. Run with `--nocapture` for the tables.

mod common;

use moving_mass::analysis::{Summary, simulate, summarize};
use moving_mass::scenario::Scenario;

fn summary(s: &Scenario) -> Summary {
    summarize(&s.validate().unwrap()).unwrap()
}

/// (Region-1, Region-2) rms of the dynamic deflection at mid-span, m.
fn rms(s: &Scenario) -> (f64, f64) {
    let m = summary(s);
    (
        m.rms.motion.dynamic_deflection_m.unwrap(),
        m.rms.residual.dynamic_deflection_m.unwrap(),
    )
}

/// Mid-span deflection history (t, w) of a scenario.
fn history(s: &Scenario) -> Vec<(f64, f64)> {
    simulate(&s.validate().unwrap())
        .unwrap()
        .samples
        .iter()
        .map(|x| (x.time, x.deflection))
        .collect()
}

/// max_t |w(t) − w_ref(t)| over the instants of `coarse` (all on the reference grid, whose
/// step divides the coarse one).
fn max_error(coarse: &[(f64, f64)], reference: &[(f64, f64)]) -> f64 {
    let stride = (reference.len() - 1) / (coarse.len() - 1);
    assert_eq!((coarse.len() - 1) * stride, reference.len() - 1);
    coarse
        .iter()
        .enumerate()
        .map(|(i, &(t, w))| {
            let (tr, wr) = reference[i * stride];
            assert!((t - tr).abs() < 1e-9);
            (w - wr).abs()
        })
        .fold(0.0, f64::max)
}

/// The paper's case with γ = 0 on 50 elements, at step `dt` (s).
fn midspan_stop(dt: f64) -> Scenario {
    let mut s = common::scenario("midspan-stop");
    s.beam.elements = 50;
    s.solver.gamma = Some(0.0);
    s.solver.time_step = Some(dt);
    s
}

/// Issue 5: halving Δt cuts the error by about 4 (undamped average acceleration, γ = 0, is
/// second order), measured on the Region-1 and Region-2 rms of the dynamic deflection against
/// a run at Δt = 6.25e-5 s (whose own error is 1/64 of the finest step's below, so it shifts the
/// ratios by < 2 %). Every step divides t_a = 0.3 s, t_m − t_d = 2.7 s and t_m, so the corners
/// of the trapezoid fall on the grid.
///
/// Regression: the corners are where the acceleration of the mass jumps, and with it the
/// tangential term m a N N′ᵀ and d̈. Evaluating the step that ends on a corner with the
/// kinematics after the jump made the scheme FIRST order here (ratios 2.2-2.4, a 0.14 % error
/// of rms₂ at Δt = 1e-3), while the force and no-convective models, which have no such term,
/// stayed at 4.0. `integrate` now ends such a step with the left limit and restarts d̈ from the
/// equation of motion with the right one.
///
/// Tolerance on the ratio: 3.5 … 4.6 (measured 3.9-4.1): second order with the leading error
/// term not yet fully dominant at the coarsest step. The pointwise history error is printed
/// too but not held to 4: the moving point mass excites every mode n with a free amplitude
/// ∝ n⁻⁵, and Newmark's phase error in mode n only follows Δt² while ω_nΔt ≪ 1, which gives
/// the max-norm error an observed order between 1 and 2 (see `moving_force.rs`); the rms levels are
/// carried by the resolved low modes.
#[test]
fn halving_the_time_step_cuts_the_error_by_four() {
    let reference_step = 6.25e-5;
    let r = rms(&midspan_stop(reference_step));
    let h_ref = history(&midspan_stop(reference_step));
    let steps = [2e-3, 1e-3, 5e-4];
    let mut errs = Vec::new();
    println!("midspan-stop, 50 elements, γ = 0; errors against Δt = {reference_step:e} s:");
    println!("  Δt (s)    rms₁ error (mm)  ratio  rms₂ error (mm)  ratio  max|w − w_ref| (mm)");
    for (i, &dt) in steps.iter().enumerate() {
        let x = rms(&midspan_stop(dt));
        let e = ((x.0 - r.0).abs(), (x.1 - r.1).abs());
        let emax = max_error(&history(&midspan_stop(dt)), &h_ref);
        let (q1, q2) = if i > 0 {
            let p: &(f64, f64) = &errs[i - 1];
            (p.0 / e.0, p.1 / e.1)
        } else {
            (f64::NAN, f64::NAN)
        };
        println!(
            "  {dt:<8.1e}  {:<15.3e}  {q1:<5.2}  {:<15.3e}  {q2:<5.2}  {:.3e}",
            e.0 * 1e3,
            e.1 * 1e3,
            emax * 1e3
        );
        errs.push(e);
    }
    for w in errs.windows(2) {
        for (a, b) in [(w[0].0, w[1].0), (w[0].1, w[1].1)] {
            assert!((3.5..4.6).contains(&(a / b)), "ratio {} in {errs:?}", a / b);
        }
    }
}

/// Issue 5: refining the mesh from 50 to 400 elements changes the paper's Region-2 rms by less
/// than 1 % in the continuous scheme (the scenario as it is: γ = 0.005, Δt = 1e-3 s). The
/// nodal scheme on the same case is not converged (each jump of the mass from node to node
/// excites the beam); its values are printed and checked against the independent NumPy
/// re-implementation of `docs/paper-notes.md` (1.045 mm at 50, 0.620 mm at 100), to
/// within 2 %, the agreement one expects between two codes of the same equations (the Table 2
/// figures agree to < 1 %).
#[test]
fn region2_rms_converges_with_the_mesh_and_the_nodal_scheme_does_not() {
    let meshes = [50u64, 100, 200, 400];
    let run = |scheme: &str, model: &str, elements: u64| {
        let mut s = common::scenario("midspan-stop");
        s.beam.elements = elements;
        s.load.model = Some(model.into());
        if scheme == "nodal" {
            s.solver.scheme = Some("nodal".into());
            s.solver.time_step = None; // the nodal steps follow the mesh; Δt_r = 0.005 s
        }
        rms(&s).1
    };
    let cont: Vec<f64> = meshes
        .iter()
        .map(|&n| run("continuous", "mass", n))
        .collect();
    let nodal: Vec<f64> = meshes.iter().map(|&n| run("nodal", "mass", n)).collect();
    let no_conv: Vec<f64> = meshes
        .iter()
        .map(|&n| run("continuous", "mass-no-convective", n))
        .collect();
    println!("midspan-stop, Region-2 rms of the dynamic deflection at mid-span (mm):");
    println!(
        "  elements   continuous \"mass\"   nodal (paper)   continuous \"mass-no-convective\""
    );
    for i in 0..meshes.len() {
        println!(
            "  {:<9}  {:<18.4}  {:<14.4}  {:.4}",
            meshes[i],
            cont[i] * 1e3,
            nodal[i] * 1e3,
            no_conv[i] * 1e3
        );
    }
    let finest = cont[meshes.len() - 1];
    for (n, r) in meshes.iter().zip(&cont) {
        let change = (r - finest).abs() / finest;
        assert!(
            change < 0.01,
            "{n} elements: {r} vs {finest} ({change:.2e})"
        );
    }
    for (got, notes) in [(nodal[0], 1.045e-3), (nodal[1], 0.620e-3)] {
        assert!(
            (got - notes).abs() < 0.02 * notes,
            "{got} vs the notes' {notes}"
        );
    }
    // and it is not converged: 50 → 400 elements more than halves it
    assert!(nodal[3] < 0.5 * nodal[0]);
}
