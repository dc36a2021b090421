//! Turning a [`Scenario`] into a [`Model`]: every range check happens here, once, one short
//! function per section (`beam`, `load`, `damping`, `solver`, `output`; the profile
//! in `profile`). The first problem found is returned as an [`InputError`] naming the scenario
//! key and the allowed range.

mod beam;
mod damping;
mod load;
mod output;
mod profile;
mod solver;

use crate::error::InputError;
use crate::model::Model;
use crate::scenario::Scenario;

/// Default g, m/s².
pub const DEFAULT_GRAVITY: f64 = 9.81;
/// Default Newmark amplitude decay factor (the paper's).
pub const DEFAULT_GAMMA: f64 = 0.005;
/// Default Δt_r of the nodal scheme, s (the paper's Table 2).
pub const DEFAULT_RESIDUAL_STEP: f64 = 0.005;

pub(crate) fn positive(field: &str, v: f64, unit: &str) -> Result<f64, InputError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(InputError::new(
            field,
            format!("must be a finite number > 0 {unit} (got {v})"),
        ))
    }
}

pub(crate) fn non_negative(field: &str, v: f64, unit: &str) -> Result<f64, InputError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(InputError::new(
            field,
            format!("must be a finite number >= 0 {unit} (got {v})"),
        ))
    }
}

fn in_range(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, InputError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(InputError::new(
            field,
            format!("must be in [{lo}, {hi}] {unit} (got {v})"),
        ))
    }
}

fn not_allowed(field: &str, why: &str) -> InputError {
    InputError::new(field, format!("is not used {why}; remove it"))
}

