//! Issue 9 items 1 and 3: a run never returns a non-finite result and never panics on a
//! count that overflows. Validation refuses such inputs first (see the unit tests of
//! `scenario::validate`); here the models are built past it with the hidden
//! `Model::from_parts_unchecked`, to check the run's own guard.

mod common;

use std::sync::Arc;

use moving_mass::Error;
use moving_mass::analysis::{simulate, summarize};
use moving_mass::integrate::TimeGrid;
use moving_mass::model::{Model, ModelParts, Scheme};
use moving_mass::profile::{Motion, Trapezoidal};

/// The continuous Example-1 crossing of `common`, 20 elements, t_m = 1 s, t_r = 0.5 s,
/// Δt = 1 ms, with `edit` applied to its validated parts.
fn unchecked(edit: impl FnOnce(&mut ModelParts)) -> Model {
    let s = common::constant_speed_crossing(20, 70.0, 1.0, 0.5, "mass", 1e-3);
    let mut parts = s.validate().unwrap().into_parts();
    edit(&mut parts);
    Model::from_parts_unchecked(parts)
}

/// Asserts a numerical failure whose one-line message names `what` and a likely cause.
fn numerical(result: moving_mass::Result<impl std::fmt::Debug>, what: &str) -> Option<usize> {
    match result {
        Err(e @ Error::Numerical { .. }) => {
            let text = e.to_string();
            println!("{text}");
            assert!(text.starts_with("numerical failure: "), "{text}");
            assert!(
                text.contains(what) && text.contains("(likely cause: "),
                "{text}"
            );
            assert!(!text.contains('\n'), "{text}");
            let Error::Numerical { step, .. } = e else {
                unreachable!()
            };
            step
        }
        other => panic!("expected a numerical failure, got {other:?}"),
    }
}

#[test]
fn the_unchecked_base_model_runs_finite() {
    let s = summarize(&unchecked(|_| ())).unwrap();
    assert!(s.first_non_finite().is_none());
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

/// g = 1e200 m/s²: deflections near 1e198 m are finite, their squares are not; before the
/// fix the run succeeded with every rms `null` (NaN) in summary.json.
#[test]
fn an_overflowing_rms_is_a_numerical_failure() {
    let m = unchecked(|p| p.load.gravity = 1e200);
    assert_eq!(
        numerical(summarize(&m), "rms.motion.dynamic_deflection_m"),
        None
    );
    assert_eq!(numerical(simulate(&m), "is not finite"), None);
}

/// g = 1e306 m/s²: the response itself overflows, and the run stops at the first such sample.
#[test]
fn a_non_finite_sample_stops_the_run() {
    let m = unchecked(|p| p.load.gravity = 1e306);
    let step = numerical(summarize(&m), "is not finite at t = ");
    assert!(step.is_some());
}

/// t_a = 5e-324 s (a denormal): 1/t_a overflows and the mass's acceleration is infinite.
/// Before the fix the run succeeded with NaN in timeseries.csv.
#[test]
fn a_denormal_corner_time_is_a_numerical_failure() {
    let m = unchecked(|p| {
        let shape = Trapezoidal {
            move_time: 1.0,
            accel_time: 5e-324,
            decel_time: 0.2,
        };
        p.motion = Motion::new(p.load.start, p.load.stop, Arc::new(shape));
    });
    numerical(simulate(&m), "is not finite at t = 0 s (step 0)");
}

/// Issue 9 item 1: Δt_r = 1e-20 s over t_r = 1 s is 1e20 steps, more than a usize holds;
/// before the fix `TimeGrid::of` panicked with "capacity overflow".
#[test]
fn an_overflowing_step_count_is_an_error_not_a_panic() {
    let m = unchecked(|p| {
        p.scheme = Scheme::Nodal {
            residual_step: 1e-20,
        };
        p.residual_time = 1.0;
    });
    match TimeGrid::of(&m) {
        Err(Error::Input(e)) => assert_eq!(e.field, "profile.residual_step", "{e}"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(simulate(&m), Err(Error::Input(_))));
    let m = unchecked(|p| {
        p.scheme = Scheme::Continuous {
            time_step: 5e-324,
            basis: moving_mass::model::TimeStepBasis::User,
        }
    });
    match summarize(&m) {
        Err(Error::Input(e)) => assert_eq!(e.field, "solver.time_step", "{e}"),
        other => panic!("{other:?}"),
    }
}

/// Units sanity: E in GPa, ρ in g/cm³, or a sag beyond L/50 draw one-line warnings.
#[test]
fn units_warnings_name_the_key_and_the_likely_unit() {
    let warned = |edit: &dyn Fn(&mut moving_mass::scenario::Scenario)| {
        let mut s = common::constant_speed_crossing(20, 70.0, 1.0, 0.5, "mass", 1e-3);
        edit(&mut s);
        s.validate().unwrap().warnings()
    };
    let w = warned(&|s| s.beam.youngs_modulus = 210.0);
    println!("{w:?}");
    assert!(
        w[0].starts_with("beam.youngs_modulus = 210 Pa is unusual for a beam (1e8 to 1e13 Pa)"),
        "{w:?}"
    );
    assert!(
        w[0].ends_with("did you mean 210e9 (given in GPa)?"),
        "{w:?}"
    );
    // 210 Pa also sags the beam by far more than L/50
    assert!(w[1].contains("exceeds L/50 = 0.2 m"), "{w:?}");
    let w = warned(&|s| s.beam.youngs_modulus = 210e3);
    assert!(
        w[0].ends_with("did you mean 2.1e11 (given in MPa or N/mm^2)?"),
        "{w:?}"
    );
    let w = warned(&|s| s.beam.density = 7.82);
    println!("{w:?}");
    assert_eq!(
        w,
        [
            "beam.density = 7.82 kg/m^3 is unusual for a beam (100 to 3e4 kg/m^3): did you mean 7.82e3 (given in g/cm^3 or t/m^3)?"
        ]
    );
    let w = warned(&|s| s.beam.second_moment = 1e-9);
    println!("{w:?}");
    assert_eq!(w.len(), 1);
    assert!(w[0].starts_with("static deflection up to 112.6"), "{w:?}");
    assert!(warned(&|_| ()).is_empty());
}

/// A band solve that breaks down carries its row: a 1 µm beam with the smallest E, ρ, A and I
/// allowed under 1e7 kg passes validation, but the mass matrix's pivots vanish beside the mass.
#[test]
fn a_singular_solve_carries_the_band_row() {
    use moving_mass::scenario::*;
    let s = Scenario {
        beam: BeamSection {
            length: 1e-6,
            elements: 5000,
            youngs_modulus: 1.0,
            density: 0.1,
            area: 1e-14,
            second_moment: 1e-30,
            ..Default::default()
        },
        load: LoadSection {
            mass: Some(1e7),
            start: Some(0.0),
            stop: Some(1e-6),
            gravity: Some(100.0),
            model: None,
            axles: None,
            suspension: None,
        },
        profile: common::constant_speed_crossing(20, 70.0, 1e-6, 0.0, "mass", 1e-3).profile,
        ..Default::default()
    };
    let e = summarize(&s.validate().unwrap()).unwrap_err();
    println!("{e}");
    match &e {
        Error::Numerical { row, message, .. } => {
            assert!(row.is_some(), "{e:?}");
            assert!(message.contains("pivot at row"), "{e}");
        }
        other => panic!("{other:?}"),
    }
}
