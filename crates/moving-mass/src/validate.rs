//! Turning a [`Scenario`] into a [`Model`]: every range check happens here, once.

use crate::assembly::{BeamMatrices, Coupling, Placement};
use crate::error::InputError;
use crate::model::{
    Beam, Damping, Initial, Load, LoadModel, MAX_ELEMENTS, MAX_STEPS, Model, Scheme, TimeStepBasis,
};
use crate::profile::{DesignPoint, Kinematics};
use crate::scenario::{Scenario, SensorSpec};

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
        let b = &self.beam;
        let length = positive("beam.length", b.length, "m")?;
        if b.elements == 0 || b.elements > MAX_ELEMENTS as u64 {
            return Err(InputError::new(
                "beam.elements",
                format!(
                    "must be a whole number in [1, {MAX_ELEMENTS}] (got {})",
                    b.elements
                ),
            ));
        }
        let beam = Beam {
            length,
            elements: b.elements as usize,
            youngs_modulus: positive("beam.youngs_modulus", b.youngs_modulus, "Pa")?,
            density: positive("beam.density", b.density, "kg/m^3")?,
            area: positive("beam.area", b.area, "m^2")?,
            second_moment: positive("beam.second_moment", b.second_moment, "m^4")?,
        };

        let l = &self.load;
        let model = match l.model.as_deref().unwrap_or("mass") {
            "mass" => LoadModel::Mass,
            "mass-no-convective" => LoadModel::MassNoConvective,
            "force" => LoadModel::Force,
            other => {
                return Err(InputError::new(
                    "load.model",
                    format!(
                        "must be \"mass\", \"mass-no-convective\" or \"force\" (got \"{other}\")"
                    ),
                ));
            }
        };
        let load = Load {
            mass: non_negative("load.mass", l.mass, "kg")?,
            start: in_range("load.start", l.start, 0.0, length, "m (on the beam)")?,
            stop: in_range("load.stop", l.stop, 0.0, length, "m (on the beam)")?,
            gravity: non_negative(
                "load.gravity",
                l.gravity.unwrap_or(DEFAULT_GRAVITY),
                "m/s^2",
            )?,
            model,
        };
        if load.start == load.stop {
            return Err(InputError::new(
                "load.stop",
                format!(
                    "must differ from load.start = {} m (the mass must move)",
                    load.start
                ),
            ));
        }

        let damping = Damping {
            mass_coefficient: non_negative(
                "damping.mass_coefficient",
                self.damping.mass_coefficient,
                "1/s",
            )?,
            stiffness_coefficient: non_negative(
                "damping.stiffness_coefficient",
                self.damping.stiffness_coefficient,
                "s",
            )?,
        };

        let s = &self.solver;
        let gamma = in_range(
            "solver.gamma",
            s.gamma.unwrap_or(DEFAULT_GAMMA),
            0.0,
            0.5,
            "",
        )?;
        let initial = match s.initial.as_deref().unwrap_or("static") {
            "static" => Initial::Static,
            "undeformed" => Initial::Undeformed,
            other => {
                return Err(InputError::new(
                    "solver.initial",
                    format!("must be \"static\" or \"undeformed\" (got \"{other}\")"),
                ));
            }
        };

        let scheme_name = s.scheme.as_deref().unwrap_or("continuous");
        let design_point = if self.profile.spec.needs_design_point() {
            let placement = if scheme_name == "nodal" {
                Placement::Nodal
            } else {
                Placement::Continuous
            };
            Some(shaper_design_point(&beam, &load, &damping, placement)?)
        } else {
            None
        };
        let motion = self
            .profile
            .spec
            .motion(load.start, load.stop, design_point)?;
        let tm = motion.move_time();
        let residual_time = non_negative(
            "profile.residual_time",
            self.profile.residual_time.unwrap_or(0.0),
            "s",
        )?;

        let scheme = match scheme_name {
            "nodal" => {
                if s.time_step.is_some() {
                    return Err(not_allowed(
                        "solver.time_step",
                        "by the nodal scheme (its steps follow the mesh; see profile.residual_step)",
                    ));
                }
                if model == LoadModel::MassNoConvective {
                    return Err(InputError::new(
                        "load.model",
                        "\"mass-no-convective\" needs solver.scheme = \"continuous\" (the nodal scheme has no convective terms; use \"mass\")",
                    ));
                }
                let residual_step = positive(
                    "profile.residual_step",
                    self.profile.residual_step.unwrap_or(DEFAULT_RESIDUAL_STEP),
                    "s",
                )?;
                let h = beam.element_length();
                for (field, x) in [("load.start", load.start), ("load.stop", load.stop)] {
                    check_on_node(field, x, h, beam.elements)?;
                }
                let travelled = ((load.stop - load.start).abs() / h).round() as usize;
                let residual_steps = (residual_time / residual_step).round() as usize;
                check_steps(travelled + residual_steps)?;
                Scheme::Nodal { residual_step }
            }
            "continuous" => {
                if self.profile.residual_step.is_some() {
                    return Err(not_allowed(
                        "profile.residual_step",
                        "by the continuous scheme (it uses solver.time_step throughout)",
                    ));
                }
                let (target, basis) = match s.time_step {
                    Some(dt) => (positive("solver.time_step", dt, "s")?, TimeStepBasis::User),
                    None => {
                        let f = beam.bare_frequency(4);
                        (
                            (1.0 / (20.0 * f)).min(tm / 100.0),
                            TimeStepBasis::Automatic { frequency_hz: f },
                        )
                    }
                };
                let n1 = (tm / target).ceil();
                let n2 = residual_time / (tm / n1.max(1.0));
                if !(n1 + n2).is_finite() || n1 + n2 > MAX_STEPS as f64 {
                    return Err(InputError::new(
                        "solver.time_step",
                        format!(
                            "gives {:.3e} steps; at most {MAX_STEPS} are allowed (a step of at least {:.3e} s)",
                            n1 + n2,
                            (tm + residual_time) / MAX_STEPS as f64
                        ),
                    ));
                }
                let time_step = tm / n1.max(1.0);
                Scheme::Continuous { time_step, basis }
            }
            other => {
                return Err(InputError::new(
                    "solver.scheme",
                    format!("must be \"continuous\" or \"nodal\" (got \"{other}\")"),
                ));
            }
        };

        let sensor = match &self.output.sensor {
            None => 0.5 * length,
            Some(SensorSpec::Named(n)) if n == "mid" => 0.5 * length,
            Some(SensorSpec::Named(n)) if n == "stop" => load.stop,
            Some(SensorSpec::Named(n)) => {
                return Err(InputError::new(
                    "output.sensor",
                    format!(
                        "must be \"mid\", \"stop\" or a position in [0, {length}] m (got \"{n}\")"
                    ),
                ));
            }
            Some(SensorSpec::Position(x)) => in_range(
                "output.sensor",
                *x,
                0.0,
                length,
                "m (a position on the beam)",
            )?,
        };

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

