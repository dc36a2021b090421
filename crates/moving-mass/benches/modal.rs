//! Timing of the modal frequency sweep: the Example-1 beam at 2 000 elements, the 70 kg mass
//! (continuous placement) at 101 evenly spread positions, the lowest 3 modes at each.
//!
//! A plain timing program (`harness = false`): `cargo bench -p moving-mass --bench modal`
//! prints the best and median wall time of the whole sweep on the default rayon pool (all
//! cores) and on a one-thread pool.

use std::time::{Duration, Instant};

use moving_mass::modal;
use moving_mass::model::Model;
use moving_mass::scenario::{BeamSection, LoadSection, ProfileSection, ProfileSpec, Scenario};

const ELEMENTS: u64 = 2000;
const POSITIONS: usize = 101;
const MODES: usize = 3;
const REPEATS: usize = 7;

fn model() -> Model {
    Scenario {
        beam: BeamSection {
            length: 10.0,
            elements: ELEMENTS,
            youngs_modulus: 206.8e9,
            density: 7820.0,
            area: 0.007646 * 0.11774,
            second_moment: 1.04e-6,
            ..Default::default()
        },
        load: LoadSection {
            mass: Some(70.0),
            start: Some(0.0),
            stop: Some(10.0),
            gravity: None,
            model: None,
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
        ..Default::default()
    }
    .validate()
    .expect("valid scenario")
}

fn time_sweep(
    model: &Model,
    positions: &[f64],
) -> (Duration, Duration, Vec<(f64, Vec<modal::Mode>)>) {
    let mut times = Vec::with_capacity(REPEATS);
    let mut last = None;
    for _ in 0..REPEATS {
        let t = Instant::now();
        let r = modal::frequency_sweep(model, positions, MODES).expect("sweep");
        times.push(t.elapsed());
        if let Some(prev) = &last {
            assert_eq!(prev, &r, "sweep is not reproducible");
        }
        last = Some(r);
    }
    times.sort();
    (times[0], times[REPEATS / 2], last.unwrap())
}

fn main() {
    let model = model();
    let positions: Vec<f64> = (0..POSITIONS)
        .map(|i| 10.0 * i as f64 / (POSITIONS - 1) as f64)
        .collect();
    let threads = rayon::current_num_threads();
    let (best, median, result) = time_sweep(&model, &positions);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (best1, median1, result1) = one.install(|| time_sweep(&model, &positions));
    assert_eq!(result, result1, "thread count changed the result");

    println!(
        "modal sweep: n_fe = {ELEMENTS}, {POSITIONS} positions, {MODES} modes, continuous placement"
    );
    println!(
        "  {threads} threads: best {:.1} ms, median {:.1} ms ({:.2} ms per position)",
        best.as_secs_f64() * 1e3,
        median.as_secs_f64() * 1e3,
        best.as_secs_f64() * 1e3 / POSITIONS as f64
    );
    println!(
        "  1 thread:  best {:.1} ms, median {:.1} ms",
        best1.as_secs_f64() * 1e3,
        median1.as_secs_f64() * 1e3
    );
    let f1: Vec<f64> = result.iter().map(|(_, m)| m[0].frequency_hz).collect();
    let (lo, hi) = f1
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &f| (a.min(f), b.max(f)));
    println!(
        "  f1 ranges over [{lo:.5}, {hi:.5}] Hz (mid-span {:.5} Hz)",
        f1[POSITIONS / 2]
    );
}
