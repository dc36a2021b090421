//! Scenario description: the user's inputs exactly as they appear in a scenario file, in SI
//! units, with every key named as in the README. [`Scenario::validate`] checks every value once
//! and turns it into a ready-made [`crate::model::Model`]; nothing downstream re-checks it.
//!
//! All sections reject unknown keys, so a misspelt key is an error, never silently ignored.

use std::io::Read;
use std::path::Path;

pub mod keys;
pub mod validate;

use serde::{Deserialize, Serialize};

pub use crate::profile::ProfileSpec;
pub use keys::{KEYS, Key, Value, ValueType};

pub mod examples;
mod read;

pub use read::line_of_key;

/// The largest scenario text read, bytes (16 MiB); larger files are refused unread.
pub const MAX_SCENARIO_BYTES: u64 = 16 * 1024 * 1024;

/// The bytes of the file at `path`, refused if it holds more than `limit` bytes: a regular
/// file by its size before reading, anything else (a pipe, `/dev/zero`) by reading at most
/// `limit + 1` bytes. The error says which limit was hit.
pub fn read_limited(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let too_big = || {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than the limit of {limit} bytes"),
        )
    };
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if meta.is_dir() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "is a directory",
        ));
    }
    if meta.is_file() && meta.len() > limit {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_big());
    }
    Ok(bytes)
}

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
    /// `[drive]`: what the machine that moves the mass can do (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drive: Option<DriveSection>,
    /// `[payload]`: a mass hanging from the load point on a rope (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload: Option<PayloadSection>,
}

/// `[payload]`: a payload hanging from the load point on a rope, swinging in the beam's plane
/// ([`crate::payload`]). `mass` and `rope_length` are required; the rope is rigid unless
/// `rope_stiffness` is given.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadSection {
    /// m_p, kg (required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// l, m (required): the unstretched rope length, constant (no hoisting).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rope_length: Option<f64>,
    /// k, N/m: an elastic rope (default: rigid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rope_stiffness: Option<f64>,
    /// c, N·s/m: damping along an elastic rope (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rope_damping: Option<f64>,
    /// θ₀, rad from the downward vertical (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_angle: Option<f64>,
}

/// `[drive]`: the limits of the drive that runs the motion. `simulate` warns when the profile
/// exceeds them; `tune` keeps every candidate within them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSection {
    /// V, m/s (required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_velocity: Option<f64>,
    /// A, m/s² (required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_acceleration: Option<f64>,
    /// B, m/s² (default A).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_deceleration: Option<f64>,
    /// J, m/s³ (default: not limited).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_jerk: Option<f64>,
}

/// `[beam]`: a uniform Euler-Bernoulli beam on its supports (default: pin at A, x = 0, roller at
/// B), with optional intermediate supports, added and point masses and springs.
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
    /// `"pinned-pinned"` (default: pin at A, roller at B), `"clamped-clamped"`,
    /// `"clamped-pinned"`, `"pinned-clamped"`, `"clamped-free"` or `"free-clamped"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub supports: Option<String>,
    /// x of extra pinned supports (v = 0), m from A, on nodes inside the beam.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intermediate_supports: Option<Vec<f64>>,
    /// Non-structural mass per length (rails, deck), kg/m (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub added_mass_per_length: Option<f64>,
    /// `"none"` (default) or `"self-weight"`: the reference shape of the rolling surface.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camber: Option<String>,
    /// Lumped masses fixed on nodes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_masses: Option<Vec<PointMassEntry>>,
    /// Vertical elastic supports on nodes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub springs: Option<Vec<SpringEntry>>,
}

/// One entry of `beam.point_masses`: `{ x = 8.0, mass = 150.0 }`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMassEntry {
    /// Position, m from A (on a node).
    pub x: f64,
    /// Mass, kg.
    pub mass: f64,
}

/// One entry of `beam.springs`: `{ x = 0.0, stiffness = 5e7 }`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringEntry {
    /// Position, m from A (on a node).
    pub x: f64,
    /// k, N/m.
    pub stiffness: f64,
}

/// `[load]`: the moving mass.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSection {
    /// m, kg: one mass at the reference point (exclusive with `axles`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Several masses that move together at fixed offsets from the reference point (exclusive
    /// with `mass`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axles: Option<Vec<AxleSection>>,
    /// L_AC, m from A. Required, except by a table profile, where it defaults to the table's
    /// first position.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// L_AD, m from A. Required, except by a table profile, where it defaults to the table's
    /// last position.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop: Option<f64>,
    /// g, m/s² (default 9.81).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<f64>,
    /// `"mass"` (default), `"mass-no-convective"` or `"force"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
}

/// One entry of `load.axles`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleSection {
    /// Offset from the reference point that follows the profile, m (0: the leading axle;
    /// negative: behind it).
    pub offset: f64,
    /// Mass, kg.
    pub mass: f64,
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
    /// ζ: η and β chosen so that both `frequencies` get this damping ratio (exclusive with
    /// nonzero coefficients).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratio: Option<f64>,
    /// [f₁, f₂], Hz, where `ratio` holds (default: the first two bending frequencies of the
    /// bare structure).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequencies: Option<Vec<f64>>,
}

/// `[solver]`: the time integration.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSection {
    /// `"continuous"` (default), `"nodal"` (the paper's node-synchronous scheme) or `"modal"`
    /// (modal superposition, [`crate::modal_scheme`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scheme: Option<String>,
    /// K, the number of bending modes of the modal scheme (default: every mode below the
    /// automatic cut-off, [`crate::modal_scheme::default_cutoff_hz`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<u64>,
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
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum SensorSpec {
    /// A position in m from A.
    Position(f64),
    /// `"mid"` or `"stop"`.
    Named(String),
}

/// Reads a number as a position and a string as a name; anything else is refused with the
/// words a user knows (`must be "mid", "stop" or a position in m`), not serde's "did not match
/// any variant of untagged enum". Names are checked by validation.
impl<'de> Deserialize<'de> for SensorSpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = SensorSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"mid\", \"stop\" or a position in m")
            }
            fn visit_f64<E>(self, v: f64) -> Result<SensorSpec, E> {
                Ok(SensorSpec::Position(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<SensorSpec, E> {
                Ok(SensorSpec::Position(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<SensorSpec, E> {
                Ok(SensorSpec::Position(v as f64))
            }
            fn visit_str<E>(self, v: &str) -> Result<SensorSpec, E> {
                Ok(SensorSpec::Named(v.to_string()))
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}
