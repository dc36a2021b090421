//! The `[payload]` section: a mass hanging from the load point on a rope. Optional; with it,
//! `mass` and `rope_length` are required, the rope is rigid unless `rope_stiffness` is given,
//! `rope_damping` (elastic rope only) defaults to 0 and `initial_angle` to 0.
//!
//! The payload is coupled in the continuous scheme only: the nodal scheme (the paper's) and the
//! modal scheme refuse it. It hangs from one contact that stays on the beam, so `load.axles`
//! (several contacts: which one holds the rope?) is refused and `load.start`, `load.stop` must
//! lie in [0, L].

use super::ranges::{
    PAYLOAD_INITIAL_ANGLE, PAYLOAD_MASS, PAYLOAD_ROPE_DAMPING, PAYLOAD_ROPE_LENGTH,
    PAYLOAD_ROPE_STIFFNESS,
};
use crate::error::InputError;
use crate::model::{Beam, Load, Payload};
use crate::scenario::PayloadSection;

/// Checks `[payload]` against the scheme and the load, and builds its [`Payload`].
pub(super) fn payload(
    p: Option<&PayloadSection>,
    scheme: &str,
    load: &Load,
    beam: &Beam,
) -> Result<Option<Payload>, InputError> {
    let Some(p) = p else { return Ok(None) };
    if scheme != "continuous" {
        return Err(InputError::new(
            "payload",
            format!(
                "needs solver.scheme = \"continuous\" (the {scheme} scheme does not couple a hanging payload)"
            ),
        ));
    }
    if load.axles.len() > 1 {
        return Err(InputError::new(
            "load.axles",
            "cannot carry a [payload]: the rope hangs from one contact (use load.mass)",
        ));
    }
    for (key, x) in [("load.start", load.start), ("load.stop", load.stop)] {
        if !(0.0..=beam.length).contains(&x) {
            return Err(InputError::new(
                key,
                format!(
                    "must be in [0, {}] m with a [payload]: the rope hangs from the beam (got {x})",
                    beam.length
                ),
            ));
        }
    }
    let required = |key: &str, v: Option<f64>, range: &str| {
        v.ok_or_else(|| {
            InputError::new(
                format!("payload.{key}"),
                format!("is required in [payload] (a finite number in {range})"),
            )
        })
    };
    let mass = PAYLOAD_MASS.check(
        "payload.mass",
        required("mass", p.mass, &PAYLOAD_MASS.to_string())?,
    )?;
    let rope_length = PAYLOAD_ROPE_LENGTH.check(
        "payload.rope_length",
        required(
            "rope_length",
            p.rope_length,
            &PAYLOAD_ROPE_LENGTH.to_string(),
        )?,
    )?;
    let rope_stiffness = p
        .rope_stiffness
        .map(|k| PAYLOAD_ROPE_STIFFNESS.check("payload.rope_stiffness", k))
        .transpose()?;
    let rope_damping = match (p.rope_damping, rope_stiffness) {
        (None, _) => 0.0,
        (Some(_), None) => {
            return Err(super::not_allowed(
                "payload.rope_damping",
                "by a rigid rope (give payload.rope_stiffness for an elastic one)",
            ));
        }
        (Some(c), Some(_)) => PAYLOAD_ROPE_DAMPING.check("payload.rope_damping", c)?,
    };
    let initial_angle =
        PAYLOAD_INITIAL_ANGLE.check("payload.initial_angle", p.initial_angle.unwrap_or(0.0))?;
    Ok(Some(Payload {
        mass,
        rope_length,
        rope_stiffness,
        rope_damping,
        initial_angle,
    }))
}
