//! A load riding on a suspension (`[load.suspension]`): the FE scheme against an independent
//! modal-superposition reference written here, and the rigid-axle limit.
//!
//! Reference (test side only). The simply supported deck's sine modes φ_j = sin(jπx/L),
//! j = 1..J, modal mass m̄L/2 and ω_j = (jπ/L)² √(EI/m̄); the unsprung mass m_u follows the
//! deck at the contact x = v t (w_c = Σ φ_j q_j, with its full convective acceleration
//! ẅ_c = Σ φ_j q̈_j + 2v φ′_j q̇_j + v² φ″_j q_j), the body z rides on k, c above it:
//!
//! ```text
//! (m̄L/2)(q̈_j + ω_j² q_j) = f_j + φ_j [S − m_u (g + ẅ_c) − m_b g],   m_b z̈ = −S,
//! S = k (z − w_c) + c (ż − ẇ_c),
//! ```
//!
//! with f_j = −m̄ g L (1 − cos jπ)/(jπ) the self-weight (absent on a beam cambered to its
//! self-weight shape, whose rolling surface is the sagged one: then q is the vehicle's part
//! only). The coupled mass matrix (m̄L/2) I + m_u φ φᵀ is inverted by Sherman-Morrison and the
//! system integrated by classical RK4 at 1/20 of the FE step.

mod common;

use moving_mass::analysis::{self, Simulation};
use moving_mass::scenario::*;

const L: f64 = 20.0;
const E: f64 = 35e9;
const RHO: f64 = 2500.0;
const AREA: f64 = 2.0;
const I: f64 = 0.23;
const G: f64 = 9.81;

#[derive(Clone, Copy, Debug)]
struct Vehicle {
    body: f64,
    unsprung: f64,
    stiffness: f64,
    damping: f64,
}

/// The 20 m deck crossed at constant speed `v` from A to B (t_m = L/v, no residual time),
/// undamped deck, γ = 0 (the reference has no numerical damping), Δt = `dt`.
fn crossing(vehicle: Option<Vehicle>, rigid_mass: f64, v: f64, dt: f64, camber: bool) -> Scenario {
    Scenario {
        beam: BeamSection {
            length: L,
            elements: 40,
            youngs_modulus: E,
            density: RHO,
            area: AREA,
            second_moment: I,
            camber: camber.then(|| "self-weight".into()),
            ..Default::default()
        },
        load: LoadSection {
            mass: Some(vehicle.map_or(rigid_mass, |c| c.body)),
            start: Some(0.0),
            stop: Some(L),
            gravity: Some(G),
            model: None,
            axles: None,
            suspension: vehicle.map(|c| SuspensionSection {
                stiffness: c.stiffness,
                damping: c.damping,
                unsprung_mass: c.unsprung,
            }),
        },
        profile: ProfileSection {
            spec: ProfileSpec::Trapezoidal {
                move_time: Some(L / v),
                accel_time: Some(0.0),
                decel_time: Some(0.0),
            },
            residual_time: Some(0.0),
            residual_step: None,
        },
        solver: SolverSection {
            gamma: Some(0.0),
            time_step: Some(dt),
            ..Default::default()
        },
        ..Default::default()
    }
}

fn run(s: &Scenario) -> Simulation {
    analysis::simulate(&s.validate().unwrap()).unwrap()
}

