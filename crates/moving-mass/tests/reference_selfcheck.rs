//! Self-checks of the independent reference solutions in `tests/reference/` against known
//! limits, closed forms and each other. Run with `--nocapture` to see the reported numbers.

mod reference;

use reference::frequencies::{frequency_function_closed, frequency_matrix, point_mass_roots};
use reference::galerkin::{galerkin_energy_at_rest, modal_deflection};
use reference::linalg;
use reference::*;
use std::f64::consts::PI;

// Example 1 beam
const EI: f64 = 215072.0;
const RHO_A: f64 = 7.039877;
const L: f64 = 10.0;

// ---------------------------------------------------------------- point-mass frequencies

#[test]
fn zero_mass_gives_bare_frequencies() {
    let w = point_mass_frequencies(EI, RHO_A, L, 0.0, 3.7, 6);
    for (i, wi) in w.iter().enumerate() {
        assert_eq!(*wi, bare_frequency(EI, RHO_A, L, i + 1));
    }
    // mass at a support: bare beam
    for a in [0.0, L] {
        let w = point_mass_frequencies(EI, RHO_A, L, 70.0, a, 4);
        for (i, wi) in w.iter().enumerate() {
            assert_eq!(*wi, bare_frequency(EI, RHO_A, L, i + 1));
        }
    }
}

#[test]
fn mass_at_node_leaves_even_modes_unchanged() {
    let w = point_mass_frequencies(EI, RHO_A, L, 70.0, 0.5 * L, 6);
    for n in [2usize, 4, 6] {
        let b = bare_frequency(EI, RHO_A, L, n);
        assert!(
            (w[n - 1] - b).abs() <= 1e-12 * b,
            "mode {n}: {} vs {b}",
            w[n - 1]
        );
    }
    // odd modes strictly lowered
    for n in [1usize, 3, 5] {
        assert!(w[n - 1] < bare_frequency(EI, RHO_A, L, n) * (1.0 - 1e-3));
    }
    // node of mode 3 at L/3: ω₃ unchanged
    let w = point_mass_frequencies(EI, RHO_A, L, 70.0, L / 3.0, 4);
    let b3 = bare_frequency(EI, RHO_A, L, 3);
    assert!((w[2] - b3).abs() <= 1e-9 * b3);
}

#[test]
fn example1_fundamental_frequency() {
    let w = point_mass_frequencies(EI, RHO_A, L, 70.0, 5.0, 5);
    let f: Vec<f64> = w.iter().map(|x| x / (2.0 * PI)).collect();
    println!("Example 1 (M = 70 kg at L/2): f = {f:?} Hz");
    println!(
        "  bare f1 = {} Hz",
        bare_frequency(EI, RHO_A, L, 1) / (2.0 * PI)
    );
    assert!((f[0] - 1.58297).abs() < 1e-5, "f1 = {}", f[0]);
}

#[test]
fn small_mass_matches_rayleigh_first_order() {
    for &alpha in &[0.2, 0.37, 0.5, 0.81] {
        let a = alpha * L;
        let mass = 1e-4 * RHO_A * L;
        let w1 = point_mass_frequencies(EI, RHO_A, L, mass, a, 1)[0];
        let wb = bare_frequency(EI, RHO_A, L, 1);
        let approx = wb * wb * (1.0 - 2.0 * mass * (PI * alpha).sin().powi(2) / (RHO_A * L));
        let rel = (w1 * w1 - approx).abs() / (wb * wb);
        println!("Rayleigh a/L = {alpha}: |ω1² − first order|/ω1b² = {rel:.3e} (μ = 1e-4)");
        assert!(rel < 1e-7, "second-order remainder too big: {rel}");
    }
}

