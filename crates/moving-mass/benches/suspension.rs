//! Per-step cost of suspended axles (issue 12): `cargo bench -p moving-mass --bench
//! suspension`. A plain main: `bridge-two-axle` (two axles driving on and off a 20 m deck)
//! against the same run with a suspension under each axle (k = 4e5 N/m, c = 1e4 N·s/m,
//! m_u = 500 kg of each 3.5 t), at 40 (the example's mesh) and 2 000 elements; the stepping
//! alone (`integrate::run`, no modal analysis), median of up to 15 runs after a warm-up. The
//! body is condensed into its contact's element block, so the goal is the same cost.

mod common;

use common::time_steps;
use moving_mass::scenario::SuspensionSection;

fn main() {
    let base = moving_mass::scenario::examples::example("bridge-two-axle").expect("example");
    for elements in [40, 2000] {
        let mut without = base.clone();
        without.beam.elements = elements;
        let mut with = without.clone();
        for axle in with.load.axles.as_mut().expect("two axles") {
            axle.mass -= 500.0;
            axle.suspension = Some(SuspensionSection {
                stiffness: 4e5,
                damping: 1e4,
                unsprung_mass: 500.0,
            });
        }
        let (steps, bare) = time_steps(&without);
        let (_, t) = time_steps(&with);
        println!(
            "{elements:>5} elements {steps} steps: rigid axles {:.3} µs/step, suspended axles {:.3} µs/step ({:+.1} %)",
            bare * 1e6,
            t * 1e6,
            (t / bare - 1.0) * 100.0
        );
    }
}