/// Mid-span deflection, body displacement and contact force of the reference at the instants
/// `times` (s), with `modes` sine modes and RK4 step `h`.
fn reference(
    c: Vehicle,
    v: f64,
    camber: bool,
    modes: usize,
    h: f64,
    times: &[f64],
) -> Vec<[f64; 3]> {
    let mbar = RHO * AREA;
    let ei = E * I;
    let d = mbar * L / 2.0;
    let kj = |j: usize| j as f64 * std::f64::consts::PI / L;
    let omega2: Vec<f64> = (1..=modes).map(|j| kj(j).powi(4) * ei / mbar).collect();
    let fsw: Vec<f64> = (1..=modes)
        .map(|j| {
            if camber {
                0.0
            } else {
                let jp = j as f64 * std::f64::consts::PI;
                -mbar * G * L * (1.0 - jp.cos()) / jp
            }
        })
        .collect();
    // the static self-weight state (none with camber)
    let q_sw: Vec<f64> = (0..modes).map(|j| fsw[j] / (d * omega2[j])).collect();
    let shapes = |x: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let on = (0.0..=L).contains(&x);
        let mut p = vec![0.0; modes];
        let mut p1 = vec![0.0; modes];
        let mut p2 = vec![0.0; modes];
        if on {
            for j in 0..modes {
                let k = kj(j + 1);
                p[j] = (k * x).sin();
                p1[j] = k * (k * x).cos();
                p2[j] = -k * k * (k * x).sin();
            }
        }
        (p, p1, p2)
    };
    // y = (q, q̇, z, ż)
    let n = 2 * modes + 2;
    let deriv = |t: f64, y: &[f64]| -> Vec<f64> {
        let (q, qd) = (&y[..modes], &y[modes..2 * modes]);
        let (z, zd) = (y[2 * modes], y[2 * modes + 1]);
        let (p, p1, p2) = shapes(v * t);
        let dotp = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let w = dotp(&p, q);
        let wd = dotp(&p, qd) + v * dotp(&p1, q);
        let s = c.stiffness * (z - w) + c.damping * (zd - wd);
        let r = 2.0 * v * dotp(&p1, qd) + v * v * dotp(&p2, q);
        let contact = s - c.unsprung * (G + r) - c.body * G;
        let b: Vec<f64> = (0..modes)
            .map(|j| fsw[j] - d * omega2[j] * q[j] + p[j] * contact)
            .collect();
        // ((d I + m_u p pᵀ)⁻¹ b = (b − p m_u (p·b)/(d + m_u p·p)) / d
        let coef = c.unsprung * dotp(&p, &b) / (d + c.unsprung * dotp(&p, &p));
        let mut out = vec![0.0; n];
        for j in 0..modes {
            out[j] = qd[j];
            out[modes + j] = (b[j] - p[j] * coef) / d;
        }
        out[2 * modes] = zd;
        out[2 * modes + 1] = -s / c.body;
        out
    };
    let mut y = vec![0.0; n];
    y[..modes].copy_from_slice(&q_sw);
    // the body at rest on its static spring over the contact at x = 0 (z = w_c = 0, ż = 0):
    // the vehicle stands at t = 0 and is at speed v just after (t_a = 0), its body's
    // velocity continuous
    let mid_sw: f64 = (0..modes)
        .map(|j| q_sw[j] * (kj(j + 1) * L / 2.0).sin())
        .sum();
    let mut out = Vec::with_capacity(times.len());
    let mut t = 0.0;
    for &target in times {
        while t < target - 1e-9 * h {
            let step = h.min(target - t);
            let k1 = deriv(t, &y);
            let add = |a: &[f64], k: &[f64], f: f64| -> Vec<f64> {
                a.iter().zip(k).map(|(x, y)| x + f * y).collect()
            };
            let k2 = deriv(t + step / 2.0, &add(&y, &k1, step / 2.0));
            let k3 = deriv(t + step / 2.0, &add(&y, &k2, step / 2.0));
            let k4 = deriv(t + step, &add(&y, &k3, step));
            for i in 0..n {
                y[i] += step / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t += step;
        }
        let q = &y[..modes];
        let mid: f64 = (0..modes).map(|j| q[j] * (kj(j + 1) * L / 2.0).sin()).sum();
        // the contact force from the derivative: P = m_u (g + ẅ_c) + m_b (g + z̈)
        let dy = deriv(t, &y);
        let (p, p1, p2) = shapes(v * t);
        let dotp = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let wdd = dotp(&p, &dy[modes..2 * modes])
            + 2.0 * v * dotp(&p1, &y[modes..2 * modes])
            + v * v * dotp(&p2, q);
        let force = c.unsprung * (G + wdd) + c.body * (G + dy[2 * modes + 1]);
        out.push([mid - mid_sw, y[2 * modes], force]);
    }
    out
}