#[test]
fn exact_roots_are_roots_of_closed_form_and_singular() {
    for &(alpha, mu) in &[
        (0.5, 0.994),
        (0.3, 0.2),
        (0.123, 5.0),
        (0.77, 50.0),
        (0.01, 1.0),
    ] {
        let roots = point_mass_roots(alpha, mu, 8);
        for (i, &x) in roots.iter().enumerate() {
            let n = i + 1;
            // interlacing
            assert!(x > (n - 1) as f64 * PI && x <= n as f64 * PI + 1e-12);
            // closed-form residual relative to its local slope scale
            let h = 1e-6;
            let f = frequency_function_closed(x, alpha, mu);
            let slope = (frequency_function_closed(x + h, alpha, mu)
                - frequency_function_closed(x - h, alpha, mu))
                / (2.0 * h);
            let dx = if slope != 0.0 { (f / slope).abs() } else { 0.0 };
            assert!(
                dx < 1e-9 * x,
                "closed form disagrees: α={alpha} μ={mu} n={n} dx={dx}"
            );
            // smallest singular value of the 4×4 matrix
            let sv = linalg::singular_values(&frequency_matrix(x, alpha, mu));
            assert!(
                sv[0] < 1e-7 * sv[3],
                "σmin/σmax = {} at α={alpha} μ={mu} n={n}",
                sv[0] / sv[3]
            );
        }
    }
}

#[test]
fn ritz_upper_bounds_converge_to_exact() {
    let (mass, a) = (70.0, 3.1);
    let exact = point_mass_frequencies(EI, RHO_A, L, mass, a, 4);
    let mut prev_err = f64::INFINITY;
    for &n in &[8usize, 16, 32, 64, 128] {
        let ritz = point_mass_frequencies_ritz(EI, RHO_A, L, mass, a, 4, n);
        let err = (ritz[0] - exact[0]) / exact[0];
        println!(
            "Ritz N = {n}: (ω1_ritz − ω1_exact)/ω1 = {err:.3e}; ω4 rel = {:.3e}",
            (ritz[3] - exact[3]) / exact[3]
        );
        for k in 0..4 {
            assert!(
                ritz[k] >= exact[k] * (1.0 - 1e-12),
                "Ritz not an upper bound"
            );
        }
        assert!(err < prev_err);
        prev_err = err;
    }
    assert!(prev_err < 1e-5);
}

#[test]
fn symmetric_positions_and_heavy_mass_limit() {
    let w1 = point_mass_frequencies(EI, RHO_A, L, 40.0, 2.0, 5);
    let w2 = point_mass_frequencies(EI, RHO_A, L, 40.0, 8.0, 5);
    for (a, b) in w1.iter().zip(&w2) {
        assert!((a - b).abs() < 1e-11 * a);
    }
    // very heavy mass at mid-span: ω1 → √(48EI/(M L³)); Λ3 → 2·3.926602 (propped-cantilever halves)
    let mu = 1e4;
    let roots = point_mass_roots(0.5, mu, 3);
    let mass = mu * RHO_A * L;
    let w1 = (roots[0] / L).powi(2) * (EI / RHO_A).sqrt();
    let spring = (48.0 * EI / (mass * L.powi(3))).sqrt();
    println!(
        "heavy mass: ω1/√(48EI/ML³) = {}, Λ3 = {}",
        w1 / spring,
        roots[2]
    );
    assert!((w1 / spring - 1.0).abs() < 1e-4);
    assert!((roots[2] - 2.0 * 3.926_602_312_047_919).abs() < 1e-2);
}

// ---------------------------------------------------------------- moving force

#[test]
fn modal_closed_form_matches_numerical_ode() {
    // q̈ + ω² q = c sin Ωt (t ≤ L/v), free after: RK4 with tiny steps vs fryba_modal_state
    for &(alpha, n) in &[(0.37, 1usize), (1.0, 1), (0.9, 2), (2.0, 2)] {
        let v = speed_from_parameter(EI, RHO_A, L, alpha);
        let p = 1000.0;
        let w = bare_frequency(EI, RHO_A, L, n);
        let om = n as f64 * PI * v / L;
        let c = 2.0 * p / (RHO_A * L);
        let tl = L / v;
        let t_end = 1.7 * tl;
        let steps = 200_000;
        let h = t_end / steps as f64;
        let (mut q, mut qd) = (0.0f64, 0.0f64);
        let mut max_err: f64 = 0.0;
        let mut max_q: f64 = 0.0;
        // integrate in two pieces so that the step lands on t_L
        let n1 = (tl / h).round() as usize;
        let h1 = tl / n1 as f64;
        let h2 = (t_end - tl) / (steps - n1) as f64;
        let mut t = 0.0;
        for i in 0..steps {
            let hh = if i < n1 { h1 } else { h2 };
            let fz = |tt: f64| if i < n1 { c * (om * tt).sin() } else { 0.0 };
            let acc = |tt: f64, q: f64| fz(tt) - w * w * q;
            let k1 = (qd, acc(t, q));
            let k2 = (qd + 0.5 * hh * k1.1, acc(t + 0.5 * hh, q + 0.5 * hh * k1.0));
            let k3 = (qd + 0.5 * hh * k2.1, acc(t + 0.5 * hh, q + 0.5 * hh * k2.0));
            let k4 = (qd + hh * k3.1, acc(t + hh, q + hh * k3.0));
            q += hh / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            qd += hh / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            t += hh;
            let (qe, _) = fryba_modal_state(EI, RHO_A, L, p, v, n, t);
            max_err = max_err.max((q - qe).abs());
            max_q = max_q.max(qe.abs());
        }
        let (_, qde) = fryba_modal_state(EI, RHO_A, L, p, v, n, t_end);
        println!(
            "modal ODE α={alpha} n={n}: max|q_rk4 − q_closed|/max|q| = {:.2e}",
            max_err / max_q
        );
        assert!(max_err < 1e-8 * max_q);
        assert!((qd - qde).abs() < 1e-7 * max_q * w);
    }
}

