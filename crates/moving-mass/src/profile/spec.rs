//! The `[profile]` section as one typed value: [`ProfileSpec`] (tagged by `kind`) plus the keys
//! every kind shares (`residual_time`, `residual_step`), and the step that turns it into a
//! [`Motion`] with every range checked.
//!
//! The TOML form is flat: `kind = "s-curve"`, `move_time = 3.0`, `accel_time = …` side by side.
//! Reading takes the whole table (unknown keys refused), then gives each kind only the keys it
//! uses: a key that another kind uses is refused with a message naming the key and the kind.
//! Writing emits the same keys in the same order as they are read, so a scenario written back
//! is read again unchanged.
//!
//! Building the motion ([`ProfileSpec::motion`]) needs, for a shaper without its design
//! frequency or damping ratio, mode 1 with the mass at rest at the stop ([`DesignPoint`]), or
//! at the start for the acceleration's shaper of a `limits` move. That modal solve is the
//! caller's separate step (validation does it only when [`ProfileSpec::needs_design_point`] or
//! [`ProfileSpec::needs_start_design_point`] says so).

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::{
    BaseShape, Cycloidal, DriveLimits, Limits, Motion, PhaseShaped, ProfileError, SCurve, Shaped,
    Shaper, TableProfile, Trapezoidal, UnitMotion,
};
use crate::error::{InputError, quote};
use crate::scenario::validate::ranges::{PROFILE_MOVE_TIME, bound, number};
use crate::validate::{in_range, non_negative, not_allowed, positive};

/// The profile kinds, as spelt by `profile.kind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProfileKind {
    /// Trapezoidal velocity.
    Trapezoidal,
    /// Trapezoid with constant-jerk corners.
    SCurve,
    /// A base motion convolved with an input shaper.
    Shaped,
    /// Cycloidal.
    Cycloidal,
    /// A spline through samples.
    Table,
    /// The time-optimal move under drive limits.
    Limits,
}

impl ProfileKind {
    /// Every kind, in the order the documentation lists them.
    pub const ALL: [ProfileKind; 6] = [
        ProfileKind::Trapezoidal,
        ProfileKind::SCurve,
        ProfileKind::Cycloidal,
        ProfileKind::Shaped,
        ProfileKind::Table,
        ProfileKind::Limits,
    ];

    /// The scenario spelling.
    pub fn name(self) -> &'static str {
        match self {
            ProfileKind::Trapezoidal => "trapezoidal",
            ProfileKind::SCurve => "s-curve",
            ProfileKind::Shaped => "shaped",
            ProfileKind::Cycloidal => "cycloidal",
            ProfileKind::Table => "table",
            ProfileKind::Limits => "limits",
        }
    }

    /// From the scenario spelling.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// An input shaper family (`profile.shaper`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShaperKind {
    /// Zero vibration (2 impulses over T_d/2).
    Zv,
    /// Zero vibration and derivative (3 impulses over T_d).
    Zvd,
    /// Extra insensitive, 5 % tolerance (3 impulses over about T_d).
    Ei,
}

impl ShaperKind {
    /// All shapers.
    pub const ALL: [ShaperKind; 3] = [ShaperKind::Zv, ShaperKind::Zvd, ShaperKind::Ei];

    /// The scenario spelling.
    pub fn name(self) -> &'static str {
        match self {
            ShaperKind::Zv => "zv",
            ShaperKind::Zvd => "zvd",
            ShaperKind::Ei => "ei",
        }
    }

    /// From the scenario spelling.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }

    /// The shaper designed at `f_hz` (Hz) and damping ratio `zeta` (EI with
    /// [`Shaper::EI_DEFAULT_TOLERANCE`]).
    pub fn design(self, f_hz: f64, zeta: f64) -> Result<Shaper, ProfileError> {
        match self {
            ShaperKind::Zv => Shaper::zv(f_hz, zeta),
            ShaperKind::Zvd => Shaper::zvd(f_hz, zeta),
            ShaperKind::Ei => Shaper::ei(f_hz, zeta, Shaper::EI_DEFAULT_TOLERANCE),
        }
    }
}

/// The base command of a shaped profile (`profile.base`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaseKind {
    /// Trapezoidal velocity (the default).
    Trapezoidal,
    /// S-curve (needs `jerk_time`).
    SCurve,
}

impl BaseKind {
    /// The scenario spelling.
    pub fn name(self) -> &'static str {
        match self {
            BaseKind::Trapezoidal => "trapezoidal",
            BaseKind::SCurve => "s-curve",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        [BaseKind::Trapezoidal, BaseKind::SCurve]
            .into_iter()
            .find(|k| k.name() == s)
    }
}

/// The kind-specific keys of `[profile]` (all times in s). Keys are optional where the file may
/// leave them out; [`ProfileSpec::motion`] reports a missing required key by its name.
///
/// Serialized flat, tagged by `kind` (`{"kind": "s-curve", "move_time": 3.0, ...}`), as in the
/// scenario file; reading refuses the keys the kind does not use, and `residual_time` /
/// `residual_step`, which belong to the section ([`crate::scenario::ProfileSection`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ProfileTable", into = "ProfileTable")]
pub enum ProfileSpec {
    /// `kind = "trapezoidal"`.
    Trapezoidal {
        /// t_m, s (required).
        move_time: Option<f64>,
        /// t_a, s (default 0).
        accel_time: Option<f64>,
        /// t_d, s (default 0).
        decel_time: Option<f64>,
    },
    /// `kind = "s-curve"`.
    SCurve {
        /// t_m, s (required).
        move_time: Option<f64>,
        /// t_a, s (default 0).
        accel_time: Option<f64>,
        /// t_d, s (default 0).
        decel_time: Option<f64>,
        /// t_j, s: each constant-jerk corner (required).
        jerk_time: Option<f64>,
    },
    /// `kind = "cycloidal"`.
    Cycloidal {
        /// t_m, s (required).
        move_time: Option<f64>,
    },
    /// `kind = "shaped"`.
    Shaped {
        /// t_m, s (required): the whole shaped move.
        move_time: Option<f64>,
        /// t_a of the base, s (default 0).
        accel_time: Option<f64>,
        /// t_d of the base, s (default 0).
        decel_time: Option<f64>,
        /// t_j of an s-curve base, s (required by it, refused by a trapezoidal base).
        jerk_time: Option<f64>,
        /// The base command (default trapezoidal).
        base: Option<BaseKind>,
        /// The shaper (required).
        shaper: Option<ShaperKind>,
        /// Design frequency, Hz (default: f_1 with the mass at the stop).
        shaper_frequency: Option<f64>,
        /// Design damping ratio (default: the modal damping of mode 1 at the stop).
        shaper_damping: Option<f64>,
        /// Design frequencies of a multi-mode shaper, Hz (instead of `shaper_frequency`): the
        /// shaper designed at each, convolved ([`Shaper::convolve`]), e.g. a crane girder's f_1m
        /// and its payload's pendulum frequency. 1 to [`MAX_SHAPER_FREQUENCIES`] entries.
        shaper_frequencies: Option<Vec<f64>>,
        /// The design damping ratio at each of `shaper_frequencies` (same length; default
        /// `shaper_damping`, else the modal damping of mode 1 at the stop, for each).
        shaper_dampings: Option<Vec<f64>>,
    },
    /// `kind = "table"`.
    Table {
        /// t_m, s: if given, must equal the last sample time.
        move_time: Option<f64>,
        /// Sample times, s (strictly increasing from 0).
        times: Option<Vec<f64>>,
        /// Sample positions, m from A (monotone).
        positions: Option<Vec<f64>>,
        /// A CSV file of the samples, resolved by the reader of the scenario file.
        file: Option<String>,
    },
    /// `kind = "limits"`: the time-optimal move under these limits; t_m is derived. With a
    /// `shaper` (and/or an `accel_shaper`) its deceleration (acceleration) phase is convolved
    /// with that shaper alone ([`PhaseShaped`]); t_m grows by the shapers' delay.
    Limits {
        /// V, m/s (required).
        max_velocity: Option<f64>,
        /// A, m/s² (required).
        max_acceleration: Option<f64>,
        /// J, m/s³ (default: no jerk limit, a trapezoidal velocity).
        max_jerk: Option<f64>,
        /// B, m/s² (default A).
        max_deceleration: Option<f64>,
        /// The deceleration's shaper (default: none).
        shaper: Option<ShaperKind>,
        /// Its design frequency, Hz (default: f_1 with the mass at the stop).
        shaper_frequency: Option<f64>,
        /// Its design damping ratio (default: the modal damping of mode 1 at the stop).
        shaper_damping: Option<f64>,
        /// The acceleration's shaper (default: none).
        accel_shaper: Option<ShaperKind>,
        /// Its design frequency, Hz (default: f_1 with the mass at the start).
        accel_shaper_frequency: Option<f64>,
        /// Its design damping ratio (default: the modal damping of mode 1 at the start).
        accel_shaper_damping: Option<f64>,
    },
}

