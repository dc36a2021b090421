//! `profile.kind = "limits"`: the time-optimal rest-to-rest move under drive limits.
//!
//! Durations are checked against (1) hand-derived closed forms with exact answers, one per
//! case of the planner (cruise reached or not, acceleration reached or not, asymmetric
//! acceleration and deceleration), and (2) an independent planner written here: the phase
//! from rest to v uses the uniform formula a_p = min(a, √(vJ)), ramps a_p/J, constant part
//! v/a_p − a_p/J (no case split), its distance is integrated segment by segment from the
//! jerk, and the peak velocity of a short move is found by bisection on that distance. The
//! library instead splits into the closed-form cases of its module docs. Tolerance 1e-9
//! relative (the issue's); both are exact to rounding (~1e-15).

use moving_mass::profile::{DriveLimits, Limits, Motion, UnitMotion};
use proptest::prelude::*;
use std::sync::Arc;

fn lim(v: f64, a: f64, b: f64, j: Option<f64>) -> DriveLimits {
    DriveLimits {
        max_velocity: v,
        max_acceleration: a,
        max_deceleration: b,
        max_jerk: j,
    }
}

/// (duration, jerk) segments of one phase from rest to `v` under `a`, `j` — plus, without a
/// jerk limit, one constant-acceleration segment given as (duration, acceleration) with a
/// marker jerk NaN.
fn phase(v: f64, a: f64, j: Option<f64>) -> Vec<(f64, f64, f64)> {
    match j {
        None => vec![(v / a, f64::NAN, a)],
        Some(j) => {
            let ap = a.min((v * j).sqrt());
            vec![
                (ap / j, j, 0.0),
                ((v / ap - ap / j).max(0.0), 0.0, 0.0),
                (ap / j, -j, 0.0),
            ]
        }
    }
}

/// Distance and end velocity of segments integrated exactly from rest.
fn integrate(segs: &[(f64, f64, f64)]) -> (f64, f64) {
    let (mut x, mut v, mut a) = (0.0_f64, 0.0_f64, 0.0_f64);
    for &(t, j, acc) in segs {
        if j.is_nan() {
            x += v * t + 0.5 * acc * t * t;
            v += acc * t;
            continue;
        }
        x += v * t + 0.5 * a * t * t + j * t * t * t / 6.0;
        v += a * t + 0.5 * j * t * t;
        a += j * t;
    }
    (x, v)
}

