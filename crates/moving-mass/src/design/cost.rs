//! What tune minimises: the residual objective ([`ResidualObjective`]) and its cost.
//!
//! With g the Region-2 rms of the dynamic deflection at the sensor (m) and s the Region-2 rms
//! of the payload's sway angle (rad, `rms.residual.sway_angle_rad`), g₀ and s₀ those of the
//! unshaped move (t_a = t_d = 0) of the same case at the same move time:
//!
//! - `girder`: cost = g (m), the default without a `[payload]`;
//! - `sway`: cost = s (rad);
//! - `both`: cost = max(g/g₀, s/s₀) (dimensionless), the default with a `[payload]`: the
//!   larger of the two residuals, each relative to the unshaped move's.
//!
//! The reduction of a design against the references is 1 − cost/cost₀ (for `both`,
//! cost₀ = 1), so that for `girder` it is the deflection rms reduction of the table, and for
//! `both` it is the smaller of the two reductions. `sway` and `both` need a payload.
//!
//! The unshaped move's velocity steps swing the payload by impulses across the rope
//! ([`crate::payload`], velocity steps), so s₀ > 0.

use serde::{Deserialize, Serialize};

use crate::analysis::Summary;
use crate::error::InputError;

/// The residual a tune run minimises (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResidualObjective {
    /// Region-2 rms of the girder's dynamic deflection, m.
    Girder,
    /// Region-2 rms of the payload's sway angle, rad.
    Sway,
    /// The larger of both, each divided by the unshaped move's.
    Both,
}

impl ResidualObjective {
    /// The spelling of `--objective` and of the JSON option.
    pub fn name(self) -> &'static str {
        match self {
            ResidualObjective::Girder => "girder",
            ResidualObjective::Sway => "sway",
            ResidualObjective::Both => "both",
        }
    }

    /// From its spelling.
    pub fn parse(s: &str) -> Option<Self> {
        [Self::Girder, Self::Sway, Self::Both]
            .into_iter()
            .find(|o| o.name() == s)
    }

    /// The objective of a run: `given`, else `both` with a payload and `girder` without;
    /// `sway` or `both` without a payload is an error naming `objective`.
    pub fn resolve(given: Option<Self>, payload: bool) -> Result<Self, InputError> {
        match (given, payload) {
            (None, true) => Ok(Self::Both),
            (None, false) => Ok(Self::Girder),
            (Some(o @ (Self::Sway | Self::Both)), false) => Err(InputError::new(
                "objective",
                format!(
                    "\"{}\" needs a [payload] in the scenario (without one: \"girder\")",
                    o.name()
                ),
            )),
            (Some(o), _) => Ok(o),
        }
    }

    /// Whether the cost needs the unshaped move's residuals.
    pub fn needs_reference(self) -> bool {
        self == Self::Both
    }

    /// The cost of `r` (module docs); `unshaped` is used by `both` only. A missing sway rms
    /// (no payload) is NaN, never a silent zero.
    pub fn cost(self, r: Residuals, unshaped: Option<Residuals>) -> f64 {
        let sway = r.sway_rad.unwrap_or(f64::NAN);
        match self {
            Self::Girder => r.girder_m,
            Self::Sway => sway,
            Self::Both => match unshaped {
                Some(u) => {
                    let g = r.girder_m / u.girder_m;
                    let s = sway / u.sway_rad.unwrap_or(f64::NAN);
                    // NaN in either is NaN (f64::max would drop it).
                    if g.is_nan() || s.is_nan() {
                        f64::NAN
                    } else {
                        g.max(s)
                    }
                }
                None => f64::NAN,
            },
        }
    }

    /// 1 − cost(r)/cost(unshaped) (module docs).
    pub fn reduction(self, r: Residuals, unshaped: Residuals) -> f64 {
        1.0 - self.cost(r, Some(unshaped)) / self.cost(unshaped, Some(unshaped))
    }
}

/// The two Region-2 residuals of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residuals {
    /// Region-2 rms of the dynamic deflection at the sensor, m (NaN when not computed).
    pub girder_m: f64,
    /// Region-2 rms of the sway angle, rad (None without a payload).
    pub sway_rad: Option<f64>,
}

impl Residuals {
    /// From a summary.
    pub fn of(s: &Summary) -> Self {
        Self {
            girder_m: s.rms.residual.dynamic_deflection_m.unwrap_or(f64::NAN),
            sway_rad: s.rms.residual.sway_angle_rad,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(g: f64, s: f64) -> Residuals {
        Residuals {
            girder_m: g,
            sway_rad: Some(s),
        }
    }

    /// `both` is the larger of the normalised residuals, whichever it is; the reduction of
    /// `both` is the smaller of the two reductions; `girder` and `sway` are the residuals.
    #[test]
    fn both_takes_the_larger_normalised_residual() {
        let un = r(2e-3, 0.04);
        // Girder 10 % of unshaped, sway 25 %: the sway decides.
        let a = r(2e-4, 0.01);
        assert!((ResidualObjective::Both.cost(a, Some(un)) - 0.25).abs() < 1e-15);
        // Girder 50 %, sway 5 %: the girder decides.
        let b = r(1e-3, 0.002);
        assert!((ResidualObjective::Both.cost(b, Some(un)) - 0.5).abs() < 1e-15);
        assert!((ResidualObjective::Both.reduction(b, un) - 0.5).abs() < 1e-15);
        assert!((ResidualObjective::Both.reduction(a, un) - 0.75).abs() < 1e-15);
        assert_eq!(ResidualObjective::Girder.cost(a, None), 2e-4);
        assert_eq!(ResidualObjective::Sway.cost(a, None), 0.01);
        assert!((ResidualObjective::Girder.reduction(a, un) - 0.9).abs() < 1e-15);
        // No sway: NaN, not zero.
        let none = Residuals {
            girder_m: 1e-3,
            sway_rad: None,
        };
        assert!(ResidualObjective::Both.cost(none, Some(un)).is_nan());
        assert!(ResidualObjective::Sway.cost(none, None).is_nan());
    }

    #[test]
    fn the_default_follows_the_payload_and_sway_needs_one() {
        assert_eq!(
            ResidualObjective::resolve(None, true).unwrap(),
            ResidualObjective::Both
        );
        assert_eq!(
            ResidualObjective::resolve(None, false).unwrap(),
            ResidualObjective::Girder
        );
        for o in [ResidualObjective::Sway, ResidualObjective::Both] {
            assert_eq!(
                ResidualObjective::resolve(Some(o), false)
                    .unwrap_err()
                    .field,
                "objective"
            );
        }
        assert_eq!(
            ResidualObjective::parse("both"),
            Some(ResidualObjective::Both)
        );
        assert_eq!(ResidualObjective::parse("deck"), None);
    }
}