impl ProfileSpec {
    /// The time-optimal move under `drive`, unshaped (the keys of `kind = "limits"`; B only
    /// where it differs from A).
    pub fn limits(drive: &DriveLimits) -> Self {
        ProfileSpec::Limits {
            max_velocity: Some(drive.max_velocity),
            max_acceleration: Some(drive.max_acceleration),
            max_jerk: drive.max_jerk,
            max_deceleration: (drive.max_deceleration != drive.max_acceleration)
                .then_some(drive.max_deceleration),
            shaper: None,
            shaper_frequency: None,
            shaper_damping: None,
            accel_shaper: None,
            accel_shaper_frequency: None,
            accel_shaper_damping: None,
        }
    }
}

impl Default for ProfileSpec {
    fn default() -> Self {
        ProfileSpec::Trapezoidal {
            move_time: None,
            accel_time: None,
            decel_time: None,
        }
    }
}

/// The most entries of `profile.shaper_frequencies` (each multiplies the shaper's impulses).
pub const MAX_SHAPER_FREQUENCIES: usize = 4;

/// Mode 1 with the mass at rest at the stop, the default design point of an input shaper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignPoint {
    /// f_1, Hz.
    pub frequency_hz: f64,
    /// Its modal damping ratio.
    pub damping_ratio: f64,
}

/// The design points a profile's shapers may take their defaults from.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DesignPoints {
    /// Mode 1 with the mass at rest at the start (a `limits` move's acceleration shaper).
    pub start: Option<DesignPoint>,
    /// Mode 1 with the mass at rest at the stop (every other shaper).
    pub stop: Option<DesignPoint>,
}

impl DesignPoints {
    /// Only the stop's design point.
    pub fn at_stop(stop: DesignPoint) -> Self {
        Self {
            start: None,
            stop: Some(stop),
        }
    }
}

/// The scenario keys of one shaper and where its default design point is.
struct ShaperKeys {
    shaper: &'static str,
    frequency: &'static str,
    damping: &'static str,
    at: &'static str,
}

/// The keys of the shaper of `kind = "shaped"` and of a `limits` move's deceleration.
const SHAPER_KEYS: ShaperKeys = ShaperKeys {
    shaper: "profile.shaper",
    frequency: "profile.shaper_frequency",
    damping: "profile.shaper_damping",
    at: "stop",
};

/// The keys of a `limits` move's acceleration shaper.
const ACCEL_SHAPER_KEYS: ShaperKeys = ShaperKeys {
    shaper: "profile.accel_shaper",
    frequency: "profile.accel_shaper_frequency",
    damping: "profile.accel_shaper_damping",
    at: "start",
};

impl ProfileSpec {
    /// The kind.
    pub fn kind(&self) -> ProfileKind {
        match self {
            ProfileSpec::Trapezoidal { .. } => ProfileKind::Trapezoidal,
            ProfileSpec::SCurve { .. } => ProfileKind::SCurve,
            ProfileSpec::Cycloidal { .. } => ProfileKind::Cycloidal,
            ProfileSpec::Shaped { .. } => ProfileKind::Shaped,
            ProfileSpec::Table { .. } => ProfileKind::Table,
            ProfileSpec::Limits { .. } => ProfileKind::Limits,
        }
    }

    /// t_m as given in the file, s.
    pub fn move_time(&self) -> Option<f64> {
        match *self {
            ProfileSpec::Trapezoidal { move_time, .. }
            | ProfileSpec::SCurve { move_time, .. }
            | ProfileSpec::Cycloidal { move_time }
            | ProfileSpec::Shaped { move_time, .. }
            | ProfileSpec::Table { move_time, .. } => move_time,
            ProfileSpec::Limits { .. } => None,
        }
    }

    /// Whether [`ProfileSpec::motion`] needs the [`DesignPoint`] at the stop: a shaped profile,
    /// or a `limits` move with a `shaper`, without its design frequency or damping ratio.
    pub fn needs_design_point(&self) -> bool {
        match self {
            ProfileSpec::Shaped {
                shaper_frequency,
                shaper_damping,
                shaper_frequencies,
                shaper_dampings,
                ..
            } => {
                (shaper_frequency.is_none() && shaper_frequencies.is_none())
                    || (shaper_damping.is_none() && shaper_dampings.is_none())
            }
            ProfileSpec::Limits {
                shaper: Some(_),
                shaper_frequency,
                shaper_damping,
                ..
            } => shaper_frequency.is_none() || shaper_damping.is_none(),
            _ => false,
        }
    }

    /// Whether [`ProfileSpec::motion`] needs the [`DesignPoint`] at the start: a `limits` move
    /// with an `accel_shaper` without its design frequency or damping ratio.
    pub fn needs_start_design_point(&self) -> bool {
        matches!(
            self,
            ProfileSpec::Limits { accel_shaper: Some(_), accel_shaper_frequency, accel_shaper_damping, .. }
                if accel_shaper_frequency.is_none() || accel_shaper_damping.is_none()
        )
    }

