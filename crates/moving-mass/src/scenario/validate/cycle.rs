//! `[[moves]]`: a cycle of moves instead of one `[profile]` (built as one
//! [`crate::profile::Cycle`] motion).
//!
//! Rules: `[profile]` is left out (each move has its own kind and keys; the last move's
//! `dwell` is the residual time); 1 to [`MAX_MOVES`] moves; `load.start` is where the first
//! move starts and is required; `load.stop` may be left out and, if given, must equal the last
//! move's `to`; every `to` lies in the travel range of `load.start` (the continuous scheme's
//! [−10 L, 11 L]) and differs from the previous position; `dwell` in [`MOVES_DWELL`] (default
//! 0); a table profile is not a move (a table already carries any position history); the nodal
//! scheme is refused (its grid follows one monotone move). `output.settle_band_m` is only used
//! by a cycle.

use super::load::{load_between, travel_range};
use super::profile::{check_ranges, design_points};
use super::ranges::{MAX_MOVES, MOVES_DWELL, OUTPUT_SETTLE_BAND};
use crate::error::InputError;
use crate::model::{Beam, Damping, Load};
use crate::profile::{Cycle, Motion, ProfileKind};
use crate::scenario::{MoveSection, OutputSection, ProfileSection, Scenario};

/// The load of a cycle: from `load.start` to the last move's `to`, every `to` checked.
pub(super) fn load(
    s: &Scenario,
    moves: &[MoveSection],
    beam: &Beam,
    nodal: bool,
) -> Result<Load, InputError> {
    refuse_profile(&s.profile)?;
    if nodal {
        return Err(InputError::new(
            "moves",
            "need solver.scheme = \"continuous\" or \"modal\" (the nodal scheme's grid follows one monotone move)",
        ));
    }
    if moves.is_empty() || moves.len() > MAX_MOVES {
        return Err(InputError::new(
            "moves",
            format!("must hold 1 to {MAX_MOVES} moves (got {})", moves.len()),
        ));
    }
    let start = s.load.start.ok_or_else(|| {
        InputError::new(
            "load.start",
            "is required with [[moves]] (where the first move starts, m from A)",
        )
    })?;
    let (lo, hi, unit) = travel_range(beam.length, false);
    let mut previous = super::in_range("load.start", start, lo, hi, unit)?;
    for (i, m) in moves.iter().enumerate() {
        let to = super::in_range(&format!("moves[{i}].to"), m.to, lo, hi, unit)?;
        if to == previous {
            return Err(InputError::new(
                format!("moves[{i}].to"),
                format!("must differ from where the move starts, {previous} m (each move travels)"),
            ));
        }
        MOVES_DWELL.check(&format!("moves[{i}].dwell"), m.dwell.unwrap_or(0.0))?;
        if m.spec.kind() == ProfileKind::Table {
            return Err(InputError::new(
                format!("moves[{i}].kind"),
                "a table profile is not a move of a cycle (a table carries any position history itself: give it as [profile]); use \"trapezoidal\", \"s-curve\", \"cycloidal\", \"shaped\" or \"limits\"",
            ));
        }
        previous = to;
    }
    if let Some(stop) = s.load.stop {
        if stop != previous {
            return Err(InputError::new(
                "load.stop",
                format!(
                    "must equal the last move's to = {previous} m with [[moves]], or be left out (got {stop} m)"
                ),
            ));
        }
    }
    load_between(&s.load, start, previous, beam, false)
}

/// `[profile]` must be left out: the first key it sets is named.
fn refuse_profile(p: &ProfileSection) -> Result<(), InputError> {
    if p.is_unset() {
        return Ok(());
    }
    let key = if p.residual_time.is_some() {
        "residual_time"
    } else if p.residual_step.is_some() {
        "residual_step"
    } else {
        "kind"
    };
    Err(InputError::new(
        format!("profile.{key}"),
        "is not used with [[moves]] (each move has its own kind and keys; the last move's dwell is the residual time); remove [profile]",
    ))
}

/// The cycle's motion and its residual time (the last move's dwell), every move's profile
/// keys checked as `[profile]`'s are and named `moves[i].KEY`.
pub(super) fn motion(
    moves: &[MoveSection],
    s: &Scenario,
    beam: &Beam,
    load: &Load,
    damping: &Damping,
) -> Result<(Motion, f64), InputError> {
    let mut legs = Vec::with_capacity(moves.len());
    let mut from = load.start;
    for (i, m) in moves.iter().enumerate() {
        let named = |e: InputError| in_move(i, e);
        let section = ProfileSection {
            spec: m.spec.clone(),
            residual_time: None,
            residual_step: None,
        };
        check_ranges(&section).map_err(named)?;
        let leg = Load {
            start: from,
            stop: m.to,
            ..load.clone()
        };
        let design = design_points(&m.spec, beam, &leg, damping, &s.solver).map_err(named)?;
        let motion = m.spec.motion(from, m.to, design).map_err(named)?;
        legs.push((motion, m.dwell.unwrap_or(0.0)));
        from = m.to;
    }
    let residual_time = legs.last().map_or(0.0, |l| l.1);
    let cycle = Cycle::new(legs).map_err(|e| InputError::new("moves", e.to_string()))?;
    Ok((cycle.into_motion(), residual_time))
}

/// An error of a move's profile (`profile.max_jerk`, or `load.stop` for its end) on the
/// move's key (`moves[1].max_jerk`, `moves[1].to`).
fn in_move(i: usize, e: InputError) -> InputError {
    let field = match (e.field.strip_prefix("profile."), e.field.as_str()) {
        (Some(key), _) => format!("moves[{i}].{key}"),
        (None, "load.stop" | "load.start") => format!("moves[{i}].to"),
        (None, other) => other.to_string(),
    };
    InputError::new(field, e.message)
}

/// `output.settle_band_m`, m: only with `[[moves]]` (`None`: 5 % of each move's peak).
pub(super) fn settle_band(o: &OutputSection, cycle: bool) -> Result<Option<f64>, InputError> {
    match (o.settle_band_m, cycle) {
        (None, _) => Ok(None),
        (Some(_), false) => Err(super::not_allowed(
            "output.settle_band_m",
            "without [[moves]] (it sets the settling band of a cycle's stops)",
        )),
        (Some(b), true) => OUTPUT_SETTLE_BAND
            .check("output.settle_band_m", b)
            .map(Some),
    }
}

/// With a payload every stop of a cycle lies on the beam, as `load.start` and `load.stop` must
/// (the trolley holding the rope stays on it).
pub(super) fn on_beam_with_payload(moves: &[MoveSection], beam: &Beam) -> Result<(), InputError> {
    for (i, m) in moves.iter().enumerate() {
        if !(0.0..=beam.length).contains(&m.to) {
            return Err(InputError::new(
                format!("moves[{i}].to"),
                format!(
                    "must be in [0, {}] m with [payload] (the trolley holding the rope stays on the beam; got {} m)",
                    beam.length, m.to
                ),
            ));
        }
    }
    Ok(())
}
