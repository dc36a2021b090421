//! Issue 11, the structure side: supports, spans, added and point masses, springs and damping
//! ratios against exact values written here, from the characteristic equations of the
//! Euler-Bernoulli beam (solved by bisection in this file) and the closed forms of statics.
//!
//! Tolerances. Cubic Hermite elements with consistent mass overestimate the frequency of a
//! mode of wavenumber β by about (β h)⁴/1440 relative (the eigenvalue by (βh)⁴/720, Strang &
//! Fix ch. 6; measured here: 1.36e-7 for clamped-clamped at βh = 0.118, where the estimate
//! gives 1.36e-7); every mesh below keeps βh ≤ 0.15, an error below 3.5e-7, so frequencies are
//! checked to 1e-6. Nodal displacements of Hermite elements under
//! point loads and consistent uniform loads are exact (the element solves the beam equation
//! exactly), so statics are checked to 1e-9, far above the rounding of a 20-element solve.

use moving_mass::analysis;
use moving_mass::assembly::BeamMatrices;
use moving_mass::banded::TwistedFactor;
use moving_mass::modal::{Family, ModalSolver};
use moving_mass::model::{Beam, Model};
use moving_mass::scenario::Scenario;
use std::f64::consts::PI;

const E: f64 = 206.8e9;
const I: f64 = 1.04e-6;
const EI: f64 = E * I;
const RHO_A: f64 = 7820.0 * 9.0024e-4;
/// The added mass per length used by the frequency checks, kg/m.
const ADDED: f64 = 3.0;

