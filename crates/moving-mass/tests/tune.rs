//! `design` (tune): the stop mode, the searches, the robustness band and the recommendation.
//!
//! The paper's case (L = 10 m, stop at mid-span, t_m = 3 s) runs here on a coarser model
//! (50 elements, Δt = 2 ms) to keep the suite quick; the full model (100 elements, 1 ms) is
//! run by the command-line test `crates/moving-mass-cli/tests/tune.rs` and by the benchmark.

mod common;

use moving_mass::analysis::{simulate, summarize};
use moving_mass::design::{self as tune, Options, Report, Role};
use moving_mass::profile::{ProfileKind as Kind, ProfileSpec};
use moving_mass::scenario::Scenario;

/// The paper's case on a coarser mesh and step.
fn coarse() -> Scenario {
    let mut s = common::scenario("midspan-stop");
    s.beam.elements = 50;
    s.solver.time_step = Some(2e-3);
    s
}

fn quiet(_: tune::Event) {}

fn row<'a>(r: &'a Report, label: &str) -> &'a tune::Row {
    r.rows.iter().find(|x| x.label == label).unwrap()
}

#[test]
fn stop_mode_matches_the_exact_point_mass_frequency() {
    // paper-notes: 70 kg at mid-span of the Example-1 beam, f1 = 1.58297 Hz (exact equation).
    let m = common::model("midspan-stop");
    let mode = tune::stop_mode(&m).unwrap();
    assert!(
        (mode.frequency_hz - 1.58297).abs() < 2e-5,
        "{}",
        mode.frequency_hz
    );
    assert!((mode.period_s - 0.6317).abs() < 1e-4);
    assert_eq!(mode.damping_ratio, 0.0);
    // A moving force adds no inertia: the bare beam, f1 = (π/2L²)√(EI/ρA) = 2.74555 Hz.
    let mut s = common::scenario("midspan-stop");
    s.load.model = Some("force".into());
    let f = tune::stop_mode(&s.validate().unwrap())
        .unwrap()
        .frequency_hz;
    assert!((f - 2.74555).abs() < 1e-4, "{f}");
    // Rayleigh damping gives the modal ratio ζ = η/(2ω) + βω/2.
    let mut s = common::scenario("midspan-stop");
    s.damping.mass_coefficient = 0.2;
    let mode = tune::stop_mode(&s.validate().unwrap()).unwrap();
    let w = 2.0 * std::f64::consts::PI * mode.frequency_hz;
    assert!((mode.damping_ratio - 0.1 / w).abs() < 1e-15);
}

