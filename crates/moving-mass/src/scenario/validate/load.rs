//! The `[load]` section: the moving mass and its travel.

use super::ranges::{LOAD_GRAVITY, LOAD_MASS};
use super::{DEFAULT_GRAVITY, in_range};
use crate::error::InputError;
use crate::model::{Beam, Load, LoadModel};
use crate::scenario::LoadSection;

/// Checks `[load]` against the validated beam and builds the [`Load`].
pub(super) fn load(l: &LoadSection, beam: &Beam) -> Result<Load, InputError> {
    let length = beam.length;
    let load = Load {
        model: load_model(l.model.as_deref())?,
        mass: LOAD_MASS.check("load.mass", l.mass)?,
        start: in_range("load.start", l.start, 0.0, length, "m (on the beam)")?,
        stop: in_range("load.stop", l.stop, 0.0, length, "m (on the beam)")?,
        gravity: LOAD_GRAVITY.check("load.gravity", l.gravity.unwrap_or(DEFAULT_GRAVITY))?,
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
    Ok(load)
}

/// `load.model`: `"mass"` (default), `"mass-no-convective"` or `"force"`.
fn load_model(name: Option<&str>) -> Result<LoadModel, InputError> {
    match name.unwrap_or("mass") {
        "mass" => Ok(LoadModel::Mass),
        "mass-no-convective" => Ok(LoadModel::MassNoConvective),
        "force" => Ok(LoadModel::Force),
        other => Err(InputError::new(
            "load.model",
            format!("must be \"mass\", \"mass-no-convective\" or \"force\" (got \"{other}\")"),
        )),
    }
}
