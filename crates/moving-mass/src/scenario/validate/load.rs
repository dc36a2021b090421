//! The `[load]` section: the moving mass and its travel.

use super::ranges::{LOAD_GRAVITY, LOAD_MASS};
use super::{DEFAULT_GRAVITY, in_range};
use crate::error::{InputError, quote};
use crate::model::{Beam, Load, LoadModel};
use crate::scenario::{LoadSection, ProfileSpec};

/// Checks `[load]` against the validated beam and builds the [`Load`]; `profile` gives a
/// table profile's default travel ([`travel_ends`]).
pub(super) fn load(
    l: &LoadSection,
    profile: &ProfileSpec,
    beam: &Beam,
) -> Result<Load, InputError> {
    let length = beam.length;
    let (start, stop) = travel_ends(l, profile)?;
    let load = Load {
        model: load_model(l.model.as_deref())?,
        mass: LOAD_MASS.check("load.mass", l.mass)?,
        start: in_range("load.start", start, 0.0, length, "m (on the beam)")?,
        stop: in_range("load.stop", stop, 0.0, length, "m (on the beam)")?,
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

/// `load.start` and `load.stop`, m: as given, or for a table profile the table's first and
/// last positions where left out.
fn travel_ends(l: &LoadSection, profile: &ProfileSpec) -> Result<(f64, f64), InputError> {
    let table = match profile {
        ProfileSpec::Table {
            positions: Some(p), ..
        } if !p.is_empty() => Some((p[0], p[p.len() - 1])),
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
        pick("load.start", l.start, table.map(|t| t.0))?,
        pick("load.stop", l.stop, table.map(|t| t.1))?,
    ))
}

/// `load.model`: `"mass"` (default), `"mass-no-convective"` or `"force"`.
fn load_model(name: Option<&str>) -> Result<LoadModel, InputError> {
    match name.unwrap_or("mass") {
        "mass" => Ok(LoadModel::Mass),
        "mass-no-convective" => Ok(LoadModel::MassNoConvective),
        "force" => Ok(LoadModel::Force),
        other => Err(InputError::new(
            "load.model",
            format!(
                "must be \"mass\", \"mass-no-convective\" or \"force\" (got {})",
                quote(other)
            ),
        )),
    }
}