#[test]
fn paper_case_recommendation_beats_the_rule_and_the_unshaped_move() {
    let r = tune::tune(&coarse(), &Options::default(), &quiet).unwrap();
    let best = &r.rows[r.recommended.unwrap()];
    let unshaped = row(&r, "unshaped");
    let rule = row(&r, "rule");
    assert_eq!(unshaped.role, Role::Unshaped);
    assert!(matches!(best.role, Role::Searched(_)));
    assert!(best.reduction >= 0.9, "{}", best.reduction);
    assert!(best.residual_rms() <= 0.1 * unshaped.residual_rms());
    assert!(best.residual_rms() < rule.residual_rms());
    // The searched trapezoid is at least as good as the rule (a trapezoid with t_a = t_d too).
    assert!(row(&r, "trapezoidal").residual_rms() <= rule.residual_rms());
    // One row per searched kind (shaped: one per shaper), references first.
    let labels: Vec<&str> = r.rows.iter().map(|x| x.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "unshaped",
            "rule",
            "trapezoidal",
            "s-curve",
            "shaped-zv",
            "shaped-zvd",
            "shaped-ei",
            "cycloidal"
        ]
    );
    // The rule: t_a = t_d = T_1m, not capped at t_m = 3 s.
    assert!(!r.rule.capped);
    assert_eq!(r.rule.accel_time, r.stop_mode.period_s);
    // The unshaped move has unbounded acceleration; the others a finite peak.
    assert_eq!(unshaped.peak_acceleration_m_s2, None);
    assert!(rule.peak_acceleration_m_s2.unwrap() > 0.0);
    // Every row's numbers are exactly those of simulating its scenario.
    for x in &r.rows {
        let s = simulate(&x.scenario.validate().unwrap()).unwrap().summary;
        assert_eq!(s.rms, x.rms, "{}", x.label);
    }
    // Robustness band: nominal + 5 payload factors (1.0 once) + 2 stop shifts.
    assert_eq!(r.cases.len(), 7);
    assert_eq!(r.cases[0].payload_factor, 1.0);
    let stops: Vec<f64> = r.cases.iter().map(|c| c.stop_m).collect();
    assert!(stops.contains(&4.75) && stops.contains(&5.25), "{stops:?}");
    for x in &r.rows {
        let band = &x.robustness;
        assert_eq!(band.cases.len(), 7);
        assert_eq!(band.cases[0].reduction, x.reduction);
        assert!(band.worst_reduction <= x.reduction);
        let min = band
            .cases
            .iter()
            .map(|c| c.reduction)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(band.worst_reduction, min);
    }
    // The unshaped row is its own reference in every case.
    assert!(unshaped.robustness.cases.iter().all(|c| c.reduction == 0.0));
    // Shapers are designed at f_1m and stay frozen there in the perturbed cases.
    for label in ["shaped-zv", "shaped-zvd", "shaped-ei"] {
        let ProfileSpec::Shaped {
            shaper_frequency,
            shaper_damping,
            ..
        } = row(&r, label).scenario.profile.spec
        else {
            panic!("{label} is not shaped")
        };
        assert_eq!(shaper_frequency, Some(r.stop_mode.frequency_hz));
        assert_eq!(shaper_damping, Some(0.0));
    }
}

