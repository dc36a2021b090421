//! Cycles of moves (`[[moves]]`, issue 13): one continuous run through several rest-to-rest
//! moves with dwells.
//!
//! Checked against values written here, not computed by the library:
//! - the kinematics of an out-and-back cycle (a trapezoid out, a cycloid back) at every grid
//!   instant against each move's closed form, to 1e-12 of the travel (rounding of the
//!   formulas, ~1e-15);
//! - a cycle of one move reproduces the single-move run bit for bit (every sample and every
//!   summary number), and its stop equals the single move's Region-2 numbers exactly;
//! - the `stops` of the built-in crane-cycle against arrival times from the closed form of the
//!   acceleration-limited move, and against the dwell rms, largest residual and settling time
//!   recomputed here from the time series;
//! - the second move of an out-and-back after a long dwell against the same move simulated
//!   alone (the first move's vibration has decayed by e^(−ζω·15 s) ≈ 2e-8 by then);
//! - validation refuses every bad cycle input on its key path.

use std::f64::consts::PI;

use moving_mass::analysis::{self, Simulation};
use moving_mass::scenario::Scenario;

/// The Example-1 beam (10 m, 20 elements), 70 kg, ζ = 2 %, Δt = 1 ms, mid-span sensor.
const BEAM: &str = r#"
[beam]
length = 10.0
elements = 20
youngs_modulus = 206.8e9
density = 7820.0
area = 9.0024e-4
second_moment = 1.04e-6
[damping]
ratio = 0.02
[solver]
time_step = 1e-3
"#;

fn simulate(toml: &str) -> Simulation {
    let s = Scenario::from_toml_str(toml).unwrap_or_else(|e| panic!("{e}\n{toml}"));
    let m = s.validate().unwrap_or_else(|e| panic!("{e}\n{toml}"));
    analysis::simulate(&m).unwrap()
}

/// The trapezoid's unit motion (u, u̇, ü) at τ for t_m, t_a, t_d: peak u̇ = 1/(t_m − (t_a + t_d)/2).
fn trapezoid(tau: f64, tm: f64, ta: f64, td: f64) -> (f64, f64, f64) {
    let vp = 1.0 / (tm - 0.5 * (ta + td));
    if tau <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if tau < ta {
        (0.5 * vp * tau * tau / ta, vp * tau / ta, vp / ta)
    } else if tau <= tm - td {
        (vp * (tau - 0.5 * ta), vp, 0.0)
    } else if tau < tm {
        let r = tm - tau;
        (1.0 - 0.5 * vp * r * r / td, vp * r / td, -vp / td)
    } else {
        (1.0, 0.0, 0.0)
    }
}

/// The cycloid's unit motion at τ for t_m.
fn cycloid(tau: f64, tm: f64) -> (f64, f64, f64) {
    let tau = tau.clamp(0.0, tm);
    let w = 2.0 * PI / tm;
    (
        tau / tm - (w * tau).sin() / (2.0 * PI),
        (1.0 - (w * tau).cos()) / tm,
        w * (w * tau).sin() / tm,
    )
}

#[test]
fn an_out_and_back_cycle_follows_each_moves_closed_form() {
    let toml = format!(
        r#"{BEAM}
[load]
mass = 70.0
start = 1.0
[[moves]]
to = 8.0
dwell = 2.5
kind = "trapezoidal"
move_time = 4.0
accel_time = 1.0
decel_time = 1.0
[[moves]]
to = 3.0
dwell = 1.0
kind = "cycloidal"
move_time = 3.0
"#
    );
    let sim = simulate(&toml);
    // Arrivals at 4 s and 4 + 2.5 + 3 = 9.5 s; departure back at 6.5 s; cycle 10.5 s.
    let expect = |t: f64| -> (f64, f64) {
        let (from, d, (u, du, _)) = if t < 6.5 {
            (1.0, 7.0, trapezoid(t, 4.0, 1.0, 1.0))
        } else {
            (8.0, -5.0, cycloid(t - 6.5, 3.0))
        };
        (from + d * u, d * du)
    };
    let mut worst: f64 = 0.0;
    for s in &sim.samples {
        let (x, v) = expect(s.time);
        let k = s.kinematics;
        worst = worst
            .max((k.position - x).abs())
            .max((k.velocity - v).abs());
    }
    println!("largest |s - closed form|, |v - closed form| over the cycle: {worst:e}");
    assert!(worst < 1e-12 * 7.0, "{worst}");
    // Going back, the velocity is negative.
    assert!(sim.samples.iter().any(|s| s.kinematics.velocity < -1.0));
    // The grid lands on every departure and arrival.
    for t in [4.0, 6.5, 9.5] {
        assert!(
            sim.samples.iter().any(|s| s.time == t),
            "no instant at {t} s"
        );
    }
    assert_eq!(sim.samples[sim.stop_index].time, 9.5);
    let summary = &sim.summary;
    let stops = summary.stops.as_ref().expect("a cycle has stops");
    let got: Vec<(f64, f64, f64)> = stops
        .iter()
        .map(|s| (s.position_m, s.arrival_time_s, s.dwell_s))
        .collect();
    assert_eq!(got, vec![(8.0, 4.0, 2.5), (3.0, 9.5, 1.0)]);
    assert_eq!(summary.cycle_time_s, Some(10.5));
    assert_eq!(summary.move_time_s, 9.5);
    assert!((summary.end_time_s - 10.5).abs() < 1e-12);
}

