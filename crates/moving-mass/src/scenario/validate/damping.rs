//! The `[damping]` section: Rayleigh coefficients C = η M(t) + β K.

use super::non_negative;
use crate::error::InputError;
use crate::model::Damping;
use crate::scenario::DampingSection;

/// Checks `[damping]` and builds the [`Damping`].
pub(super) fn damping(d: &DampingSection) -> Result<Damping, InputError> {
    Ok(Damping {
        mass_coefficient: non_negative("damping.mass_coefficient", d.mass_coefficient, "1/s")?,
        stiffness_coefficient: non_negative(
            "damping.stiffness_coefficient",
            d.stiffness_coefficient,
            "s",
        )?,
    })
}
