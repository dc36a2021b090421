//! Timing of whole simulations (issue 5's benchmark): `cargo bench -p moving-mass --bench
//! simulate`. A plain main: each case is run up to `REPEATS` times (at least 3, and no more
//! than fit in about 2 s) after a warm-up, and the median wall time is printed, with the time
//! per step.
//!
//! Cases: Example-1 in the continuous scheme (`scenarios/example1-continuous.toml`,
//! Δt = 1e-3 s, 3 000 steps) at 200 and 2 000 elements, and the paper's nodal Example-1
//! (`scenarios/example1.toml`, one step per element) at 200, 2 000 and 20 000 elements. 20 000
//! is beyond `MAX_ELEMENTS` (5 000): that case times the cost per step only; its numbers are not
//! accurate in double precision.
//! Structures (issue 11): `gantry-cantilever` (clamped-free, a tip point mass; 5 000 steps) and
//! `runway-two-span` (an intermediate support, added mass; 5 000 steps) at 200 and 2 000
//! elements: supports, point masses and springs are diagonal, so the per step per element cost
//! must match the simple span's.
//! OpenSees takes 2-3 s for the 3 000-step run; the goal is ≥ 100× faster.
//!
//! The modal scheme (issue 14) runs the same Example-1 cases at 200 and 2 000 elements, and
//! `bridge-two-axle` (two axles, off-beam travel, camber) at 200 and 2 000 in both schemes, and
//! `midspan-stop` at 100 elements in both the continuous and the modal scheme gives the
//! speed-up of the modal scheme (goal ≥ 20×). `cargo bench --bench simulate -- modal` (or
//! `continuous`) times midspan-stop alone, for a profiler.

use std::hint::black_box;
use std::time::{Duration, Instant};

use moving_mass::analysis::summarize;
use moving_mass::scenario::Scenario;

const REPEATS: usize = 15;

fn scenario(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    toml::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn bench(label: &str, name: &str, elements: u64) -> f64 {
    let mut s = scenario(name);
    if label == "modal" {
        s.solver.scheme = Some("modal".into());
    }
    s.beam.elements = elements.min(moving_mass::model::MAX_ELEMENTS as u64);
    let model = s.validate().expect("valid scenario");
    // Past MAX_ELEMENTS the scenario is refused (double precision no longer holds the static
    // solution: K's condition number grows as n_fe⁴); the model is then enlarged by hand
    // (through the unchecked escape hatch), for the cost per step only.
    let mut parts = model.into_parts();
    parts.beam.elements = elements as usize;
    let model = moving_mass::model::Model::from_parts_unchecked(parts);
    // Past the cap the modal analysis of the summary refuses the mesh: time the stepping alone.
    let oversize = elements as usize > moving_mass::model::MAX_ELEMENTS;
    let run = |m: &moving_mass::model::Model| -> usize {
        if oversize {
            let mut count = 0usize;
            moving_mass::integrate::run(m, &mut |_: &moving_mass::integrate::Sample| count += 1)
                .expect("runs")
                .steps
        } else {
            summarize(m).expect("runs").steps
        }
    };
    let t = Instant::now();
    let steps = run(&model); // warm-up
    let once = t.elapsed().as_secs_f64();
    let repeats = ((2.0 / once) as usize).clamp(3, REPEATS);
    let times: Vec<Duration> = (0..repeats)
        .map(|_| {
            let t = Instant::now();
            black_box(run(black_box(&model)));
            t.elapsed()
        })
        .collect();
    let m = median(times);
    println!(
        "{label:<12} {name:<20} {elements:>6} elements  {steps:>5} steps  total {:>9.3} ms  per step {:>7.3} µs  per step per element {:>6.1} ns",
        m.as_secs_f64() * 1e3,
        m.as_secs_f64() * 1e6 / steps as f64,
        m.as_secs_f64() * 1e9 / (steps as f64 * elements as f64)
    );
    m.as_secs_f64()
}

fn main() {
    // `cargo test --benches` runs bench targets with `--bench`-less args; keep it cheap then.
    if std::env::args().any(|a| a == "--test") {
        return;
    }
    if let Some(case) = std::env::args().skip(1).find(|a| !a.starts_with('-')) {
        // one case only, e.g. `-- modal` (for profiling)
        bench(&case, "midspan-stop", 100);
        return;
    }
    println!(
        "median of 3-{REPEATS} runs (analysis::summarize, matrices and grid included); load {}",
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
    for n in [200, 2_000] {
        bench("continuous", "example1-continuous", n);
        bench("modal", "example1-continuous", n);
    }
    for n in [200, 2_000, 20_000] {
        bench("nodal", "example1", n);
    }
    for n in [200, 2_000] {
        bench("cantilever", "gantry-cantilever", n);
    }
    for n in [200, 2_000] {
        bench("two-span", "runway-two-span", n);
    }
    // several contacts: two axles driving on and off a cambered deck (Woodbury corrections
    // in both schemes)
    for n in [200, 2_000] {
        bench("continuous", "bridge-two-axle", n);
        bench("modal", "bridge-two-axle", n);
    }
    // issue 14's goal: the modal scheme at least 20x faster than the continuous one on
    // midspan-stop at 100 elements (library time: summarize, f_1m included)
    let c = bench("continuous", "midspan-stop", 100);
    let m = bench("modal", "midspan-stop", 100);
    println!(
        "midspan-stop, 100 elements: modal {:.1}x faster than continuous",
        c / m
    );
}
