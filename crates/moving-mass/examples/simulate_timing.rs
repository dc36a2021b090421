//! The library's own time for one simulation of a scenario file, the reference of the Python
//! overhead benchmark (`scripts/bench-python.sh`):
//!
//! ```sh
//! cargo run --release -p moving-mass --example simulate_timing -- scenarios/example1.toml [REPEATS]
//! ```
//!
//! Times validation plus [`moving_mass::analysis::simulate`] (what `moving_mass.simulate` runs),
//! after one warm-up run, and prints the median and the best wall time in seconds.

use std::hint::black_box;
use std::time::Instant;

use moving_mass::scenario::Scenario;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenarios/example1.toml".into());
    let repeats: usize = args
        .next()
        .map_or(51, |r| r.parse().expect("REPEATS: a count"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let scenario: Scenario = toml::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    let run = |s: &Scenario| {
        let model = s.validate().expect("a valid scenario");
        moving_mass::analysis::simulate(&model).expect("runs")
    };
    black_box(run(&scenario));
    let mut times: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            black_box(run(black_box(&scenario)));
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    println!(
        "median_s {:.6e} best_s {:.6e} runs {}",
        times[times.len() / 2],
        times[0],
        times.len()
    );
}
