//! Natural frequencies of the FE model against closed forms and an independent solution of the
//! exact frequency equation of a simply supported beam carrying a point mass.

use moving_mass::assembly::BeamMatrices;
use moving_mass::modal::{self, Family, Mode};
use moving_mass::model::{Beam, Model};
use moving_mass::scenario::{
    BeamSection, LoadSection, ProfileSection, ProfileSpec, Scenario, SolverSection,
};
use moving_mass::{Error, InputError};

// Example-1 of the paper.
const E: f64 = 206.8e9;
const RHO: f64 = 7820.0;
const AREA: f64 = 0.007646 * 0.11774; // 9.0024e-4 m²
const I: f64 = 1.04e-6;
const EI: f64 = E * I; // 215 072 N·m²
const RHO_A: f64 = RHO * AREA; // 7.039877 kg/m

fn beam(length: f64, elements: usize) -> Beam {
    Beam {
        length,
        elements,
        youngs_modulus: E,
        density: RHO,
        area: AREA,
        second_moment: I,
        ..Default::default()
    }
}

/// A validated model of the Example-1 beam with a mass `mass` (kg) travelling over the whole
/// span; `scheme` is "nodal" or "continuous", `load_model` the scenario's `load.model`.
fn model(length: f64, elements: u64, mass: f64, scheme: &str, load_model: Option<&str>) -> Model {
    let s = Scenario {
        beam: BeamSection {
            length,
            elements,
            youngs_modulus: E,
            density: RHO,
            area: AREA,
            second_moment: I,
            ..Default::default()
        },
        load: LoadSection {
            mass: Some(mass),
            start: Some(0.0),
            stop: Some(length),
            gravity: None,
            model: load_model.map(String::from),
            axles: None,
            suspension: None,
        },
        profile: ProfileSection {
            spec: ProfileSpec::Trapezoidal {
                move_time: Some(3.0),
                accel_time: None,
                decel_time: None,
            },
            ..Default::default()
        },
        solver: SolverSection {
            scheme: Some(scheme.into()),
            ..Default::default()
        },
        ..Default::default()
    };
    s.validate().expect("valid scenario")
}

