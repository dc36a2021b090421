//! Issue 14: the modal scheme against the continuous FE scheme at 400 elements on every
//! built-in example. Run with `--nocapture` for the accuracy table.
//!
//! Reference: the continuous scheme (the mass at its exact position on 400 Hermite elements,
//! converged in the mesh: Region-2 rms within 1 % from 50 elements, `tests/convergence.rs`),
//! computed here, in the test, at the same Δt = 1 ms as the modal run, so the comparison
//! isolates what the modal scheme adds: the truncation to the modes below its cut-off and the
//! static correction. Tolerance: 0.5 % on the Region-1 and Region-2 rms of the dynamic
//! deflection and of the acceleration at the sensor, the accuracy goal. The nodal
//! examples (example1, table2-*) are run with the same beam, load and profile in both schemes
//! at this step (their nodal-only `profile.residual_step` removed).

use moving_mass::analysis::{Summary, summarize};
use moving_mass::scenario::{Scenario, examples};

fn scenario(name: &str, scheme: &str, elements: u64) -> Scenario {
    let mut s: Scenario = examples::example(name).unwrap();
    s.beam.elements = elements;
    s.solver.scheme = Some(scheme.into());
    s.profile.residual_step = None;
    s.solver.time_step = Some(1e-3);
    s
}

fn run(s: &Scenario) -> Summary {
    summarize(&s.validate().unwrap()).unwrap()
}

const QUANTITIES: [&str; 4] = [
    "Region-1 rms dynamic deflection (m)",
    "Region-1 rms acceleration (m/s^2)",
    "Region-2 rms dynamic deflection (m)",
    "Region-2 rms acceleration (m/s^2)",
];

fn quantities(s: &Summary) -> [Option<f64>; 4] {
    [
        s.rms.motion.dynamic_deflection_m,
        s.rms.motion.acceleration_m_s2,
        s.rms.residual.dynamic_deflection_m,
        s.rms.residual.acceleration_m_s2,
    ]
}

#[test]
fn modal_matches_continuous_400_within_half_percent_on_every_example() {
    let mut worst: f64 = 0.0;
    println!("| example | quantity | modal | continuous-400 | rel. diff | modes |");
    println!("|---|---|---|---|---|---|");
    for e in examples::EXAMPLES {
        let modal_scenario = scenario(e.name, "modal", 400);
        if let Err(err) = modal_scenario.validate() {
            // several axles, camber or a payload: refused by the modal scheme (tested below)
            assert!(
                ["load.axles", "beam.camber", "payload"].contains(&err.field.as_str()),
                "{err}"
            );
            println!(
                "| {} | (refused by the modal scheme: {}) | | | | |",
                e.name, err.field
            );
            continue;
        }
        let reference = run(&scenario(e.name, "continuous", 400));
        let modal = run(&modal_scenario);
        let k = modal
            .modes_used
            .expect("the modal scheme reports its modes");
        assert_eq!(reference.modes_used, None);
        assert_eq!(modal.scheme, "modal");
        // at rest the static correction makes the deflection the exact FE static one
        let d0 = (modal.initial_deflection_m / reference.initial_deflection_m - 1.0).abs();
        assert!(d0 < 1e-9, "{}: initial deflection off by {d0:e}", e.name);
        // f_1m of the modal model (kept modes + static flexibility of the rest) against the
        // FE eigensolution: the truncation error is O((λ/ω_K²)²) of the flexibility share;
        // 1e-9 is the FE eigensolver's own accuracy on 400 elements (module docs of `modal`:
        // 2e-10 at 200)
        let df = modal.f1_stop_hz.unwrap() / reference.f1_stop_hz.unwrap() - 1.0;
        println!(
            "{}: f_1m modal {} Hz, FE {} Hz, rel. diff {df:+.2e}",
            e.name,
            modal.f1_stop_hz.unwrap(),
            reference.f1_stop_hz.unwrap()
        );
        assert!(df.abs() < 1e-9, "{}: f_1m off by {df:e}", e.name);
        for ((name, m), c) in QUANTITIES
            .iter()
            .zip(quantities(&modal))
            .zip(quantities(&reference))
        {
            let (Some(m), Some(c)) = (m, c) else {
                assert_eq!(m, c, "{}: {name} present in one scheme only", e.name);
                continue;
            };
            let rel = m / c - 1.0;
            println!(
                "| {} | {name} | {m:.6e} | {c:.6e} | {rel:+.2e} | {k} |",
                e.name
            );
            assert!(rel.abs() <= 5e-3, "{}: {name}: {m} vs {c}", e.name);
            worst = worst.max(rel.abs());
        }
    }
    println!("largest relative difference {worst:.2e}");
}

/// `solver.modes` overrides the cut-off and is reported; fewer modes than the default are
/// measurably worse on the case the cut-off was chosen on (midspan-stop, Region-2), so the
/// comparison above is not insensitive to the truncation.
#[test]
fn fewer_modes_are_worse_and_reported() {
    let reference = run(&scenario("midspan-stop", "continuous", 400));
    let mut s = scenario("midspan-stop", "modal", 400);
    s.solver.modes = Some(8);
    let few = run(&s);
    assert_eq!(few.modes_used, Some(8));
    let c = reference.rms.residual.dynamic_deflection_m.unwrap();
    let rel = few.rms.residual.dynamic_deflection_m.unwrap() / c - 1.0;
    println!("midspan-stop, 8 modes: Region-2 rms dynamic deflection off by {rel:+.2e}");
    assert!(rel.abs() > 5e-3, "{rel}");
}

/// What the modal scheme does not carry (yet) is refused on the key that asks for it: several
/// axles (`bridge-two-axle`) and a cambered beam.
#[test]
fn several_axles_and_camber_are_refused() {
    let mut s: Scenario = examples::example("bridge-two-axle").unwrap();
    s.solver.scheme = Some("modal".into());
    s.profile.residual_step = None;
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "load.axles", "{e}");
    let mut s = scenario("midspan-stop", "modal", 20);
    s.beam.camber = Some("self-weight".into());
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "beam.camber", "{e}");
    assert!(!e.to_string().contains('\n'));
}