#[test]
fn resonant_case_is_continuous() {
    // Ω_n = ω_n for α = n; compare α = 2 exactly with α = 2(1 ± 1e-7) for mode 2
    let p = 1.0;
    let w2 = bare_frequency(EI, RHO_A, L, 2);
    let c = 2.0 * p / (RHO_A * L);
    for &t_frac in &[0.3, 0.999, 1.0, 1.5] {
        let v = speed_from_parameter(EI, RHO_A, L, 2.0);
        let t = t_frac * L / v;
        let (q0, qd0) = fryba_modal_state(EI, RHO_A, L, p, v, 2, t);
        // resonant closed form c (sin ωt − ωt cos ωt)/(2ω²) in the forced phase
        if t_frac <= 1.0 {
            let qr = c * ((w2 * t).sin() - w2 * t * (w2 * t).cos()) / (2.0 * w2 * w2);
            assert!((q0 - qr).abs() < 1e-12 * c / (w2 * w2));
        }
        for s in [1.0 - 1e-7, 1.0 + 1e-7] {
            let (q1, qd1) = fryba_modal_state(EI, RHO_A, L, p, v * s, 2, t);
            assert!((q1 - q0).abs() < 1e-5 * c / (w2 * w2), "q: {q0} vs {q1}");
            assert!((qd1 - qd0).abs() < 1e-5 * c / w2, "q̇: {qd0} vs {qd1}");
        }
    }
}

#[test]
fn slow_force_tends_to_static_deflection() {
    let p = 1000.0;
    let w0 = fryba_static_midspan(EI, L, p);
    for &alpha in &[1e-2, 1e-3] {
        let v = speed_from_parameter(EI, RHO_A, L, alpha);
        let mut max_dev: f64 = 0.0;
        for i in 1..50 {
            let t = i as f64 / 50.0 * L / v;
            for &x in &[0.25 * L, 0.5 * L, 0.6 * L] {
                let wd = fryba_moving_force(EI, RHO_A, L, p, v, x, t, 60);
                let ws = quasi_static_deflection(EI, L, p, v, x, t);
                max_dev = max_dev.max((wd - ws).abs() / w0);
            }
        }
        println!("quasi-static α = {alpha}: max |w − w_static|/w0 = {max_dev:.3e}");
        assert!(max_dev < 2.0 * alpha);
    }
    // static formula sanity: mid-span under mid-span load
    assert!((static_point_load_deflection(EI, L, p, 0.5 * L, 0.5 * L) - w0).abs() < 1e-15 * w0);
}

