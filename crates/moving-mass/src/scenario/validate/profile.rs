//! The `[profile]` section: the motion s(t) of the mass (built by
//! [`crate::profile::ProfileSpec::motion`], which checks every profile key), and the residual
//! time t_r.
//!
//! A shaper that leaves out its design frequency or damping ratio takes mode 1 with the mass at
//! rest at the stop (at the start for a `limits` move's `accel_shaper`): [`design_points`], a
//! separate modal step run before the motion is built and only when the profile needs it.

use super::ranges::{
    MAX_ACCELERATION, MAX_JERK, MAX_VELOCITY, MIN_TIME_FRACTION, PROFILE_CORNER_TIME,
    PROFILE_MOVE_TIME, PROFILE_RESIDUAL_STEP, PROFILE_RESIDUAL_TIME, PROFILE_SHAPER_DAMPING,
    PROFILE_SHAPER_FREQUENCY, PROFILE_TIMES, bound, number,
};
use super::solver;
use crate::assembly::{BeamMatrices, Coupling};
use crate::error::InputError;
use crate::model::{Beam, Damping, Load, LoadModel};
use crate::profile::spec::ProfileTable;
use crate::profile::{DesignPoint, DesignPoints, Kinematics, Motion, ProfileSpec, TableProfile};
use crate::scenario::{ProfileSection, SolverSection};

/// t_r, s (default 0).
pub(super) fn residual_time(p: &ProfileSection) -> Result<f64, InputError> {
    PROFILE_RESIDUAL_TIME.check("profile.residual_time", p.residual_time.unwrap_or(0.0))
}

/// Checks every number given in `[profile]` against its finite range (the kind's own rules
/// follow in [`crate::profile::ProfileSpec::motion`]), read from its flat TOML form.
pub(super) fn check_ranges(p: &ProfileSection) -> Result<(), InputError> {
    let p = ProfileTable::from(p.clone());
    let scalars = [
        ("profile.move_time", p.move_time, PROFILE_MOVE_TIME),
        ("profile.accel_time", p.accel_time, PROFILE_CORNER_TIME),
        ("profile.decel_time", p.decel_time, PROFILE_CORNER_TIME),
        ("profile.jerk_time", p.jerk_time, PROFILE_CORNER_TIME),
        (
            "profile.residual_time",
            p.residual_time,
            PROFILE_RESIDUAL_TIME,
        ),
        (
            "profile.residual_step",
            p.residual_step,
            PROFILE_RESIDUAL_STEP,
        ),
        (
            "profile.shaper_frequency",
            p.shaper_frequency,
            PROFILE_SHAPER_FREQUENCY,
        ),
        (
            "profile.shaper_damping",
            p.shaper_damping,
            PROFILE_SHAPER_DAMPING,
        ),
        (
            "profile.accel_shaper_frequency",
            p.accel_shaper_frequency,
            PROFILE_SHAPER_FREQUENCY,
        ),
        (
            "profile.accel_shaper_damping",
            p.accel_shaper_damping,
            PROFILE_SHAPER_DAMPING,
        ),
    ];
    let limits = [
        ("profile.max_velocity", p.max_velocity, MAX_VELOCITY),
        (
            "profile.max_acceleration",
            p.max_acceleration,
            MAX_ACCELERATION,
        ),
        ("profile.max_jerk", p.max_jerk, MAX_JERK),
        (
            "profile.max_deceleration",
            p.max_deceleration,
            MAX_ACCELERATION,
        ),
    ];
    for (field, value, range) in scalars.into_iter().chain(limits) {
        if let Some(v) = value {
            range.check(field, v)?;
        }
    }
    for (field, list, range) in [
        (
            "profile.shaper_frequencies",
            &p.shaper_frequencies,
            PROFILE_SHAPER_FREQUENCY,
        ),
        (
            "profile.shaper_dampings",
            &p.shaper_dampings,
            PROFILE_SHAPER_DAMPING,
        ),
    ] {
        for &v in list.iter().flatten() {
            range.check(field, v)?;
        }
    }
    if let Some(tm) = p.move_time {
        for (field, value) in [
            ("profile.accel_time", p.accel_time),
            ("profile.decel_time", p.decel_time),
            ("profile.jerk_time", p.jerk_time),
        ] {
            corner_time(field, value.unwrap_or(0.0), tm)?;
        }
    }
    if let Some(times) = &p.times {
        table_times(times)?;
    }
    Ok(())
}