    /// The motion from `start` to `stop` (m from A, already checked), with every profile key
    /// range-checked; errors name the scenario key. `design` fills a shaper's missing
    /// frequency or damping ratio (see [`ProfileSpec::needs_design_point`] and
    /// [`ProfileSpec::needs_start_design_point`]).
    pub fn motion(
        &self,
        start: f64,
        stop: f64,
        design: DesignPoints,
    ) -> Result<Motion, InputError> {
        let design_point = design.stop;
        if let ProfileSpec::Table {
            move_time,
            times,
            positions,
            ..
        } = self
        {
            return table_motion(
                *move_time,
                times.as_deref(),
                positions.as_deref(),
                start,
                stop,
            );
        }
        if let ProfileSpec::Limits {
            max_velocity,
            max_acceleration,
            max_jerk,
            max_deceleration,
            shaper,
            shaper_frequency,
            shaper_damping,
            accel_shaper,
            accel_shaper_frequency,
            accel_shaper_damping,
        } = *self
        {
            let plan = limits_plan(
                max_velocity,
                max_acceleration,
                max_jerk,
                max_deceleration,
                start,
                stop,
            )?;
            let phases = PhaseShapers {
                accel: (accel_shaper, accel_shaper_frequency, accel_shaper_damping),
                decel: (shaper, shaper_frequency, shaper_damping),
            };
            return limits_motion(plan, start, stop, design, phases);
        }
        let tm = positive(
            "profile.move_time",
            self.move_time()
                .ok_or_else(|| InputError::new("profile.move_time", "is required (t_m, s > 0)"))?,
            "s",
        )?;
        let shape: Arc<dyn UnitMotion> = match self {
            ProfileSpec::Trapezoidal {
                accel_time,
                decel_time,
                ..
            } => Arc::new(trapezoid(*accel_time, *decel_time, tm)?),
            ProfileSpec::SCurve {
                accel_time,
                decel_time,
                jerk_time,
                ..
            } => {
                let t = trapezoid(*accel_time, *decel_time, tm)?;
                Arc::new(
                    SCurve::new(tm, t.accel_time, t.decel_time, required_jerk(*jerk_time)?)
                        .map_err(profile_error)?,
                )
            }
            ProfileSpec::Cycloidal { .. } => Arc::new(Cycloidal::new(tm).map_err(profile_error)?),
            ProfileSpec::Shaped {
                accel_time,
                decel_time,
                jerk_time,
                base,
                shaper,
                shaper_frequency,
                shaper_damping,
                shaper_frequencies,
                shaper_dampings,
                ..
            } => {
                let base = base_shape(*base, *accel_time, *decel_time, *jerk_time)?;
                let shaper = match shaper_frequencies {
                    None => designed_shaper(
                        &SHAPER_KEYS,
                        *shaper,
                        *shaper_frequency,
                        *shaper_damping,
                        design_point,
                    )?,
                    Some(fs) => multi_mode_shaper(
                        *shaper,
                        fs,
                        shaper_dampings.as_deref(),
                        *shaper_damping,
                        design_point,
                    )?,
                };
                Arc::new(Shaped::new(tm, base, shaper).map_err(profile_error)?)
            }
            ProfileSpec::Table { .. } | ProfileSpec::Limits { .. } => {
                unreachable!("handled above")
            }
        };
        Ok(Motion::new(start, stop, shape))
    }
}

/// A shaper (its scenario keys `keys`) at its design frequency and damping ratio, each taken
/// from `design_point` when left out.
fn designed_shaper(
    keys: &ShaperKeys,
    shaper: Option<ShaperKind>,
    shaper_frequency: Option<f64>,
    shaper_damping: Option<f64>,
    design_point: Option<DesignPoint>,
) -> Result<Shaper, InputError> {
    let (f, zeta) = match (shaper_frequency, shaper_damping, design_point) {
        (Some(f), Some(z), _) => (f, z),
        (f, z, Some(d)) => (f.unwrap_or(d.frequency_hz), z.unwrap_or(d.damping_ratio)),
        (_, _, None) => {
            return Err(InputError::new(
                keys.frequency,
                format!(
                    "could not be found by modal analysis at the {}; give it (Hz > 0)",
                    keys.at
                ),
            ));
        }
    };
    let f = positive(keys.frequency, f, "Hz")?;
    let zeta = in_range(keys.damping, zeta, 0.0, 0.99, "")?;
    let shaper = shaper.ok_or_else(|| {
        InputError::new(
            keys.shaper,
            "is required by kind = \"shaped\" (\"zv\", \"zvd\" or \"ei\")",
        )
    })?;
    shaper.design(f, zeta).map_err(|e| match e {
        ProfileError::EiNotConverged { .. } => InputError::new(keys.damping, e.to_string()),
        e => profile_error(e),
    })
}

/// The shaper designed at each of `frequencies` (`profile.shaper_frequencies`) with its
/// damping ratio (`dampings`, else `damping` or the design point's for all), convolved.
fn multi_mode_shaper(
    shaper: Option<ShaperKind>,
    frequencies: &[f64],
    dampings: Option<&[f64]>,
    damping: Option<f64>,
    design_point: Option<DesignPoint>,
) -> Result<Shaper, InputError> {
    let n = frequencies.len();
    if n == 0 || n > MAX_SHAPER_FREQUENCIES {
        return Err(InputError::new(
            "profile.shaper_frequencies",
            format!("must hold 1 to {MAX_SHAPER_FREQUENCIES} frequencies, Hz > 0 (got {n})"),
        ));
    }
    if let Some(z) = dampings.filter(|z| z.len() != n) {
        return Err(InputError::new(
            "profile.shaper_dampings",
            format!(
                "must hold one damping ratio per entry of profile.shaper_frequencies ({n}; got {})",
                z.len()
            ),
        ));
    }
    let mut out = Shaper::identity();
    for (i, &f) in frequencies.iter().enumerate() {
        let z = dampings
            .map(|z| z[i])
            .or(damping)
            .or(design_point.map(|d| d.damping_ratio));
        let one = designed_shaper(&SHAPER_KEYS, shaper, Some(f), z, design_point).map_err(|e| {
            let field = match e.field.as_str() {
                "profile.shaper_frequency" => "profile.shaper_frequencies",
                "profile.shaper_damping" if dampings.is_some() => "profile.shaper_dampings",
                other => other,
            };
            InputError::new(field, e.message)
        })?;
        out = out.convolve(&one);
    }
    Ok(out)
}

/// t_j, required by an s-curve.
fn required_jerk(jerk_time: Option<f64>) -> Result<f64, InputError> {
    jerk_time.ok_or_else(|| {
        InputError::new(
            "profile.jerk_time",
            "is required by an s-curve (t_j, s, in (0, min(t_a, t_d)/2])",
        )
    })
}

/// The base of a shaped profile, its times checked (its move time is set by [`Shaped::new`]).
fn base_shape(
    base: Option<BaseKind>,
    accel_time: Option<f64>,
    decel_time: Option<f64>,
    jerk_time: Option<f64>,
) -> Result<BaseShape, InputError> {
    let ta = non_negative("profile.accel_time", accel_time.unwrap_or(0.0), "s")?;
    let td = non_negative("profile.decel_time", decel_time.unwrap_or(0.0), "s")?;
    match base.unwrap_or(BaseKind::Trapezoidal) {
        BaseKind::Trapezoidal => {
            if jerk_time.is_some() {
                return Err(not_allowed(
                    "profile.jerk_time",
                    "by base = \"trapezoidal\" (an s-curve base uses it)",
                ));
            }
            Ok(BaseShape::Trapezoidal {
                accel_time: ta,
                decel_time: td,
            })
        }
        BaseKind::SCurve => Ok(BaseShape::SCurve {
            accel_time: ta,
            decel_time: td,
            jerk_time: required_jerk(jerk_time)?,
        }),
    }
}