/// The FE run's mid-span deflection from the self-weight sag (5 m̄ g L⁴ / 384 EI, nodally
/// exact), body displacement and contact force, at every instant before the stop.
fn fe_histories(sim: &Simulation) -> (Vec<f64>, Vec<[f64; 3]>) {
    let sag = 5.0 * RHO * AREA * G * L.powi(4) / (384.0 * E * I);
    let stop = sim.stop_index;
    let times = sim.samples[..stop].iter().map(|s| s.time).collect();
    let values = sim.samples[..stop]
        .iter()
        .map(|s| {
            let b = s
                .body
                .expect("a suspended run has body values")
                .axle(0)
                .unwrap();
            [s.deflection + sag, b.displacement, b.contact_force]
        })
        .collect();
    (times, values)
}

/// Largest difference of column `k` over the run, divided by the reference's peak |value|.
fn relative_error(fe: &[[f64; 3]], reference: &[[f64; 3]], k: usize) -> (f64, f64) {
    let peak = reference.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
    let worst = fe
        .iter()
        .zip(reference)
        .map(|(a, b)| (a[k] - b[k]).abs())
        .fold(0.0, f64::max);
    (worst / peak, peak)
}

/// A light fast car (1 t body on 4e4 N/m, f_b = 1.0 Hz, 100 kg unsprung, at 25 m/s on the
/// cambered deck) and a heavy slow truck (30 t body on 3e6 N/m, f_b = 1.6 Hz, 3 t unsprung,
/// a third of the deck's mass, at 5 m/s on the sagged deck): the FE scheme (40 elements,
/// Δt = 0.5 ms) against the 16-mode reference at Δt/20: the deck's mid-span deflection (from
/// the self-weight sag), the body's displacement and the contact force P, each within 0.5 %
/// of its peak over the crossing. (P's small dynamic part alone is printed too: it holds the
/// contact's acceleration, where the FE beam's modes above the reference's 16 show.) The differences are the FE mesh and the Newmark step (both
/// converged far below this: f_1 of 40 Hermite elements is exact to 1e-8, and the period
/// error (ωΔt)²/12 is 2e-5 for the deck, 1e-6 for the bodies) and the modal truncation.
#[test]
fn sprung_mass_crossing_matches_modal_superposition() {
    let car = Vehicle {
        body: 1000.0,
        unsprung: 100.0,
        stiffness: 4e4,
        damping: 2e3,
    };
    let truck = Vehicle {
        body: 30_000.0,
        unsprung: 3000.0,
        stiffness: 3e6,
        damping: 6e4,
    };
    let dt = 5e-4;
    for (name, c, v, camber) in [
        ("light fast car", car, 25.0, true),
        ("heavy slow truck", truck, 5.0, false),
    ] {
        let sim = run(&crossing(Some(c), 0.0, v, dt, camber));
        let (times, fe) = fe_histories(&sim);
        let reference = reference(c, v, camber, 16, dt / 20.0, &times);
        let (w, w_peak) = relative_error(&fe, &reference, 0);
        let (z, z_peak) = relative_error(&fe, &reference, 1);
        let (p, p_peak) = relative_error(&fe, &reference, 2);
        // for the record: the contact force's dynamic part P − (m_u + m_b) g alone
        let weight = (c.body + c.unsprung) * G;
        let dynamic = |r: &[[f64; 3]]| -> Vec<[f64; 3]> {
            r.iter().map(|x| [0.0, 0.0, x[2] - weight]).collect()
        };
        let (pd, pd_peak) = relative_error(&dynamic(&fe), &dynamic(&reference), 2);
        println!(
            "{name}: mid-span deflection peak {w_peak:.5e} m, FE off by {:.4} %; body peak {z_peak:.5e} m, off by {:.4} %; contact force peak {p_peak:.6e} N, off by {:.4} % (its dynamic part, peak {pd_peak:.4e} N, by {:.2} %)",
            100.0 * w,
            100.0 * z,
            100.0 * p,
            100.0 * pd
        );
        assert!(w < 5e-3, "{name}: deflection {w}");
        assert!(z < 5e-3, "{name}: body {z}");
        assert!(p < 5e-3, "{name}: contact force {p}");
    }
}

