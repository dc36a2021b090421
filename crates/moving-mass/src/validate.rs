//! Turning a [`Scenario`] into a [`Model`]: every range check happens here, once.

use std::sync::Arc;

use crate::assembly::{BeamMatrices, Coupling, Placement};
use crate::error::{InputError, quote};
use crate::model::{
    Beam, Damping, Initial, Load, LoadModel, MAX_ELEMENTS, MAX_STEPS, Model, Scheme, TimeStepBasis,
};
use crate::profile::{
    BaseShape, Cycloidal, Kinematics, Motion, ProfileError, SCurve, Shaped, Shaper, TableProfile,
    Trapezoidal, UnitMotion,
};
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
                        "must be \"mass\", \"mass-no-convective\" or \"force\" (got {})",
                        quote(other)
                    ),
                ));
            }
        };
        let (start, stop) = self.travel_ends()?;
        let load = Load {
            mass: non_negative("load.mass", l.mass, "kg")?,
            start: in_range("load.start", start, 0.0, length, "m (on the beam)")?,
            stop: in_range("load.stop", stop, 0.0, length, "m (on the beam)")?,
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
                    format!(
                        "must be \"static\" or \"undeformed\" (got {})",
                        quote(other)
                    ),
                ));
            }
        };

        let scheme_name = s.scheme.as_deref().unwrap_or("continuous");
        // f_1 and the modal damping ratio with the mass at rest at the stop: the default design
        // point of an input shaper.
        let stop_mode = || -> Result<(f64, f64), InputError> {
            let placement = if scheme_name == "nodal" {
                Placement::Nodal
            } else {
                Placement::Continuous
            };
            let matrices = BeamMatrices::assemble(&beam, load.gravity);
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
            let first =
                crate::modal::first_bending(&matrices, coupling.as_ref()).map_err(|_| {
                    InputError::new(
                        "profile.shaper_frequency",
                        "could not be found by modal analysis at the stop; give it (Hz > 0)",
                    )
                })?;
            Ok((first.frequency_hz, damping.ratio_at(first.angular)))
        };
        let motion = self.build_motion(&load, &stop_mode)?;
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
                    format!("must be \"continuous\" or \"nodal\" (got {})", quote(other)),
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
                        "must be \"mid\", \"stop\" or a position in [0, {length}] m (got {})",
                        quote(n)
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

    /// `load.start` and `load.stop`, m: as given, or for a table profile the table's first
    /// and last positions where left out.
    fn travel_ends(&self) -> Result<(f64, f64), InputError> {
        let table = match (self.profile.kind.as_str(), &self.profile.positions) {
            ("table", Some(p)) if !p.is_empty() => Some((p[0], p[p.len() - 1])),
            _ => None,
        };
        let pick = |field: &str, given: Option<f64>, from_table: Option<f64>| {
            given.or(from_table).ok_or_else(|| {
                InputError::new(
                    field,
                    "is required (m from A; only a table profile may leave it out, to start and stop where the table does)",
                )
            })
        };
        Ok((
            pick("load.start", self.load.start, table.map(|t| t.0))?,
            pick("load.stop", self.load.stop, table.map(|t| t.1))?,
        ))
    }

    fn build_motion(
        &self,
        load: &Load,
        stop_mode: &dyn Fn() -> Result<(f64, f64), InputError>,
    ) -> Result<Motion, InputError> {
        let p = &self.profile;
        let kind = p.kind.as_str();
        let kinds = "\"trapezoidal\", \"s-curve\", \"cycloidal\", \"shaped\" or \"table\"";
        let why = format!("by kind = \"{kind}\"");
        let forbid = |fields: &[(&str, bool)]| -> Result<(), InputError> {
            match fields.iter().find(|(_, present)| *present) {
                Some((f, _)) => Err(not_allowed(f, &why)),
                None => Ok(()),
            }
        };
        let shaper_keys = [
            ("profile.base", p.base.is_some()),
            ("profile.shaper", p.shaper.is_some()),
            ("profile.shaper_frequency", p.shaper_frequency.is_some()),
            ("profile.shaper_damping", p.shaper_damping.is_some()),
        ];
        let table_keys = [
            ("profile.times", p.times.is_some()),
            ("profile.positions", p.positions.is_some()),
            ("profile.file", p.file.is_some()),
        ];
        if kind == "table" {
            forbid(&shaper_keys)?;
            forbid(&[
                ("profile.accel_time", p.accel_time.is_some()),
                ("profile.decel_time", p.decel_time.is_some()),
                ("profile.jerk_time", p.jerk_time.is_some()),
            ])?;
            let (Some(t), Some(x)) = (&p.times, &p.positions) else {
                return Err(InputError::new(
                    "profile.times",
                    "a table profile needs profile.times and profile.positions (or profile.file, a CSV of time_s, position_m)",
                ));
            };
            if t.len() != x.len() {
                return Err(InputError::new(
                    "profile.positions",
                    format!(
                        "must have as many entries as profile.times ({} vs {})",
                        x.len(),
                        t.len()
                    ),
                ));
            }
            let samples: Vec<(f64, f64)> = t.iter().copied().zip(x.iter().copied()).collect();
            let table = TableProfile::new(&samples).map_err(profile_error)?;
            check_table_path(&table, self.solver.scheme.as_deref(), self.beam.length)?;
            for (field, given, table_value) in [
                ("load.start", load.start, table.start()),
                ("load.stop", load.stop, table.stop()),
            ] {
                if (given - table_value).abs()
                    > 1e-9 * load.start.abs().max(load.stop.abs()).max(1.0)
                {
                    return Err(InputError::new(
                        field,
                        format!(
                            "must equal the table's {} position {table_value} m (got {given} m)",
                            &field[5..]
                        ),
                    ));
                }
            }
            if let Some(tm) = p.move_time {
                if (tm - table.motion().move_time()).abs() > 1e-12 * tm.abs() {
                    return Err(InputError::new(
                        "profile.move_time",
                        format!(
                            "must equal the table's last time {} s, or be left out (got {tm} s)",
                            table.motion().move_time()
                        ),
                    ));
                }
            }
            return Ok(table.motion());
        }
        forbid(&table_keys)?;
        let tm = positive(
            "profile.move_time",
            p.move_time
                .ok_or_else(|| InputError::new("profile.move_time", "is required (t_m, s > 0)"))?,
            "s",
        )?;
        let jerk = || {
            p.jerk_time.ok_or_else(|| {
                InputError::new(
                    "profile.jerk_time",
                    "is required by an s-curve (t_j, s, in (0, min(t_a, t_d)/2])",
                )
            })
        };
        let shape: Arc<dyn UnitMotion> = match kind {
            "trapezoidal" => {
                forbid(&shaper_keys)?;
                forbid(&[("profile.jerk_time", p.jerk_time.is_some())])?;
                Arc::new(trapezoid(p.accel_time, p.decel_time, tm)?)
            }
            "s-curve" => {
                forbid(&shaper_keys)?;
                let t = trapezoid(p.accel_time, p.decel_time, tm)?;
                Arc::new(
                    SCurve::new(tm, t.accel_time, t.decel_time, jerk()?).map_err(profile_error)?,
                )
            }
            "cycloidal" => {
                forbid(&shaper_keys)?;
                forbid(&[
                    ("profile.accel_time", p.accel_time.is_some()),
                    ("profile.decel_time", p.decel_time.is_some()),
                    ("profile.jerk_time", p.jerk_time.is_some()),
                ])?;
                Arc::new(Cycloidal::new(tm).map_err(profile_error)?)
            }
            "shaped" => {
                let base = match p.base.as_deref().unwrap_or("trapezoidal") {
                    "trapezoidal" => {
                        forbid(&[("profile.jerk_time", p.jerk_time.is_some())])?;
                        let (ta, td) = (p.accel_time.unwrap_or(0.0), p.decel_time.unwrap_or(0.0));
                        non_negative("profile.accel_time", ta, "s")?;
                        non_negative("profile.decel_time", td, "s")?;
                        BaseShape::Trapezoidal {
                            accel_time: ta,
                            decel_time: td,
                        }
                    }
                    "s-curve" => BaseShape::SCurve {
                        accel_time: non_negative(
                            "profile.accel_time",
                            p.accel_time.unwrap_or(0.0),
                            "s",
                        )?,
                        decel_time: non_negative(
                            "profile.decel_time",
                            p.decel_time.unwrap_or(0.0),
                            "s",
                        )?,
                        jerk_time: jerk()?,
                    },
                    other => {
                        return Err(InputError::new(
                            "profile.base",
                            format!(
                                "must be \"trapezoidal\" or \"s-curve\" (got {})",
                                quote(other)
                            ),
                        ));
                    }
                };
                let (f, zeta) = match (p.shaper_frequency, p.shaper_damping) {
                    (Some(f), Some(z)) => (f, z),
                    (f, z) => {
                        let (f0, z0) = stop_mode()?;
                        (f.unwrap_or(f0), z.unwrap_or(z0))
                    }
                };
                let f = positive("profile.shaper_frequency", f, "Hz")?;
                let zeta = in_range("profile.shaper_damping", zeta, 0.0, 0.99, "")?;
                let shaper = match p.shaper.as_deref() {
                    Some("zv") => Shaper::zv(f, zeta),
                    Some("zvd") => Shaper::zvd(f, zeta),
                    Some("ei") => Shaper::ei(f, zeta, Shaper::EI_DEFAULT_TOLERANCE),
                    Some(other) => {
                        return Err(InputError::new(
                            "profile.shaper",
                            format!("must be \"zv\", \"zvd\" or \"ei\" (got {})", quote(other)),
                        ));
                    }
                    None => {
                        return Err(InputError::new(
                            "profile.shaper",
                            "is required by kind = \"shaped\" (\"zv\", \"zvd\" or \"ei\")",
                        ));
                    }
                }
                .map_err(profile_error)?;
                Arc::new(Shaped::new(tm, base, shaper).map_err(profile_error)?)
            }
            other => {
                return Err(InputError::new(
                    "profile.kind",
                    format!("must be {kinds} (got {})", quote(other)),
                ));
            }
        };
        Ok(Motion::new(load.start, load.stop, shape))
    }
}

