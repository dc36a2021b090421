//! The `[damping]` section: Rayleigh coefficients C = η M(t) + β K.

use super::ranges::{DAMPING_MASS_COEFFICIENT, DAMPING_STIFFNESS_COEFFICIENT};
use crate::error::InputError;
use crate::model::Damping;
use crate::scenario::DampingSection;

/// Checks `[damping]` and builds the [`Damping`].
pub(super) fn damping(d: &DampingSection) -> Result<Damping, InputError> {
    Ok(Damping {
        mass_coefficient: DAMPING_MASS_COEFFICIENT
            .check("damping.mass_coefficient", d.mass_coefficient)?,
        stiffness_coefficient: DAMPING_STIFFNESS_COEFFICIENT
            .check("damping.stiffness_coefficient", d.stiffness_coefficient)?,
    })
}