/// As k grows the suspension locks and the sprung vehicle becomes today's rigid moving mass of
/// m_b + m_u (the same library scheme run without a suspension: a consistency check of the
/// limit, not an independent reference). The mid-span deflection's largest difference over the
/// crossing must shrink with k, and at k = 1e12 N/m (body frequency 920 Hz) be below 1e-4 of
/// the peak: the body's compliance m_b ω²/k ~ 3e-8 at the deck's frequency, so what remains is
/// the body's own, undamped high-frequency response. The deck is cambered (flat rolling
/// surface), so the crossing starts without a jump of the contact's acceleration: on the
/// sagged deck the vehicle meets the support's slope at full speed, the jump excites the
/// stiff body's undamped mode at t = 0 and that mode dominates the difference (measured
/// 4.8e-2, 2.3e-3, 2.8e-4 for the three k, shrinking like 1/√k).
#[test]
fn a_stiff_suspension_tends_to_the_rigid_moving_mass() {
    let (body, unsprung, v, dt) = (30_000.0, 3000.0, 5.0, 5e-4);
    let rigid = run(&crossing(None, body + unsprung, v, dt, true));
    let mid = |s: &Simulation| -> Vec<f64> { s.samples.iter().map(|x| x.deflection).collect() };
    let wr = mid(&rigid);
    let sag = 5.0 * RHO * AREA * G * L.powi(4) / (384.0 * E * I);
    let peak = wr.iter().map(|w| (w + sag).abs()).fold(0.0, f64::max);
    let mut last = f64::INFINITY;
    for k in [1e8, 1e10, 1e12] {
        let c = Vehicle {
            body,
            unsprung,
            stiffness: k,
            damping: 0.0,
        };
        let ws = mid(&run(&crossing(Some(c), 0.0, v, dt, true)));
        let diff = ws
            .iter()
            .zip(&wr)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / peak;
        println!(
            "k = {k:e} N/m: mid-span deflection differs from the rigid mass by {diff:.3e} of the peak {peak:.4e} m"
        );
        assert!(diff < last, "k = {k}: {diff} not below {last}");
        last = diff;
    }
    assert!(last < 1e-4, "{last}");
}