/// The table profile's spline; `start`/`stop` must be its first and last positions.
fn table_motion(
    move_time: Option<f64>,
    times: Option<&[f64]>,
    positions: Option<&[f64]>,
    start: f64,
    stop: f64,
) -> Result<Motion, InputError> {
    let (Some(t), Some(x)) = (times, positions) else {
        return Err(InputError::new(
            "profile.times",
            "a table profile needs profile.times and profile.positions (or profile.file, a CSV of time_s, position_m)",
        ));
    };
    if t.len() != x.len() {
        return Err(InputError::new(
            "profile.positions",
            format!(
                "must have as many entries as profile.times ({} vs {})",
                x.len(),
                t.len()
            ),
        ));
    }
    let samples: Vec<(f64, f64)> = t.iter().copied().zip(x.iter().copied()).collect();
    let table = TableProfile::new(&samples).map_err(profile_error)?;
    for (field, given, table_value) in [
        ("load.start", start, table.start()),
        ("load.stop", stop, table.stop()),
    ] {
        if (given - table_value).abs() > 1e-9 * start.abs().max(stop.abs()).max(1.0) {
            return Err(InputError::new(
                field,
                format!(
                    "must equal the table's {} position {table_value} m (got {given} m)",
                    &field[5..]
                ),
            ));
        }
    }
    if let Some(tm) = move_time {
        if (tm - table.motion().move_time()).abs() > 1e-12 * tm.abs() {
            return Err(InputError::new(
                "profile.move_time",
                format!(
                    "must equal the table's last time {} s, or be left out (got {tm} s)",
                    table.motion().move_time()
                ),
            ));
        }
    }
    Ok(table.motion())
}

/// The limits profile's time-optimal move.
fn limits_plan(
    max_velocity: Option<f64>,
    max_acceleration: Option<f64>,
    max_jerk: Option<f64>,
    max_deceleration: Option<f64>,
    start: f64,
    stop: f64,
) -> Result<Limits, InputError> {
    let required = |key: &str, v: Option<f64>, unit: &str| {
        v.ok_or_else(|| {
            InputError::new(
                format!("profile.{key}"),
                format!("is required by kind = \"limits\" ({unit} > 0)"),
            )
        })
    };
    let v = positive(
        "profile.max_velocity",
        required("max_velocity", max_velocity, "m/s")?,
        "m/s",
    )?;
    let a = positive(
        "profile.max_acceleration",
        required("max_acceleration", max_acceleration, "m/s^2")?,
        "m/s^2",
    )?;
    let b = positive(
        "profile.max_deceleration",
        max_deceleration.unwrap_or(a),
        "m/s^2",
    )?;
    let j = max_jerk
        .map(|j| positive("profile.max_jerk", j, "m/s^3"))
        .transpose()?;
    let limits = DriveLimits {
        max_velocity: v,
        max_acceleration: a,
        max_deceleration: b,
        max_jerk: j,
    };
    Limits::new((stop - start).abs(), limits).map_err(|e| match e {
        ProfileError::OutOfRange {
            name: "distance", ..
        } => InputError::new("load.stop", "must differ from load.start"),
        e => profile_error(e),
    })
}

/// The shaper keys of a `limits` move's two phases: (kind, design frequency in Hz, design
/// damping ratio) each, as `profile.accel_shaper*` and `profile.shaper*` give them.
struct PhaseShapers {
    accel: (Option<ShaperKind>, Option<f64>, Option<f64>),
    decel: (Option<ShaperKind>, Option<f64>, Option<f64>),
}

/// The `limits` move `plan`, its phases shaped as the keys say; its move time must land in
/// [`PROFILE_MOVE_TIME`].
fn limits_motion(
    plan: Limits,
    start: f64,
    stop: f64,
    design: DesignPoints,
    phases: PhaseShapers,
) -> Result<Motion, InputError> {
    let (shaper, shaper_frequency, shaper_damping) = phases.decel;
    let (accel_shaper, accel_shaper_frequency, accel_shaper_damping) = phases.accel;
    let designed = |keys, kind: Option<ShaperKind>, f, z, at| match kind {
        Some(k) => designed_shaper(keys, Some(k), f, z, at),
        None => Ok(Shaper::identity()),
    };
    let shape: Arc<dyn UnitMotion> = if shaper.is_none() && accel_shaper.is_none() {
        Arc::new(plan)
    } else {
        let decel = designed(
            &SHAPER_KEYS,
            shaper,
            shaper_frequency,
            shaper_damping,
            design.stop,
        )?;
        let accel = designed(
            &ACCEL_SHAPER_KEYS,
            accel_shaper,
            accel_shaper_frequency,
            accel_shaper_damping,
            design.start,
        )?;
        let cruise = plan.cruise();
        Arc::new(
            PhaseShaped::new(Arc::new(plan), cruise, accel, decel)
                .map_err(|e| InputError::new(ACCEL_SHAPER_KEYS.shaper, e.to_string()))?,
        )
    };
    let tm = shape.move_time();
    if !PROFILE_MOVE_TIME.contains(tm) {
        return Err(InputError::new(
            "profile.max_velocity",
            format!(
                "the limits give a move time of {} s, outside profile.move_time's {PROFILE_MOVE_TIME}: check the units of the limits",
                bound(tm)
            ),
        ));
    }
    Ok(Motion::new(start, stop, shape))
}

/// A profile construction error as an input error on the scenario key it is about.
fn profile_error(e: ProfileError) -> InputError {
    let field = match &e {
        ProfileError::OutOfRange { name, .. } => match *name {
            "f_hz" => "profile.shaper_frequency".to_string(),
            "zeta" => "profile.shaper_damping".to_string(),
            // t_a + t_d > t_m: reported on t_d, as the trapezoid's own check does.
            "accel_time + decel_time" => "profile.decel_time".to_string(),
            n => format!("profile.{n}"),
        },
        ProfileError::ShaperTooLong { .. } => "profile.move_time".into(),
        ProfileError::InvalidBase { source, .. } => return profile_error((**source).clone()),
        ProfileError::EiNotConverged { .. } => "profile.shaper_damping".into(),
        ProfileError::NonMonotonePosition { .. } | ProfileError::ZeroTravel { .. } => {
            "profile.positions".into()
        }
        _ => "profile.times".into(),
    };
    InputError::new(field, e.to_string())
}

/// A sum of given times to 10 significant digits, as [`number`] writes it: the rounding of
/// the sum (`0.10000000000000009`) dropped, a real excess (`3.0000001`) kept.
fn digits10(v: f64) -> String {
    number(format!("{v:.9e}").parse().unwrap_or(v))
}

/// Validates (t_a, t_d) against t_m and builds the trapezoid.
fn trapezoid(ta: Option<f64>, td: Option<f64>, tm: f64) -> Result<Trapezoidal, InputError> {
    let ta = non_negative("profile.accel_time", ta.unwrap_or(0.0), "s")?;
    let td = non_negative("profile.decel_time", td.unwrap_or(0.0), "s")?;
    if ta + td > tm * (1.0 + 1e-12) {
        return Err(InputError::new(
            "profile.decel_time",
            format!(
                "t_a + t_d = {} s must not exceed t_m = {} s (t_d in [0, {}] s with t_a = {} s)",
                digits10(ta + td),
                number(tm),
                digits10((tm - ta).max(0.0)),
                number(ta)
            ),
        ));
    }
    Ok(Trapezoidal {
        move_time: tm,
        accel_time: ta,
        decel_time: td.min(tm - ta),
    })
}

/// The flat TOML form of `[profile]`: every key any kind uses, in the order they are written.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ProfileTable {
    pub(crate) kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) move_time: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) accel_time: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) decel_time: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) jerk_time: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) residual_time: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) residual_step: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) base: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) shaper: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) shaper_frequency: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) shaper_damping: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) shaper_frequencies: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) shaper_dampings: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) times: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) positions: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) file: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) max_velocity: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) max_acceleration: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) max_jerk: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) max_deceleration: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) accel_shaper: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) accel_shaper_frequency: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) accel_shaper_damping: Option<f64>,
}