/// A table's motion stays on the beam, and is monotone in the nodal scheme (the mass crosses
/// each node once there); the continuous scheme carries any position history.
fn check_table_path(
    table: &TableProfile,
    scheme: Option<&str>,
    length: f64,
) -> Result<(), InputError> {
    if scheme == Some("nodal") {
        table.monotone().map_err(|e| {
            InputError::new(
                "profile.positions",
                format!(
                    "{e}; the nodal scheme needs a motion that never reverses (the mass crosses each node once): use solver.scheme = \"continuous\" for out-and-back motion"
                ),
            )
        })?;
    }
    let (lo, hi) = table.position_range();
    if lo < 0.0 || hi > length {
        return Err(InputError::new(
            "profile.positions",
            format!(
                "the table's motion reaches {lo} m to {hi} m (between the samples too); it must stay on the beam, in [0, {length}] m"
            ),
        ));
    }
    Ok(())
}

/// A profile construction error as an input error on the scenario key it is about.
fn profile_error(e: ProfileError) -> InputError {
    let field = match &e {
        ProfileError::OutOfRange { name, .. } => match *name {
            "f_hz" => "profile.shaper_frequency".to_string(),
            "zeta" => "profile.shaper_damping".to_string(),
            n => format!("profile.{n}"),
        },
        ProfileError::ShaperTooLong { .. } => "profile.move_time".into(),
        ProfileError::InvalidBase { source, .. } => return profile_error((**source).clone()),
        ProfileError::EiNotConverged { .. } => "profile.shaper_damping".into(),
        ProfileError::NonMonotonePosition { .. } | ProfileError::ZeroTravel { .. } => {
            "profile.positions".into()
        }
        _ => "profile.times".into(),
    };
    InputError::new(field, e.to_string())
}