impl Scenario {
    /// Checks every value and builds the [`Model`]. The first problem found is returned, with
    /// the scenario key and the allowed range.
    pub fn validate(&self) -> Result<Model, InputError> {
        let beam = beam::beam(&self.beam)?;
        let load = load::load(&self.load, &beam)?;
        let damping = damping::damping(&self.damping)?;
        let gamma = solver::gamma(&self.solver)?;
        let initial = solver::initial(&self.solver)?;
        let scheme_name = solver::scheme_name(&self.solver);
        let stop_mode = || profile::stop_mode(&beam, &load, &damping, scheme_name);
        let motion = self.build_motion(&load, &stop_mode)?;
        let residual_time = profile::residual_time(&self.profile)?;
        let grid = solver::GridInputs {
            beam: &beam,
            load: &load,
            move_time: motion.move_time(),
            residual_time,
        };
        let scheme = solver::scheme(&self.solver, &self.profile, &grid)?;
        let sensor = output::sensor(&self.output, &beam, &load)?;
        Ok(Model {
            beam,
            load,
            motion,
            residual_time,
            damping,
            scheme,
            gamma,
            initial,
            sensor,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::scenario::*;

    fn base() -> Scenario {
        Scenario {
            beam: BeamSection {
                length: 10.0,
                elements: 20,
                youngs_modulus: 206.8e9,
                density: 7820.0,
                area: 9.0024e-4,
                second_moment: 1.04e-6,
            },
            load: LoadSection {
                mass: 70.0,
                start: 0.0,
                stop: 5.0,
                ..Default::default()
            },
            profile: ProfileSection {
                kind: "trapezoidal".into(),
                move_time: Some(3.0),
                accel_time: Some(0.3),
                decel_time: Some(0.3),
                residual_time: Some(1.0),
                ..Default::default()
            },
            ..Default::default()
        }
    }

    /// Asserts that `edit` makes validation fail on `field`, with a message that states a range.
    fn rejects(field: &str, edit: impl FnOnce(&mut Scenario)) {
        let mut s = base();
        edit(&mut s);
        let e = s.validate().expect_err(field);
        assert_eq!(e.field, field, "{e}");
        assert!(!e.to_string().contains('\n'));
    }

    #[test]
    fn base_scenario_is_valid() {
        let m = base().validate().unwrap();
        assert_eq!(m.sensor, 5.0);
        assert!(matches!(m.scheme, crate::model::Scheme::Continuous { .. }));
    }

    #[test]
    fn each_rule_rejects_its_bad_input() {
        rejects("beam.length", |s| s.beam.length = -1.0);
        rejects("beam.length", |s| s.beam.length = f64::NAN);
        rejects("beam.elements", |s| s.beam.elements = 0);
        rejects("beam.elements", |s| s.beam.elements = 1_000_000_000);
        rejects("beam.youngs_modulus", |s| s.beam.youngs_modulus = 0.0);
        rejects("beam.density", |s| s.beam.density = f64::INFINITY);
        rejects("beam.area", |s| s.beam.area = -1e-4);
        rejects("beam.second_moment", |s| s.beam.second_moment = 0.0);
        rejects("load.mass", |s| s.load.mass = -70.0);
        rejects("load.stop", |s| s.load.stop = 10.5);
        rejects("load.start", |s| s.load.start = -0.1);
        rejects("load.stop", |s| s.load.stop = 0.0);
        rejects("load.gravity", |s| s.load.gravity = Some(f64::NAN));
        rejects("load.model", |s| s.load.model = Some("masss".into()));
        rejects("profile.move_time", |s| s.profile.move_time = Some(0.0));
        rejects("profile.move_time", |s| s.profile.move_time = None);
        rejects("profile.accel_time", |s| s.profile.accel_time = Some(-0.1));
        rejects("profile.decel_time", |s| s.profile.decel_time = Some(2.8));
        rejects("profile.residual_time", |s| {
            s.profile.residual_time = Some(-1.0)
        });
        rejects("profile.kind", |s| s.profile.kind = "trapezoid".into());
        rejects("profile.jerk_time", |s| s.profile.jerk_time = Some(0.1));
        rejects("profile.residual_step", |s| {
            s.profile.residual_step = Some(0.01)
        });
        rejects("damping.mass_coefficient", |s| {
            s.damping.mass_coefficient = -1.0
        });
        rejects("damping.stiffness_coefficient", |s| {
            s.damping.stiffness_coefficient = f64::NAN
        });
        rejects("solver.gamma", |s| s.solver.gamma = Some(-0.1));
        rejects("solver.scheme", |s| s.solver.scheme = Some("modal".into()));
        rejects("solver.time_step", |s| s.solver.time_step = Some(0.0));
        rejects("solver.time_step", |s| s.solver.time_step = Some(1e-12));
        rejects("solver.initial", |s| {
            s.solver.initial = Some("moving".into())
        });
        rejects("output.sensor", |s| {
            s.output.sensor = Some(SensorSpec::Position(11.0))
        });
        rejects("output.sensor", |s| {
            s.output.sensor = Some(SensorSpec::Named("middle".into()))
        });
    }

    #[test]
    fn nodal_scheme_needs_start_and_stop_on_nodes() {
        let mut s = base();
        s.solver.scheme = Some("nodal".into());
        s.load.stop = 5.2; // h = 0.5 m
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "load.stop");
        assert!(
            e.message.contains("5 m (node 10) and 5.5 m (node 11)"),
            "{e}"
        );
        s.load.stop = 5.0;
        s.solver.time_step = Some(1e-3);
        assert_eq!(s.validate().unwrap_err().field, "solver.time_step");
    }

    #[test]
    fn continuous_step_divides_the_move_time() {
        let mut s = base();
        s.solver.time_step = Some(0.0007);
        let m = s.validate().unwrap();
        let crate::model::Scheme::Continuous { time_step, .. } = m.scheme else {
            panic!()
        };
        let n = 3.0 / time_step;
        assert!((n - n.round()).abs() < 1e-9 && time_step <= 0.0007);
    }

    #[test]
    fn profile_kinds_check_their_keys() {
        let with = |kind: &str, edit: &dyn Fn(&mut ProfileSection)| {
            let mut s = base();
            s.profile.kind = kind.into();
            edit(&mut s.profile);
            s.validate()
        };
        assert!(with("s-curve", &|p| p.jerk_time = Some(0.1)).is_ok());
        assert_eq!(
            with("s-curve", &|_| ()).unwrap_err().field,
            "profile.jerk_time"
        );
        assert_eq!(
            with("s-curve", &|p| p.jerk_time = Some(0.2))
                .unwrap_err()
                .field,
            "profile.jerk_time"
        );
        assert_eq!(
            with("cycloidal", &|_| ()).unwrap_err().field,
            "profile.accel_time"
        );
        let cyc = |p: &mut ProfileSection| {
            p.accel_time = None;
            p.decel_time = None;
        };
        assert!(with("cycloidal", &cyc).is_ok());
        let shaped = |p: &mut ProfileSection| {
            p.shaper = Some("zvd".into());
            p.shaper_frequency = Some(1.58);
            p.shaper_damping = Some(0.0);
        };
        let m = with("shaped", &shaped).unwrap();
        assert!((m.motion.at(3.0).position - 5.0).abs() < 1e-12);
        assert_eq!(
            with("shaped", &|p| {
                shaped(p);
                p.shaper = None
            })
            .unwrap_err()
            .field,
            "profile.shaper"
        );
        assert_eq!(
            with("shaped", &|p| {
                shaped(p);
                p.shaper_frequency = Some(0.1)
            })
            .unwrap_err()
            .field,
            "profile.move_time"
        );
        assert_eq!(
            with("trapezoidal", &|p| p.shaper = Some("zv".into()))
                .unwrap_err()
                .field,
            "profile.shaper"
        );
        let table = |p: &mut ProfileSection| {
            cyc(p);
            p.move_time = None;
            p.times = Some(vec![0.0, 1.0, 2.0, 3.0]);
            p.positions = Some(vec![0.0, 1.0, 4.0, 5.0]);
        };
        let m = with("table", &table).unwrap();
        assert_eq!(m.move_time(), 3.0);
        assert_eq!(
            with("table", &|p| {
                table(p);
                p.positions = Some(vec![0.0, 1.0, 4.0, 6.0])
            })
            .unwrap_err()
            .field,
            "load.stop"
        );
        assert_eq!(
            with("table", &|p| {
                table(p);
                p.times = Some(vec![0.0, 1.0, 1.0, 3.0])
            })
            .unwrap_err()
            .field,
            "profile.times"
        );
        assert_eq!(
            with("table", &|p| {
                table(p);
                p.positions = Some(vec![0.0, 2.0, 1.0, 5.0])
            })
            .unwrap_err()
            .field,
            "profile.positions"
        );
    }
}
