//! The hanging payload (`[payload]`) against references written here: the static deflection
//! of a simply supported beam under a point load and its self-weight, a test-side RK4 of the
//! large-angle pendulum on a rigid support, the small-angle closed form of the residual sway
//! after acceleration pulses, and the elastic pendulum's sway and bounce frequencies.

use moving_mass::analysis::{self, Simulation};
use moving_mass::scenario::Scenario;

const G: f64 = 9.81;
/// A steel section (A, I) of 0.01 m², 1e-4 m⁴: 2 mm of static deflection.
const FLEXIBLE: (f64, f64) = (0.01, 1e-4);
/// A "rigid" girder (1 m², 2 m⁴, EI = 4.2e11 N·m²): 0.1 µm of static deflection, 40 000 ×
/// stiffer than FLEXIBLE at the contact, and its first mode (118 Hz) still below the axial one.
const RIGID: (f64, f64) = (1.0, 2.0);

/// A simply supported 8 m beam of 8 elements (nodes every metre), a trolley from 1 m to 7 m
/// in t_m = 3 s with 0.6 s ramps and 6 s of residual time, a payload of 200 kg on 2 m of rope;
/// `payload` and `solver` add keys to those sections.
fn scenario(section: (f64, f64), start: f64, stop: f64, payload: &str, solver: &str) -> Scenario {
    Scenario::from_toml_str(&scenario_text(section, start, stop, payload, solver)).unwrap()
}

/// The TOML text of [`scenario`].
fn scenario_text(
    (area, second_moment): (f64, f64),
    start: f64,
    stop: f64,
    payload: &str,
    solver: &str,
) -> String {
    format!(
        r#"
[beam]
length = 8.0
elements = 8
youngs_modulus = 210e9
density = 7850.0
area = {area}
second_moment = {second_moment}

[load]
mass = 300.0
start = {start}
stop = {stop}

[payload]
mass = 200.0
rope_length = 2.0
{payload}

[profile]
kind = "trapezoidal"
move_time = 3.0
accel_time = 0.6
decel_time = 0.6
residual_time = 6.0

[solver]
{solver}
"#
    )
}

fn run(s: &Scenario) -> Simulation {
    analysis::simulate(&s.validate().unwrap()).unwrap()
}

/// s̈(t) of the trapezoid from `start` to `stop` (t_m = 3 s, t_a = t_d = 0.6 s): ±a on the
/// ramps, a = D / ((t_m − t_a/2 − t_d/2) t_a).
fn trapezoid_acceleration(distance: f64, t: f64) -> f64 {
    let a = distance / (2.4 * 0.6);
    if t < 0.6 {
        a
    } else if t < 2.4 {
        0.0
    } else if t < 3.0 {
        -a
    } else {
        0.0
    }
}

/// At rest at t = 0 (trolley at mid-span, a node): the rope carries m_p g, and the mid-span
/// deflection is the one-mass value with m_t + m_p, (m_t + m_p) g L³/(48 EI) + 5 q L⁴/(384 EI)
/// (exact at the nodes for Hermite elements with consistent loads), to 1e-9.
#[test]
fn at_rest_the_rope_carries_the_payload_weight() {
    let s = scenario(FLEXIBLE, 4.0, 6.0, "", "");
    let sim = run(&s);
    let first = sim.samples[0];
    let p = first.payload.expect("payload sample");
    let ei = 210e9 * FLEXIBLE.1;
    let exact = -(500.0 * G * 8f64.powi(3) / (48.0 * ei))
        - 5.0 * 7850.0 * FLEXIBLE.0 * G * 8f64.powi(4) / (384.0 * ei);
    println!(
        "rope force {} N vs {} N; deflection {} vs {} m; static {}",
        p.rope_force,
        200.0 * G,
        first.deflection,
        exact,
        first.static_deflection
    );
    assert!((p.rope_force - 200.0 * G).abs() < 1e-9 * 200.0 * G);
    assert!((first.deflection - exact).abs() < 1e-9 * exact.abs());
    assert!((first.static_deflection - exact).abs() < 1e-9 * exact.abs());
    assert_eq!(p.sway_angle, 0.0);
    assert!((p.x - 4.0).abs() < 1e-12 && (p.y - (first.deflection - 2.0)).abs() < 1e-12);
}