#[test]
fn dynamic_amplification_values() {
    let modes = 15;
    for &alpha in &[0.1, 0.5, 0.6, 1.0] {
        let d50 = dynamic_amplification_midspan(alpha, 50, true);
        println!("α = {alpha}: during passage with 50 modes = {d50:.5}");
        let d_pass = dynamic_amplification_midspan(alpha, modes, true);
        let d_all = dynamic_amplification_midspan(alpha, modes, false);
        println!(
            "α = {alpha}: max w(L/2)/w0 during passage = {d_pass:.5}, incl. free vibration = {d_all:.5}"
        );
    }
    // α of the maximum (during passage) by golden-section on [0.4, 0.9]
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let f = |a: f64| dynamic_amplification_midspan(a, modes, true);
    let (mut a, mut b) = (0.4, 0.9);
    for _ in 0..30 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let am = 0.5 * (a + b);
    let dm = f(am);
    println!("maximum during passage: α = {am:.4}, max w(L/2)/w0 = {dm:.5}");
    assert!((0.55..0.7).contains(&am));
    assert!((1.70..1.78).contains(&dm));
    // Frýba's single-mode figure: max ≈ 1.743 (= 1.7685 · 96/π⁴) near α ≈ 0.62
    let d1 = dynamic_amplification_midspan(0.617, 1, true);
    println!("single mode, α = 0.617: max w(L/2)/w0 = {d1:.5}");
    assert!((d1 - 1.7429).abs() < 1e-3);
    let d05 = dynamic_amplification_midspan(0.5, modes, true);
    assert!((1.6..1.8).contains(&d05));
}

#[test]
fn convergence_in_modes() {
    let p = 1000.0;
    let v = speed_from_parameter(EI, RHO_A, L, 0.5);
    let t = 0.61 * L / v;
    let reference = fryba_moving_force(EI, RHO_A, L, p, v, 0.5 * L, t, 801);
    let w0 = fryba_static_midspan(EI, L, p);
    let mut prev = f64::INFINITY;
    for &m in &[1usize, 3, 7, 15, 31, 63] {
        let e = (fryba_moving_force(EI, RHO_A, L, p, v, 0.5 * L, t, m) - reference).abs() / w0;
        println!("modes = {m}: |w − w_801|/w0 = {e:.3e}");
        assert!(e <= prev);
        prev = e;
    }
    assert!(prev < 1e-5);
}

#[test]
fn residual_amplitude_closed_form() {
    let p = 1000.0;
    let scale = 2.0 * p * L.powi(3) / (PI.powi(4) * EI);
    let w1 = bare_frequency(EI, RHO_A, L, 1);
    for &alpha in &[0.1, 0.2, 1.0 / 3.0, 0.45, 0.6, 0.999_999_9, 1.0, 1.3, 2.5] {
        let v = speed_from_parameter(EI, RHO_A, L, alpha);
        let a1 = single_mode_residual_amplitude(EI, RHO_A, L, p, v);
        let (q, qd) = fryba_modal_state(EI, RHO_A, L, p, v, 1, L / v);
        let from_state = (q * q + (qd / w1).powi(2)).sqrt();
        // free-vibration maximum of mode 1 after the force has left
        let tl = L / v;
        let peak = (0..2000)
            .map(|i| {
                fryba_modal_state(
                    EI,
                    RHO_A,
                    L,
                    p,
                    v,
                    1,
                    tl + i as f64 / 2000.0 * 2.0 * PI / w1,
                )
                .0
                .abs()
            })
            .fold(0.0, f64::max);
        println!(
            "α = {alpha:.7}: A1/(2PL³/π⁴EI) = {:.6}, from modal state = {:.6}",
            a1 / scale,
            from_state / scale
        );
        assert!((a1 - from_state).abs() < 1e-9 * scale);
        assert!((peak - a1).abs() < 1e-5 * scale);
    }
    // zeros at α = 1/(2k+1), k ≥ 1, i.e. L/v = (k + 1/2) T1
    for k in 1..6 {
        let alpha = 1.0 / (2 * k + 1) as f64;
        let v = speed_from_parameter(EI, RHO_A, L, alpha);
        let a1 = single_mode_residual_amplitude(EI, RHO_A, L, p, v);
        let t1 = 2.0 * PI / w1;
        assert!(a1 < 1e-12 * scale, "α = {alpha}: {a1}");
        assert!(((L / v) / t1 - (k as f64 + 0.5)).abs() < 1e-12);
    }
    // α = 1: π/2 · scale
    let v = speed_from_parameter(EI, RHO_A, L, 1.0);
    assert!(
        (single_mode_residual_amplitude(EI, RHO_A, L, p, v) - 0.5 * PI * scale).abs()
            < 1e-12 * scale
    );
}

// ---------------------------------------------------------------- moving mass (Galerkin)

fn crossing(mass: f64, alpha: f64, modes: usize) -> GalerkinParams {
    let v = speed_from_parameter(EI, RHO_A, L, alpha);
    let tl = L / v;
    let mut p = GalerkinParams::new(
        EI,
        RHO_A,
        L,
        mass,
        TrapezoidalProfile::constant_speed(0.0, L, tl),
        1.5 * tl,
    );
    p.modes = modes;
    p
}