/// crane-clamped's scenario text with its `[profile]` replaced by `moves`.
fn crane_with(moves: &str) -> String {
    let text = include_str!("../../../scenarios/crane-clamped.toml");
    let start = text.find("[profile]").unwrap();
    let end = text.find("[damping]").unwrap();
    format!("{}{moves}\n{}", &text[..start], &text[end..])
}

#[test]
fn a_cycle_of_one_move_reproduces_the_single_move_run_bit_for_bit() {
    let single = simulate(include_str!("../../../scenarios/crane-clamped.toml"));
    let cycle = simulate(&crane_with(
        "[[moves]]\nto = 12.0\ndwell = 2.0\nkind = \"trapezoidal\"\nmove_time = 8.0\n\
         accel_time = 1.0\ndecel_time = 1.0\n",
    ));
    assert_eq!(single.samples.len(), cycle.samples.len());
    assert!(single.samples == cycle.samples, "samples differ");
    let (a, b) = (&single.summary, &cycle.summary);
    let mut json = serde_json::to_value(b).unwrap();
    let obj = json.as_object_mut().unwrap();
    obj.remove("stops").expect("stops present");
    obj.remove("cycle_time_s").expect("cycle time present");
    assert_eq!(serde_json::to_value(a).unwrap(), json);
    let s = &b.stops.as_ref().unwrap()[0];
    println!(
        "one move: stop {} m at {} s, dwell rms {:e} m (Region-2 {:e} m), residual max {:e} m, settling {:?} s",
        s.position_m,
        s.arrival_time_s,
        s.dwell_rms_dynamic_deflection_m.unwrap(),
        a.rms.residual.dynamic_deflection_m.unwrap(),
        s.residual_amplitude_m.unwrap(),
        s.settling_time_s
    );
    assert_eq!(
        (s.position_m, s.arrival_time_s, s.dwell_s),
        (12.0, 8.0, 2.0)
    );
    assert_eq!(b.cycle_time_s, Some(10.0));
    // The one stop's dwell is Region-2, the move Region-1: the same numbers exactly.
    assert_eq!(
        s.dwell_rms_dynamic_deflection_m,
        a.rms.residual.dynamic_deflection_m
    );
    assert_eq!(s.residual_amplitude_m, a.peak.residual_dynamic_deflection_m);
    assert_eq!(
        s.move_peak_dynamic_deflection_m,
        a.peak.motion_dynamic_deflection_m
    );
}

/// The trapezoidal rule rms √(∫w² dt / T) over samples `from..=to`.
fn rms(sim: &Simulation, from: usize, to: usize) -> f64 {
    let s = &sim.samples;
    let (mut integral, mut duration) = (0.0, 0.0);
    for i in from + 1..=to {
        let (w0, w1) = (s[i - 1].dynamic_deflection(), s[i].dynamic_deflection());
        let dt = s[i].time - s[i - 1].time;
        integral += 0.5 * (w0 * w0 + w1 * w1) * dt;
        duration += dt;
    }
    (integral / duration).sqrt()
}