/// Classical RK4 of l θ̈ + s̈ cos θ + g sin θ = 0 (the rigid-support pendulum), steps of
/// `h` that divide the profile's corners, so that s̈ is constant within each step.
fn rk4_pendulum(l: f64, distance: f64, h: f64, steps: usize) -> Vec<f64> {
    let (mut th, mut w) = (0.0f64, 0.0f64);
    let mut out = vec![th];
    for i in 0..steps {
        let sa = trapezoid_acceleration(distance, (i as f64 + 0.5) * h);
        let f = |th: f64, w: f64| (w, -(sa * th.cos() + G * th.sin()) / l);
        let (k1t, k1w) = f(th, w);
        let (k2t, k2w) = f(th + 0.5 * h * k1t, w + 0.5 * h * k1w);
        let (k3t, k3w) = f(th + 0.5 * h * k2t, w + 0.5 * h * k2w);
        let (k4t, k4w) = f(th + h * k3t, w + h * k3w);
        th += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
        w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
        out.push(th);
    }
    out
}

/// Rigid girder limit (RIGID: EI = 4.2e11 N·m², 0.1 µm of static deflection): θ(t) through a
/// 6 m trapezoidal move (a = 4.17 m/s², |θ| up to 0.6 rad) and 6 s of free swing equals the
/// test-side RK4 (h = 0.1 ms) to 1e-5 rad. Δt = 1 ms, γ = 0: the Newmark period error
/// (ωΔt)²/12 = 4e-7 accumulates to ~3e-6 rad over the 9 s.
#[test]
fn rigid_girder_sway_matches_an_independent_pendulum() {
    let s = scenario(RIGID, 1.0, 7.0, "", "time_step = 1e-3\ngamma = 0.0");
    let sim = run(&s);
    let h = 1e-4;
    let reference = rk4_pendulum(2.0, 6.0, h, 90_000);
    let mut worst: f64 = 0.0;
    let mut largest: f64 = 0.0;
    for smp in &sim.samples {
        let k = (smp.time / h).round() as usize;
        let th = smp.payload.unwrap().sway_angle;
        worst = worst.max((th - reference[k]).abs());
        largest = largest.max(th.abs());
    }
    println!("max |θ − θ_RK4| = {worst:.3e} rad, max |θ| = {largest:.3} rad");
    assert!(largest > 0.3, "a large-angle case: {largest}");
    assert!(worst < 1e-5, "{worst}");
}