/// The independent planner: the move time.
fn reference_move_time(d: f64, l: &DriveLimits) -> f64 {
    let dist = |v: f64| {
        integrate(&phase(v, l.max_acceleration, l.max_jerk)).0
            + integrate(&phase(v, l.max_deceleration, l.max_jerk)).0
    };
    let time = |v: f64| -> f64 {
        phase(v, l.max_acceleration, l.max_jerk)
            .iter()
            .chain(&phase(v, l.max_deceleration, l.max_jerk))
            .map(|s| s.0)
            .sum()
    };
    let vmax = l.max_velocity;
    if dist(vmax) <= d {
        return time(vmax) + (d - dist(vmax)) / vmax;
    }
    let (mut lo, mut hi) = (0.0, vmax);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if dist(mid) < d {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    time(0.5 * (lo + hi))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn durations_equal_hand_derived_closed_forms() {
    // (travel m, limits, exact t_m s, peak velocity m/s, what the case exercises)
    let cases = [
        (
            10.0,
            lim(2.0, 1.0, 1.0, None),
            7.0,
            2.0,
            "no jerk, cruise: D/V + V/A",
        ),
        (
            1.0,
            lim(10.0, 1.0, 1.0, None),
            2.0,
            1.0,
            "no jerk, short: 2√(D/A)",
        ),
        (
            3.0,
            lim(10.0, 1.0, 2.0, None),
            3.0,
            2.0,
            "no jerk, asymmetric, short: v = √(2DAB/(A+B)) = 2",
        ),
        (
            10.0,
            lim(2.0, 1.0, 1.0, Some(1.0)),
            8.0,
            2.0,
            "7 segments: 2(V/A + A/J) + cruise 2",
        ),
        (
            5.0,
            lim(1.0, 2.0, 2.0, Some(1.0)),
            7.0,
            1.0,
            "V reached, A not: 4√(V/J) + cruise 3",
        ),
        (
            2.0,
            lim(10.0, 10.0, 10.0, Some(1.0)),
            4.0,
            1.0,
            "neither: v = (D√J/2)^(2/3) = 1, 4√(v/J)",
        ),
        (
            6.0,
            lim(100.0, 1.0, 1.0, Some(1.0)),
            6.0,
            2.0,
            "A reached, V not: v² + v = D, v = 2",
        ),
        (
            7.03125,
            lim(100.0, 1.0, 2.0, Some(1.0)),
            6.25,
            2.25,
            "A reached, B not: v = 2.25",
        ),
    ];
    for (d, l, tm, vp, what) in cases {
        let p = Limits::new(d, l).unwrap();
        let r_ref = reference_move_time(d, &l);
        println!(
            "{what}: t_m = {:.15} s (hand {tm}, reference planner {r_ref:.15}), v_peak = {:.15} (hand {vp})",
            p.move_time(),
            p.peak_velocity()
        );
        assert!(
            rel(p.move_time(), tm) < 1e-9,
            "{what}: {} vs {tm}",
            p.move_time()
        );
        assert!(rel(r_ref, tm) < 1e-9, "{what}: reference {r_ref} vs {tm}");
        assert!(
            rel(p.peak_velocity(), vp) < 1e-9,
            "{what}: {}",
            p.peak_velocity()
        );
    }
}

/// Checks the move of `d` under `l`: ends at rest exactly at the target, u, u̇ (and ü with a
/// jerk limit) continuous at every segment boundary, no limit exceeded, and one limit active.
fn check_move(d: f64, l: &DriveLimits) -> Result<(), TestCaseError> {
    let p = Limits::new(d, *l).unwrap();
    let tm = p.move_time();
    let r = reference_move_time(d, l);
    prop_assert!(rel(tm, r) < 1e-9, "t_m {} vs reference {}", tm, r);
    let motion = Motion::new(0.25, 0.25 + d, Arc::new(p.clone()));
    let end = motion.at(tm);
    prop_assert_eq!((end.velocity, end.acceleration), (0.0, 0.0));
    prop_assert!((end.position - (0.25 + d)).abs() <= 4.0 * f64::EPSILON * (0.25 + d));
    // Continuity across each boundary: the jump over ±δ is bounded by 2δ × the next
    // derivative's peak (+ rounding).
    let delta = 1e-9 * tm;
    let amax = l.max_acceleration.max(l.max_deceleration);
    for b in p.breakpoints() {
        let (u0, v0, a0) = p.unit_state(b - delta);
        let (u1, v1, a1) = p.unit_state(b + delta);
        let vscale = l.max_velocity / d;
        prop_assert!((u1 - u0).abs() <= 2.0 * delta * vscale * 1.01 + 1e-14);
        prop_assert!((v1 - v0).abs() <= 2.0 * delta * amax / d * 1.01 + 1e-13 * vscale);
        if let Some(j) = l.max_jerk {
            prop_assert!((a1 - a0).abs() <= 2.0 * delta * j / d * 1.01 + 1e-12 * amax / d);
        }
    }
    // Limits respected on a dense grid.
    for k in 0..=2000 {
        let s = motion.at(tm * k as f64 / 2000.0);
        prop_assert!(s.velocity.abs() <= l.max_velocity * (1.0 + 1e-12));
        prop_assert!(s.acceleration.abs() <= amax * (1.0 + 1e-12));
    }
    Ok(())
}

#[test]
fn moves_end_at_rest_at_the_target_and_are_continuous() {
    for (d, l) in [
        (10.0, lim(2.0, 1.0, 1.0, Some(1.0))),
        (7.03125, lim(100.0, 1.0, 2.0, Some(1.0))),
        (3.0, lim(10.0, 1.0, 2.0, None)),
        (1e-3, lim(3.0, 5.0, 2.0, Some(50.0))),
    ] {
        check_move(d, &l).unwrap();
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn durations_equal_the_reference_planner(
        d in 1e-3..100.0_f64, v in 0.05..5.0_f64, a in 0.05..10.0_f64, rb in 0.2..5.0_f64,
        j in prop::option::of(0.1..100.0_f64)) {
        check_move(d, &lim(v, a, a * rb, j))?;
    }
}

#[test]
fn a_limits_scenario_derives_its_move_time() {
    let text = "[beam]\nlength = 3.0\nelements = 20\nyoungs_modulus = 70e9\ndensity = 2700.0\n\
        area = 1.9e-3\nsecond_moment = 2.9e-6\n[load]\nmass = 5.0\nstart = 1.5\nstop = 0.0\n\
        [profile]\nkind = \"limits\"\nmax_velocity = 1.0\nmax_acceleration = 2.0\n\
        max_jerk = 8.0\nresidual_time = 0.1\n";
    let s: moving_mass::scenario::Scenario = toml::from_str(text).unwrap();
    let m = s.validate().unwrap();
    // 1.5 m, V reached (V/A + A/J = 0.75 s per phase, 0.75 m), cruise 0.75 s: 2.25 s.
    assert!(rel(m.move_time(), 2.25) < 1e-12, "{}", m.move_time());
    assert_eq!(m.motion().at(2.25).position, 0.0);
    assert!(m.motion().at(1.0).velocity < 0.0, "moves towards A");
    let summary = moving_mass::analysis::summarize(&m).unwrap();
    assert!(rel(summary.move_time_s, 2.25) < 1e-12);
    // A written scenario reads back the same.
    let again: moving_mass::scenario::Scenario =
        toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
    assert_eq!(again, s);
    // move_time is derived, so it is refused; a missing limit is named.
    let e = toml::from_str::<moving_mass::scenario::Scenario>(
        &text.replace("residual_time", "move_time = 2.0\nresidual_time"),
    )
    .unwrap_err();
    assert!(e.message().contains("profile.move_time"), "{e}");
    let e = toml::from_str::<moving_mass::scenario::Scenario>(
        &text.replace("max_velocity = 1.0\n", ""),
    )
    .unwrap()
    .validate()
    .unwrap_err();
    assert_eq!(e.field, "profile.max_velocity");
    let e = toml::from_str::<moving_mass::scenario::Scenario>(
        &text.replace("max_jerk = 8.0", "max_jerk = 1e12"),
    )
    .unwrap()
    .validate()
    .unwrap_err();
    assert_eq!(e.field, "profile.max_jerk");
}