/// Validates (t_a, t_d) against t_m and builds the trapezoid.
fn trapezoid(ta: Option<f64>, td: Option<f64>, tm: f64) -> Result<Trapezoidal, InputError> {
    let ta = non_negative("profile.accel_time", ta.unwrap_or(0.0), "s")?;
    let td = non_negative("profile.decel_time", td.unwrap_or(0.0), "s")?;
    if ta + td > tm * (1.0 + 1e-12) {
        return Err(InputError::new(
            "profile.decel_time",
            format!(
                "t_a + t_d = {} s must not exceed t_m = {tm} s (t_d in [0, {}] s with t_a = {ta} s)",
                ta + td,
                (tm - ta).max(0.0)
            ),
        ));
    }
    Ok(Trapezoidal {
        move_time: tm,
        accel_time: ta,
        decel_time: td.min(tm - ta),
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
                start: Some(0.0),
                stop: Some(5.0),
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
        rejects("load.stop", |s| s.load.stop = Some(10.5));
        rejects("load.start", |s| s.load.start = Some(-0.1));
        rejects("load.stop", |s| s.load.stop = Some(0.0));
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
        // Out and back: the continuous scheme carries it, the nodal scheme refuses it.
        let back = |p: &mut ProfileSection| {
            table(p);
            p.positions = Some(vec![0.0, 2.0, 1.0, 5.0])
        };
        assert!(with("table", &back).is_ok());
        let mut s = base();
        back(&mut s.profile);
        s.profile.kind = "table".into();
        s.profile.accel_time = None;
        s.profile.decel_time = None;
        s.solver.scheme = Some("nodal".into());
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "profile.positions");
        assert!(
            e.message.contains("table row 2")
                && e.message.contains("solver.scheme = \"continuous\""),
            "{e}"
        );
    }
}