/// Small angles (a 2 cm move, a = 0.0139 m/s², θ ≈ 1e-3 rad): after the move the payload's
/// offset from the trolley swings with the amplitude of the closed form for the two
/// acceleration pulses, |Σ_k (2 a_k/ω²) sin(ω t_k/2) e^{−iω c_k}| (pulse k of acceleration
/// a_k, duration t_k, centred at c_k; ω = √(g/l)), and θ with that over l, to 1e-4
/// relative (the neglected θ²/8 is 1e-7, the sampled maximum misses at most (ωΔt)²/8 =
/// 6e-7, the rigid support is exact to 1e-9).
#[test]
fn small_angle_residual_sway_matches_the_pulse_closed_form() {
    let s = scenario(RIGID, 3.0, 3.02, "", "time_step = 1e-3\ngamma = 0.0");
    let sim = run(&s);
    let sm = &sim.summary;
    let omega = (G / 2.0f64).sqrt();
    let a = 0.02 / (2.4 * 0.6);
    let (mut re, mut im) = (0.0, 0.0);
    for (ak, tk, ck) in [(a, 0.6, 0.3), (-a, 0.6, 2.7)] {
        let amp = 2.0 * ak / (omega * omega) * (omega * tk / 2.0f64).sin();
        re += amp * (omega * ck).cos();
        im -= amp * (omega * ck).sin();
    }
    let exact = re.hypot(im);
    let got_m = sm.residual_sway_amplitude_m.unwrap();
    let got_rad = sm.residual_sway_amplitude_rad.unwrap();
    println!(
        "residual sway {got_m:.6e} m vs {exact:.6e} m; {got_rad:.6e} rad vs {:.6e} rad",
        exact / 2.0
    );
    assert!(((got_m - exact) / exact).abs() < 1e-4);
    assert!(((got_rad - exact / 2.0) / (exact / 2.0)).abs() < 1e-4);
    let fp = sm.pendulum_frequency_hz.unwrap();
    assert!((fp - omega / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
    assert!(sm.rms.residual.sway_angle_rad.unwrap() > 0.0);
    assert!(sm.peak.rope_force_n.unwrap() >= 200.0 * G);
}

/// The unshaped move (t_a = t_d = 0: velocity steps of V = D/t_m at t = 0 and at the stop) on
/// the rigid girder: each step is an impulse across the rope, l Δθ̇ = ∓V, so after the stop
/// θ(t) = −(V/(lω)) [sin ωt − sin ω(t − t_m)], of amplitude (V/(lω))·|2 sin(ω t_m/2)|
/// (ω = √(g/l)), written here from the small-angle pendulum; to 1e-4 relative (θ ≈ 1.5e-3
/// rad: the neglected θ²/8 is 3e-7, the sampled maximum misses at most (ωΔt)²/8 = 6e-7, the
/// rigid support is exact to 1e-9). Without the impulse the payload would not sway at all.
#[test]
fn velocity_steps_of_the_unshaped_move_swing_the_payload() {
    let text = scenario_text(RIGID, 3.0, 3.02, "", "time_step = 1e-3\ngamma = 0.0").replace(
        "move_time = 3.0\naccel_time = 0.6\ndecel_time = 0.6",
        "move_time = 2.5\naccel_time = 0.0\ndecel_time = 0.0",
    );
    assert!(text.contains("accel_time = 0.0"));
    let sim = run(&Scenario::from_toml_str(&text).unwrap());
    let sm = &sim.summary;
    let (l, tm) = (2.0, 2.5);
    let omega = (G / l).sqrt();
    let v = 0.02 / tm;
    let exact_rad = v / (l * omega) * (2.0 * (omega * tm / 2.0).sin()).abs();
    let got_rad = sm.residual_sway_amplitude_rad.unwrap();
    let got_m = sm.residual_sway_amplitude_m.unwrap();
    println!(
        "unshaped residual sway {got_rad:.6e} rad vs {exact_rad:.6e} rad; {got_m:.6e} m vs {:.6e} m",
        l * exact_rad
    );
    assert!(((got_rad - exact_rad) / exact_rad).abs() < 1e-4);
    assert!(((got_m - l * exact_rad) / (l * exact_rad)).abs() < 1e-4);
}

/// Times of the upward zero crossings of `y` (linear interpolation between samples).
fn up_crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len())
        .filter(|&i| y[i - 1] < 0.0 && y[i] >= 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]))
        .collect()
}

/// The mean frequency of a signal from its first and last upward zero crossings, Hz.
fn crossing_frequency(t: &[f64], y: &[f64]) -> f64 {
    let c = up_crossings(t, y);
    assert!(c.len() >= 3, "{} crossings", c.len());
    (c.len() - 1) as f64 / (c[c.len() - 1] - c[0])
}