/// f_1 and the modal damping ratio of mode 1 with the mass at rest at the stop: the default
/// design point of an input shaper. A separate step of validation, run only for a shaped
/// profile that leaves its design frequency or damping out.
fn shaper_design_point(
    beam: &Beam,
    load: &Load,
    damping: &Damping,
    placement: Placement,
) -> Result<DesignPoint, InputError> {
    let matrices = BeamMatrices::assemble(beam, load.gravity);
    let kin = Kinematics {
        position: load.stop,
        velocity: 0.0,
        acceleration: 0.0,
    };
    let coupling = (load.model != LoadModel::Force).then(|| {
        Coupling::at(
            &matrices,
            load.model,
            placement,
            load.mass,
            load.gravity,
            kin,
        )
    });
    let first = crate::modal::first_bending(&matrices, coupling.as_ref()).map_err(|_| {
        InputError::new(
            "profile.shaper_frequency",
            "could not be found by modal analysis at the stop; give it (Hz > 0)",
        )
    })?;
    Ok(DesignPoint {
        frequency_hz: first.frequency_hz,
        damping_ratio: damping.ratio_at(first.angular),
    })
}

fn check_on_node(field: &str, x: f64, h: f64, elements: usize) -> Result<(), InputError> {
    let k = x / h;
    let j = k.round();
    if (k - j).abs() > 1e-9 {
        let lo = k.floor().max(0.0);
        let hi = k.ceil().min(elements as f64);
        return Err(InputError::new(
            field,
            format!(
                "{x} m is not on a node, as the nodal scheme needs (h = {h} m); nearest nodes: {} m (node {}) and {} m (node {}); or use solver.scheme = \"continuous\"",
                lo * h,
                lo as usize,
                hi * h,
                hi as usize
            ),
        ));
    }
    Ok(())
}

fn check_steps(n: usize) -> Result<(), InputError> {
    if n > MAX_STEPS {
        return Err(InputError::new(
            "profile.residual_step",
            format!("gives {n} steps; at most {MAX_STEPS} are allowed"),
        ));
    }
    Ok(())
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
}
