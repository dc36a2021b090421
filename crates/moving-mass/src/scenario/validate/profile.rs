//! The `[profile]` section: the motion s(t) of the mass, and the residual time t_r.
//!
//! A shaped profile's default design point (f_1 and ζ_1 with the mass at rest at the stop) is
//! found here by a modal solve on the validated beam and load.

use std::sync::Arc;

use super::{in_range, non_negative, not_allowed, positive};
use crate::assembly::{BeamMatrices, Coupling, Placement};
use crate::error::InputError;
use crate::model::{Beam, Damping, Load, LoadModel};
use crate::profile::{
    BaseShape, Cycloidal, Kinematics, Motion, ProfileError, SCurve, Shaped, Shaper, TableProfile,
    Trapezoidal, UnitMotion,
};
use crate::scenario::{ProfileSection, Scenario};

/// t_r, s (default 0).
pub(super) fn residual_time(p: &ProfileSection) -> Result<f64, InputError> {
    non_negative("profile.residual_time", p.residual_time.unwrap_or(0.0), "s")
}

/// f_1 and the modal damping ratio with the mass at rest at the stop: the default design
/// point of an input shaper.
pub(super) fn stop_mode(
    beam: &Beam,
    load: &Load,
    damping: &Damping,
    scheme_name: &str,
) -> Result<(f64, f64), InputError> {
    let placement = if scheme_name == "nodal" {
        Placement::Nodal
    } else {
        Placement::Continuous
    };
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
    Ok((first.frequency_hz, damping.ratio_at(first.angular)))
}

impl Scenario {
    pub(super) fn build_motion(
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
                            format!("must be \"trapezoidal\" or \"s-curve\" (got \"{other}\")"),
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
                            format!("must be \"zv\", \"zvd\" or \"ei\" (got \"{other}\")"),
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
                    format!("must be {kinds} (got \"{other}\")"),
                ));
            }
        };
        Ok(Motion::new(load.start, load.stop, shape))
    }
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