#[test]
fn search_is_independent_of_the_thread_count() {
    let opts = Options {
        kinds: vec![Kind::Trapezoidal, Kind::SCurve],
        ..Options::default()
    };
    let mut s = coarse();
    s.beam.elements = 20;
    s.solver.time_step = Some(5e-3);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let r = pool.install(|| tune::tune(&s, &opts, &quiet)).unwrap();
        serde_json::to_string(&r).unwrap()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

#[test]
fn rule_is_capped_when_twice_t1m_exceeds_the_move_time() {
    let mut s = coarse();
    s.beam.elements = 20;
    s.solver.time_step = Some(5e-3);
    let opts = Options {
        move_time: Some(1.0),
        kinds: vec![Kind::Cycloidal],
        ..Options::default()
    };
    let r = tune::tune(&s, &opts, &quiet).unwrap();
    assert!(r.skipped.is_empty());
    assert!(r.rule.capped);
    assert_eq!(r.rule.accel_time, 0.5);
    assert_eq!(r.move_time_s, 1.0);
    assert_eq!(
        row(&r, "rule").scenario.profile.spec,
        ProfileSpec::Trapezoidal {
            move_time: Some(1.0),
            accel_time: Some(0.5),
            decel_time: Some(0.5),
        }
    );
    assert_eq!(r.recommended, Some(2));
}

#[test]
fn shapers_longer_than_the_move_are_skipped() {
    let mut s = coarse();
    s.beam.elements = 20;
    s.solver.time_step = Some(5e-3);
    // T_1m = 0.632 s: ZV lasts T/2 and fits in 0.5 s, ZVD and EI (about T) do not.
    let opts = Options {
        move_time: Some(0.5),
        kinds: vec![Kind::Shaped],
        ..Options::default()
    };
    let r = tune::tune(&s, &opts, &quiet).unwrap();
    let labels: Vec<&str> = r.rows.iter().map(|x| x.label.as_str()).collect();
    assert_eq!(labels, ["unshaped", "rule", "shaped-zv"]);
    assert_eq!(r.skipped.len(), 2, "{:?}", r.skipped);
    assert!(r.skipped[0].starts_with("shaped-zvd: the shaper lasts"));
}

#[test]
fn max_residual_finds_a_feasible_shortest_move() {
    let mut s = coarse();
    s.beam.elements = 20;
    s.solver.time_step = Some(5e-3);
    let opts = Options {
        kinds: vec![Kind::Trapezoidal, Kind::Cycloidal],
        max_residual: Some(5e-5),
        ..Options::default()
    };
    let r = tune::tune(&s, &opts, &quiet).unwrap();
    let tune::Objective::ShortestMoveTime { range_s, .. } = r.objective else {
        panic!("objective")
    };
    assert!((range_s.0 - 0.6).abs() < 1e-12 && (range_s.1 - 9.0).abs() < 1e-12);
    let best = &r.rows[r.recommended.unwrap()];
    assert!(best.feasible && best.residual_rms() <= 5e-5);
    assert!(best.move_time_s >= range_s.0 && best.move_time_s <= range_s.1);
    // The numbers are those of its scenario, at its own move time.
    let sum = summarize(&best.scenario.validate().unwrap()).unwrap();
    assert_eq!(sum.rms, best.rms);
    assert_eq!(sum.move_time_s, best.move_time_s);
    // Feasible rows meet the bound; the others are flagged.
    for x in &r.rows {
        assert_eq!(x.feasible, x.residual_rms() <= 5e-5, "{}", x.label);
    }
}

#[test]
fn bad_options_and_scenarios_name_the_field() {
    let s = coarse();
    let cases: Vec<(Options, &str)> = vec![
        (
            Options {
                move_time: Some(0.0),
                ..Options::default()
            },
            "move_time",
        ),
        (
            Options {
                kinds: vec![],
                ..Options::default()
            },
            "kinds",
        ),
        (
            Options {
                payload_range: (1.2, 0.8),
                ..Options::default()
            },
            "payload_range",
        ),
        (
            Options {
                max_residual: Some(-1e-3),
                ..Options::default()
            },
            "max_residual",
        ),
    ];
    for (o, field) in cases {
        match tune::tune(&s, &o, &quiet) {
            Err(moving_mass::Error::Input(e)) => assert_eq!(e.field, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    let mut no_residual = coarse();
    no_residual.profile.residual_time = None;
    match tune::tune(&no_residual, &Options::default(), &quiet) {
        Err(moving_mass::Error::Input(e)) => assert_eq!(e.field, "profile.residual_time"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_cancelled_tune_stops_and_an_uncancelled_one_equals_tune() {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let mut s = coarse();
    s.beam.elements = 10;
    let opts = Options {
        kinds: vec![Kind::Trapezoidal],
        ..Options::default()
    };
    // Set before the start: not one simulation runs.
    let runs = AtomicUsize::new(0);
    let count = |e: tune::Event| {
        if let tune::Event::Simulated(_) = e {
            runs.fetch_add(1, Ordering::Relaxed);
        }
    };
    let stopped = tune::tune_cancellable(&s, &opts, &count, &AtomicBool::new(true)).unwrap();
    assert!(stopped.is_none());
    assert_eq!(runs.load(Ordering::Relaxed), 0);
    // Set by the observer after the 5th simulation: at most the ones already started finish.
    let cancel = AtomicBool::new(false);
    let runs = AtomicUsize::new(0);
    let stop_at_5 = |e: tune::Event| {
        if let tune::Event::Simulated(_) = e {
            if runs.fetch_add(1, Ordering::Relaxed) + 1 == 5 {
                cancel.store(true, Ordering::Relaxed);
            }
        }
    };
    assert!(
        tune::tune_cancellable(&s, &opts, &stop_at_5, &cancel)
            .unwrap()
            .is_none()
    );
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert!(runs.load(Ordering::Relaxed) < 5 + workers);
    // Never set: the same report as tune.
    let full = tune::tune(&s, &opts, &quiet).unwrap();
    let same = tune::tune_cancellable(&s, &opts, &quiet, &AtomicBool::new(false)).unwrap();
    let json = |r: &Report| serde_json::to_string(r).unwrap();
    assert_eq!(json(&same.expect("not cancelled")), json(&full));
}

/// With drive limits: the baselines are in the table, the time-optimal row has the closed-form
/// move time, its shaped versions last exactly one shaper longer and stay within the limits
/// (a convex combination of copies of the time-optimal move), and nothing outside the limits
/// is recommended. The paper's 5 m move under V = 2.5 m/s, A = 2 m/s², J = 4 m/s³: A²/J = 1 <
/// V, so each phase lasts V/A + A/J = 1.75 s over 2.1875 m, then 0.625 m of cruise, 0.25 s:
/// t_m = 3.75 s.
#[test]
fn drive_limits_add_the_time_optimal_baselines() {
    let mut s = coarse();
    s.beam.elements = 20;
    s.solver.time_step = Some(5e-3);
    let drive = moving_mass::profile::DriveLimits {
        max_velocity: 2.5,
        max_acceleration: 2.0,
        max_deceleration: 2.0,
        max_jerk: Some(4.0),
    };
    // t_m = 4 s (the scenario's 3 s is shorter than the time-optimal 3.75 s: nothing
    // searched would be admissible). A trapezoid has infinite jerk: with a jerk limit its
    // space is empty and the row is skipped with the reason.
    let o = Options {
        move_time: Some(4.0),
        kinds: vec![Kind::Trapezoidal, Kind::SCurve],
        payload_cases: 1,
        payload_range: (1.0, 1.0),
        stop_shift: 0.0,
        drive: Some(drive),
        ..Options::default()
    };
    let r = tune::tune(&s, &o, &quiet).unwrap();
    let labels: Vec<&str> = r.rows.iter().map(|x| x.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "unshaped",
            "rule",
            "as-given",
            "time-optimal",
            "time-optimal+zv",
            "time-optimal+zvd",
            "time-optimal+ei",
            "s-curve"
        ]
    );
    assert!(
        r.skipped
            .iter()
            .any(|n| n.starts_with("trapezoidal: no design within the drive's limits")),
        "{:?}",
        r.skipped
    );
    // The searched row keeps within the limits backed off by the margin.
    let sc = row(&r, "s-curve");
    let k = 1.0 - tune::bounds::DRIVE_MARGIN;
    assert!(sc.peak_velocity_m_s <= 2.5 * k * (1.0 + 1e-9));
    assert!(sc.peak_acceleration_m_s2.unwrap() <= 2.0 * k * (1.0 + 1e-9));
    assert!(sc.peak_jerk_m_s3.unwrap() <= 4.0 * k * (1.0 + 1e-9));
    let t_opt = row(&r, "time-optimal");
    println!(
        "time-optimal t_m = {} s (closed form 3.75 s)",
        t_opt.move_time_s
    );
    assert!((t_opt.move_time_s - 3.75).abs() < 1e-12);
    assert_eq!(t_opt.role, Role::Baseline);
    assert_eq!(t_opt.reduction_vs_time_optimal, Some(0.0));
    assert_eq!(t_opt.within_drive, Some(true));
    assert!((t_opt.peak_jerk_m_s3.unwrap() - 4.0).abs() < 1e-9);
    let f = r.stop_mode.frequency_hz;
    for (label, shaper) in [
        (
            "time-optimal+zv",
            moving_mass::profile::Shaper::zv(f, 0.0).unwrap(),
        ),
        (
            "time-optimal+zvd",
            moving_mass::profile::Shaper::zvd(f, 0.0).unwrap(),
        ),
    ] {
        let x = row(&r, label);
        assert!(
            (x.move_time_s - 3.75 - shaper.duration()).abs() < 1e-9,
            "{label}"
        );
        assert_eq!(x.within_drive, Some(true), "{label}");
        assert!(x.peak_velocity_m_s <= 2.5 * (1.0 + 1e-9));
        assert!(x.peak_acceleration_m_s2.unwrap() <= 2.0 * (1.0 + 1e-9));
    }
    // The as-given trapezoid (t_a = t_d = 0.3 s over 5 m in 3 s: 1.852 m/s, 6.2 m/s², jumps)
    // exceeds the drive, and so does the unshaped move; neither is recommended.
    assert_eq!(row(&r, "as-given").within_drive, Some(false));
    assert_eq!(row(&r, "unshaped").within_drive, Some(false));
    if let Some(i) = r.recommended {
        assert_eq!(r.rows[i].within_drive, Some(true));
    }
}
