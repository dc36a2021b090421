//! The `[drive]` section: the limits of the machine that runs the motion (velocity,
//! acceleration, deceleration, jerk). Optional; with it, `max_velocity` and `max_acceleration`
//! are required, `max_deceleration` defaults to `max_acceleration` and `max_jerk` to none.

use super::ranges::{MAX_ACCELERATION, MAX_JERK, MAX_VELOCITY};
use crate::error::InputError;
use crate::profile::DriveLimits;
use crate::scenario::DriveSection;

/// Checks `[drive]` and builds its [`DriveLimits`].
pub(super) fn drive(d: Option<&DriveSection>) -> Result<Option<DriveLimits>, InputError> {
    let Some(d) = d else { return Ok(None) };
    let required = |key: &str, v: Option<f64>, unit: &str| {
        v.ok_or_else(|| {
            InputError::new(
                format!("drive.{key}"),
                format!("is required in [drive] (a finite number in {unit})"),
            )
        })
    };
    let a = MAX_ACCELERATION.check(
        "drive.max_acceleration",
        required(
            "max_acceleration",
            d.max_acceleration,
            &MAX_ACCELERATION.to_string(),
        )?,
    )?;
    Ok(Some(DriveLimits {
        max_velocity: MAX_VELOCITY.check(
            "drive.max_velocity",
            required("max_velocity", d.max_velocity, &MAX_VELOCITY.to_string())?,
        )?,
        max_acceleration: a,
        max_deceleration: MAX_ACCELERATION
            .check("drive.max_deceleration", d.max_deceleration.unwrap_or(a))?,
        max_jerk: d
            .max_jerk
            .map(|j| MAX_JERK.check("drive.max_jerk", j))
            .transpose()?,
    }))
}
