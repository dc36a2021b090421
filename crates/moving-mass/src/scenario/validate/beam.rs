//! The `[beam]` section: geometry, material and mesh.

use super::ranges::{
    BEAM_AREA, BEAM_DENSITY, BEAM_ELEMENTS, BEAM_LENGTH, BEAM_SECOND_MOMENT, BEAM_YOUNGS_MODULUS,
};
use crate::error::InputError;
use crate::model::{Beam, Camber};
use crate::scenario::BeamSection;

/// Checks `[beam]` and builds the [`Beam`].
pub(super) fn beam(b: &BeamSection) -> Result<Beam, InputError> {
    let length = BEAM_LENGTH.check("beam.length", b.length)?;
    if !BEAM_ELEMENTS.contains(b.elements as f64) {
        return Err(InputError::new(
            "beam.elements",
            format!(
                "must be a whole number in {BEAM_ELEMENTS} (got {})",
                b.elements
            ),
        ));
    }
    Ok(Beam {
        length,
        elements: b.elements as usize,
        youngs_modulus: BEAM_YOUNGS_MODULUS.check("beam.youngs_modulus", b.youngs_modulus)?,
        density: BEAM_DENSITY.check("beam.density", b.density)?,
        area: BEAM_AREA.check("beam.area", b.area)?,
        second_moment: BEAM_SECOND_MOMENT.check("beam.second_moment", b.second_moment)?,
        camber: camber(b.camber.as_deref())?,
    })
}

/// `beam.camber`: `"none"` (default) or `"self-weight"`.
fn camber(name: Option<&str>) -> Result<Camber, InputError> {
    match name.unwrap_or("none") {
        "none" => Ok(Camber::None),
        "self-weight" => Ok(Camber::SelfWeight),
        other => Err(InputError::new(
            "beam.camber",
            format!(
                "must be \"none\" or \"self-weight\" (got {})",
                crate::error::quote(other)
            ),
        )),
    }
}