/// A sprung body on a (nearly) rigid support: k = 1e3 N/m, m_b = 10 kg on a 2 m steel block
/// (E I = 2.1e9 N·m², mid-span stiffness 48EI/L³ = 1.26e10 N/m, f_1 = 203 Hz). Its bounce mode,
/// the lowest natural mode of the model at rest at mid-span, is √(k/m_b)/2π = 1.591549 Hz to
/// 1e-6: the support's compliance in series with the spring shifts it by k L³/(96 EI) = 4e-8
/// (the comparison uses that series stiffness, so it is exact to the beam's inertia,
/// (f/f_1)² ~ 6e-5 of that shift; the eigensolver's tolerance is 1e-13). The unsprung mass does
/// not move on a rigid support, so it does not enter; the mode is the body's
/// (`body_share` ≈ 1), and `first_bending` (f_1m) looks past it to the beam's mode.
#[test]
fn a_sprung_body_on_a_rigid_support_bounces_at_sqrt_k_over_m() {
    let (k, mb, l, ei): (f64, f64, f64, f64) = (1e3, 10.0, 2.0, 2.1e11 * 1e-2);
    let text = format!(
        "[beam]\nlength = {l}\nelements = 4\nyoungs_modulus = 2.1e11\ndensity = 7850.0\narea = 1.0\nsecond_moment = 1e-2\n\
         [load]\nmass = {mb}\nstart = 0.5\nstop = 1.0\nsuspension = {{ stiffness = {k}, damping = 0.0, unsprung_mass = 2.0 }}\n\
         [profile]\nkind = \"trapezoidal\"\nmove_time = 1.0\naccel_time = 0.2\ndecel_time = 0.2\nresidual_time = 0.0\n\
         [solver]\ntime_step = 0.01\n"
    );
    let model = Scenario::from_toml_str(&text).unwrap().validate().unwrap();
    let two_pi = 2.0 * std::f64::consts::PI;
    let rigid = (k / mb).sqrt() / two_pi;
    let series = 1.0 / (1.0 / k + l.powi(3) / (48.0 * ei));
    let exact = (series / mb).sqrt() / two_pi;
    let modes = moving_mass::modal::modes_at(&model, 1.0, 2).unwrap();
    let f = modes[0].frequency_hz;
    println!(
        "bounce mode {f:.10} Hz vs sqrt(k/m)/2pi = {rigid:.10} Hz (rel. {:.2e}), with the support in series {exact:.10} Hz (rel. {:.2e}); body share {:.9}; next mode {:.4e} Hz",
        (f - rigid).abs() / rigid,
        (f - exact).abs() / exact,
        modes[0].body_share,
        modes[1].frequency_hz
    );
    assert!((f - rigid).abs() <= 1e-6 * rigid, "{f} vs {rigid}");
    assert!((f - exact).abs() <= 1e-9 * exact, "{f} vs {exact}");
    assert!(modes[0].body_share > 0.999_999);
    let first = moving_mass::analysis::stop_frequency(&model).unwrap().0;
    assert!(
        first > 100.0 * rigid,
        "f_1m {first} is the beam's, not the bounce"
    );
}

/// Bad suspension input is refused with the key path and the allowed range or reason.
#[test]
fn bad_suspension_input_names_its_key() {
    let base = |load: &str, solver: &str| {
        format!(
            "[beam]\nlength = 10.0\nelements = 10\nyoungs_modulus = 2.1e11\ndensity = 7850.0\narea = 1e-2\nsecond_moment = 1e-4\n\
             [load]\nstart = 0.0\nstop = 5.0\n{load}\n\
             [profile]\nkind = \"trapezoidal\"\nmove_time = 2.0\naccel_time = 0.5\ndecel_time = 0.5\nresidual_time = 0.5\n{solver}"
        )
    };
    let ok =
        "mass = 1000.0\nsuspension = { stiffness = 1e5, damping = 1e3, unsprung_mass = 100.0 }";
    let cases = [
        (
            base(ok, "[solver]\nscheme = \"nodal\""),
            "load.suspension",
            "continuous",
        ),
        (
            base(ok, "[solver]\nscheme = \"modal\""),
            "load.suspension",
            "continuous",
        ),
        (
            base(&format!("{ok}\nmodel = \"force\""), ""),
            "load.suspension",
            "load.model",
        ),
        (
            base("mass = 1000.0\nsuspension = { stiffness = -1.0 }", ""),
            "load.suspension.stiffness",
            "[0.001, 1e15] N/m",
        ),
        (
            base(
                "mass = 1000.0\nsuspension = { stiffness = 1e5, damping = 1e13 }",
                "",
            ),
            "load.suspension.damping",
            "[0, 1e12] N*s/m",
        ),
        (
            base("mass = 0.0\nsuspension = { stiffness = 1e5 }", ""),
            "load.mass",
            "sprung body",
        ),
        (
            base(
                "axles = [{ offset = 0.0, mass = 500.0 }, { offset = -1.0, mass = 500.0, suspension = { stiffness = 1e5, unsprung_mass = 2e7 } }]",
                "",
            ),
            "load.axles[1].suspension.unsprung_mass",
            "[0, 1e7] kg",
        ),
        (
            base(ok, "[payload]\nmass = 100.0\nrope_length = 2.0"),
            "load.suspension",
            "[payload]",
        ),
        (
            base(
                "axles = [{ offset = 0.0, mass = 500.0 }]\nsuspension = { stiffness = 1e5 }",
                "",
            ),
            "load.suspension",
            "each axle its own",
        ),
    ];
    for (text, field, words) in cases {
        let e = Scenario::from_toml_str(&text)
            .and_then(|s| s.validate().map(|_| ()))
            .expect_err(field);
        println!("{}: {}", e.field, e.message);
        assert_eq!(e.field, field, "{e}");
        assert!(e.message.contains(words), "{e}");
        assert!(!e.to_string().contains('\n'), "{e}");
    }
}