impl From<crate::scenario::ProfileSection> for ProfileTable {
    fn from(p: crate::scenario::ProfileSection) -> Self {
        let mut t = ProfileTable {
            kind: p.spec.kind().name().into(),
            move_time: p.spec.move_time(),
            residual_time: p.residual_time,
            residual_step: p.residual_step,
            ..Default::default()
        };
        match p.spec {
            ProfileSpec::Trapezoidal {
                accel_time,
                decel_time,
                ..
            } => {
                t.accel_time = accel_time;
                t.decel_time = decel_time;
            }
            ProfileSpec::SCurve {
                accel_time,
                decel_time,
                jerk_time,
                ..
            } => {
                t.accel_time = accel_time;
                t.decel_time = decel_time;
                t.jerk_time = jerk_time;
            }
            ProfileSpec::Cycloidal { .. } => {}
            ProfileSpec::Shaped {
                accel_time,
                decel_time,
                jerk_time,
                base,
                shaper,
                shaper_frequency,
                shaper_damping,
                shaper_frequencies,
                shaper_dampings,
                ..
            } => {
                t.shaper_frequencies = shaper_frequencies;
                t.shaper_dampings = shaper_dampings;
                t.accel_time = accel_time;
                t.decel_time = decel_time;
                t.jerk_time = jerk_time;
                t.base = base.map(|b| b.name().into());
                t.shaper = shaper.map(|s| s.name().into());
                t.shaper_frequency = shaper_frequency;
                t.shaper_damping = shaper_damping;
            }
            ProfileSpec::Table {
                times,
                positions,
                file,
                ..
            } => {
                t.times = times;
                t.positions = positions;
                t.file = file;
            }
            ProfileSpec::Limits {
                max_velocity,
                max_acceleration,
                max_jerk,
                max_deceleration,
                shaper,
                shaper_frequency,
                shaper_damping,
                accel_shaper,
                accel_shaper_frequency,
                accel_shaper_damping,
            } => {
                t.max_velocity = max_velocity;
                t.max_acceleration = max_acceleration;
                t.max_jerk = max_jerk;
                t.max_deceleration = max_deceleration;
                t.shaper = shaper.map(|s| s.name().into());
                t.shaper_frequency = shaper_frequency;
                t.shaper_damping = shaper_damping;
                t.accel_shaper = accel_shaper.map(|s| s.name().into());
                t.accel_shaper_frequency = accel_shaper_frequency;
                t.accel_shaper_damping = accel_shaper_damping;
            }
        }
        t
    }
}

impl TryFrom<ProfileTable> for crate::scenario::ProfileSection {
    type Error = InputError;

    fn try_from(t: ProfileTable) -> Result<Self, InputError> {
        let kind = ProfileKind::parse(&t.kind).ok_or_else(|| {
            InputError::new(
                "profile.kind",
                format!(
                    "must be \"trapezoidal\", \"s-curve\", \"cycloidal\", \"shaped\", \"table\" or \"limits\" (got {})",
                    quote(&t.kind)
                ),
            )
        })?;
        t.refuse_unused(kind)?;
        t.refuse_conflicts()?;
        let spec = match kind {
            ProfileKind::Trapezoidal => ProfileSpec::Trapezoidal {
                move_time: t.move_time,
                accel_time: t.accel_time,
                decel_time: t.decel_time,
            },
            ProfileKind::SCurve => ProfileSpec::SCurve {
                move_time: t.move_time,
                accel_time: t.accel_time,
                decel_time: t.decel_time,
                jerk_time: t.jerk_time,
            },
            ProfileKind::Cycloidal => ProfileSpec::Cycloidal {
                move_time: t.move_time,
            },
            ProfileKind::Shaped => ProfileSpec::Shaped {
                move_time: t.move_time,
                accel_time: t.accel_time,
                decel_time: t.decel_time,
                jerk_time: t.jerk_time,
                base: parse_named(
                    "profile.base",
                    t.base.as_deref(),
                    BaseKind::parse,
                    "\"trapezoidal\" or \"s-curve\"",
                )?,
                shaper: parse_shaper("profile.shaper", t.shaper.as_deref())?,
                shaper_frequency: t.shaper_frequency,
                shaper_damping: t.shaper_damping,
                shaper_frequencies: t.shaper_frequencies,
                shaper_dampings: t.shaper_dampings,
            },
            ProfileKind::Table => ProfileSpec::Table {
                move_time: t.move_time,
                times: t.times,
                positions: t.positions,
                file: t.file,
            },
            ProfileKind::Limits => ProfileSpec::Limits {
                max_velocity: t.max_velocity,
                max_acceleration: t.max_acceleration,
                max_jerk: t.max_jerk,
                max_deceleration: t.max_deceleration,
                shaper: parse_shaper("profile.shaper", t.shaper.as_deref())?,
                shaper_frequency: t.shaper_frequency,
                shaper_damping: t.shaper_damping,
                accel_shaper: parse_shaper("profile.accel_shaper", t.accel_shaper.as_deref())?,
                accel_shaper_frequency: t.accel_shaper_frequency,
                accel_shaper_damping: t.accel_shaper_damping,
            },
        };
        Ok(Self {
            spec,
            residual_time: t.residual_time,
            residual_step: t.residual_step,
        })
    }
}

impl From<ProfileSpec> for ProfileTable {
    fn from(spec: ProfileSpec) -> Self {
        crate::scenario::ProfileSection {
            spec,
            residual_time: None,
            residual_step: None,
        }
        .into()
    }
}

impl TryFrom<ProfileTable> for ProfileSpec {
    type Error = InputError;

    fn try_from(t: ProfileTable) -> Result<Self, InputError> {
        let section = crate::scenario::ProfileSection::try_from(t)?;
        for (key, given) in [
            ("residual_time", section.residual_time.is_some()),
            ("residual_step", section.residual_step.is_some()),
        ] {
            if given {
                return Err(not_allowed(
                    &format!("profile.{key}"),
                    "by the profile kind (it belongs to the [profile] section)",
                ));
            }
        }
        Ok(section.spec)
    }
}

/// A shaper family from its spelling.
fn parse_shaper(field: &str, given: Option<&str>) -> Result<Option<ShaperKind>, InputError> {
    parse_named(field, given, ShaperKind::parse, "\"zv\", \"zvd\" or \"ei\"")
}

/// A named choice from its spelling; `allowed` lists the spellings for the message.
fn parse_named<T>(
    field: &str,
    given: Option<&str>,
    parse: impl Fn(&str) -> Option<T>,
    allowed: &str,
) -> Result<Option<T>, InputError> {
    given
        .map(|s| {
            parse(s).ok_or_else(|| {
                InputError::new(field, format!("must be {allowed} (got {})", quote(s)))
            })
        })
        .transpose()
}

impl ProfileTable {
    /// Refuses a multi-mode shaper's list keys beside the single-mode keys they replace, and
    /// `shaper_dampings` without `shaper_frequencies`.
    fn refuse_conflicts(&self) -> Result<(), InputError> {
        let lists = self.shaper_frequencies.is_some();
        if lists && self.shaper_frequency.is_some() {
            return Err(not_allowed(
                "profile.shaper_frequency",
                "with profile.shaper_frequencies (give every frequency in the list)",
            ));
        }
        if self.shaper_dampings.is_some() && !lists {
            return Err(not_allowed(
                "profile.shaper_dampings",
                "without profile.shaper_frequencies (use profile.shaper_damping)",
            ));
        }
        if self.shaper_dampings.is_some() && self.shaper_damping.is_some() {
            return Err(not_allowed(
                "profile.shaper_damping",
                "with profile.shaper_dampings (give every damping ratio in the list)",
            ));
        }
        Ok(())
    }

