//! The `[beam]` section: geometry, material and mesh.

use super::positive;
use crate::error::InputError;
use crate::model::{Beam, MAX_ELEMENTS};
use crate::scenario::BeamSection;

/// Checks `[beam]` and builds the [`Beam`].
pub(super) fn beam(b: &BeamSection) -> Result<Beam, InputError> {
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
    Ok(Beam {
        length,
        elements: b.elements as usize,
        youngs_modulus: positive("beam.youngs_modulus", b.youngs_modulus, "Pa")?,
        density: positive("beam.density", b.density, "kg/m^3")?,
        area: positive("beam.area", b.area, "m^2")?,
        second_moment: positive("beam.second_moment", b.second_moment, "m^4")?,
    })
}