#[test]
fn tiny_mass_matches_moving_force() {
    for &alpha in &[0.2, 0.6] {
        let mass = 1e-6 * RHO_A * L;
        let p = crossing(mass, alpha, 12);
        let v = speed_from_parameter(EI, RHO_A, L, alpha);
        let hist = galerkin_moving_mass(&p);
        let w0 = fryba_static_midspan(EI, L, mass * p.g);
        let mut max_err: f64 = 0.0;
        for &(t, w) in &hist {
            let wf = -fryba_moving_force(EI, RHO_A, L, mass * p.g, v, 0.5 * L, t, 12);
            max_err = max_err.max((w - wf).abs() / w0);
        }
        println!(
            "tiny mass α = {alpha}: max |w_galerkin + w_fryba|/w0 = {max_err:.3e} ({} samples)",
            hist.len()
        );
        assert!(max_err < 1e-5);
    }
}

#[test]
fn galerkin_converges_in_dt_and_modes() {
    let mass = 70.0;
    // trapezoidal motion 1 m → 9 m
    let prof = TrapezoidalProfile {
        start: 1.0,
        stop: 9.0,
        t_m: 1.2,
        t_a: 0.3,
        t_d: 0.25,
    };
    let mut p = GalerkinParams::new(EI, RHO_A, L, mass, prof, 2.0);
    p.modes = 12;
    let w_end = |p: &GalerkinParams| galerkin_moving_mass(p).last().unwrap().1;
    let base = p.base_dt();
    let mut vals = Vec::new();
    for &f in &[1.0, 0.5, 0.25] {
        p.dt = Some(base * f);
        vals.push(w_end(&p));
    }
    let e1 = (vals[0] - vals[1]).abs();
    let e2 = (vals[1] - vals[2]).abs();
    println!(
        "dt convergence (N=12, dt = T_N/50, /2, /4): w_mid(2 s) = {vals:?}; diffs {e1:.3e}, {e2:.3e}, ratio {:.1}",
        e1 / e2
    );
    assert!(e2 < e1 && e1 / e2 > 8.0);
    assert!(e1 < 1e-6 * vals[2].abs());
    p.dt = None;
    let mut prev = f64::NAN;
    let mut diffs = Vec::new();
    for &n in &[4usize, 8, 16, 32] {
        p.modes = n;
        p.dt = Some(2.0 * PI / p.omega(32) / 50.0);
        let v = w_end(&p);
        if prev.is_finite() {
            diffs.push((v - prev).abs());
        }
        println!("N = {n}: w_mid(2 s) = {v:.9e}");
        prev = v;
    }
    println!("modes convergence diffs: {diffs:?}");
    assert!(diffs[2] < diffs[0]);
    assert!(diffs[2] < 1e-2 * prev.abs());
}

#[test]
fn static_equilibrium_is_preserved_and_rest_start_oscillates_at_loaded_frequency() {
    let mass = 70.0;
    let a = 3.0;
    let still = TrapezoidalProfile {
        start: a,
        stop: a,
        t_m: 0.0,
        t_a: 0.0,
        t_d: 0.0,
    };
    let mut p = GalerkinParams::new(EI, RHO_A, L, mass, still, 3.0);
    p.modes = 16;
    p.initial = InitialState::StaticEquilibrium;
    let h = galerkin_moving_mass(&p);
    let w_eq = h[0].1;
    let dev = h.iter().map(|&(_, w)| (w - w_eq).abs()).fold(0.0, f64::max);
    assert!(dev < 1e-12 * w_eq.abs(), "dev {dev}");
    let ws = -static_point_load_deflection(EI, L, mass * p.g, a, 0.5 * L);
    println!("static equilibrium (16 modes) w_mid = {w_eq:.9e}, exact static = {ws:.9e}");
    assert!((w_eq - ws).abs() < 1e-4 * ws.abs());
    // start at rest: oscillation about w_eq at the loaded fundamental frequency
    p.initial = InitialState::AtRest;
    p.t_end = 20.0;
    let h = galerkin_moving_mass(&p);
    let ups: Vec<f64> = h
        .windows(2)
        .filter(|w| w[0].1 - w_eq < 0.0 && w[1].1 - w_eq >= 0.0)
        .map(|w| {
            let (t0, y0, t1, y1) = (w[0].0, w[0].1 - w_eq, w[1].0, w[1].1 - w_eq);
            t0 - y0 * (t1 - t0) / (y1 - y0)
        })
        .collect();
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    let w1 = point_mass_frequencies(EI, RHO_A, L, mass, a, 1)[0];
    let rel = (period * w1 / (2.0 * PI) - 1.0).abs();
    println!(
        "rest start: mean period {period:.6} s vs exact 2π/ω1 = {:.6} s (rel {rel:.2e}); max |w|/|w_eq| = {:.4}",
        2.0 * PI / w1,
        h.iter().map(|x| x.1.abs()).fold(0.0, f64::max) / w_eq.abs()
    );
    assert!(rel < 1e-3);
}