#[test]
fn the_stops_of_the_crane_cycle_match_its_time_series() {
    let sim = simulate(include_str!("../../../scenarios/crane-cycle.toml"));
    // Acceleration-limited move over D = 10 m at V = 1 m/s, A = 0.5 m/s²: 2 s ramps covering
    // 1 m each, 8 m of cruise in 8 s: t_m = 12 s. Dwells 3 s and 4 s.
    let arrivals = [12.0, 12.0 + 3.0 + 12.0];
    let departures = [0.0, 15.0];
    let stops = sim.summary.stops.as_ref().unwrap();
    assert_eq!(stops.len(), 2);
    for (k, stop) in stops.iter().enumerate() {
        assert_eq!(stop.position_m, [12.0, 2.0][k]);
        assert!(
            (stop.arrival_time_s - arrivals[k]).abs() <= 1e-12 * arrivals[k],
            "{}",
            stop.arrival_time_s
        );
    }
    let cycle = sim.summary.cycle_time_s.unwrap();
    assert!((cycle - 31.0).abs() <= 1e-12 * 31.0, "{cycle}");
    let index = |t: f64| {
        sim.samples
            .iter()
            .position(|s| (s.time - t).abs() <= 1e-12 * t.max(1.0))
            .unwrap_or_else(|| panic!("no instant at {t} s"))
    };
    let last = sim.samples.len() - 1;
    for (k, stop) in stops.iter().enumerate() {
        let (d, a) = (index(departures[k]), index(arrivals[k]));
        let e = if k + 1 < stops.len() {
            index(departures[k + 1])
        } else {
            last
        };
        let w = |i: usize| sim.samples[i].dynamic_deflection().abs();
        let peak = (d..=a).map(w).fold(0.0, f64::max);
        let band = 0.05 * peak;
        let amplitude = (a..=e).map(w).fold(0.0, f64::max);
        // The last instant of the dwell outside the band; settled from the next one on.
        let settling = match (a..=e).rev().find(|&i| w(i) > band) {
            None => Some(0.0),
            Some(i) if i == e => None,
            Some(i) => Some(sim.samples[i + 1].time - sim.samples[a].time),
        };
        let dwell_rms = rms(&sim, a, e);
        println!(
            "stop {}: at {} m, {} s; move peak {:e} m, band {:e} m; dwell rms {:e} m (here {:e}), residual max {:e} m (here {:e}), settling {:?} s (here {:?})",
            k + 1,
            stop.position_m,
            stop.arrival_time_s,
            stop.move_peak_dynamic_deflection_m,
            stop.settle_band_m,
            stop.dwell_rms_dynamic_deflection_m.unwrap(),
            dwell_rms,
            stop.residual_amplitude_m.unwrap(),
            amplitude,
            stop.settling_time_s,
            settling
        );
        assert_eq!(stop.move_peak_dynamic_deflection_m, peak);
        assert_eq!(stop.settle_band_m, band);
        assert_eq!(stop.residual_amplitude_m, Some(amplitude));
        let r = stop.dwell_rms_dynamic_deflection_m.unwrap();
        assert!(
            (r - dwell_rms).abs() <= 1e-12 * dwell_rms,
            "{r} vs {dwell_rms}"
        );
        assert_eq!(stop.settling_time_s, settling);
        // It does settle here, within the dwell, and not at once (the move leaves vibration).
        let t = settling.unwrap();
        assert!(t > 0.0 && t < stop.dwell_s, "{t}");
    }
    // The last stop's dwell is Region-2.
    assert_eq!(
        stops[1].dwell_rms_dynamic_deflection_m,
        sim.summary.rms.residual.dynamic_deflection_m
    );
}

#[test]
fn a_given_settling_band_is_used_and_a_tight_one_never_settles() {
    let base = include_str!("../../../scenarios/crane-cycle.toml");
    let with_band = |b: f64| format!("{base}settle_band_m = {b:e}\n");
    let wide = simulate(&with_band(1.0));
    for s in wide.summary.stops.as_ref().unwrap() {
        assert_eq!(s.settle_band_m, 1.0);
        assert_eq!(s.settling_time_s, Some(0.0));
    }
    // Far below the residual that 1 % damping leaves after 3 s and 4 s.
    let tight = simulate(&with_band(1e-15));
    for s in tight.summary.stops.as_ref().unwrap() {
        assert_eq!(s.settling_time_s, None);
    }
    let json = serde_json::to_string(&tight.summary).unwrap();
    assert!(json.contains("\"settling_time_s\":null"), "{json}");
}

/// The crane girder with ζ = 1 %: acceleration-limited moves of `moves`.
fn crane_moves(start: f64, moves: &[(f64, f64)]) -> String {
    let mut text = crane_with("");
    text = text.replace(
        "start = 2.0\nstop = 12.0\n",
        &format!("start = {start:?}\n"),
    );
    for (to, dwell) in moves {
        text.push_str(&format!(
            "\n[[moves]]\nto = {to:?}\ndwell = {dwell:?}\nkind = \"limits\"\nmax_velocity = 1.0\nmax_acceleration = 0.5\n"
        ));
    }
    text
}

