//! Per-step cost of a hanging payload (issue 12): `cargo bench -p moving-mass --bench
//! payload`. A plain main: `crane-payload` (8 000 steps, rigid rope; and with an elastic rope,
//! k = 8e6 N/m) against the same run without `[payload]`, at 32 (the example's mesh) and 2 000
//! elements; the stepping alone (`integrate::run`, no modal analysis), median of up to 15
//! runs after a warm-up. The goal: within 20 % of the run without payload.

mod common;

use common::time_steps;

fn main() {
    let base = moving_mass::scenario::examples::example("crane-payload").expect("example");
    for elements in [32, 2000] {
        let mut with = base.clone();
        with.beam.elements = elements;
        let mut elastic = with.clone();
        elastic.payload.as_mut().unwrap().rope_stiffness = Some(8e6);
        let mut without = with.clone();
        without.payload = None;
        let (steps, bare) = time_steps(&without);
        for (label, s) in [("rigid rope", &with), ("elastic rope", &elastic)] {
            let (_, t) = time_steps(s);
            println!(
                "{elements:>5} elements {steps} steps: without payload {:.3} µs/step, {label} {:.3} µs/step ({:+.1} %)",
                bare * 1e6,
                t * 1e6,
                (t / bare - 1.0) * 100.0
            );
        }
    }
}
