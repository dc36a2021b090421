//! Turning a [`Scenario`] into a [`Model`]: every range check happens here, once, one short
//! function per section (`beam`, `load`, `damping`, `solver`, `output`, `payload`; the profile
//! in `profile`, which hands the profile keys to [`crate::profile::ProfileSpec::motion`]),
//! against the finite ranges of [`ranges`]. The first problem found is returned as an
//! [`InputError`] naming the scenario
//! key and the allowed range.

mod beam;
mod damping;
mod drive;
mod load;
mod output;
mod payload;
mod profile;
pub mod ranges;
mod solver;

use crate::error::InputError;
use crate::model::{Model, ModelParts};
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

pub(crate) fn in_range(
    field: &str,
    v: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<f64, InputError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(InputError::new(
            field,
            format!("must be in [{lo}, {hi}] {unit} (got {v})"),
        ))
    }
}

pub(crate) fn not_allowed(field: &str, why: &str) -> InputError {
    InputError::new(field, format!("is not used {why}; remove it"))
}

impl Scenario {
    /// Checks every value and builds the [`Model`]. The first problem found is returned, with
    /// the scenario key and the allowed range.
    pub fn validate(&self) -> Result<Model, InputError> {
        let beam = beam::beam(&self.beam)?;
        let nodal = solver::scheme_name(&self.solver) == "nodal";
        if nodal {
            beam::nodal_refuses(&self.beam)?;
        }
        let load = load::load(&self.load, &self.profile.spec, &beam, nodal)?;
        let damping = damping::damping(&self.damping, &beam)?;
        let gamma = solver::gamma(&self.solver)?;
        let initial = solver::initial(&self.solver)?;
        profile::check_ranges(&self.profile)?;
        let motion = profile::motion(&self.profile, &self.solver, &beam, &load, &damping)?;
        let residual_time = profile::residual_time(&self.profile)?;
        let grid = solver::GridInputs {
            beam: &beam,
            load: &load,
            move_time: motion.move_time(),
            residual_time,
        };
        let scheme = solver::scheme(&self.solver, &self.profile, &grid)?;
        let sensor = output::sensor(&self.output, &beam, &load)?;
        let drive = drive::drive(self.drive.as_ref())?;
        let payload = payload::payload(
            self.payload.as_ref(),
            solver::scheme_name(&self.solver),
            &load,
            &beam,
        )?;
        Ok(Model::from_validated(ModelParts {
            beam,
            load,
            motion,
            residual_time,
            damping,
            scheme,
            gamma,
            initial,
            sensor,
            drive,
            payload,
        }))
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
                ..Default::default()
            },
            load: LoadSection {
                mass: Some(70.0),
                start: Some(0.0),
                stop: Some(5.0),
                ..Default::default()
            },
            profile: ProfileSection {
                spec: trapezoid(Some(3.0), Some(0.3), Some(0.3)),
                residual_time: Some(1.0),
                residual_step: None,
            },
            ..Default::default()
        }
    }

    fn trapezoid(tm: Option<f64>, ta: Option<f64>, td: Option<f64>) -> ProfileSpec {
        ProfileSpec::Trapezoidal {
            move_time: tm,
            accel_time: ta,
            decel_time: td,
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
        assert_eq!(m.sensor(), 5.0);
        assert!(matches!(
            m.scheme(),
            crate::model::Scheme::Continuous { .. }
        ));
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
        rejects("load.mass", |s| s.load.mass = Some(-70.0));
        rejects("load.stop", |s| s.load.stop = Some(110.5));
        rejects("load.start", |s| s.load.start = Some(-100.1));
        let nodal = |s: &mut Scenario| s.solver.scheme = Some("nodal".into());
        rejects("load.stop", |s| {
            nodal(s);
            s.load.stop = Some(10.5)
        });
        rejects("load.start", |s| {
            nodal(s);
            s.load.start = Some(-0.1)
        });
        rejects("load.axles", |s| {
            s.load.mass = None;
            s.load.axles = Some(vec![AxleSection {
                offset: 0.0,
                mass: 70.0,
            }]);
            nodal(s)
        });
        rejects("load.axles", |s| {
            s.load.axles = Some(vec![AxleSection {
                offset: 0.0,
                mass: 70.0,
            }])
        });
        rejects("load.axles[1].offset", |s| {
            s.load.mass = None;
            s.load.axles = Some(vec![
                AxleSection {
                    offset: 0.0,
                    mass: 70.0,
                },
                AxleSection {
                    offset: 0.5,
                    mass: 70.0,
                },
            ])
        });
        rejects("load.axles[0].offset", |s| {
            s.load.mass = None;
            s.load.axles = Some(vec![AxleSection {
                offset: -1.0,
                mass: 70.0,
            }])
        });
        rejects("beam.camber", |s| s.beam.camber = Some("up".into()));
        rejects("beam.camber", |s| {
            s.beam.camber = Some("self-weight".into());
            nodal(s)
        });
        rejects("load.stop", |s| s.load.stop = Some(0.0));
        rejects("load.gravity", |s| s.load.gravity = Some(f64::NAN));
        rejects("load.model", |s| s.load.model = Some("masss".into()));
        let trap = |tm, ta, td| move |s: &mut Scenario| s.profile.spec = trapezoid(tm, ta, td);
        rejects("profile.move_time", trap(Some(0.0), Some(0.3), Some(0.3)));
        rejects("profile.move_time", trap(None, Some(0.3), Some(0.3)));
        rejects("profile.accel_time", trap(Some(3.0), Some(-0.1), Some(0.3)));
        rejects("profile.decel_time", trap(Some(3.0), Some(0.3), Some(2.8)));
        rejects("profile.residual_time", |s| {
            s.profile.residual_time = Some(-1.0)
        });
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
        rejects("solver.scheme", |s| s.solver.scheme = Some("modes".into()));
        rejects("solver.modes", |s| s.solver.modes = Some(4));
        rejects("solver.modes", |s| {
            s.solver.scheme = Some("modal".into());
            s.solver.modes = Some(0)
        });
        rejects("solver.modes", |s| {
            s.solver.scheme = Some("modal".into());
            s.solver.modes = Some(41) // 2 n_fe = 40
        });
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

    /// Issue 9 item 3: absurd but finite values are refused up front, naming a finite range.
    #[test]
    fn absurd_values_are_refused_with_a_finite_range() {
        let says = |field: &str, edit: &dyn Fn(&mut Scenario), range: &str| {
            let mut s = base();
            edit(&mut s);
            let e = s.validate().expect_err(field);
            assert_eq!(e.field, field, "{e}");
            assert!(e.message.contains(range), "{e}");
        };
        says(
            "load.gravity",
            &|s| s.load.gravity = Some(1e200),
            "[0, 100] m/s^2",
        );
        says("load.mass", &|s| s.load.mass = Some(1e300), "[0, 1e7] kg");
        says("beam.length", &|s| s.beam.length = 1e300, "[1e-6, 1e4] m");
        says(
            "beam.youngs_modulus",
            &|s| s.beam.youngs_modulus = 1e300,
            "1e14] Pa",
        );
        says(
            "beam.density",
            &|s| s.beam.density = 5e-324,
            "[0.1, 1e5] kg/m^3",
        );
        says("beam.area", &|s| s.beam.area = 5e-324, "[1e-14, 100] m^2");
        says(
            "beam.second_moment",
            &|s| s.beam.second_moment = 1e10,
            "1000] m^4",
        );
        says(
            "damping.mass_coefficient",
            &|s| s.damping.mass_coefficient = 1e300,
            "[0, 1e7] 1/s",
        );
        says(
            "damping.stiffness_coefficient",
            &|s| s.damping.stiffness_coefficient = 1e3,
            "[0, 100] s",
        );
        says(
            "profile.move_time",
            &|s| s.profile.spec = trapezoid(Some(5e-324), Some(0.3), Some(0.3)),
            "[1e-6, 1e6] s",
        );
        says(
            "profile.residual_time",
            &|s| s.profile.residual_time = Some(1e300),
            "[0, 1e6] s",
        );
        says(
            "solver.time_step",
            &|s| s.solver.time_step = Some(5e-324),
            "[1e-12, 1e4] s",
        );
        // a denormal corner time: 1/t_a overflows (t_m = 3 s here)
        says(
            "profile.accel_time",
            &|s| s.profile.spec = trapezoid(Some(3.0), Some(5e-324), Some(0.3)),
            "at least 1e-9 t_m = 3e-9 s",
        );
        says(
            "profile.decel_time",
            &|s| s.profile.spec = trapezoid(Some(3.0), Some(0.3), Some(1e-10)),
            "must be 0 or at least",
        );
        says(
            "profile.times",
            &|s| {
                s.profile.spec = ProfileSpec::Table {
                    move_time: None,
                    times: Some(vec![0.0, 5e-324, 2.0, 3.0]),
                    positions: Some(vec![0.0, 1.0, 4.0, 5.0]),
                    file: None,
                };
            },
            "at least 1e-9 of the last time",
        );
        // the smallest corner allowed still builds
        let mut s = base();
        s.profile.spec = trapezoid(Some(3.0), Some(3e-9), Some(0.3));
        assert!(s.validate().is_ok());
    }

    /// Issue 9 item 1: Δt_r = 1e-20 s over t_r = 1 s is 1e20 steps, more than a usize holds;
    /// the count is checked in floating point, so validation refuses it instead of wrapping.
    #[test]
    fn nodal_step_count_is_checked_before_any_cast() {
        let mut s = base();
        s.solver.scheme = Some("nodal".into());
        s.profile.residual_step = Some(1e-20);
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "profile.residual_step", "{e}");
        s.profile.residual_step = Some(1e-11);
        let e = s.validate().unwrap_err();
        assert!(e.message.contains("1.000e11 steps"), "{e}");
    }

    #[test]
    fn nodal_scheme_needs_start_and_stop_on_nodes() {
        let mut s = base();
        s.solver.scheme = Some("nodal".into());
        s.load.stop = Some(5.2); // h = 0.5 m
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "load.stop");
        assert!(
            e.message.contains("5 m (node 10) and 5.5 m (node 11)"),
            "{e}"
        );
        s.load.stop = Some(5.0);
        s.solver.time_step = Some(1e-3);
        assert_eq!(s.validate().unwrap_err().field, "solver.time_step");
    }

    #[test]
    fn continuous_step_divides_the_move_time() {
        let mut s = base();
        s.solver.time_step = Some(0.0007);
        let m = s.validate().unwrap();
        let crate::model::Scheme::Continuous { time_step, .. } = m.scheme() else {
            panic!()
        };
        let n = 3.0 / time_step;
        assert!((n - n.round()).abs() < 1e-9 && time_step <= 0.0007);
    }
}