#[test]
fn after_a_long_dwell_the_return_move_is_the_same_move_made_alone() {
    // ζ ω_1 = 0.01 · 2π · 19 Hz = 1.19 /s: after the 15 s dwell the first move's vibration is
    // down by e^-17.9 ≈ 2e-8, so the return move sees the beam at rest at 12 m.
    let cycle = simulate(&crane_moves(2.0, &[(12.0, 15.0), (2.0, 2.0)]));
    let alone = simulate(&crane_moves(12.0, &[(2.0, 2.0)]));
    let c = cycle.summary.stops.as_ref().unwrap()[1].clone();
    let a = alone.summary.stops.as_ref().unwrap()[0].clone();
    let rc = c.dwell_rms_dynamic_deflection_m.unwrap();
    let ra = a.dwell_rms_dynamic_deflection_m.unwrap();
    let (pc, pa) = (
        c.residual_amplitude_m.unwrap(),
        a.residual_amplitude_m.unwrap(),
    );
    println!(
        "return move: dwell rms {rc:e} m in the cycle, {ra:e} m alone (rel. {:e}); residual max {pc:e} vs {pa:e} m",
        (rc - ra).abs() / ra
    );
    assert!((rc - ra).abs() <= 1e-6 * ra, "{rc} vs {ra}");
    assert!((pc - pa).abs() <= 1e-6 * pa, "{pc} vs {pa}");
    assert!((c.arrival_time_s - (12.0 + 15.0 + 12.0)).abs() < 1e-11);
}

/// The field of the validation (or reading) error of a cycle scenario.
fn refused(toml: &str) -> moving_mass::error::InputError {
    match Scenario::from_toml_str(toml) {
        Err(e) => e,
        Ok(s) => s.validate().expect_err(toml),
    }
}

#[test]
fn bad_cycles_are_refused_on_their_key() {
    let ok = crane_moves(2.0, &[(12.0, 3.0), (2.0, 4.0)]);
    assert!(Scenario::from_toml_str(&ok).unwrap().validate().is_ok());
    let cases: Vec<(String, &str, &str)> = vec![
        (
            ok.replace("[damping]", "[profile]\nresidual_time = 1.0\n[damping]"),
            "profile.residual_time",
            "not used with [[moves]]",
        ),
        (
            crane_moves(2.0, &[(12.0, 3.0), (12.0, 4.0)]),
            "moves[1].to",
            "must differ",
        ),
        (
            crane_moves(2.0, &[(2.0, 3.0)]),
            "moves[0].to",
            "must differ",
        ),
        (
            crane_moves(2.0, &[(12.0, -1.0), (2.0, 4.0)]),
            "moves[0].dwell",
            "[0, 1e6] s",
        ),
        (
            crane_moves(2.0, &[(12.0, 3.0), (1e4, 4.0)]),
            "moves[1].to",
            "-10 L to 11 L",
        ),
        (
            ok.replace("start = 2.0\n", "start = 2.0\nstop = 12.0\n"),
            "load.stop",
            "must equal the last move's to = 2 m",
        ),
        (
            ok.replace("start = 2.0\n", ""),
            "load.start",
            "is required with [[moves]]",
        ),
        (
            format!(
                "{BEAM}[load]\nmass = 70.0\nstart = 1.0\n[[moves]]\nto = 8.0\nkind = \"cycloidal\"\nmove_time = 3.0\n"
            )
            .replace("[solver]", "[solver]\nscheme = \"nodal\""),
            "moves",
            "solver.scheme = \"continuous\"",
        ),
        (
            ok.replacen("max_acceleration = 0.5", "max_acceleration = 0.0", 1),
            "moves[0].max_acceleration",
            "[1e-6, 1e6] m/s^2",
        ),
        (
            ok.replacen("max_velocity = 1.0", "max_velocity = 1.0\nmove_time = 3.0", 2),
            "moves[0].move_time",
            "kind = \"limits\"",
        ),
        (
            ok.replacen("dwell = 3.0", "dwell = 3.0\nresidual_time = 1.0", 1),
            "moves[0].residual_time",
            "the last move's dwell is the residual time",
        ),
        (
            ok.replacen("dwell = 4.0", "dwell = 4.0\nmovetime = 1.0", 1),
            "moves[1].movetime",
            "unknown key",
        ),
        (
            ok.replacen(
                "kind = \"limits\"\nmax_velocity = 1.0\nmax_acceleration = 0.5",
                "kind = \"table\"\ntimes = [0.0, 1.0, 2.0, 3.0]\npositions = [2.0, 3.0, 4.0, 12.0]",
                1,
            ),
            "moves[0].kind",
            "not a move",
        ),
        (
            ok.replacen("to = 12.0\n", "", 1),
            "moves[0].to",
            "is required",
        ),
        (
            include_str!("../../../scenarios/crane-clamped.toml").to_string()
                + "settle_band_m = 1e-9\n",
            "output.settle_band_m",
            "without [[moves]]",
        ),
        (
            ok.replace("[output]", "[output]\nsettle_band_m = 0.0"),
            "output.settle_band_m",
            "[1e-15, 1000] m",
        ),
    ];
    for (toml, field, says) in cases {
        let e = refused(&toml);
        println!("{e}");
        assert_eq!(e.field, field, "{e}");
        assert!(e.message.contains(says), "{e}");
        assert!(!e.to_string().contains('\n'), "{e}");
    }
}

