//! The timing harness of the per-step cost benches (`payload`, `suspension`): the stepping
//! alone (`integrate::run`, no modal analysis), median of up to 15 runs after a warm-up.

use std::hint::black_box;
use std::time::{Duration, Instant};

use moving_mass::scenario::Scenario;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// Validates `s` and times its stepping: (time steps, median seconds per step). The number of
/// timed runs fills about 2 s (3 to 15).
pub fn time_steps(s: &Scenario) -> (usize, f64) {
    let model = s.validate().expect("valid scenario");
    let run = || {
        moving_mass::integrate::run(
            black_box(&model),
            &mut |_: &moving_mass::integrate::Sample| {},
        )
        .expect("runs")
        .steps
    };
    let t = Instant::now();
    let steps = run();
    let once = t.elapsed().as_secs_f64();
    let repeats = ((2.0 / once) as usize).clamp(3, 15);
    let times: Vec<Duration> = (0..repeats)
        .map(|_| {
            let t = Instant::now();
            black_box(run());
            t.elapsed()
        })
        .collect();
    (steps, median(times).as_secs_f64() / steps as f64)
}