/// A scenario on the Example-1 section of length `length` (m) and `elements` elements; `beam`
/// holds extra `[beam]` lines, `rest` extra sections. The load is a massless force crossing
/// 0 → `length`/2 in 1 s.
fn scenario(length: f64, elements: usize, beam: &str, rest: &str) -> Scenario {
    let text = format!(
        "[beam]\nlength = {length}\nelements = {elements}\nyoungs_modulus = {E:e}\n\
         density = 7820.0\narea = 9.0024e-4\nsecond_moment = {I:e}\n{beam}\n\
         [load]\nmass = 0.0\nstart = 0.0\nstop = {}\nmodel = \"force\"\n\
         [profile]\nkind = \"trapezoidal\"\nmove_time = 1.0\nresidual_time = 0.0\n{rest}\n",
        length / 2.0
    );
    Scenario::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn model(length: f64, elements: usize, beam: &str, rest: &str) -> Model {
    scenario(length, elements, beam, rest)
        .validate()
        .unwrap_or_else(|e| panic!("{e}"))
}

fn beam(length: f64, elements: usize, extra: &str) -> Beam {
    model(length, elements, extra, "").beam().clone()
}

/// The lowest `count` bending frequencies of the bare structure, Hz.
fn bending_hz(b: &Beam, count: usize) -> Vec<f64> {
    let m = BeamMatrices::assemble(b, 9.81);
    ModalSolver::new(&m)
        .unwrap()
        .family_modes(&[], Family::Bending, count)
        .unwrap()
        .iter()
        .map(|m| m.frequency_hz)
        .collect()
}

/// The root of `f` in [lo, hi] (a sign change there) by bisection, to full precision.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    assert!(flo * f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) * flo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// f = (βL)² / (2π L²) √(EI/m̄), Hz.
fn frequency(beta_l: f64, span: f64, mass_per_length: f64) -> f64 {
    beta_l * beta_l / (2.0 * PI * span * span) * (EI / mass_per_length).sqrt()
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    let rel = ((got - want) / want).abs();
    println!("{what}: {got:.9e} vs exact {want:.9e} (rel {rel:.2e}, tol {tol:e})");
    assert!(
        rel < tol,
        "{what}: {got} vs {want}, relative error {rel:e} > {tol:e}"
    );
}

/// β₁L of the clamped-clamped (cos cosh = 1), clamped-pinned (tan = tanh) and cantilever
/// (cos cosh = −1) beams, and the FE frequencies with added mass against them.
#[test]
fn single_span_frequencies_match_the_characteristic_equations() {
    let cc = bisect(|x| x.cos() * x.cosh() - 1.0, 4.6, 4.8);
    let cp = bisect(|x| x.tan() - x.tanh(), 3.8, 4.0);
    let cf = bisect(|x| x.cos() * x.cosh() + 1.0, 1.8, 1.9);
    assert!((cc - 4.730041).abs() < 1e-6, "{cc}");
    assert!((cp - 3.926602).abs() < 1e-6, "{cp}");
    assert!((cf - 1.875104).abs() < 1e-6, "{cf}");
    let m = RHO_A + ADDED;
    let added = format!("added_mass_per_length = {ADDED}");
    for (supports, beta_l) in [
        ("clamped-clamped", cc),
        ("clamped-pinned", cp),
        ("pinned-clamped", cp),
        ("clamped-free", cf),
        ("free-clamped", cf),
    ] {
        let b = beam(10.0, 40, &format!("supports = \"{supports}\"\n{added}"));
        close(
            supports,
            bending_hz(&b, 1)[0],
            frequency(beta_l, 10.0, m),
            1e-6,
        );
    }
}

/// Two equal spans: mode 1 is the simply supported span's (antisymmetric), mode 2 has
/// β L_span = 3.926602 (each span a propped cantilever); three equal spans: mode 1 is again the
/// simply supported span's.
#[test]
fn multi_span_frequencies_match_the_span_equations() {
    let m = RHO_A + ADDED;
    let added = format!("added_mass_per_length = {ADDED}");
    // 60 elements: β₂h = 3.93/30 = 0.13
    let two = beam(10.0, 60, &format!("intermediate_supports = [5.0]\n{added}"));
    let f = bending_hz(&two, 2);
    close("two spans, mode 1", f[0], frequency(PI, 5.0, m), 1e-6);
    let cp = bisect(|x| x.tan() - x.tanh(), 3.8, 4.0);
    close("two spans, mode 2", f[1], frequency(cp, 5.0, m), 1e-6);
    // 72 elements: β₁h = (π/3)·0.125 = 0.13
    let three = beam(
        9.0,
        72,
        &format!("intermediate_supports = [6.0, 3.0]\n{added}"),
    );
    close(
        "three spans, mode 1",
        bending_hz(&three, 1)[0],
        frequency(PI, 3.0, m),
        1e-6,
    );
    assert_eq!(three.span_lengths(), vec![3.0, 3.0, 3.0]);
}

/// det of the 2×2 system of a beam clamped at x = 0, W = A(cosh βx − cos βx) +
/// B(sinh βx − sin βx), with two end conditions at x = a, each a linear function of
/// (W, W′, W″, W‴) there.
fn clamped_root_determinant(beta: f64, a: f64, rows: [&dyn Fn([f64; 4]) -> f64; 2]) -> f64 {
    let (c, s, ch, sh) = (
        (beta * a).cos(),
        (beta * a).sin(),
        (beta * a).cosh(),
        (beta * a).sinh(),
    );
    // W and its first three derivatives at x = a, of the A and of the B function.
    let fa = [
        ch - c,
        beta * (sh + s),
        beta * beta * (ch + c),
        beta.powi(3) * (sh - s),
    ];
    let fb = [
        sh - s,
        beta * (ch - c),
        beta * beta * (sh + s),
        beta.powi(3) * (ch + c),
    ];
    rows[0](fa) * rows[1](fb) - rows[1](fa) * rows[0](fb)
}

/// A mass M at mid-span of a clamped-clamped beam (symmetric mode 1 of the half beam: clamped
/// at 0, W′ = 0 and 2 EI W‴ + M ω² W = 0 at L/2, with M ω² = M β⁴ EI/m̄), and a cantilever
/// with a tip mass M (W″ = 0 and EI W‴ + M ω² W = 0 at L).
#[test]
fn point_mass_frequencies_match_their_frequency_equations() {
    let (l, m) = (10.0, RHO_A + ADDED);
    let added = format!("added_mass_per_length = {ADDED}");
    let mass = 0.5 * m * l;
    let mu = mass / m;
    let mid = |beta: f64| {
        clamped_root_determinant(
            beta,
            l / 2.0,
            [&|w| w[1], &move |w| 2.0 * w[3] + mu * beta.powi(4) * w[0]],
        )
    };
    // β₁ lies below the bare beam's 4.730041/L and above the pinned-mid-span limit.
    let beta = bisect(mid, 2.0 / l, 4.7300 / l);
    let b = beam(
        l,
        40,
        &format!(
            "supports = \"clamped-clamped\"\n{added}\npoint_masses = [{{ x = 5.0, mass = {mass} }}]"
        ),
    );
    close(
        "clamped-clamped + mid-span mass",
        bending_hz(&b, 1)[0],
        frequency(beta * l, l, m),
        1e-6,
    );

    let tip = 0.3 * m * l;
    let mu = tip / m;
    let end = |beta: f64| {
        clamped_root_determinant(
            beta,
            l,
            [&|w| w[2], &move |w| w[3] + mu * beta.powi(4) * w[0]],
        )
    };
    let beta = bisect(end, 0.5 / l, 1.8751 / l);
    // The classical form (Blevins, table 8-8): 1 + cos cosh + (M/m̄L) βL (cos sinh − sin cosh) = 0.
    let x = beta * l;
    let blevins =
        1.0 + x.cos() * x.cosh() + tip / (m * l) * x * (x.cos() * x.sinh() - x.sin() * x.cosh());
    assert!(blevins.abs() < 1e-9 * x.cosh(), "{blevins}");
    let b = beam(
        l,
        40,
        &format!(
            "supports = \"clamped-free\"\n{added}\npoint_masses = [{{ x = 10.0, mass = {tip} }}]"
        ),
    );
    close(
        "cantilever + tip mass",
        bending_hz(&b, 1)[0],
        frequency(beta * l, l, m),
        1e-6,
    );
}

/// The static displacement vector (bending DOFs) of `b` under self-weight at g and point loads
/// `loads` (x on a node, N, +y up).
fn statics(b: &Beam, g: f64, loads: &[(f64, f64)]) -> Vec<f64> {
    let m = BeamMatrices::assemble(b, g);
    let mut d = m.bending.load.clone();
    for &(x, p) in loads {
        d[2 * m.mesh.nearest_node(x)] += p;
    }
    TwistedFactor::new(&m.bending.stiffness)
        .unwrap()
        .solve_in_place(&mut d);
    d
}

fn v_at(b: &Beam, d: &[f64], x: f64) -> f64 {
    d[2 * (x / b.element_length()).round() as usize]
}

#[test]
fn statics_match_the_closed_forms() {
    let (l, p) = (10.0, 1000.0);
    let added = format!("added_mass_per_length = {ADDED}");
    let q = (RHO_A + ADDED) * 9.81;
    // clamped-clamped, P at mid-span: P L³/(192 EI)
    let b = beam(l, 20, "supports = \"clamped-clamped\"");
    let d = statics(&b, 0.0, &[(5.0, -p)]);
    close(
        "clamped-clamped P",
        -v_at(&b, &d, 5.0),
        p * l.powi(3) / (192.0 * EI),
        1e-9,
    );
    // cantilever: tip load P L³/(3 EI), self-weight q L⁴/(8 EI) with the added mass
    let b = beam(l, 20, &format!("supports = \"clamped-free\"\n{added}"));
    let d = statics(&b, 0.0, &[(10.0, -p)]);
    close(
        "cantilever P",
        -v_at(&b, &d, 10.0),
        p * l.powi(3) / (3.0 * EI),
        1e-9,
    );
    let d = statics(&b, 9.81, &[]);
    close(
        "cantilever q",
        -v_at(&b, &d, 10.0),
        q * l.powi(4) / (8.0 * EI),
        1e-9,
    );
    let b = beam(l, 20, &format!("supports = \"free-clamped\"\n{added}"));
    let d = statics(&b, 9.81, &[]);
    close(
        "free-clamped q",
        -v_at(&b, &d, 0.0),
        q * l.powi(4) / (8.0 * EI),
        1e-9,
    );
    // propped cantilever under self-weight: w(L/2) = q L⁴/(192 EI)
    let b = beam(l, 20, &format!("supports = \"clamped-pinned\"\n{added}"));
    let d = statics(&b, 9.81, &[]);
    close(
        "propped cantilever q",
        -v_at(&b, &d, 5.0),
        q * l.powi(4) / (192.0 * EI),
        1e-9,
    );
    // a point mass's weight is a point load: clamped-clamped with 100 kg at mid-span
    let b = beam(
        l,
        20,
        "supports = \"clamped-clamped\"\npoint_masses = [{ x = 5.0, mass = 100.0 }]",
    );
    let d = statics(&b, 9.81, &[]);
    let want = q_of(&b) * l.powi(4) / (384.0 * EI) + 100.0 * 9.81 * l.powi(3) / (192.0 * EI);
    close(
        "clamped-clamped point mass + q",
        -v_at(&b, &d, 5.0),
        want,
        1e-9,
    );
    // springs under both ends of the simply supported span, P at mid-span:
    // P L³/(48 EI) + P/(2k) (the beam in series with the two springs)
    let k = 2e5;
    let b = beam(
        l,
        20,
        &format!("springs = [{{ x = 0.0, stiffness = {k} }}, {{ x = 10.0, stiffness = {k} }}]"),
    );
    let d = statics(&b, 0.0, &[(5.0, -p)]);
    let want = p * l.powi(3) / (48.0 * EI) + p / (2.0 * k);
    close("springs in series", -v_at(&b, &d, 5.0), want, 1e-9);
    close("spring end sag", -v_at(&b, &d, 0.0), p / (2.0 * k), 1e-9);
}

fn q_of(b: &Beam) -> f64 {
    b.mass_per_length() * 9.81
}

/// Reactions of a two-span continuous beam under self-weight, 3/8, 10/8, 3/8 q L_span, from
/// the element end forces k_e d_e − f_e of Hermite elements written here.
#[test]
fn two_span_reactions_are_three_ten_three_eighths() {
    let (l, n) = (12.0, 24);
    let b = beam(
        l,
        n,
        &format!("intermediate_supports = [6.0]\nadded_mass_per_length = {ADDED}"),
    );
    let d = statics(&b, 9.81, &[]);
    let (h, q) = (b.element_length(), q_of(&b));
    let ke = |i: usize, j: usize| {
        let k = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        EI / h.powi(3) * k[i][j]
    };
    let fe = [
        -q * h / 2.0,
        -q * h * h / 12.0,
        -q * h / 2.0,
        q * h * h / 12.0,
    ];
    // The force the element exerts... the support reaction at node j is the sum over the
    // elements meeting there of (k_e d_e − f_e) at v_j.
    let reaction = |node: usize| {
        let mut r = 0.0;
        for e in [node.wrapping_sub(1), node] {
            if e >= n {
                continue;
            }
            let local = if e == node { 0 } else { 2 };
            r += (0..4).map(|j| ke(local, j) * d[2 * e + j]).sum::<f64>() - fe[local];
        }
        r
    };
    let span = 6.0;
    close("end reaction A", reaction(0), 3.0 / 8.0 * q * span, 1e-9);
    close("middle reaction", reaction(12), 10.0 / 8.0 * q * span, 1e-9);
    close("end reaction B", reaction(24), 3.0 / 8.0 * q * span, 1e-9);
}

/// ζ = 0.02 from `damping.ratio` (at the bare structure's first two bending modes): the
/// logarithmic decrement of the cantilever's tip in free vibration after release from the
/// undeformed shape under self-weight. γ = 0 (no numerical dissipation), Δt = T₁/200; the
/// first 5 periods are skipped (mode 2 decays 6× faster per unit time and is then below 1e-3 of
/// mode 1), then δ = ln(p₀/p₁₀)/10 over ten peaks, ζ = δ/√(4π² + δ²), within 1 %.
#[test]
fn damping_ratio_gives_the_log_decrement_of_mode_1() {
    let zeta = 0.02;
    let b = beam(10.0, 20, "supports = \"clamped-free\"");
    let f1 = bending_hz(&b, 1)[0];
    let t1 = 1.0 / f1;
    let m = model(
        10.0,
        20,
        "supports = \"clamped-free\"",
        &format!(
            "[damping]\nratio = {zeta}\n[solver]\ngamma = 0.0\ntime_step = {}\ninitial = \"undeformed\"\n\
             [output]\nsensor = \"tip\"",
            t1 / 200.0
        ),
    );
    let mut m = m.into_parts();
    m.residual_time = 16.0 * t1;
    let sim = analysis::simulate(&Model::from_parts_unchecked(m)).unwrap();
    let w: Vec<(f64, f64)> = sim
        .samples
        .iter()
        .map(|s| (s.time, s.dynamic_deflection()))
        .collect();
    let mut peaks = Vec::new();
    for k in 1..w.len() - 1 {
        let (y0, y1, y2) = (w[k - 1].1, w[k].1, w[k + 1].1);
        if w[k].0 > 5.0 * t1 && y1 > y0 && y1 >= y2 {
            // the parabola through three samples
            let c = 0.5 * (y0 - 2.0 * y1 + y2);
            let s = 0.25 * (y0 - y2) / c;
            peaks.push(y1 - 0.25 * (y0 - y2) * s);
        }
    }
    assert!(peaks.len() >= 11, "{} peaks", peaks.len());
    let delta = (peaks[0] / peaks[10]).ln() / 10.0;
    let measured = delta / (4.0 * PI * PI + delta * delta).sqrt();
    close("zeta from the log decrement", measured, zeta, 0.01);
    let report = sim
        .summary
        .damping
        .expect("the summary reports the ratio damping");
    close("zeta_1 reported", report.mode_ratios[0], zeta, 1e-9);
    close("zeta_2 reported", report.mode_ratios[1], zeta, 1e-9);
    close("f_1 used", report.frequencies_hz[0], f1, 1e-12);
}

/// The two-span girder of the convergence check: Example-1's section over two 10 m spans, the
/// 70 kg mass from 1 m to 15 m in 3 s (t_a = t_d = 0.3 s), 2 s of residual vibration read at
/// the stop.
const TWO_SPAN: &str = "[beam]\nlength = 20.0\nelements = 50\nyoungs_modulus = 206.8e9\n\
    density = 7820.0\narea = 9.0024e-4\nsecond_moment = 1.04e-6\nintermediate_supports = [10.0]\n\
    [load]\nmass = 70.0\nstart = 1.0\nstop = 15.0\n\
    [profile]\nkind = \"trapezoidal\"\nmove_time = 3.0\naccel_time = 0.3\ndecel_time = 0.3\n\
    residual_time = 2.0\n[solver]\ntime_step = 1e-3\n[output]\nsensor = \"stop\"\n";

/// Region-2 rms of the dynamic deflection converges with the mesh (continuous scheme): within
/// 1 % from 50 to 400 elements, for the clamped crane girder (built-in `crane-clamped`) and a
/// two-span girder ([`TWO_SPAN`]).
#[test]
fn region_2_rms_converges_with_the_mesh() {
    let crane = moving_mass::scenario::examples::example("crane-clamped").unwrap();
    let two_span = Scenario::from_toml_str(TWO_SPAN).unwrap();
    for (name, base) in [("crane-clamped", crane), ("two-span", two_span)] {
        let rms = |elements: u64| {
            let mut s = base.clone();
            s.beam.elements = elements;
            let summary = analysis::summarize(&s.validate().unwrap()).unwrap();
            summary.rms.residual.dynamic_deflection_m.unwrap()
        };
        let (coarse, fine) = (rms(50), rms(400));
        close(
            &format!("{name}: Region-2 rms, 50 vs 400 elements"),
            coarse,
            fine,
            0.01,
        );
    }
}

/// The summary names the structure: supports, spans, total mass (structural + added + point).
#[test]
fn summary_reports_the_structure() {
    let m = model(
        12.0,
        24,
        "supports = \"clamped-free\"\nintermediate_supports = [4.0]\nadded_mass_per_length = 2.0\n\
         point_masses = [{ x = 12.0, mass = 15.0 }, { x = 6.0, mass = 5.0 }]",
        "",
    );
    let s = analysis::summarize(&m).unwrap();
    assert_eq!(s.supports, "clamped-free");
    assert_eq!(s.span_lengths_m, vec![4.0, 8.0]);
    let want = (RHO_A + 2.0) * 12.0 + 20.0;
    assert!(
        (s.total_beam_mass_kg - want).abs() < 1e-12 * want,
        "{}",
        s.total_beam_mass_kg
    );
    assert!(s.damping.is_none());
}

/// Writing the defaults out changes nothing, bit for bit.
#[test]
fn explicit_defaults_give_todays_numbers_bit_for_bit() {
    let plain = analysis::summarize(&model(10.0, 20, "", "")).unwrap();
    let explicit = analysis::summarize(&model(
        10.0,
        20,
        "supports = \"pinned-pinned\"\nadded_mass_per_length = 0.0\ncamber = \"none\"\n\
         intermediate_supports = []\npoint_masses = []\nsprings = []",
        "",
    ))
    .unwrap();
    assert_eq!(plain, explicit);
}

/// The error validation gives, which must be one line.
fn refused(beam: &str, rest: &str) -> moving_mass::InputError {
    let e = scenario(10.0, 20, beam, rest)
        .validate()
        .expect_err("must be refused");
    assert!(!e.to_string().contains('\n'), "{e}");
    e
}

#[test]
fn bad_structures_are_refused_with_the_key_and_the_range() {
    let e = refused("intermediate_supports = [5.2]", "");
    assert_eq!(e.field, "beam.intermediate_supports[0]");
    assert!(
        e.message
            .contains("nearest nodes: 5 m (node 10) and 5.5 m (node 11)"),
        "{e}"
    );
    let e = refused("point_masses = [{ x = 3.1, mass = 1.0 }]", "");
    assert_eq!(e.field, "beam.point_masses[0].x");
    let e = refused("springs = [{ x = 10.0, stiffness = 0.0 }]", "");
    assert_eq!(e.field, "beam.springs[0].stiffness");
    assert!(e.message.contains("[1e-6, 1e15] N/m"), "{e}");
    let e = refused("intermediate_supports = [0.0]", "");
    assert!(e.message.contains("inside the beam"), "{e}");
    let e = refused(
        "intermediate_supports = [5.0]\nsprings = [{ x = 5.0, stiffness = 1e6 }]",
        "",
    );
    assert_eq!(e.field, "beam.springs[0].x");
    let e = refused("supports = \"fixed\"", "");
    assert_eq!(e.field, "beam.supports");
    let e = refused("added_mass_per_length = -1.0", "");
    assert!(e.message.contains("[0, 1e6] kg/m"), "{e}");
    let e = refused("camber = \"yes\"", "");
    assert_eq!(e.field, "beam.camber");
    let e = refused("", "[output]\nsensor = \"tip\"");
    assert_eq!(e.field, "output.sensor");
    assert!(e.message.contains("has none"), "{e}");
    let e = refused(
        "supports = \"clamped-free\"",
        "[solver]\nscheme = \"nodal\"",
    );
    assert_eq!(e.field, "beam.supports");
    assert!(
        e.message.contains("use solver.scheme = \"continuous\""),
        "{e}"
    );
    let e = refused("", "[damping]\nratio = 0.02\nmass_coefficient = 0.1");
    assert_eq!(e.field, "damping.ratio");
    let e = refused("", "[damping]\nratio = 0.02\nfrequencies = [5.0, 2.0]");
    assert_eq!(e.field, "damping.frequencies");
    let e = refused("", "[damping]\nratio = 1.5");
    assert!(e.message.contains("[0, 1]"), "{e}");
    let e = scenario(10.0, 1, "supports = \"clamped-clamped\"", "")
        .validate()
        .unwrap_err();
    assert_eq!(e.field, "beam.elements");
    assert!(!e.to_string().contains('\n'));
}

/// The damping ratio at given frequencies: η and β from ζ = η/(2ω) + βω/2 at both.
#[test]
fn damping_ratio_at_given_frequencies() {
    let m = model(
        10.0,
        20,
        "",
        "[damping]\nratio = 0.05\nfrequencies = [2.0, 10.0]",
    );
    let d = m.damping();
    let (w1, w2) = (2.0 * PI * 2.0, 2.0 * PI * 10.0);
    for w in [w1, w2] {
        let z = d.mass_coefficient / (2.0 * w) + d.stiffness_coefficient * w / 2.0;
        assert!((z - 0.05).abs() < 1e-14, "{z}");
    }
}

/// The axial family follows the supports: held at one end (pin–roller, cantilevers, clamped–
/// pinned) f_n = (2n − 1)/(4L) √(EA/m̄); held at both (clamped–clamped, pinned–clamped)
/// f_n = n/(2L) √(EA/m̄). Linear elements with consistent mass overestimate a bar frequency of
/// wavenumber k by about (kh)²/24 relative (measured: 2.57e-6 for mode 1 held at one end, where
/// the estimate gives 2.57e-6), so each mode is checked to twice that estimate.
#[test]
fn axial_frequencies_follow_the_supports() {
    let m = RHO_A + ADDED;
    let c = (E * 9.0024e-4 / m).sqrt();
    let l = 10.0;
    for (supports, both) in [
        ("pinned-pinned", false),
        ("clamped-free", false),
        ("free-clamped", false),
        ("clamped-pinned", false),
        ("clamped-clamped", true),
        ("pinned-clamped", true),
    ] {
        let b = beam(
            l,
            200,
            &format!("supports = \"{supports}\"\nadded_mass_per_length = {ADDED}"),
        );
        let mats = BeamMatrices::assemble(&b, 9.81);
        let modes = ModalSolver::new(&mats)
            .unwrap()
            .family_modes(&[], Family::Axial, 2)
            .unwrap();
        for (k, mode) in modes.iter().enumerate() {
            let n = (k + 1) as f64;
            let exact = if both {
                n / (2.0 * l) * c
            } else {
                (2.0 * n - 1.0) / (4.0 * l) * c
            };
            let kh = 2.0 * PI * exact / c * b.element_length();
            close(
                &format!("{supports} axial {}", k + 1),
                mode.frequency_hz,
                exact,
                2.0 * kh * kh / 24.0,
            );
        }
    }
}