fn bending(modes: &[Mode]) -> Vec<&Mode> {
    modes
        .iter()
        .filter(|m| m.family == Family::Bending)
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

// ---------------------------------------------------------------------------------------------
// Independent oracle: the exact frequency equation of a simply supported Euler-Bernoulli beam
// with a point mass `mass` at x = a.
//
// With λ⁴ = ρAω²/EI, w1 = A sin λx + B sinh λx on [0, a] and w2 = C sin λ(L−x) + D sinh λ(L−x)
// on [a, L] satisfy the pin and roller conditions (w = w″ = 0). At x = a: w, w′, w″ are
// continuous, and the shear jumps by the inertia force of the mass. The mass, accelerating
// with the beam (ẅ = −ω² w), pushes on it with −M ẅ(a) δ(x − a) = +M ω² w(a) δ(x − a), so
// EI w⁗ − ρAω² w = M ω² w(a) δ(x − a), and integrating across a:
// EI (w2‴ − w1‴)(a) = +M ω² w(a). (The sign is the one that lowers the frequency.)
//
// Dividing the jump condition by EI λ³ gives μ = M ω²/(EI λ³) = M λ/(ρA). The 4×4 system
// in (A, B, C, D) is singular at the natural frequencies: scan det(λ) for sign changes and
// bisect.
// ---------------------------------------------------------------------------------------------

fn frequency_matrix(lambda: f64, a: f64, length: f64, mass: f64) -> [[f64; 4]; 4] {
    let b = length - a;
    let (sa, ca, sha, cha) = (
        (lambda * a).sin(),
        (lambda * a).cos(),
        (lambda * a).sinh(),
        (lambda * a).cosh(),
    );
    let (sb, cb, shb, chb) = (
        (lambda * b).sin(),
        (lambda * b).cos(),
        (lambda * b).sinh(),
        (lambda * b).cosh(),
    );
    let mu = mass * lambda / RHO_A;
    [
        // w1(a) = w2(a)
        [sa, sha, -sb, -shb],
        // w1′(a) = w2′(a): λ(A ca + B cha) = −λ(C cb + D chb)
        [ca, cha, cb, chb],
        // w1″(a) = w2″(a): λ²(−A sa + B sha) = λ²(−C sb + D shb)
        [-sa, sha, sb, -shb],
        // (w2‴ − w1‴)/λ³ = μ w(a): (C cb − D chb) − (−A ca + B cha) = μ (A sa + B sha)
        [ca - mu * sa, -cha - mu * sha, cb, -chb],
    ]
}

/// Determinant by Gaussian elimination with partial pivoting.
fn det4(mut m: [[f64; 4]; 4]) -> f64 {
    let mut det = 1.0;
    for k in 0..4 {
        let p = (k..4)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap();
        if m[p][k] == 0.0 {
            return 0.0;
        }
        if p != k {
            m.swap(p, k);
            det = -det;
        }
        det *= m[k][k];
        for i in k + 1..4 {
            let f = m[i][k] / m[k][k];
            for j in k..4 {
                m[i][j] -= f * m[k][j];
            }
        }
    }
    det
}

/// The lowest `count` exact natural frequencies (Hz) of the beam of length `length` with a
/// point mass `mass` (kg) at x = a.
fn exact_frequencies(length: f64, mass: f64, a: f64, count: usize) -> Vec<f64> {
    let det = |l: f64| det4(frequency_matrix(l, a, length, mass));
    let step = std::f64::consts::PI / length / 400.0;
    let mut roots = Vec::new();
    let mut l0 = 0.02 * std::f64::consts::PI / length;
    let mut d0 = det(l0);
    while roots.len() < count {
        let l1 = l0 + step;
        let d1 = det(l1);
        if d0 == 0.0 {
            roots.push(l0);
        } else if d0.signum() != d1.signum() {
            let (mut lo, mut hi, mut dlo) = (l0, l1, d0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                let dm = det(mid);
                if dm == 0.0 {
                    lo = mid;
                    hi = mid;
                    break;
                }
                if dm.signum() == dlo.signum() {
                    lo = mid;
                    dlo = dm;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        l0 = l1;
        d0 = d1;
    }
    roots
        .into_iter()
        .map(|l| l * l * (EI / RHO_A).sqrt() / (2.0 * std::f64::consts::PI))
        .collect()
}

#[test]
fn oracle_reproduces_the_bare_beam_and_the_papers_midspan_figure() {
    for a in [2.0, 3.5, 5.0] {
        let f = exact_frequencies(10.0, 0.0, a, 3);
        for (n, fi) in f.iter().enumerate() {
            let k = (n + 1) as f64 * std::f64::consts::PI / 10.0;
            let bare = k * k * (EI / RHO_A).sqrt() / (2.0 * std::f64::consts::PI);
            assert!(rel(*fi, bare) < 1e-12, "a = {a}: {fi} vs {bare}");
        }
    }
    let f = exact_frequencies(10.0, 70.0, 5.0, 2);
    assert!((f[0] - 1.58297).abs() < 5e-6, "{}", f[0]);
    // the antisymmetric mode has a node under the mass: unchanged
    assert!(rel(f[1], 4.0 * 2.745_549_4).abs() < 1e-6, "{}", f[1]);
}

// ---------------------------------------------------------------------------------------------

#[test]
fn bare_beam_matches_the_closed_form() {
    let b = beam(10.0, 200);
    let m = BeamMatrices::assemble(&b, 9.81);
    let modes = modal::natural_modes(&m, &[], 3).unwrap();
    assert_eq!(modes.len(), 3);
    for (k, mode) in modes.iter().enumerate() {
        let n = (k + 1) as f64;
        let exact = (n * std::f64::consts::PI / 10.0).powi(2) * (EI / RHO_A).sqrt()
            / (2.0 * std::f64::consts::PI);
        assert_eq!(mode.family, Family::Bending);
        assert_eq!(mode.order, k + 1);
        assert!(
            rel(mode.frequency_hz, exact) < 1e-6,
            "f{} = {} vs {exact}",
            k + 1,
            mode.frequency_hz
        );
        assert!(rel(mode.angular, 2.0 * std::f64::consts::PI * exact) < 1e-6);
        // the shape is ± sin(nπx/L), scaled to max |v| = 1 over the nodes
        let peak = 10.0 / (2.0 * n);
        let c = mode.shape_at(peak) / (n * std::f64::consts::PI * peak / 10.0).sin();
        assert!(
            (1.0 - 1e-6..1.001).contains(&c.abs()),
            "mode {n}: scale {c}"
        );
        for x in [0.0, 1.234, 3.3, 5.0, 7.77, 10.0] {
            let s = c * (n * std::f64::consts::PI * x / 10.0).sin();
            assert!((mode.shape_at(x) - s).abs() < 1e-6, "mode {n} at {x}");
        }
        let vmax = (0..=200)
            .map(|i| mode.shape[2 * i].abs())
            .fold(0.0, f64::max);
        assert_eq!(vmax, 1.0);
        assert!(mode.backward_error < 1e-12);
    }
    assert!((modes[0].frequency_hz - 2.74555).abs() < 5e-6);
    // shape_on is shape_at elementwise
    let xs = [0.5, 2.5, 9.0];
    let on = modes[1].shape_on(&xs);
    for (x, v) in xs.iter().zip(on) {
        assert_eq!(v, modes[1].shape_at(*x));
    }
}

/// The first two bending frequencies of the 10 m beam on 200 elements with a 70 kg and a
/// 350 kg point mass at rest at each of `positions` (m), by `scheme`, against the exact
/// frequency equation: within 1e-5.
fn point_mass_matches_the_exact_frequency_equation(scheme: &str, positions: [f64; 3]) {
    for mass in [70.0, 350.0] {
        let model = model(10.0, 200, mass, scheme, None);
        for a in positions {
            let exact = exact_frequencies(10.0, mass, a, 2);
            let modes = modal::modes_at(&model, a, 4).unwrap();
            let fe = bending(&modes);
            for k in 0..2 {
                assert!(
                    rel(fe[k].frequency_hz, exact[k]) < 1e-5,
                    "m = {mass}, a = {a}: f{} = {} vs exact {}",
                    k + 1,
                    fe[k].frequency_hz,
                    exact[k]
                );
            }
        }
    }
}

#[test]
fn point_mass_on_nodes_matches_the_exact_frequency_equation() {
    point_mass_matches_the_exact_frequency_equation("nodal", [2.0, 3.5, 5.0]);
}

#[test]
fn point_mass_inside_elements_matches_the_exact_frequency_equation() {
    // off the nodes (h = 0.05 m): ξ = 0.4, 0.25, 0.8
    point_mass_matches_the_exact_frequency_equation("continuous", [2.02, 3.5125, 4.99]);
}

#[test]
fn example1_figures() {
    let m10 = model(10.0, 200, 70.0, "nodal", None);
    // at the supports the mass sits on a fixed v: the bare beam's f1
    for x in [0.0, 10.0] {
        let f = modal::modes_at(&m10, x, 1).unwrap()[0].frequency_hz;
        assert!((f - 2.74555).abs() < 5e-6, "x = {x}: {f}");
    }
    let f = modal::modes_at(&m10, 5.0, 1).unwrap()[0].frequency_hz;
    assert!((f - 1.58297).abs() < 5e-6, "{f}");
    assert_eq!(format!("{f:.4}"), "1.5830"); // the paper's figure

    // f_1m with the mass at mid-span. The paper prints 1.58, 2.55 and 4.9 Hz (T_1m = 0.63,
    // 0.39, 0.20 s). 1.58 and 4.9 are reproduced to the printed digits; for L = 7.5 m the
    // exact frequency equation gives 2.5444 Hz, so the printed 2.55 is 0.2 % high (it does
    // not round to it). The test holds the FE result to the exact solution and to the paper
    // within 0.25 %.
    for (length, printed, period) in [(10.0, 1.58, 0.63), (7.5, 2.55, 0.39), (5.0, 4.9, 0.20)] {
        let m = model(length, 200, 70.0, "continuous", None);
        let f = modal::modes_at(&m, 0.5 * length, 1).unwrap()[0].frequency_hz;
        let exact = exact_frequencies(length, 70.0, 0.5 * length, 1)[0];
        assert!(rel(f, exact) < 1e-6, "L = {length}: {f} vs exact {exact}");
        assert!(
            rel(f, printed) < 2.5e-3,
            "L = {length}: {f} vs paper {printed}"
        );
        assert_eq!(
            format!("{:.2}", 1.0 / f),
            format!("{period:.2}"),
            "T_1m, L = {length}"
        );
        if length != 7.5 {
            let digits = if length == 5.0 { 1 } else { 2 };
            assert_eq!(format!("{f:.digits$}"), format!("{printed:.digits$}"));
        } else {
            assert_eq!(format!("{f:.4}"), "2.5444");
        }
    }
}

#[test]
fn force_model_adds_no_mass() {
    let m = model(10.0, 200, 70.0, "continuous", Some("force"));
    let f = modal::modes_at(&m, 5.0, 1).unwrap()[0].frequency_hz;
    assert!((f - 2.74555).abs() < 5e-6);
}

#[test]
fn first_axial_mode_lies_between_bending_modes_6_and_7() {
    let b = beam(10.0, 200);
    let m = BeamMatrices::assemble(&b, 9.81);
    let modes = modal::natural_modes(&m, &[], 9).unwrap();
    let families: Vec<Family> = modes.iter().map(|m| m.family).collect();
    let mut expected = vec![Family::Bending; 9];
    expected[6] = Family::Axial;
    assert_eq!(families, expected);
    assert!(
        modes
            .windows(2)
            .all(|w| w[0].frequency_hz <= w[1].frequency_hz)
    );
    // pin–roller is fixed–free axially: f_k = (2k − 1)/(4L) √(E/ρ)
    let exact = 1.0 / 40.0 * (E / RHO).sqrt();
    let axial = &modes[6];
    assert_eq!(axial.order, 1);
    assert!((exact - 128.5).abs() < 0.1);
    assert!(
        rel(axial.frequency_hz, exact) < 1e-4,
        "{}",
        axial.frequency_hz
    );
    // u(x) = sin(πx/2L), max at the roller
    for x in [0.0, 2.5, 5.0, 10.0] {
        let s = (std::f64::consts::PI * x / 20.0).sin();
        assert!((axial.shape_at(x) - s).abs() < 1e-4, "{x}");
    }
    assert_eq!(modes[5].order, 6);
    assert_eq!(modes[7].order, 7);
}

#[test]
fn axial_mode_with_a_mass_at_the_roller_matches_the_bar_equation() {
    // fixed–free bar with a tip mass M: βL tan βL = ρAL/M, ω = β √(E/ρ)
    let (length, mass) = (10.0, 70.0);
    let model = model(length, 200, mass, "nodal", None);
    let modes = modal::modes_at(&model, length, 12).unwrap();
    let axial = modes.iter().find(|m| m.family == Family::Axial).unwrap();
    let ratio = RHO_A * length / mass;
    let g = |x: f64| x * x.tan() - ratio;
    let (mut lo, mut hi) = (1e-9, std::f64::consts::FRAC_PI_2 - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let beta = 0.5 * (lo + hi) / length;
    let exact = beta * (E / RHO).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        rel(axial.frequency_hz, exact) < 1e-5,
        "{} vs {exact}",
        axial.frequency_hz
    );
}

#[test]
fn sweep_is_in_input_order_and_equals_single_runs() {
    let m = model(10.0, 100, 70.0, "continuous", None);
    let positions = [7.3, 0.0, 5.0, 2.11, 10.0, 5.0];
    let sweep = modal::frequency_sweep(&m, &positions, 4).unwrap();
    assert_eq!(sweep.len(), positions.len());
    for ((x, modes), &p) in sweep.iter().zip(&positions) {
        assert_eq!(*x, p);
        assert_eq!(modes, &modal::modes_at(&m, p, 4).unwrap());
    }
    // mirror positions give the same frequencies, to the rounding level of the assembled
    // problem (about 1e-11 at 100 elements)
    let a = modal::modes_at(&m, 2.11, 2).unwrap();
    let b = modal::modes_at(&m, 10.0 - 2.11, 2).unwrap();
    for (x, y) in a.iter().zip(&b) {
        assert!(rel(x.frequency_hz, y.frequency_hz) < 1e-9);
    }
}

fn input_error(r: Result<impl std::fmt::Debug, Error>) -> InputError {
    match r {
        Err(Error::Input(e)) => e,
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn bad_input_names_the_field() {
    let m = model(10.0, 20, 70.0, "continuous", None);
    // 3 n_fe = 60 free DOFs
    for count in [0, 61] {
        let e = input_error(modal::modes_at(&m, 5.0, count));
        assert_eq!(e.field, "modes");
        assert!(e.message.contains("[1, 60]"), "{}", e.message);
        let e = input_error(modal::frequency_sweep(&m, &[5.0], count));
        assert_eq!(e.field, "modes");
    }
    assert_eq!(modal::modes_at(&m, 5.0, 60).unwrap().len(), 60);
    for x in [-0.1, 10.1, f64::NAN, f64::INFINITY] {
        let e = input_error(modal::modes_at(&m, x, 2));
        assert_eq!(e.field, "position");
        assert!(e.message.contains("[0, 10]"), "{}", e.message);
        let e = input_error(modal::frequency_sweep(&m, &[1.0, x], 2));
        assert_eq!(e.field, "position");
        assert!(e.message.contains("positions[1]"), "{}", e.message);
    }
    let mats = BeamMatrices::assemble(&beam(10.0, 20), 9.81);
    let e = input_error(modal::natural_modes(&mats, &[], 0));
    assert_eq!(e.field, "modes");
}

#[test]
fn a_mesh_too_fine_for_double_precision_is_refused_not_returned() {
    // at 20 000 elements the rounding of K moves f1 by about 60 %
    let m = BeamMatrices::assemble(&beam(10.0, 20_000), 9.81);
    match modal::natural_modes(&m, &[], 1) {
        Err(Error::Numerical { message, .. }) => {
            assert!(message.contains("too fine"), "{message}")
        }
        other => panic!("expected a numerical error, got {other:?}"),
    }
    // 2 000 elements are fine: f1 to about 1e-6
    let m = BeamMatrices::assemble(&beam(10.0, 2000), 9.81);
    let f = modal::natural_modes(&m, &[], 1).unwrap()[0].frequency_hz;
    assert!(rel(f, 2.745_549_479_091_039) < 3e-6, "{f}");
}