    /// Refuses the keys that `kind` does not use, naming the key and the kind.
    fn refuse_unused(&self, kind: ProfileKind) -> Result<(), InputError> {
        use ProfileKind as K;
        let keys = [
            (
                "accel_time",
                self.accel_time.is_some(),
                &[K::Trapezoidal, K::SCurve, K::Shaped][..],
            ),
            (
                "decel_time",
                self.decel_time.is_some(),
                &[K::Trapezoidal, K::SCurve, K::Shaped],
            ),
            (
                "jerk_time",
                self.jerk_time.is_some(),
                &[K::SCurve, K::Shaped],
            ),
            ("base", self.base.is_some(), &[K::Shaped]),
            ("shaper", self.shaper.is_some(), &[K::Shaped, K::Limits]),
            (
                "shaper_frequency",
                self.shaper_frequency.is_some(),
                &[K::Shaped, K::Limits],
            ),
            (
                "shaper_damping",
                self.shaper_damping.is_some(),
                &[K::Shaped, K::Limits],
            ),
            ("accel_shaper", self.accel_shaper.is_some(), &[K::Limits]),
            (
                "accel_shaper_frequency",
                self.accel_shaper_frequency.is_some(),
                &[K::Limits],
            ),
            (
                "accel_shaper_damping",
                self.accel_shaper_damping.is_some(),
                &[K::Limits],
            ),
            (
                "shaper_frequencies",
                self.shaper_frequencies.is_some(),
                &[K::Shaped],
            ),
            (
                "shaper_dampings",
                self.shaper_dampings.is_some(),
                &[K::Shaped],
            ),
            ("times", self.times.is_some(), &[K::Table]),
            ("positions", self.positions.is_some(), &[K::Table]),
            ("file", self.file.is_some(), &[K::Table]),
            ("max_velocity", self.max_velocity.is_some(), &[K::Limits]),
            (
                "max_acceleration",
                self.max_acceleration.is_some(),
                &[K::Limits],
            ),
            ("max_jerk", self.max_jerk.is_some(), &[K::Limits]),
            (
                "max_deceleration",
                self.max_deceleration.is_some(),
                &[K::Limits],
            ),
            (
                "move_time",
                self.move_time.is_some(),
                &[K::Trapezoidal, K::SCurve, K::Cycloidal, K::Shaped, K::Table],
            ),
        ];
        match keys
            .iter()
            .find(|(_, present, users)| *present && !users.contains(&kind))
        {
            Some((key, _, _)) => Err(not_allowed(
                &format!("profile.{key}"),
                &format!("by kind = \"{}\"", kind.name()),
            )),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    const BEAM: &str = "[beam]\nlength = 10.0\nelements = 20\nyoungs_modulus = 206.8e9\n\
        density = 7820.0\narea = 9.0024e-4\nsecond_moment = 1.04e-6\n\
        [load]\nmass = 70.0\nstart = 0.0\nstop = 5.0\n";

    /// The scenario with `profile` as its `[profile]` body.
    fn read(profile: &str) -> Result<Scenario, String> {
        toml::from_str(&format!("{BEAM}[profile]\n{profile}\n"))
            .map_err(|e| e.message().to_string())
    }

    /// The field of the validation error of `profile`.
    fn invalid(profile: &str) -> String {
        read(profile).unwrap().validate().unwrap_err().field
    }

    const TRAP: &str = "move_time = 3.0\naccel_time = 0.3\ndecel_time = 0.3\nresidual_time = 1.0";

    #[test]
    fn each_kind_reads_its_keys_and_writes_them_back_unchanged() {
        for body in [
            format!("kind = \"trapezoidal\"\n{TRAP}"),
            format!("kind = \"s-curve\"\n{TRAP}\njerk_time = 0.1"),
            "kind = \"cycloidal\"\nmove_time = 3.0\nresidual_step = 0.01".into(),
            format!(
                "kind = \"shaped\"\n{TRAP}\nbase = \"s-curve\"\njerk_time = 0.1\nshaper = \"ei\"\n\
                 shaper_frequency = 1.58\nshaper_damping = 0.01"
            ),
            "kind = \"table\"\ntimes = [0.0, 1.0, 2.0, 3.0]\npositions = [0.0, 1.0, 4.0, 5.0]"
                .into(),
            "kind = \"table\"\nfile = \"log.csv\"".into(),
        ] {
            let s = read(&body).unwrap_or_else(|e| panic!("{body}: {e}"));
            let text = toml::to_string(&s).unwrap();
            let again: Scenario = toml::from_str(&text).unwrap();
            assert_eq!(again, s, "{text}");
        }
        let s = read(&format!("kind = \"s-curve\"\n{TRAP}\njerk_time = 0.1")).unwrap();
        assert_eq!(
            s.profile.spec,
            ProfileSpec::SCurve {
                move_time: Some(3.0),
                accel_time: Some(0.3),
                decel_time: Some(0.3),
                jerk_time: Some(0.1),
            }
        );
        assert_eq!(s.profile.residual_time, Some(1.0));
        // Written in the order of the keys of the old flat section.
        let text = toml::to_string(&s.profile).unwrap();
        assert_eq!(
            text,
            "kind = \"s-curve\"\nmove_time = 3.0\naccel_time = 0.3\ndecel_time = 0.3\n\
             jerk_time = 0.1\nresidual_time = 1.0\n"
        );
    }

    #[test]
    fn the_spec_alone_is_tagged_by_kind_in_json() {
        let spec = ProfileSpec::Shaped {
            move_time: Some(3.0),
            accel_time: Some(0.5),
            decel_time: Some(0.5),
            jerk_time: None,
            base: None,
            shaper: Some(ShaperKind::Zvd),
            shaper_frequency: None,
            shaper_damping: None,
            shaper_frequencies: None,
            shaper_dampings: None,
        };
        let json = serde_json::to_string(&spec).unwrap();
        assert_eq!(
            json,
            r#"{"kind":"shaped","move_time":3.0,"accel_time":0.5,"decel_time":0.5,"shaper":"zvd"}"#
        );
        assert_eq!(serde_json::from_str::<ProfileSpec>(&json).unwrap(), spec);
        let e = serde_json::from_str::<ProfileSpec>(r#"{"kind":"cycloidal","residual_time":1.0}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("profile.residual_time"), "{e}");
    }

    #[test]
    fn keys_another_kind_uses_are_refused_naming_the_key_and_the_kind() {
        for (body, key, kind) in [
            (
                format!("kind = \"trapezoidal\"\n{TRAP}\njerk_time = 0.1"),
                "jerk_time",
                "trapezoidal",
            ),
            (
                format!("kind = \"trapezoidal\"\n{TRAP}\nshaper = \"zv\""),
                "shaper",
                "trapezoidal",
            ),
            (
                format!("kind = \"s-curve\"\n{TRAP}\nbase = \"s-curve\""),
                "base",
                "s-curve",
            ),
            (
                format!("kind = \"cycloidal\"\n{TRAP}"),
                "accel_time",
                "cycloidal",
            ),
            (
                format!("kind = \"shaped\"\n{TRAP}\ntimes = [0.0]"),
                "times",
                "shaped",
            ),
            (
                "kind = \"table\"\njerk_time = 0.1".into(),
                "jerk_time",
                "table",
            ),
        ] {
            let e = read(&body).unwrap_err();
            assert!(
                e.contains(&format!("profile.{key}")) && e.contains(&format!("kind = \"{kind}\"")),
                "{body}: {e}"
            );
        }
        let e = read("kind = \"trapezoid\"\nmove_time = 3.0").unwrap_err();
        assert!(
            e.starts_with("profile.kind: must be \"trapezoidal\""),
            "{e}"
        );
        let e = read("kind = \"shaped\"\nmove_time = 3.0\nshaper = \"zvdd\"").unwrap_err();
        assert!(
            e.starts_with("profile.shaper: must be \"zv\", \"zvd\" or \"ei\""),
            "{e}"
        );
        let e = read("kind = \"shaped\"\nmove_time = 3.0\nbase = \"cycloidal\"").unwrap_err();
        assert!(e.starts_with("profile.base:"), "{e}");
        // A key no kind knows is an unknown field, named by serde.
        let e = read("kind = \"trapezoidal\"\nmove_time = 3.0\nmovetime = 3.0").unwrap_err();
        assert!(e.contains("unknown field `movetime`"), "{e}");
    }

    #[test]
    fn profile_kinds_check_their_values() {
        let sc = |extra: &str| format!("kind = \"s-curve\"\n{TRAP}\n{extra}");
        assert!(read(&sc("jerk_time = 0.1")).unwrap().validate().is_ok());
        assert_eq!(invalid(&sc("")), "profile.jerk_time");
        assert_eq!(invalid(&sc("jerk_time = 0.2")), "profile.jerk_time");
        assert_eq!(
            invalid("kind = \"cycloidal\"\nresidual_time = 1.0"),
            "profile.move_time"
        );
        assert!(
            read("kind = \"cycloidal\"\nmove_time = 3.0")
                .unwrap()
                .validate()
                .is_ok()
        );
        let shaped =
            format!("kind = \"shaped\"\n{TRAP}\nshaper_frequency = 1.58\nshaper_damping = 0.0");
        let m = read(&format!("{shaped}\nshaper = \"zvd\""))
            .unwrap()
            .validate()
            .unwrap();
        assert!((m.motion().at(3.0).position - 5.0).abs() < 1e-12);
        assert_eq!(invalid(&shaped), "profile.shaper");
        let too_long = format!(
            "kind = \"shaped\"\n{TRAP}\nshaper = \"zvd\"\nshaper_frequency = 0.1\nshaper_damping = 0.0"
        );
        assert_eq!(invalid(&too_long), "profile.move_time");
        // A base whose t_a + t_d exceeds the time it runs (t_m minus the shaper's length) is
        // reported on a real key, profile.decel_time (it was "profile.accel_time + decel_time").
        let base_too_long = "kind = \"shaped\"\nmove_time = 3.0\naccel_time = 1.4\n\
            decel_time = 1.4\nshaper = \"zvd\"\nshaper_frequency = 1.58\nshaper_damping = 0.0";
        assert_eq!(invalid(base_too_long), "profile.decel_time");
        assert_eq!(
            invalid(&format!("{shaped}\nshaper = \"zv\"\njerk_time = 0.05")),
            "profile.jerk_time"
        );
        let table = |t: &str, x: &str| format!("kind = \"table\"\ntimes = {t}\npositions = {x}");
        let m = read(&table("[0.0, 1.0, 2.0, 3.0]", "[0.0, 1.0, 4.0, 5.0]"))
            .unwrap()
            .validate()
            .unwrap();
        assert_eq!(m.move_time(), 3.0);
        assert_eq!(
            invalid(&table("[0.0, 1.0, 2.0, 3.0]", "[0.0, 1.0, 4.0, 6.0]")),
            "load.stop"
        );
        assert_eq!(
            invalid(&table("[0.0, 1.0, 1.0, 3.0]", "[0.0, 1.0, 4.0, 5.0]")),
            "profile.times"
        );
        // Out and back: the continuous scheme carries it, the nodal scheme refuses it.
        let back = table("[0.0, 1.0, 2.0, 3.0]", "[0.0, 2.0, 1.0, 5.0]");
        assert!(read(&back).unwrap().validate().is_ok());
        let mut s = read(&back).unwrap();
        s.solver.scheme = Some("nodal".into());
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "profile.positions");
        assert!(
            e.message.contains("table row 2")
                && e.message.contains("solver.scheme = \"continuous\""),
            "{e}"
        );
    }

    #[test]
    fn a_shaper_without_its_design_point_takes_mode_1_at_the_stop() {
        let body = format!("kind = \"shaped\"\n{TRAP}\nshaper = \"zv\"");
        let spec = read(&body).unwrap().profile.spec;
        assert!(spec.needs_design_point());
        // Without the modal step the motion cannot be built, and says which key is missing.
        let e = spec.motion(0.0, 5.0, DesignPoints::default()).unwrap_err();
        assert_eq!(e.field, "profile.shaper_frequency");
        // With it: a ZV shaper at f lasts half a period.
        let at = DesignPoint {
            frequency_hz: 1.25,
            damping_ratio: 0.0,
        };
        let m = spec.motion(0.0, 5.0, DesignPoints::at_stop(at)).unwrap();
        let given = ProfileSpec::Shaped {
            move_time: Some(3.0),
            accel_time: Some(0.3),
            decel_time: Some(0.3),
            jerk_time: None,
            base: None,
            shaper: Some(ShaperKind::Zv),
            shaper_frequency: Some(1.25),
            shaper_damping: Some(0.0),
            shaper_frequencies: None,
            shaper_dampings: None,
        };
        assert!(!given.needs_design_point());
        let g = given.motion(0.0, 5.0, DesignPoints::default()).unwrap();
        for k in 0..=30 {
            let t = 0.1 * k as f64;
            assert_eq!(m.at(t), g.at(t), "t = {t}");
        }
        // Validation runs the modal step itself.
        assert!(read(&body).unwrap().validate().is_ok());
    }

    /// `shaper_frequencies`: the shaper is the convolution of the shaper at each frequency
    /// (checked against impulses built here: a ZV at f has A = 1/(1+K), K/(1+K) at 0 and
    /// T_d/2, K = exp(−ζπ/√(1−ζ²)), T_d = 1/(f√(1−ζ²)); the product of two ZVs has four
    /// impulses at the sums of times with the products of amplitudes); and the conflicting
    /// keys are refused by name.
    #[test]
    fn a_two_frequency_shaper_is_the_convolution_of_both() {
        let zv = |f: f64, z: f64| {
            let k = (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp();
            let td = 1.0 / (f * (1.0 - z * z).sqrt());
            [(0.0, 1.0 / (1.0 + k)), (0.5 * td, k / (1.0 + k))]
        };
        let mut want: Vec<(f64, f64)> = Vec::new();
        for (t1, a1) in zv(1.5, 0.02) {
            for (t2, a2) in zv(0.25, 0.0) {
                want.push((t1 + t2, a1 * a2));
            }
        }
        want.sort_by(|p, q| p.0.total_cmp(&q.0));
        let body = "kind = \"shaped\"\nmove_time = 6.0\naccel_time = 0.5\ndecel_time = 0.5\n\
                    shaper = \"zv\"\nshaper_frequencies = [1.5, 0.25]\nshaper_dampings = [0.02, 0.0]";
        let spec = read(body).unwrap().profile.spec;
        let shaper = match &spec {
            ProfileSpec::Shaped {
                shaper,
                shaper_frequencies: Some(f),
                shaper_dampings,
                shaper_damping,
                ..
            } => multi_mode_shaper(
                *shaper,
                f,
                shaper_dampings.as_deref(),
                *shaper_damping,
                None,
            )
            .unwrap(),
            other => panic!("{other:?}"),
        };
        assert_eq!(shaper.impulses().len(), 4);
        // Sums and products of a few f64 operations: 1e-12 is far above their rounding.
        for (got, want) in shaper.impulses().iter().zip(&want) {
            assert!((got.0 - want.0).abs() < 1e-12 && (got.1 - want.1).abs() < 1e-12);
        }
        // The motion ends at t_m at rest and reads back unchanged from its TOML form.
        let m = spec.motion(0.0, 5.0, DesignPoints::default()).unwrap();
        assert_eq!(m.at(6.0).position, 5.0);
        let sc = read(body).unwrap();
        let back: Scenario = toml::from_str(&toml::to_string(&sc).unwrap()).unwrap();
        assert_eq!(back.profile.spec, spec);
        for (extra, field) in [
            ("shaper_frequency = 1.0", "profile.shaper_frequency"),
            ("shaper_damping = 0.0", "profile.shaper_damping"),
        ] {
            let e = read(&format!("{body}\n{extra}")).unwrap_err();
            assert!(e.contains(field), "{e}");
        }
        let e =
            read("kind = \"shaped\"\nmove_time = 6.0\nshaper = \"zv\"\nshaper_dampings = [0.0]")
                .unwrap_err();
        assert!(e.contains("profile.shaper_dampings"), "{e}");
        let bad = "kind = \"shaped\"\nmove_time = 6.0\nshaper = \"zv\"\nshaper_frequencies = [1.0, 2.0]\nshaper_dampings = [0.0]";
        let e = read(bad)
            .unwrap()
            .profile
            .spec
            .motion(0.0, 5.0, DesignPoints::default())
            .unwrap_err();
        assert_eq!(e.field, "profile.shaper_dampings");
        let bad = "kind = \"shaped\"\nmove_time = 6.0\nshaper = \"zv\"\nshaper_frequencies = []";
        let e = read(bad)
            .unwrap()
            .profile
            .spec
            .motion(0.0, 5.0, DesignPoints::default())
            .unwrap_err();
        assert_eq!(e.field, "profile.shaper_frequencies");
    }

    /// A limits move with `shaper` / `accel_shaper`: the design points it needs, the move time
    /// it gains (ZV on the deceleration alone: T_d/4; on both: T_a/4 + T_d/4), the TOML round
    /// trip, and the keys refused elsewhere or when the cruise is too short, by name.
    #[test]
    fn a_limits_move_shapes_its_phases_apart() {
        let limits =
            "kind = \"limits\"\nmax_velocity = 1.0\nmax_acceleration = 0.5\nmax_jerk = 5.0";
        // D = 5 m: 2.1 s phases, a 2.9 s cruise, 7.1 s in all.
        let plain = read(limits).unwrap().profile.spec;
        assert!(!plain.needs_design_point() && !plain.needs_start_design_point());
        let t0 = plain
            .motion(0.0, 5.0, DesignPoints::default())
            .unwrap()
            .move_time();
        assert!((t0 - 7.1).abs() < 1e-12);
        let dec = read(&format!("{limits}\nshaper = \"zv\""))
            .unwrap()
            .profile
            .spec;
        assert!(dec.needs_design_point() && !dec.needs_start_design_point());
        let e = dec.motion(0.0, 5.0, DesignPoints::default()).unwrap_err();
        assert_eq!(e.field, "profile.shaper_frequency");
        let stop = DesignPoint {
            frequency_hz: 2.0,
            damping_ratio: 0.0,
        };
        let m = dec.motion(0.0, 5.0, DesignPoints::at_stop(stop)).unwrap();
        assert!(
            (m.move_time() - (t0 + 0.125)).abs() < 1e-12,
            "{}",
            m.move_time()
        );
        let body = format!(
            "{limits}\nshaper = \"zv\"\nshaper_frequency = 2.0\nshaper_damping = 0.0\naccel_shaper = \"zv\""
        );
        let both = read(&body).unwrap().profile.spec;
        assert!(!both.needs_design_point() && both.needs_start_design_point());
        let e = both
            .motion(0.0, 5.0, DesignPoints::at_stop(stop))
            .unwrap_err();
        assert_eq!(e.field, "profile.accel_shaper_frequency");
        assert!(e.message.contains("at the start"), "{e}");
        let at = DesignPoints {
            start: Some(DesignPoint {
                frequency_hz: 4.0,
                damping_ratio: 0.0,
            }),
            stop: None,
        };
        let m = both.motion(0.0, 5.0, at).unwrap();
        assert!((m.move_time() - (t0 + 0.0625 + 0.125)).abs() < 1e-12);
        let sc = read(&body).unwrap();
        let back: Scenario = toml::from_str(&toml::to_string(&sc).unwrap()).unwrap();
        assert_eq!(back.profile.spec, both);
        // Validation runs the modal steps itself.
        assert!(sc.validate().is_ok());
        // The acceleration's shaper needs the cruise to outlast t_last − δ (ZVD at 0.1 Hz:
        // 10 s − 5 s, against a 2.9 s cruise).
        let long = format!(
            "{limits}\naccel_shaper = \"zvd\"\naccel_shaper_frequency = 0.1\naccel_shaper_damping = 0.0"
        );
        let e = read(&long)
            .unwrap()
            .profile
            .spec
            .motion(0.0, 5.0, DesignPoints::default())
            .unwrap_err();
        assert_eq!(e.field, "profile.accel_shaper");
        // Keys of another kind are refused by name.
        let e = read(&format!(
            "kind = \"trapezoidal\"\n{TRAP}\naccel_shaper = \"zv\""
        ))
        .unwrap_err();
        assert!(e.contains("profile.accel_shaper"), "{e}");
        let e = read(&format!("{limits}\nshaper_frequencies = [1.0]")).unwrap_err();
        assert!(e.contains("profile.shaper_frequencies"), "{e}");
        let e = read(&format!("{limits}\naccel_shaper = \"zz\"")).unwrap_err();
        assert!(e.contains("profile.accel_shaper"), "{e}");
    }

    /// t_a + t_d over t_m is reported with the sum's rounding dropped (0.1 + 0.2 is printed
    /// 0.3, not 0.30000000000000004) and a real excess kept.
    #[test]
    fn the_corner_sum_is_printed_without_rounding_noise() {
        let body = |ta: &str, td: &str| {
            format!(
                "kind = \"trapezoidal\"\nmove_time = 0.25\naccel_time = {ta}\ndecel_time = {td}"
            )
        };
        let e = read(&body("0.1", "0.2"))
            .unwrap()
            .profile
            .spec
            .motion(0.0, 5.0, DesignPoints::default())
            .unwrap_err();
        assert_eq!(e.field, "profile.decel_time");
        assert!(
            e.message
                .starts_with("t_a + t_d = 0.3 s must not exceed t_m = 0.25 s"),
            "{e}"
        );
        assert!(
            e.message.contains("t_d in [0, 0.15] s with t_a = 0.1 s"),
            "{e}"
        );
        let e = read(&body("0.125", "0.1250001"))
            .unwrap()
            .profile
            .spec
            .motion(0.0, 5.0, DesignPoints::default())
            .unwrap_err();
        assert!(e.message.starts_with("t_a + t_d = 0.2500001 s"), "{e}");
    }
}
