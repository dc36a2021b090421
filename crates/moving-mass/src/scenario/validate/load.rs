//! The `[load]` section: the moving load (one mass, or several axles that move together) and
//! its travel.
//!
//! In the continuous scheme the travel may start and end off the beam (a vehicle approaching,
//! crossing and leaving): `load.start` and `load.stop` lie in [−10 L, 11 L], and an axle loads
//! the beam only while 0 ≤ x ≤ L. The nodal scheme is the paper's model: one mass, travel on
//! the beam ([0, L]).

use super::ranges::{
    LOAD_AXLE_OFFSET, LOAD_GRAVITY, LOAD_MASS, MAX_AXLES, SUSPENSION_DAMPING, SUSPENSION_STIFFNESS,
    SUSPENSION_UNSPRUNG_MASS,
};
use super::{DEFAULT_GRAVITY, in_range};
use crate::error::{InputError, quote};
use crate::model::{Axle, Beam, Load, LoadModel, Suspension};
use crate::scenario::{LoadSection, ProfileSpec, SuspensionSection};

/// Checks `[load]` against the validated beam and builds the [`Load`]; `profile` gives a
/// table profile's default travel ([`travel_ends`]); `nodal` whether the scheme is the nodal
/// one (travel on the beam, one mass).
pub(super) fn load(
    l: &LoadSection,
    profile: &ProfileSpec,
    beam: &Beam,
    nodal: bool,
) -> Result<Load, InputError> {
    let (start, stop) = travel_ends(l, profile)?;
    let load = load_between(l, start, stop, beam, nodal)?;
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

/// The [`Load`] travelling from `start` to `stop` (each checked as `load.start` /
/// `load.stop` against the scheme's travel range; they may be equal, as for a cycle that
/// returns to its start).
pub(super) fn load_between(
    l: &LoadSection,
    start: f64,
    stop: f64,
    beam: &Beam,
    nodal: bool,
) -> Result<Load, InputError> {
    let length = beam.length;
    let (lo, hi, unit) = travel_range(length, nodal);
    let axles = axles(l, nodal)?;
    let model = load_model(l.model.as_deref())?;
    let suspended = axles.iter().position(|a| a.suspension.is_some());
    if let (true, Some(i)) = (model != LoadModel::Mass, suspended) {
        return Err(InputError::new(
            suspension_path(l, i),
            format!(
                "needs load.model = \"mass\" (the unsprung mass follows the deflection with its convective terms; got {})",
                quote(model.name())
            ),
        ));
    }
    let load = Load {
        model,
        mass: axles.iter().map(Axle::total_mass).sum(),
        start: in_range("load.start", start, lo, hi, unit)?,
        stop: in_range("load.stop", stop, lo, hi, unit)?,
        gravity: LOAD_GRAVITY.check("load.gravity", l.gravity.unwrap_or(DEFAULT_GRAVITY))?,
        axles,
    };
    Ok(load)
}

/// The allowed travel, m: [0, L] in the nodal scheme, [−10 L, 11 L] in the continuous one.
pub(super) fn travel_range(length: f64, nodal: bool) -> (f64, f64, &'static str) {
    if nodal {
        (0.0, length, "m (on the beam; the nodal scheme)")
    } else {
        (
            -10.0 * length,
            11.0 * length,
            "m (-10 L to 11 L: the continuous scheme lets the load approach and leave the beam)",
        )
    }
}

/// The axles: `load.mass` as one axle at offset 0, or `load.axles` (exclusive; the first at
/// offset 0, every offset ≤ 0, at most [`MAX_AXLES`]; refused by the nodal scheme).
fn axles(l: &LoadSection, nodal: bool) -> Result<Vec<Axle>, InputError> {
    let list = match (l.mass, &l.axles) {
        (Some(_), Some(_)) => {
            return Err(InputError::new(
                "load.axles",
                "and load.mass are exclusive: give one mass or a list of axles",
            ));
        }
        (None, None) => {
            return Err(InputError::new(
                "load.mass",
                "is required in [load] (kg, in [0, 1e7]), or give load.axles",
            ));
        }
        (Some(m), None) => {
            let mass = LOAD_MASS.check("load.mass", m)?;
            let suspension = l
                .suspension
                .as_ref()
                .map(|s| suspension("load.suspension", s, "load.mass", mass, nodal))
                .transpose()?;
            return Ok(vec![Axle {
                offset: 0.0,
                mass,
                suspension,
            }]);
        }
        (None, Some(list)) => list,
    };
    if l.suspension.is_some() {
        return Err(InputError::new(
            "load.suspension",
            "applies to load.mass; with load.axles give each axle its own (load.axles[i].suspension)",
        ));
    }
    if nodal {
        return Err(InputError::new(
            "load.axles",
            "needs solver.scheme = \"continuous\" (the nodal scheme is the paper's single mass; use load.mass)",
        ));
    }
    if list.is_empty() || list.len() > MAX_AXLES {
        return Err(InputError::new(
            "load.axles",
            format!("must hold 1 to {MAX_AXLES} axles (got {})", list.len()),
        ));
    }
    let mut out = Vec::with_capacity(list.len());
    for (i, a) in list.iter().enumerate() {
        let offset = LOAD_AXLE_OFFSET.check(&format!("load.axles[{i}].offset"), a.offset)?;
        if i == 0 && offset != 0.0 {
            return Err(InputError::new(
                "load.axles[0].offset",
                format!(
                    "must be 0: the leading axle is the reference point the profile moves (got {offset} m)"
                ),
            ));
        }
        let mass_path = format!("load.axles[{i}].mass");
        let mass = LOAD_MASS.check(&mass_path, a.mass)?;
        let suspension = a
            .suspension
            .as_ref()
            .map(|s| {
                let path = format!("load.axles[{i}].suspension");
                suspension(&path, s, &mass_path, mass, nodal)
            })
            .transpose()?;
        out.push(Axle {
            offset,
            mass,
            suspension,
        });
    }
    Ok(out)
}

/// The key path of axle `i`'s suspension as the scenario wrote it.
fn suspension_path(l: &LoadSection, i: usize) -> String {
    if l.axles.is_some() {
        format!("load.axles[{i}].suspension")
    } else {
        "load.suspension".to_string()
    }
}

/// A suspension at `path` under a body of `body_mass` kg (its key `mass_path`): k, c and m_u in
/// their ranges, a body of positive mass, and the continuous scheme (the nodal scheme is the
/// paper's rigid mass).
fn suspension(
    path: &str,
    s: &SuspensionSection,
    mass_path: &str,
    body_mass: f64,
    nodal: bool,
) -> Result<Suspension, InputError> {
    if nodal {
        return Err(InputError::new(
            path,
            "needs solver.scheme = \"continuous\" (the nodal scheme is the paper's rigid mass)",
        ));
    }
    let out = Suspension {
        stiffness: SUSPENSION_STIFFNESS.check(&format!("{path}.stiffness"), s.stiffness)?,
        damping: SUSPENSION_DAMPING.check(&format!("{path}.damping"), s.damping)?,
        unsprung_mass: SUSPENSION_UNSPRUNG_MASS
            .check(&format!("{path}.unsprung_mass"), s.unsprung_mass)?,
    };
    if body_mass <= 0.0 {
        return Err(InputError::new(
            mass_path,
            format!(
                "must be > 0 kg with {path}: it is the sprung body's mass (the unsprung mass is {path}.unsprung_mass) (got {body_mass})"
            ),
        ));
    }
    Ok(out)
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