#[test]
fn the_modal_scheme_runs_the_same_cycle() {
    let text = include_str!("../../../scenarios/crane-cycle.toml");
    let fe = simulate(text);
    let modal = simulate(&text.replace("[solver]", "[solver]\nscheme = \"modal\""));
    let (a, b) = (
        fe.summary.stops.as_ref().unwrap(),
        modal.summary.stops.as_ref().unwrap(),
    );
    assert_eq!(fe.samples.len(), modal.samples.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(
            (x.position_m, x.arrival_time_s, x.dwell_s),
            (y.position_m, y.arrival_time_s, y.dwell_s)
        );
        let (rx, ry) = (
            x.dwell_rms_dynamic_deflection_m.unwrap(),
            y.dwell_rms_dynamic_deflection_m.unwrap(),
        );
        println!(
            "stop at {} m: dwell rms {rx:e} m (continuous) vs {ry:e} m (modal, {} modes), rel. {:e}",
            x.position_m,
            modal.summary.modes_used.unwrap(),
            (rx - ry).abs() / rx
        );
        // The README's stated agreement of the two schemes on residual rms (0.35 %).
        assert!((rx - ry).abs() <= 3.5e-3 * rx, "{rx} vs {ry}");
    }
}

#[test]
fn a_cycle_scenario_is_written_back_and_read_again_unchanged() {
    let s = Scenario::from_toml_str(include_str!("../../../scenarios/crane-cycle.toml")).unwrap();
    let text = toml::to_string(&s).unwrap();
    assert!(!text.contains("[profile]"), "{text}");
    assert_eq!(text.matches("[[moves]]").count(), 2, "{text}");
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), s, "{text}");
    // Through the key table (as a sweep edits it): a beam key set, the moves kept.
    let mut edited = s.clone();
    edited
        .set("beam.elements", moving_mass::scenario::Value::Int(16))
        .unwrap();
    assert_eq!(edited.moves, s.moves);
    assert!(edited.validate().is_ok());
}

#[test]
fn a_payload_cycle_reports_each_stops_sway() {
    // crane-payload's one move as a cycle of one move: the stop's sway is the summary's.
    let text = include_str!("../../../scenarios/crane-payload.toml");
    let start = text.find("[profile]").unwrap();
    let end = text.find("[damping]").unwrap();
    let one = format!(
        "{}[[moves]]\nto = 12.0\ndwell = 8.0\nkind = \"trapezoidal\"\nmove_time = 8.0\n\
         accel_time = 1.0\ndecel_time = 1.0\n\n{}",
        &text[..start],
        &text[end..]
    );
    let (single, cycle) = (simulate(text), simulate(&one));
    assert!(single.samples == cycle.samples, "samples differ");
    let stop = &cycle.summary.stops.as_ref().unwrap()[0];
    println!(
        "payload stop: sway {:?} rad, summary {:?} rad",
        stop.residual_sway_amplitude_rad, single.summary.residual_sway_amplitude_rad
    );
    assert!(single.summary.residual_sway_amplitude_rad.is_some());
    assert_eq!(
        stop.residual_sway_amplitude_rad,
        single.summary.residual_sway_amplitude_rad
    );
    // A stop off the beam (here an intermediate one, at 17 m of 16) is refused with a payload.
    let off = one.replace(
        "[[moves]]\nto = 12.0",
        "[[moves]]\nto = 17.0\ndwell = 1.0\nkind = \"cycloidal\"\nmove_time = 2.0\n\n[[moves]]\nto = 12.0",
    );
    let e = Scenario::from_toml_str(&off)
        .unwrap()
        .validate()
        .unwrap_err();
    assert_eq!(e.field, "moves[0].to", "{e}");
}