/// An elastic rope (k = 4e5 N/m, m_p = 200 kg) on a rigid girder, trolley at rest for 6 s
/// (a 1 µm move), released at θ₀ = 0.05 rad: it sways at the linear spring pendulum's
/// √(g/L₀)/2π (L₀ = l + m_p g/k, the statically stretched rope; √(g/l)/2π within 0.1 %) and
/// bounces at √(k/m_p)/2π. The bounce is the rope's stretch minus its quasi-static part
/// (m_p g cos θ + m_p L₀ θ̇²)/k, counted by zero crossings. Tolerances: sway 1e-4 (Newmark
/// period error (ωΔt)²/12 = 2e-7; the amplitude's θ₀²/16 = 1.6e-4 period shift is taken out by
/// the large-angle factor 1 + θ₀²/16), bounce 1e-3 ((ω_bΔt)²/12 = 7e-6 at Δt = 0.2 ms; the slow quasi-static part
/// is removed to about 1 % of its θ₀² size, and zero crossings are interpolated linearly).
#[test]
fn elastic_rope_sways_and_bounces_at_its_frequencies() {
    let s = scenario(
        RIGID,
        4.0,
        4.000001,
        "rope_stiffness = 4e5\ninitial_angle = 0.05",
        "time_step = 2e-4\ngamma = 0.0",
    );
    let mut s = s;
    s.set(
        "profile.residual_time",
        moving_mass::scenario::Value::Num(8.0),
    )
    .unwrap();
    let sim = run(&s);
    let (k, m, l) = (4e5, 200.0, 2.0);
    let l0 = l + m * G / k;
    let t: Vec<f64> = sim.samples.iter().map(|s| s.time).collect();
    let th: Vec<f64> = sim
        .samples
        .iter()
        .map(|s| s.payload.unwrap().sway_angle)
        .collect();
    let theta0: f64 = 0.05;
    let sway = crossing_frequency(&t, &th);
    let sway_exact =
        (G / l0).sqrt() / (2.0 * std::f64::consts::PI) / (1.0 + theta0 * theta0 / 16.0);
    // stretch minus its quasi-static part
    let n = t.len();
    let mut bounce = Vec::with_capacity(n);
    for i in 1..n - 1 {
        let p = sim.samples[i].payload.unwrap();
        let w = sim.samples[i].deflection; // sensor at mid-span = the trolley's position, 4 m
        let len = (p.x - sim.samples[i].kinematics.position).hypot(p.y - w);
        let thd = (th[i + 1] - th[i - 1]) / (t[i + 1] - t[i - 1]);
        let quasi = m * (G * th[i].cos() + l0 * thd * thd) / k;
        bounce.push(len - l - quasi);
    }
    let bounce_f = crossing_frequency(&t[1..n - 1], &bounce);
    let bounce_exact = (k / m).sqrt() / (2.0 * std::f64::consts::PI);
    println!(
        "sway {sway:.6} Hz vs {sway_exact:.6} Hz (√(g/l)/2π = {:.6}); bounce {bounce_f:.5} Hz vs {bounce_exact:.5} Hz",
        (G / l).sqrt() / (2.0 * std::f64::consts::PI)
    );
    assert!(((sway - sway_exact) / sway_exact).abs() < 1e-4);
    assert!(((bounce_f - bounce_exact) / bounce_exact).abs() < 1e-3);
}

/// Validation: the nodal and modal schemes, several axles, a load leaving the beam and a rigid
/// rope's damping are refused, each with one line naming the key.
#[test]
fn payload_refusals_name_their_key() {
    let refuse = |s: Scenario, key: &str| {
        let e = s.validate().expect_err(key);
        assert_eq!(e.field, key, "{e}");
        assert!(!e.to_string().contains('\n'));
    };
    refuse(
        scenario(FLEXIBLE, 1.0, 7.0, "", "scheme = \"nodal\""),
        "payload",
    );
    refuse(
        scenario(FLEXIBLE, 1.0, 7.0, "", "scheme = \"modal\""),
        "payload",
    );
    refuse(scenario(FLEXIBLE, 1.0, 9.0, "", ""), "load.stop");
    refuse(
        scenario(FLEXIBLE, 1.0, 7.0, "rope_damping = 10.0", ""),
        "payload.rope_damping",
    );
    refuse(
        scenario(FLEXIBLE, 1.0, 7.0, "initial_angle = 2.0", ""),
        "payload.initial_angle",
    );
    let mut s = scenario(FLEXIBLE, 1.0, 7.0, "", "");
    s.payload.as_mut().unwrap().rope_length = Some(0.0);
    refuse(s, "payload.rope_length");
    let mut s = scenario(FLEXIBLE, 1.0, 7.0, "", "");
    s.payload.as_mut().unwrap().mass = None;
    refuse(s, "payload.mass");
    let mut s = scenario(FLEXIBLE, 1.0, 7.0, "", "");
    s.load.mass = None;
    s.load.axles = Some(vec![
        moving_mass::scenario::AxleSection {
            offset: 0.0,
            mass: 100.0,
            suspension: None,
        },
        moving_mass::scenario::AxleSection {
            offset: -0.5,
            mass: 100.0,
            suspension: None,
        },
    ]);
    refuse(s, "load.axles");
}