/// A corner time is 0 or at least [`MIN_TIME_FRACTION`] · t_m: a shorter one (a denormal, say)
/// makes the profile's 1/t overflow.
fn corner_time(field: &str, t: f64, tm: f64) -> Result<(), InputError> {
    let min = MIN_TIME_FRACTION * tm;
    if t != 0.0 && t < min * (1.0 - 1e-12) {
        return Err(InputError::new(
            field,
            format!(
                "must be 0 or at least {MIN_TIME_FRACTION:e} t_m = {} s (got {} s)",
                bound(min),
                number(t)
            ),
        ));
    }
    Ok(())
}

/// Each table time in [`PROFILE_TIMES`], and increasing ones at least [`MIN_TIME_FRACTION`] of
/// the last time apart (the spline divides by each interval).
fn table_times(times: &[f64]) -> Result<(), InputError> {
    for &t in times {
        PROFILE_TIMES.check("profile.times", t)?;
    }
    let min = MIN_TIME_FRACTION * times.last().copied().unwrap_or(0.0);
    for (row, w) in times.windows(2).enumerate() {
        let gap = w[1] - w[0];
        if gap > 0.0 && gap < min {
            return Err(InputError::new(
                "profile.times",
                format!(
                    "rows {row} and {}: times {} s and {} s must be at least {MIN_TIME_FRACTION:e} of the last time = {} s apart",
                    row + 1,
                    number(w[0]),
                    number(w[1]),
                    bound(min)
                ),
            ));
        }
    }
    Ok(())
}

/// The motion of the validated load, with the shaper's design point filled in when needed.
pub(super) fn motion(
    p: &ProfileSection,
    s: &SolverSection,
    beam: &Beam,
    load: &Load,
    damping: &Damping,
) -> Result<Motion, InputError> {
    let design = design_points(&p.spec, beam, load, damping, s)?;
    let motion = p.spec.motion(load.start, load.stop, design)?;
    if let ProfileSpec::Table {
        times: Some(t),
        positions: Some(x),
        ..
    } = &p.spec
    {
        let samples: Vec<(f64, f64)> = t.iter().copied().zip(x.iter().copied()).collect();
        // Built again only to ask it; it was accepted above, so this cannot fail.
        if let Ok(table) = TableProfile::new(&samples) {
            table_path(&table, s.scheme.as_deref(), beam.length)?;
        }
    }
    Ok(motion)
}

/// A table's motion stays on the beam, and is monotone in the nodal scheme (the mass crosses
/// each node once there); the continuous scheme carries any position history.
fn table_path(table: &TableProfile, scheme: Option<&str>, length: f64) -> Result<(), InputError> {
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
    let (min, max, _) = super::load::travel_range(length, scheme == Some("nodal"));
    if lo < min || hi > max {
        return Err(InputError::new(
            "profile.positions",
            format!(
                "the table's motion reaches {lo} m to {hi} m (between the samples too); it must stay in [{min}, {max}] m (the beam is [0, {length}] m; only the continuous scheme lets the load leave it)"
            ),
        ));
    }
    Ok(())
}

/// The design points `spec` needs (at the stop of `load`, and at its start), computed.
pub(super) fn design_points(
    spec: &ProfileSpec,
    beam: &Beam,
    load: &Load,
    damping: &Damping,
    s: &SolverSection,
) -> Result<DesignPoints, InputError> {
    let at = |position, needed: bool, field, place| {
        needed
            .then(|| design_point(beam, load, position, damping, s, field, place))
            .transpose()
    };
    Ok(DesignPoints {
        start: at(
            load.start,
            spec.needs_start_design_point(),
            "profile.accel_shaper_frequency",
            "start",
        )?,
        stop: at(
            load.stop,
            spec.needs_design_point(),
            "profile.shaper_frequency",
            "stop",
        )?,
    })
}

/// f_1 and the modal damping ratio of mode 1 with the mass at rest at `position` (m, the
/// stop or the start, named `place` in the error on `field`), placed as the scheme places it:
/// the default design point of an input shaper.
fn design_point(
    beam: &Beam,
    load: &Load,
    position: f64,
    damping: &Damping,
    s: &SolverSection,
    field: &str,
    place: &str,
) -> Result<DesignPoint, InputError> {
    let matrices = BeamMatrices::assemble(beam, load.gravity);
    let kin = Kinematics {
        position,
        velocity: 0.0,
        acceleration: 0.0,
    };
    let coupling = if load.model == LoadModel::Force {
        Vec::new()
    } else {
        Coupling::contacts(&matrices, load, solver::placement(s), kin)
    };
    let first = crate::modal::first_bending(&matrices, &coupling).map_err(|_| {
        InputError::new(
            field,
            format!("could not be found by modal analysis at the {place}; give it (Hz > 0)"),
        )
    })?;
    Ok(DesignPoint {
        frequency_hz: first.frequency_hz,
        damping_ratio: damping.ratio_at(first.angular),
    })
}
