//! Timing of one `tune` run on the paper's case: `scenarios/midspan-stop.toml` (L = 10 m,
//! 70 kg stopping at mid-span, t_m = 3 s, t_r = 2 s, continuous model, 100 elements,
//! Δt = 1 ms), all kinds, default options — exactly what `moving-mass tune --example
//! midspan-stop` computes (without writing files or plots).
//!
//! A plain timing program (`harness = false`): `cargo bench -p moving-mass --bench tune`
//! prints the wall time of each of `REPEATS` runs on the default rayon pool (all cores, or
//! `RAYON_NUM_THREADS`), the number of simulations and the time of one simulation alone.

use std::time::Instant;

use moving_mass::analysis::summarize;
use moving_mass::design as tune;
use moving_mass::scenario::Scenario;

const REPEATS: usize = 3;

fn main() {
    let text = include_str!("../../../scenarios/midspan-stop.toml");
    let scenario: Scenario = toml::from_str(text).expect("midspan-stop.toml");
    if std::env::args().any(|a| a == "--test") {
        return;
    }
    bench(scenario.clone(), "continuous");
    // issue 14: the same search in the modal scheme (`tune --scheme modal`), goal < 1 s
    let mut modal = scenario;
    modal.solver.scheme = Some("modal".into());
    bench(modal, "modal");
}

fn bench(scenario: Scenario, scheme: &str) {
    let model = scenario.validate().expect("valid scenario");
    let t = Instant::now();
    let n = 20;
    for _ in 0..n {
        std::hint::black_box(summarize(&model).expect("simulation"));
    }
    let one = t.elapsed().as_secs_f64() / n as f64;
    println!(
        "tune bench: paper's case (midspan-stop), {scheme} scheme, {} rayon threads; one simulation {:.2} ms; load {}",
        rayon::current_num_threads(),
        one * 1e3,
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
    let opts = tune::Options::default();
    let mut times = Vec::new();
    for k in 0..REPEATS {
        let t = Instant::now();
        let r = tune::tune(&scenario, &opts, &|_| {}).expect("tune");
        let s = t.elapsed().as_secs_f64();
        times.push(s);
        let best = &r.rows[r.recommended.expect("a recommendation")];
        println!(
            "  run {}: {s:.2} s wall, {} simulations ({:.1} sequential-equivalent s); recommended {} at {:.2} % reduction",
            k + 1,
            r.evaluations,
            r.evaluations as f64 * one,
            best.label,
            100.0 * best.reduction
        );
    }
    times.sort_by(f64::total_cmp);
    println!(
        "  best {:.2} s, median {:.2} s",
        times[0],
        times[times.len() / 2]
    );
}
