//! What surrounds a tune run, kept out of the front ends (command line, server, Python): the
//! search scenario with another scheme ([`with_scheme`]), the drive limits from a scenario's
//! `[drive]` and per-limit overrides ([`drive_limits`]), and the verification of the
//! recommendation with the scenario's own scheme ([`verify_recommended`]).

use serde::Serialize;

use super::{Report, Row};
use crate::analysis::{self, Summary};
use crate::error::{InputError, Result};
use crate::profile::DriveLimits;
use crate::scenario::Scenario;

/// The schemes a search may run with.
pub const SCHEMES: [&str; 3] = ["continuous", "nodal", "modal"];

/// The scenario the search runs on: `scheme` (one of [`SCHEMES`]) in place of the scenario's,
/// with the keys only the other schemes use dropped (`solver.modes` outside the modal scheme,
/// `solver.time_step` in the nodal one, `profile.residual_step` outside it). Errors name
/// `scheme`.
pub fn with_scheme(s: &Scenario, scheme: &str) -> Result<Scenario, InputError> {
    if !SCHEMES.contains(&scheme) {
        return Err(InputError::new(
            "scheme",
            format!("must be continuous, nodal or modal (got \"{scheme}\")"),
        ));
    }
    let mut t = s.clone();
    t.solver.scheme = Some(scheme.into());
    if scheme != "modal" {
        t.solver.modes = None;
    }
    if scheme == "nodal" {
        t.solver.time_step = None;
    } else {
        t.profile.residual_step = None;
    }
    Ok(t)
}

/// The drive limits of a run: the scenario's `[drive]` (`scenario`), each limit replaced by the
/// override given (m/s, m/s², m/s³; `max_acceleration` sets the deceleration limit too). None
/// when nothing is overridden (the run then uses the scenario's `[drive]` itself). Without a
/// `[drive]`, overriding any limit needs both `max_velocity` and `max_acceleration`; the error
/// names the missing one. The values' ranges are checked by [`super::Options::check`].
pub fn drive_limits(
    scenario: Option<DriveLimits>,
    max_velocity: Option<f64>,
    max_acceleration: Option<f64>,
    max_jerk: Option<f64>,
) -> Result<Option<DriveLimits>, InputError> {
    if max_velocity.is_none() && max_acceleration.is_none() && max_jerk.is_none() {
        return Ok(None);
    }
    let need = |x: Option<f64>, name: &str| {
        x.ok_or_else(|| {
            InputError::new(
                name,
                "is required with the other drive limits (or a [drive] section in the scenario)",
            )
        })
    };
    let v = need(
        max_velocity.or(scenario.map(|d| d.max_velocity)),
        "max_velocity",
    )?;
    let a = need(
        max_acceleration.or(scenario.map(|d| d.max_acceleration)),
        "max_acceleration",
    )?;
    let b = match (max_acceleration, scenario) {
        (Some(a), _) => a,
        (None, Some(d)) => d.max_deceleration,
        (None, None) => a,
    };
    Ok(Some(DriveLimits {
        max_velocity: v,
        max_acceleration: a,
        max_deceleration: b,
        max_jerk: max_jerk.or(scenario.and_then(|d| d.max_jerk)),
    }))
}

/// The recommendation run again with the scenario's own scheme.
#[derive(Clone, Debug, Serialize)]
pub struct Verified {
    /// The Region-2 deflection rms the search found (with its scheme), m.
    pub searched_rms_m: Option<f64>,
    /// The summary with the scenario's own scheme.
    pub summary: Summary,
}

/// After a search with another scheme ([`with_scheme`]): the recommended row's scenario gets
/// `original`'s solver (and residual step) back, is simulated, and replaces the row's
/// scenario (so `recommended.toml` holds the scenario's scheme). None when nothing is
/// recommended.
///
/// # Errors
/// The scenario's validation and simulation errors.
pub fn verify_recommended(original: &Scenario, report: &mut Report) -> Result<Option<Verified>> {
    let Some(i) = report.recommended else {
        return Ok(None);
    };
    let row: &mut Row = &mut report.rows[i];
    let mut v = row.scenario.clone();
    v.solver = original.solver.clone();
    v.profile.residual_step = original.profile.residual_step;
    let summary = analysis::summarize(&v.validate()?)?;
    let searched_rms_m = row.rms.residual.dynamic_deflection_m;
    row.scenario = v;
    Ok(Some(Verified {
        searched_rms_m,
        summary,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: DriveLimits = DriveLimits {
        max_velocity: 1.0,
        max_acceleration: 2.0,
        max_deceleration: 3.0,
        max_jerk: Some(4.0),
    };

    #[test]
    fn overrides_replace_single_limits() {
        assert_eq!(drive_limits(Some(D), None, None, None).unwrap(), None);
        let d = drive_limits(Some(D), None, None, Some(9.0))
            .unwrap()
            .unwrap();
        assert_eq!((d.max_velocity, d.max_deceleration), (1.0, 3.0));
        assert_eq!(d.max_jerk, Some(9.0));
        // An acceleration override sets both ramps.
        let d = drive_limits(Some(D), None, Some(5.0), None)
            .unwrap()
            .unwrap();
        assert_eq!((d.max_acceleration, d.max_deceleration), (5.0, 5.0));
        let d = drive_limits(None, Some(1.0), Some(2.0), None)
            .unwrap()
            .unwrap();
        assert_eq!((d.max_deceleration, d.max_jerk), (2.0, None));
        let e = drive_limits(None, None, Some(2.0), None).unwrap_err();
        assert_eq!(e.field, "max_velocity");
        let e = drive_limits(None, Some(1.0), None, None).unwrap_err();
        assert_eq!(e.field, "max_acceleration");
    }

    #[test]
    fn schemes_are_checked_and_their_keys_dropped() {
        let mut s = Scenario::default();
        s.solver.modes = Some(10);
        s.solver.time_step = Some(1e-3);
        assert_eq!(with_scheme(&s, "fast").unwrap_err().field, "scheme");
        let m = with_scheme(&s, "modal").unwrap();
        assert_eq!(m.solver.modes, Some(10));
        let n = with_scheme(&s, "nodal").unwrap();
        assert_eq!((n.solver.modes, n.solver.time_step), (None, None));
    }
}