#[test]
fn energy_conserved_after_the_mass_stops() {
    let prof = TrapezoidalProfile {
        start: 0.5,
        stop: 6.3,
        t_m: 1.0,
        t_a: 0.3,
        t_d: 0.3,
    };
    let mut p = GalerkinParams::new(EI, RHO_A, L, 70.0, prof, 4.0);
    p.modes = 12;
    p.self_weight = true;
    p.initial = InitialState::StaticEquilibrium;
    let st = galerkin_moving_mass_states(&p);
    let e: Vec<f64> = st
        .iter()
        .filter(|s| s.t >= prof.t_m)
        .map(|s| galerkin_energy_at_rest(&p, s))
        .collect();
    let e0 = e[0];
    let scale = st
        .iter()
        .filter(|s| s.t >= prof.t_m)
        .map(|s| galerkin_energy_at_rest(&p, s).abs())
        .fold(0.0, f64::max);
    let drift = e.iter().map(|x| (x - e0).abs()).fold(0.0, f64::max);
    let amp = st
        .iter()
        .filter(|s| s.t >= prof.t_m)
        .map(|s| modal_deflection(&s.q, L, 0.5 * L))
        .fold(0.0f64, |m, w| m.max(w.abs()));
    println!(
        "after stop: energy drift {drift:.3e} J of |E| ≤ {scale:.3e} J (w_mid amplitude ≤ {amp:.3e} m)"
    );
    assert!(drift < 1e-8 * scale);
}

#[test]
fn convective_and_self_weight_options() {
    let prof = TrapezoidalProfile {
        start: 0.5,
        stop: 9.5,
        t_m: 1.0,
        t_a: 0.3,
        t_d: 0.3,
    };
    let mut p = GalerkinParams::new(EI, RHO_A, L, 70.0, prof, 1.5);
    p.modes = 10;
    p.convective = false;
    let a = galerkin_moving_mass(&p);
    p.self_weight = true; // no effect without convective terms
    let b = galerkin_moving_mass(&p);
    assert!(a.iter().zip(&b).all(|(x, y)| x.1 == y.1));
    p.convective = true;
    let c = galerkin_moving_mass(&p);
    p.self_weight = false;
    let d = galerkin_moving_mass(&p);
    let diff = |x: &[(f64, f64)], y: &[(f64, f64)]| {
        x.iter()
            .zip(y)
            .map(|(u, v)| (u.1 - v.1).abs())
            .fold(0.0, f64::max)
    };
    let peak = a.iter().map(|x| x.1.abs()).fold(0.0, f64::max);
    println!(
        "max|w_mid| = {peak:.4e} m; convective effect {:.3e} m; self-weight-path effect {:.3e} m",
        diff(&a, &d),
        diff(&c, &d)
    );
    // slow motion: convective effect small
    let mut slow = p.clone();
    slow.profile = TrapezoidalProfile {
        start: 0.5,
        stop: 9.5,
        t_m: 20.0,
        t_a: 5.0,
        t_d: 5.0,
    };
    slow.t_end = 20.0;
    slow.modes = 6;
    slow.initial = InitialState::StaticEquilibrium;
    let s1 = galerkin_moving_mass(&slow);
    slow.convective = false;
    let s2 = galerkin_moving_mass(&slow);
    let peak_s = s2.iter().map(|x| x.1.abs()).fold(0.0, f64::max);
    println!(
        "slow move: relative convective effect {:.3e}",
        diff(&s1, &s2) / peak_s
    );
    assert!(diff(&s1, &s2) < 0.05 * peak_s);
}
