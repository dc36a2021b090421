//! Scenario description: the user's inputs exactly as they appear in a scenario file, in SI
//! units, with every key named as in the README. [`Scenario::validate`] checks every value once
//! and turns it into a ready-made [`crate::model::Model`]; nothing downstream re-checks it.
//!
//! All sections reject unknown keys, so a misspelt key is an error, never silently ignored.

pub mod keys;
pub mod validate;

use serde::{Deserialize, Serialize};

pub use crate::profile::ProfileSpec;
pub use keys::{KEYS, Key, Value, ValueType};

/// A whole scenario file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `[beam]`: geometry, material and mesh.
    pub beam: BeamSection,
    /// `[load]`: the moving mass and its travel.
    pub load: LoadSection,
    /// `[profile]`: how the mass moves in time.
    pub profile: ProfileSection,
    /// `[damping]`: Rayleigh coefficients.
    #[serde(default)]
    pub damping: DampingSection,
    /// `[solver]`: time-integration scheme.
    #[serde(default)]
    pub solver: SolverSection,
    /// `[output]`: where the response is read.
    #[serde(default)]
    pub output: OutputSection,
}

/// `[beam]`: a uniform simply supported Euler-Bernoulli beam, pin at A (x = 0), roller at B.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamSection {
    /// L_AB, m.
    pub length: f64,
    /// n_fe, number of equal elements.
    pub elements: u64,
    /// E, Pa.
    pub youngs_modulus: f64,
    /// ρ, kg/m³.
    pub density: f64,
    /// A, m².
    pub area: f64,
    /// I, m⁴.
    pub second_moment: f64,
}

/// `[load]`: the moving mass.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSection {
    /// m, kg.
    pub mass: f64,
    /// L_AC, m from A.
    pub start: f64,
    /// L_AD, m from A.
    pub stop: f64,
    /// g, m/s² (default 9.81).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<f64>,
    /// `"mass"` (default), `"mass-no-convective"` or `"force"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
}

/// `[profile]`: the motion of the mass. The kind and its keys are one typed value
/// ([`ProfileSpec`]); `residual_time` and `residual_step` apply to every kind. In TOML the keys
/// sit side by side (`kind = "s-curve"`, `move_time = 3.0`, ...); a key the kind does not use
/// is refused.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(
    try_from = "crate::profile::spec::ProfileTable",
    into = "crate::profile::spec::ProfileTable"
)]
pub struct ProfileSection {
    /// `kind` and the keys of that kind.
    pub spec: ProfileSpec,
    /// t_r, s: time simulated after the mass stops.
    pub residual_time: Option<f64>,
    /// Δt_r, s: step of the residual region in the nodal scheme.
    pub residual_step: Option<f64>,
}

/// `[damping]`: Rayleigh damping C = η M(t) + β K.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSection {
    /// η, 1/s.
    #[serde(default)]
    pub mass_coefficient: f64,
    /// β, s.
    #[serde(default)]
    pub stiffness_coefficient: f64,
}

/// `[solver]`: the time integration.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSection {
    /// `"continuous"` (default) or `"nodal"` (the paper's node-synchronous scheme).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scheme: Option<String>,
    /// γ, the Newmark amplitude decay factor (default 0.005, as in the paper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// Δt, s: the fixed step of the continuous scheme (default: from the highest frequency of
    /// interest, see the README).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_step: Option<f64>,
    /// `"static"` (default: at rest in static equilibrium with the mass at its start) or
    /// `"undeformed"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<String>,
}

/// `[output]`: the sensor.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// `"mid"` (default), `"stop"`, or a position in m from A.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor: Option<SensorSpec>,
}

/// Where the response is read.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SensorSpec {
    /// A position in m from A.
    Position(f64),
    /// `"mid"` or `"stop"`.
    Named(String),
}