/// Column names: a single suspended axle gets the plain names, several get the axle's number
/// in `load.axles` (from 1); a run without a suspension keeps exactly today's columns, and the
/// summary's body peaks appear only with a suspension. At rest at t = 0 (s̈(0) = 0 with
/// t_a = 0; an accelerating start would add m_u s̈ w′ on the sagged beam's slope) the contact
/// force is the axle's whole weight (m_b + m_u) g.
#[test]
fn body_columns_are_named_per_suspended_axle() {
    let text = |load: &str| {
        format!(
            "[beam]\nlength = 10.0\nelements = 10\nyoungs_modulus = 2.1e11\ndensity = 7850.0\narea = 1e-2\nsecond_moment = 1e-4\n\
             [load]\nstart = 0.0\nstop = 8.0\n{load}\n\
             [profile]\nkind = \"trapezoidal\"\nmove_time = 1.0\naccel_time = 0.0\ndecel_time = 0.25\nresidual_time = 0.2\n\
             [solver]\ntime_step = 0.005\n"
        )
    };
    let sim = |load: &str| {
        let model = Scenario::from_toml_str(&text(load))
            .unwrap()
            .validate()
            .unwrap();
        analysis::simulate(&model).unwrap()
    };
    let names = |s: &Simulation| -> Vec<&'static str> { s.columns().iter().map(|c| c.0).collect() };
    let rigid = sim("mass = 1000.0");
    assert_eq!(names(&rigid), analysis::TIMESERIES_COLUMNS);
    assert!(rigid.summary.peak.contact_force_n.is_none());
    let json = serde_json::to_string(&rigid.summary).unwrap();
    assert!(!json.contains("contact_force_n") && !json.contains("body_acceleration"));

    let one = sim(
        "mass = 1000.0\nsuspension = { stiffness = 1e5, damping = 1e3, unsprung_mass = 100.0 }",
    );
    let n1 = names(&one);
    assert_eq!(
        &n1[8..],
        [
            "body_displacement_m",
            "body_acceleration_m_s2",
            "contact_force_n"
        ]
    );
    let p0 = one.samples[0].body.unwrap().axle(0).unwrap().contact_force;
    assert!((p0 - 1100.0 * 9.81).abs() <= 1e-9 * p0, "{p0}");
    assert!(one.summary.peak.contact_force_n.unwrap() >= p0);
    assert!(one.summary.peak.body_acceleration_m_s2.unwrap() > 0.0);

    let s = "suspension = { stiffness = 1e5, damping = 1e3, unsprung_mass = 50.0 }";
    let three = sim(&format!(
        "axles = [{{ offset = 0.0, mass = 500.0, {s} }}, {{ offset = -1.0, mass = 300.0 }}, {{ offset = -2.0, mass = 500.0, {s} }}]"
    ));
    assert_eq!(
        &names(&three)[8..],
        [
            "body_displacement_m_1",
            "body_acceleration_m_s2_1",
            "contact_force_n_1",
            "body_displacement_m_3",
            "body_acceleration_m_s2_3",
            "contact_force_n_3"
        ]
    );
}
