//! Designing a motion profile by simulation: for each profile kind, the parameters that leave
//! the least residual vibration (Region-2 rms of the dynamic deflection at the sensor) at a
//! given move time, or the shortest move time that keeps it under a bound; with the paper's
//! rule t_a = t_d = T_1m and the unshaped move (t_a = t_d = 0) as references, and a
//! robustness band over payload and stop-point perturbations.
//!
//! # Searches
//!
//! Every candidate is a [`Design`] (the free parameters of one kind), turned into a typed
//! [`ProfileSpec`] ([`Design::spec`]) that replaces the user's `profile.spec`
//! (`residual_time` and `residual_step` kept); that scenario is validated and run by
//! [`crate::analysis::summarize`]. So the numbers of a row are exactly those of simulating
//! [`Row::scenario`].
//!
//! The stages of [`tune`], one module each: the searches ([`search`]: grid, Brent, move-time
//! scan), the robustness band ([`robustness`]) and the recommendation ([`recommend`]).
//!
//! - trapezoidal: x = t_a = t_d ∈ [0, t_m/2];
//! - s-curve: x = t_a = t_d ∈ (0, t_m/2] and r = t_j/t_a ∈ (0, 1/2] (2-D);
//! - shaped: for each shaper (ZV, ZVD, EI with 5 % tolerance) designed at f_1m with the modal
//!   damping ratio of mode 1 at the stop, a trapezoidal base with x = t_a = t_d ∈
//!   [0, (t_m − t_last)/2] (the base runs for t_m − t_last);
//! - limits (under drive limits only; not with a payload): the time-optimal move with its
//!   phases shaped apart ([`crate::profile::PhaseShaped`]), one space per shaper family: the
//!   deceleration alone shaped, and both phases shaped (the acceleration at f_1 and ζ with the
//!   mass at the start); its velocity limit lowered so that, with the shapers' delay, the move
//!   lasts t_m ([`crate::profile::Limits::lasting`]). The free parameter is the deceleration's
//!   design frequency k·f_1m (the deceleration runs before the stop, where the frequency
//!   differs): a grid of k ([`search::PHASED_FREQUENCY_FACTORS`]), its best point refined by
//!   Brent between its neighbours;
//! - cycloidal: no free parameter at a fixed move time.
//!
//! A 1-D search evaluates a uniform grid of x (spacing at most [`Options::grid_periods`] · T_1m,
//! at least [`Options::min_grid`] points), takes the [`Options::brackets`] best local minima of
//! the grid and refines each on [x_{i−1}, x_{i+1}] by a bounded Brent search (golden sections
//! and parabolic steps) on the *squared* rms, to [`Options::tolerance`] s; the best point seen
//! wins. The residual rms against a timing parameter oscillates (for the paper's case, dips
//! about 0.25 s apart in t_a = t_d), so several valleys are refined, not just the best grid
//! point's. The rms near a dip is V-shaped (the modulus of a complex amplitude), its square a
//! parabola, which the parabolic steps exploit. The s-curve adds the r levels
//! [`SCURVE_RATIOS`] to the grid and refines ⌈brackets/2⌉ starts by Brent searches in x, then
//! r, then x again.
//!
//! With a residual bound ([`Options::max_residual`]) each kind's move time is scanned
//! geometrically over [`Options::move_time_range`] × t_m ([`Options::move_time_scan`] points,
//! in fixed chunks of 4 from the shortest, stopping after the chunk holding the first feasible
//! one), each scanned t_m running the inner search above; then [`Options::move_time_bisections`]
//! bisections between the last infeasible and the first feasible scanned t_m. The residual is
//! not monotone in t_m, so an isolated feasible t_m shorter than the first feasible scan point
//! can be missed; the reported one is feasible.
//!
//! The grid points and brackets run in parallel (rayon); every refinement chain is
//! sequential, and every choice (best point, best bracket, ties) is made on the collected
//! results in a fixed order, so the result does not depend on the number of threads.
//!
//! # Robustness
//!
//! Each row's profile is frozen at its nominal design (the shaper frequency too) and run again
//! with the payload scaled by [`Options::payload_factors`] (nominal stop) and the stop moved by
//! the factors 1 ± [`Options::stop_shift`] (nominal payload; clamped to the beam; in the nodal
//! scheme snapped to the nearest node). Each perturbed case is compared against the unshaped
//! move of the same perturbed case; the robustness band is the smallest reduction over all
//! cases, the nominal one included. See [`robustness`].
//!
//! # Recommendation
//!
//! See [`RECOMMENDATION_RULE`]: among the searched kinds, the lowest residual rms (or, with a
//! residual bound, the shortest feasible move time) wins, unless another kind is within
//! [`Options::closeness`] (rms, default 1.25×) or [`Options::move_time_closeness`] (move time,
//! default 1.05×) of it and has a larger robustness band. A row with a non-finite number is
//! never recommended. See [`recommend`].

pub mod bounds;
pub mod cost;
pub mod edit;
pub mod recommend;
pub mod robustness;
pub mod search;
pub mod setup;

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use crate::parallel::*;
use serde::{Deserialize, Serialize};

use crate::analysis::{self, Levels, Summary};
use crate::error::{Error, InputError, Result};
use crate::modal;
use crate::model::{Model, Scheme};
use crate::profile::{
    BaseKind, BaseShape, DriveLimits, DrivePeaks, Limits, ProfileKind, ProfileSpec, ShaperKind,
    UnitMotion, peak_velocity_and_acceleration,
};
use crate::scenario::Scenario;

pub use cost::{ResidualObjective, Residuals};
pub use edit::recommended_toml;
pub use recommend::RECOMMENDATION_RULE;
pub use robustness::{CaseResult, Perturbation, Robustness};
use search::{DesignSpace, Found};
pub use setup::{Verified, drive_limits, verify_recommended, with_scheme};

/// The profile kinds tune can search, in table order (the default of [`Options::kinds`]).
/// `limits` (the time-optimal move with its phases shaped apart) is searched only under drive
/// limits.
pub const SEARCHABLE: [ProfileKind; 5] = [
    ProfileKind::Trapezoidal,
    ProfileKind::SCurve,
    ProfileKind::Shaped,
    ProfileKind::Limits,
    ProfileKind::Cycloidal,
];

/// The jerk-time ratios r = t_j/t_a of the s-curve grid.
pub const SCURVE_RATIOS: [f64; 2] = [0.25, 0.5];

/// Samples used for the peak velocity and acceleration of a profile.
pub const PEAK_SAMPLES: usize = 4001;

/// The free parameters of one searched profile (all times in s); with a move time it is a
/// [`ProfileSpec`] ([`Design::spec`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Design {
    /// Trapezoidal velocity.
    Trapezoidal {
        /// t_a, s.
        accel_time: f64,
        /// t_d, s.
        decel_time: f64,
    },
    /// S-curve.
    SCurve {
        /// t_a, s.
        accel_time: f64,
        /// t_d, s.
        decel_time: f64,
        /// t_j, s.
        jerk_time: f64,
    },
    /// Input-shaped trapezoid.
    Shaped {
        /// The shaper family.
        shaper: ShaperKind,
        /// t_a of the base, s.
        accel_time: f64,
        /// t_d of the base, s.
        decel_time: f64,
        /// t_j of an s-curve base, s (None: a trapezoidal base). Under a drive's jerk limit
        /// the base is an s-curve (module [`bounds`]).
        #[serde(skip_serializing_if = "Option::is_none")]
        jerk_time: Option<f64>,
        /// Design frequency, Hz.
        shaper_frequency: f64,
        /// Design damping ratio.
        shaper_damping: f64,
        /// With a payload: the pendulum frequency f_p, Hz, of a second shaper of the same
        /// family (undamped, ζ = 0) convolved with the first.
        #[serde(skip_serializing_if = "Option::is_none")]
        sway_frequency: Option<f64>,
    },
    /// The time-optimal move under the drive's (backed-off) limits, its velocity limit lowered
    /// to fill the move time, with its deceleration shaped near the stop and, where given, its
    /// acceleration shaped by the same family at the start: `kind = "limits"` with `shaper`
    /// (and `accel_shaper`), [`crate::profile::PhaseShaped`].
    PhaseShaped {
        /// The limits it is planned under (V lowered).
        limits: DriveLimits,
        /// The shaper family.
        shaper: ShaperKind,
        /// The deceleration's design frequency, Hz.
        shaper_frequency: f64,
        /// The deceleration's design damping ratio.
        shaper_damping: f64,
        /// The acceleration's design frequency, Hz (None: the acceleration is not shaped).
        #[serde(skip_serializing_if = "Option::is_none")]
        accel_shaper_frequency: Option<f64>,
        /// The acceleration's design damping ratio.
        #[serde(skip_serializing_if = "Option::is_none")]
        accel_shaper_damping: Option<f64>,
    },
    /// Cycloidal.
    Cycloidal,
    /// A fixed profile, run as it is (the baselines: the scenario's own profile, the
    /// time-optimal move under the drive's limits, and that move convolved with a shaper).
    Given {
        /// The profile; its move time is its own.
        spec: ProfileSpec,
    },
}

impl Design {
    /// The profile of this design with move time `move_time` (s).
    pub fn spec(&self, move_time: f64) -> ProfileSpec {
        let move_time = Some(move_time);
        match *self {
            Design::Trapezoidal {
                accel_time,
                decel_time,
            } => ProfileSpec::Trapezoidal {
                move_time,
                accel_time: Some(accel_time),
                decel_time: Some(decel_time),
            },
            Design::SCurve {
                accel_time,
                decel_time,
                jerk_time,
            } => ProfileSpec::SCurve {
                move_time,
                accel_time: Some(accel_time),
                decel_time: Some(decel_time),
                jerk_time: Some(jerk_time),
            },
            Design::Shaped {
                shaper,
                accel_time,
                decel_time,
                jerk_time,
                shaper_frequency,
                shaper_damping,
                sway_frequency,
            } => {
                let (single, lists) = shaper_keys(shaper_frequency, shaper_damping, sway_frequency);
                ProfileSpec::Shaped {
                    move_time,
                    accel_time: Some(accel_time),
                    decel_time: Some(decel_time),
                    jerk_time,
                    base: Some(if jerk_time.is_some() {
                        BaseKind::SCurve
                    } else {
                        BaseKind::Trapezoidal
                    }),
                    shaper: Some(shaper),
                    shaper_frequency: single.map(|x| x.0),
                    shaper_damping: single.map(|x| x.1),
                    shaper_frequencies: lists.as_ref().map(|x| x.0.clone()),
                    shaper_dampings: lists.map(|x| x.1),
                }
            }
            Design::PhaseShaped {
                limits,
                shaper,
                shaper_frequency,
                shaper_damping,
                accel_shaper_frequency,
                accel_shaper_damping,
            } => {
                let mut spec = ProfileSpec::limits(&limits);
                if let ProfileSpec::Limits {
                    shaper: s,
                    shaper_frequency: f,
                    shaper_damping: z,
                    accel_shaper: a,
                    accel_shaper_frequency: af,
                    accel_shaper_damping: az,
                    ..
                } = &mut spec
                {
                    (*s, *f, *z) = (Some(shaper), Some(shaper_frequency), Some(shaper_damping));
                    *a = accel_shaper_frequency.map(|_| shaper);
                    (*af, *az) = (accel_shaper_frequency, accel_shaper_damping);
                }
                spec
            }
            Design::Cycloidal => ProfileSpec::Cycloidal { move_time },
            Design::Given { ref spec } => spec.clone(),
        }
    }

    /// A short text of the parameters, e.g. `t_a = t_d = 0.532 s`.
    pub fn describe(&self) -> String {
        let ad = |a: f64, d: f64| {
            if a == d {
                format!("t_a = t_d = {a:.4} s")
            } else {
                format!("t_a = {a:.4} s, t_d = {d:.4} s")
            }
        };
        match *self {
            Design::Trapezoidal {
                accel_time,
                decel_time,
            } => ad(accel_time, decel_time),
            Design::SCurve {
                accel_time,
                decel_time,
                jerk_time,
            } => format!("{}, t_j = {jerk_time:.4} s", ad(accel_time, decel_time)),
            Design::Shaped {
                shaper,
                accel_time,
                decel_time,
                jerk_time,
                shaper_frequency,
                shaper_damping,
                sway_frequency,
            } => format!(
                "{} at {shaper_frequency:.4} Hz, ζ = {shaper_damping:.4}{}; base {}{}",
                shaper.name().to_uppercase(),
                sway_frequency.map_or(String::new(), |fp| format!(
                    " × {} at {fp:.4} Hz, ζ = 0",
                    shaper.name().to_uppercase()
                )),
                ad(accel_time, decel_time),
                jerk_time.map_or(String::new(), |j| format!(", t_j = {j:.4} s"))
            ),
            Design::PhaseShaped {
                limits,
                shaper,
                shaper_frequency,
                shaper_damping,
                accel_shaper_frequency,
                accel_shaper_damping,
            } => {
                let name = shaper.name().to_uppercase();
                let accel = match (accel_shaper_frequency, accel_shaper_damping) {
                    (Some(f), Some(z)) => format!("; accel {name} at {f:.4} Hz, ζ = {z:.4}"),
                    _ => String::new(),
                };
                format!(
                    "decel {name} at {shaper_frequency:.4} Hz, ζ = {shaper_damping:.4}{accel}; V = {:.6} m/s",
                    limits.max_velocity
                )
            }
            Design::Cycloidal => "-".into(),
            Design::Given { ref spec } => describe_given(spec),
        }
    }

    /// Whether the velocity jumps (a trapezoid with t_a = 0 or t_d = 0, shaped or not): its
    /// acceleration is then unbounded (impulses) in theory.
    pub fn has_velocity_jumps(&self) -> bool {
        match *self {
            Design::Trapezoidal {
                accel_time,
                decel_time,
            }
            | Design::Shaped {
                accel_time,
                decel_time,
                ..
            } => accel_time == 0.0 || decel_time == 0.0,
            _ => false,
        }
    }
}

/// The parameters of a fixed profile, e.g. `V = 1 m/s, A = 2 m/s², J = 20 m/s³`.
fn describe_given(spec: &ProfileSpec) -> String {
    match *spec {
        ProfileSpec::Limits {
            max_velocity,
            max_acceleration,
            max_jerk,
            max_deceleration,
            shaper,
            shaper_frequency,
            accel_shaper,
            accel_shaper_frequency,
            ..
        } => {
            let n = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v}"));
            let mut s = format!(
                "V = {} m/s, A = {} m/s²",
                n(max_velocity),
                n(max_acceleration)
            );
            if max_deceleration.is_some() {
                s += &format!(", B = {} m/s²", n(max_deceleration));
            }
            if max_jerk.is_some() {
                s += &format!(", J = {} m/s³", n(max_jerk));
            }
            let f = |x: Option<f64>| x.map_or("f_1".into(), |v| format!("{v:.4} Hz"));
            if let Some(k) = accel_shaper {
                let name = k.name().to_uppercase();
                s += &format!("; accel {name} at {}", f(accel_shaper_frequency));
            }
            if let Some(k) = shaper {
                let name = k.name().to_uppercase();
                s += &format!("; decel {name} at {}", f(shaper_frequency));
            }
            s
        }
        ProfileSpec::Shaped {
            move_time,
            accel_time,
            decel_time,
            jerk_time,
            shaper,
            shaper_frequency,
            shaper_damping,
            ref shaper_frequencies,
            ref shaper_dampings,
            ..
        } => {
            let f = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.4}"));
            let list = |x: &Option<Vec<f64>>| {
                x.as_ref().map(|v| {
                    v.iter()
                        .map(|y| format!("{y:.4}"))
                        .collect::<Vec<_>>()
                        .join(" × ")
                })
            };
            let name = shaper.map_or("-", |s| s.name()).to_uppercase();
            let n = shaper_frequencies.as_ref().map_or(1, Vec::len);
            format!(
                "{} at {} Hz, ζ = {}; base t_a = {} s, t_d = {} s{}, t_m = {} s",
                vec![name; n].join("×"),
                list(shaper_frequencies).unwrap_or_else(|| f(shaper_frequency)),
                list(shaper_dampings).unwrap_or_else(|| f(shaper_damping)),
                f(accel_time),
                f(decel_time),
                jerk_time.map_or(String::new(), |j| format!(", t_j = {j:.4} s")),
                f(move_time)
            )
        }
        ref other => format!("kind = \"{}\"", other.kind().name()),
    }
}

/// The shaper keys of a shaped design: (f, ζ) of a single-mode shaper, or the lists
/// ([f_1m, f_p], [ζ, 0]) of a two-frequency one (`profile.shaper_frequencies`).
type ShaperKeys = (Option<(f64, f64)>, Option<(Vec<f64>, Vec<f64>)>);

fn shaper_keys(f: f64, z: f64, sway: Option<f64>) -> ShaperKeys {
    match sway {
        None => (Some((f, z)), None),
        Some(fp) => (None, Some((vec![f, fp], vec![z, 0.0]))),
    }
}

/// Settings of a tune run. [`Options::default`] gives the documented defaults; in JSON every
/// key may be left out (its default is used), unknown keys are refused.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Options {
    /// t_m, s (None: the scenario's).
    pub move_time: Option<f64>,
    /// The kinds to search, in table order (any of [`SEARCHABLE`]).
    pub kinds: Vec<ProfileKind>,
    /// Payload factors (LO, HI) of the robustness band; 0 < LO ≤ HI.
    pub payload_range: (f64, f64),
    /// Number of payload factors, evenly spaced over the range (1 if LO = HI).
    pub payload_cases: usize,
    /// Relative shift of the stop point in the robustness band (0.05: stop × {0.95, 1.05});
    /// not used with [`Options::stop_range`].
    pub stop_shift: f64,
    /// The stop anywhere in [LO, HI] m (within the beam): [`Options::stop_cases`] stops evenly
    /// over the range replace the ±[`Options::stop_shift`] cases.
    pub stop_range: Option<(f64, f64)>,
    /// Number of stops over [`Options::stop_range`] (≥ 2).
    pub stop_cases: usize,
    /// The insensitivity band's threshold: the band is where a row's residual rms stays below
    /// this fraction of the reference's (the time-optimal move under drive limits, else the
    /// unshaped move) at the same frequency (0.05: 5 %).
    pub band_threshold: f64,
    /// Relative frequency offsets δ of the band search, ascending, each in (0, 0.9]: the
    /// structure is run at f_1m·(1 ± δ) (empty: no band).
    pub band_offsets: Vec<f64>,
    /// A bound on the residual rms, m: the objective becomes the shortest move time.
    pub max_residual: Option<f64>,
    /// With [`Options::max_residual`] and a payload: a bound on the Region-2 rms of the sway
    /// angle too, rad, in (0, π/2].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_sway: Option<f64>,
    /// The residual minimised ([`ResidualObjective`]; None: `both` with a payload, `girder`
    /// without).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<ResidualObjective>,
    /// Rope-length factors (LO, HI) of the robustness band with a payload; 0 < LO ≤ HI ≤ 10.
    pub rope_range: (f64, f64),
    /// Number of rope-length factors, evenly spaced over the range (the nominal 1 left out).
    pub rope_cases: usize,
    /// Move-time search range with a residual bound, as factors of the nominal t_m.
    pub move_time_range: (f64, f64),
    /// Number of move times scanned (geometrically spaced) before the bisection.
    pub move_time_scan: usize,
    /// Bisection steps between the last infeasible and the first feasible scanned move time.
    pub move_time_bisections: usize,
    /// Largest grid spacing, in periods T_1m.
    pub grid_periods: f64,
    /// Fewest grid points of a 1-D search.
    pub min_grid: usize,
    /// Number of grid local minima refined (the s-curve refines half as many).
    pub brackets: usize,
    /// Refinement tolerance on the times, s.
    pub tolerance: f64,
    /// Closeness margin of the recommendation on the residual rms (a factor ≥ 1).
    pub closeness: f64,
    /// Closeness margin of the recommendation on the move time, with a residual bound.
    pub move_time_closeness: f64,
    /// The drive's limits (None: the scenario's `[drive]`, if any). With limits, the table
    /// gains the baselines `as-given`, `time-optimal` and `time-optimal+zv/zvd/ei`, every row
    /// says whether it is within them, and a row outside them is never recommended.
    pub drive: Option<DriveLimits>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            move_time: None,
            kinds: SEARCHABLE.to_vec(),
            payload_range: (0.8, 1.2),
            payload_cases: 5,
            stop_shift: 0.05,
            stop_range: None,
            stop_cases: 3,
            band_threshold: 0.05,
            band_offsets: robustness::BAND_OFFSETS.to_vec(),
            max_residual: None,
            max_sway: None,
            objective: None,
            rope_range: (0.9, 1.1),
            rope_cases: 3,
            move_time_range: (0.2, 3.0),
            move_time_scan: 12,
            move_time_bisections: 5,
            grid_periods: 0.1,
            min_grid: 12,
            brackets: 4,
            tolerance: 1e-4,
            closeness: 1.25,
            move_time_closeness: 1.05,
            drive: None,
        }
    }
}

impl Options {
    /// Checks the settings; errors name the option (`move_time`, `kinds`, `payload_range`,
    /// `max_residual`, ...).
    pub fn check(&self) -> Result<(), InputError> {
        let bad = |f: &str, m: String| Err(InputError::new(f, m));
        if let Some(t) = self.move_time {
            if !(t.is_finite() && t > 0.0) {
                return bad(
                    "move_time",
                    format!("must be a finite number > 0 s (got {t})"),
                );
            }
        }
        if let Some(d) = &self.drive {
            use crate::scenario::validate::ranges::{MAX_ACCELERATION, MAX_JERK, MAX_VELOCITY};
            MAX_VELOCITY.check("max_velocity", d.max_velocity)?;
            MAX_ACCELERATION.check("max_acceleration", d.max_acceleration)?;
            MAX_ACCELERATION.check("max_deceleration", d.max_deceleration)?;
            if let Some(j) = d.max_jerk {
                MAX_JERK.check("max_jerk", j)?;
            }
        }
        if self.kinds.is_empty() {
            return bad("kinds", "must name at least one kind".into());
        }
        if let Some(k) = self.kinds.iter().find(|k| !SEARCHABLE.contains(k)) {
            return bad(
                "kinds",
                format!(
                    "\"{}\" cannot be searched (trapezoidal, s-curve, shaped or cycloidal)",
                    k.name()
                ),
            );
        }
        let (lo, hi) = self.payload_range;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
            return bad(
                "payload_range",
                format!("must be LO:HI with 0 < LO ≤ HI (got {lo}:{hi})"),
            );
        }
        if self.payload_cases == 0 {
            return bad("payload_cases", "must be at least 1".into());
        }
        if !(self.stop_shift.is_finite() && (0.0..1.0).contains(&self.stop_shift)) {
            return bad(
                "stop_shift",
                format!("must be in [0, 1) (got {})", self.stop_shift),
            );
        }
        if let Some((lo, hi)) = self.stop_range {
            if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo <= hi) {
                return bad(
                    "stop_range",
                    format!("must be LO:HI m with 0 ≤ LO ≤ HI (got {lo}:{hi})"),
                );
            }
        }
        if self.stop_cases < 2 {
            return bad("stop_cases", "must be at least 2".into());
        }
        if !(self.band_threshold.is_finite()
            && self.band_threshold > 0.0
            && self.band_threshold < 1.0)
        {
            return bad(
                "band_threshold",
                format!("must be in (0, 1) (got {})", self.band_threshold),
            );
        }
        let ascending = self.band_offsets.windows(2).all(|w| w[0] < w[1]);
        if !ascending || self.band_offsets.iter().any(|d| !(*d > 0.0 && *d <= 0.9)) {
            return bad("band_offsets", "must be ascending, each in (0, 0.9]".into());
        }
        if let Some(x) = self.max_residual {
            if !(x.is_finite() && x > 0.0) {
                return bad(
                    "max_residual",
                    format!("must be a finite number > 0 m (got {x})"),
                );
            }
        }
        if let Some(x) = self.max_sway {
            if !(x.is_finite() && x > 0.0 && x <= std::f64::consts::FRAC_PI_2) {
                return bad(
                    "max_sway",
                    format!("must be a sway rms in (0, π/2] rad (got {x})"),
                );
            }
            if self.max_residual.is_none() {
                return bad(
                    "max_sway",
                    "bounds the sway beside the girder: give max_residual too".into(),
                );
            }
        }
        let (lo, hi) = self.rope_range;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi && hi <= 10.0) {
            return bad(
                "rope_range",
                format!("must be LO:HI with 0 < LO ≤ HI ≤ 10 (got {lo}:{hi})"),
            );
        }
        if self.rope_cases == 0 {
            return bad("rope_cases", "must be at least 1".into());
        }
        let (a, b) = self.move_time_range;
        if !(a.is_finite() && b.is_finite() && a > 0.0 && a < b) {
            return bad(
                "move_time_range",
                format!("must have 0 < LO < HI (got {a}:{b})"),
            );
        }
        if self.move_time_scan < 2 {
            return bad("move_time_scan", "must be at least 2".into());
        }
        if !(self.grid_periods.is_finite() && (1e-3..=1.0).contains(&self.grid_periods)) {
            return bad(
                "grid_periods",
                format!(
                    "must be in [0.001, 1] periods of T_1m (got {})",
                    self.grid_periods
                ),
            );
        }
        if self.min_grid < 3 || self.brackets == 0 {
            return bad(
                "min_grid",
                "min_grid ≥ 3 and brackets ≥ 1 are needed".into(),
            );
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return bad("tolerance", "must be > 0 s".into());
        }
        if !(self.closeness.is_finite() && self.closeness >= 1.0) {
            return bad("closeness", "must be ≥ 1".into());
        }
        if !(self.move_time_closeness.is_finite() && self.move_time_closeness >= 1.0) {
            return bad("move_time_closeness", "must be ≥ 1".into());
        }
        Ok(())
    }

    /// The payload factors of the robustness band.
    pub fn payload_factors(&self) -> Vec<f64> {
        spread(self.payload_range, self.payload_cases)
    }

    /// The rope-length factors of the robustness band (with a payload).
    pub fn rope_factors(&self) -> Vec<f64> {
        spread(self.rope_range, self.rope_cases)
    }

    /// Whether a design meets the bounds of the shortest-move objective (girder, and sway when
    /// bounded); a non-finite cost (a reference outside the drive's limits) never does.
    fn meets(&self, value: f64, summary: &Summary) -> bool {
        let r = Residuals::of(summary);
        value.is_finite()
            && self.max_residual.is_some_and(|b| r.girder_m <= b)
            && self
                .max_sway
                .is_none_or(|b| r.sway_rad.is_some_and(|s| s <= b))
    }
}

/// `n` factors evenly over [lo, hi] (the middle one if n = 1, one if lo = hi).
fn spread((lo, hi): (f64, f64), n: usize) -> Vec<f64> {
    if lo == hi || n == 1 {
        return vec![if lo == hi { lo } else { 0.5 * (lo + hi) }];
    }
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The first bending mode with the mass at rest at its stop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StopMode {
    /// L_AD, m.
    pub position_m: f64,
    /// f_1m, Hz.
    pub frequency_hz: f64,
    /// T_1m = 1/f_1m, s.
    pub period_s: f64,
    /// Modal (Rayleigh) damping ratio of the mode, ζ = η/(2ω) + βω/2.
    pub damping_ratio: f64,
    /// With a payload: its pendulum frequency f_p = √(g/l)/2π, Hz, the second frequency of
    /// the shaped rows (the sway is undamped: ζ = 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pendulum_frequency_hz: Option<f64>,
}

/// What a row is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    /// The unshaped reference, t_a = t_d = 0.
    Unshaped,
    /// The paper's rule t_a = t_d = T_1m.
    Rule,
    /// A searched kind.
    Searched(ProfileKind),
    /// A fixed baseline under the drive's limits (`as-given`, `time-optimal`,
    /// `time-optimal+zv` …).
    Baseline,
}

/// One row of the table.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// E.g. `unshaped`, `rule`, `trapezoidal`, `s-curve`, `shaped-zvd`, `cycloidal`.
    pub label: String,
    /// What the row is.
    pub role: Role,
    /// The profile's free parameters.
    pub design: Design,
    /// t_m, s.
    pub move_time_s: f64,
    /// Peak |ṡ| of the mass, m/s.
    pub peak_velocity_m_s: f64,
    /// Peak |s̈| of the mass, m/s² (None: unbounded, the velocity jumps).
    pub peak_acceleration_m_s2: Option<f64>,
    /// Peak |s⃛| of the mass, m/s³ (None: unbounded, the acceleration jumps).
    pub peak_jerk_m_s3: Option<f64>,
    /// With drive limits: whether the profile keeps within them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub within_drive: Option<bool>,
    /// With drive limits: the Region-2 deflection rms reduction against the `time-optimal`
    /// row.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reduction_vs_time_optimal: Option<f64>,
    /// With drive limits: the Region-2 deflection rms reduction against the `as-given` row
    /// (the scenario's own profile).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reduction_vs_as_given: Option<f64>,
    /// A shaped row's impulses (time s, amplitude), the shaper the base is convolved with.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shaper_impulses: Option<Vec<(f64, f64)>>,
    /// A shaped row's base move time t_m − t_last, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_move_time_s: Option<f64>,
    /// Region-1 and Region-2 rms.
    pub rms: Levels,
    /// Region-2 deflection rms reduction against the unshaped move of the same move time.
    pub reduction: f64,
    /// With a payload: the Region-2 rms of the sway angle, rad.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_sway_rms_rad: Option<f64>,
    /// With a payload: its reduction against the unshaped move of the same move time (module
    /// [`cost`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sway_reduction: Option<f64>,
    /// The cost of [`Report::residual_objective`] when it is not the girder's rms (sway: rad;
    /// both: the larger normalised residual); what the recommendation compares.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost: Option<f64>,
    /// Robustness band.
    pub robustness: Robustness,
    /// The insensitivity band, Hz: the frequencies f_1m·k (the structure's stiffness scaled
    /// by k²) around f_1m over which the row's residual rms stays below
    /// [`Options::band_threshold`] of the reference's at the same k; None when the row's own
    /// residual is above it at f_1m. An end at the last offset searched means "at least".
    pub insensitivity_band_hz: Option<(f64, f64)>,
    /// With a residual bound: whether the move time meets it (otherwise the row is the best
    /// design at the longest move time of the range). Always true without a bound.
    pub feasible: bool,
    /// Simulations spent on this row's search.
    pub evaluations: usize,
    /// The full scenario of this row (simulating it reproduces the row's numbers).
    #[serde(skip)]
    pub scenario: Scenario,
}

impl Row {
    /// Region-2 deflection rms, m.
    pub fn residual_rms(&self) -> f64 {
        self.rms.residual.dynamic_deflection_m.unwrap_or(f64::NAN)
    }

    /// The objective's cost: [`Row::cost`], else the Region-2 deflection rms.
    pub fn cost(&self) -> f64 {
        self.cost.unwrap_or_else(|| self.residual_rms())
    }

    /// Whether every number of the row is finite (a row that is not is never recommended).
    pub fn is_finite(&self) -> bool {
        let levels = [self.rms.motion, self.rms.residual]
            .into_iter()
            .flat_map(|l| [l.dynamic_deflection_m, l.acceleration_m_s2]);
        let band = self
            .robustness
            .cases
            .iter()
            .flat_map(|c| [c.residual_rms_m, c.unshaped_residual_rms_m, c.reduction]);
        [
            self.move_time_s,
            self.peak_velocity_m_s,
            self.peak_acceleration_m_s2.unwrap_or(0.0),
            self.reduction,
            self.robustness.worst_reduction,
            self.residual_sway_rms_rad.unwrap_or(0.0),
            self.sway_reduction.unwrap_or(0.0),
            self.cost.unwrap_or(0.0),
        ]
        .into_iter()
        .chain(levels.map(|v| v.unwrap_or(0.0)))
        .chain(band)
        .all(f64::is_finite)
    }
}

/// The paper's rule profile.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RuleNote {
    /// t_a = t_d used, s.
    pub accel_time: f64,
    /// Whether 2 T_1m > t_m, so t_a = t_d was capped at t_m/2.
    pub capped: bool,
}

/// The objective of the search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "objective", rename_all = "kebab-case")]
pub enum Objective {
    /// Lowest Region-2 deflection rms at the move time.
    MinResidual {
        /// t_m, s.
        move_time_s: f64,
    },
    /// Shortest move time keeping the Region-2 deflection rms ≤ the bound.
    ShortestMoveTime {
        /// The bound, m.
        max_residual_m: f64,
        /// The bound on the sway rms, rad, when given.
        #[serde(skip_serializing_if = "Option::is_none")]
        max_sway_rad: Option<f64>,
        /// Move times searched, s.
        range_s: (f64, f64),
    },
}

/// The result of a tune run.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Mode 1 with the mass at the stop (nominal case).
    pub stop_mode: StopMode,
    /// The nominal move time, s.
    pub move_time_s: f64,
    /// The rule profile at the nominal move time.
    pub rule: RuleNote,
    /// The objective.
    pub objective: Objective,
    /// The residual minimised.
    pub residual_objective: ResidualObjective,
    /// unshaped, rule, then the searched kinds (shaped: one row per shaper).
    pub rows: Vec<Row>,
    /// Index of the recommended row (None: no searched kind meets the residual bound).
    pub recommended: Option<usize>,
    /// The rule that chose it.
    pub recommendation_rule: &'static str,
    /// The perturbed cases of the robustness band (nominal first).
    pub cases: Vec<Perturbation>,
    /// Simulations run in all.
    pub evaluations: usize,
    /// Rows left out, with the reason (a shaper longer than the move).
    pub skipped: Vec<String>,
    /// The drive's limits the rows were checked against (the options' or the scenario's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive: Option<DriveLimits>,
    /// With drive limits and a recommendation: whether the recommended scenario, as written to
    /// `recommended.toml`, keeps within the limits themselves (it is searched
    /// [`bounds::DRIVE_MARGIN`] inside them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recommended_within_drive: Option<bool>,
    /// The settings.
    pub options: Options,
}

/// Progress of a run, for a progress bar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    /// A stage began.
    Stage(&'static str),
    /// One more simulation finished; the total so far.
    Simulated(usize),
}

/// Mode 1 at the model's stop, with its Rayleigh damping ratio.
/// It is [`crate::modal::first_bending_at`] the stop, the f_1m of every summary.
pub fn stop_mode(model: &Model) -> Result<StopMode> {
    let mode = modal::first_bending_at(model, model.load().stop)?;
    Ok(StopMode {
        position_m: model.load().stop,
        frequency_hz: mode.frequency_hz,
        period_s: 1.0 / mode.frequency_hz,
        damping_ratio: model.damping().ratio_at(mode.angular),
        pendulum_frequency_hz: model
            .payload()
            .map(|p| p.pendulum_frequency_hz(model.load().gravity)),
    })
}

/// f_1 (Hz) and its modal damping ratio with the mass at rest at the start.
fn start_mode(model: &Model) -> Result<(f64, f64)> {
    let mode = modal::first_bending_at(model, model.load().start)?;
    Ok((mode.frequency_hz, model.damping().ratio_at(mode.angular)))
}

/// The shared state of a run: the base scenario and the simulation counter.
struct Runner<'a> {
    base: &'a Scenario,
    /// The base's `load.start` and `load.stop`, m.
    start: f64,
    stop: f64,
    nodal_h: Option<f64>,
    count: AtomicUsize,
    observer: &'a (dyn Fn(Event) + Sync),
    cancel: &'a AtomicBool,
    drive: Option<DriveLimits>,
    /// f_1m, Hz.
    f1: f64,
    /// With drive limits: f_1 (Hz) and its damping ratio with the mass at rest at the start,
    /// the design point of a phase-shaped move's acceleration.
    start_mode: Option<(f64, f64)>,
    /// The drive's limits backed off by [`bounds::DRIVE_MARGIN`]: what searched designs keep
    /// within.
    backed: Option<DriveLimits>,
    /// The residual minimised.
    objective: ResidualObjective,
    /// The unshaped move's summaries by (move time, case), for the `both` cost and the
    /// reductions: each computed once, under its own lock (so the count of
    /// simulations does not depend on the threads).
    unshaped: Mutex<HashMap<CaseKey, Arc<Mutex<Option<Summary>>>>>,
}

/// A move time and a perturbed case, by their bits.
type CaseKey = (u64, Option<(u64, u64, Option<u64>)>);

fn case_key(tm: f64, case: Option<&Perturbation>) -> CaseKey {
    (
        tm.to_bits(),
        case.map(|c| {
            (
                c.payload_factor.to_bits(),
                c.stop_m.to_bits(),
                c.rope_factor.map(f64::to_bits),
            )
        }),
    )
}

/// The summary standing for a design whose run failed numerically: infinite residuals (a row
/// holding it is not finite, so never recommended).
fn failed_summary() -> Summary {
    let mut s = Summary::default();
    s.rms.residual.dynamic_deflection_m = Some(f64::INFINITY);
    s.rms.residual.sway_angle_rad = Some(f64::INFINITY);
    s
}

/// The unwinding payload that stops a cancelled run ([`tune_cancellable`]).
struct Cancelled;

impl Runner<'_> {
    /// The scenario of a design at move time `tm` in case `case`.
    fn scenario(&self, design: &Design, tm: f64, case: Option<&Perturbation>) -> Scenario {
        let mut s = self.base.clone();
        s.profile.spec = design.spec(tm);
        if let Some(c) = case {
            // With a hoisted [payload] the factor scales the payload (the load the crane
            // carries, e.g. 0.2-1.0 of full load); otherwise the moving mass.
            if let Some(p) = s.payload.as_mut().filter(|p| p.mass.is_some()) {
                p.mass = p.mass.map(|m| m * c.payload_factor);
            } else {
                s.load.mass = self.base.load.mass.map(|m| m * c.payload_factor);
                if let Some(axles) = &mut s.load.axles {
                    axles.iter_mut().for_each(|a| a.mass *= c.payload_factor);
                }
            }
            s.load.stop = Some(c.stop_m);
            if let (Some(f), Some(p)) = (c.rope_factor, s.payload.as_mut()) {
                p.rope_length = p.rope_length.map(|l| l * f);
            }
        }
        s
    }

    /// The scenario of a design at move time `tm` on the structure with its stiffness scaled by
    /// k² (every natural frequency scaled by k).
    fn scenario_at_frequency(&self, design: &Design, tm: f64, k: f64) -> Scenario {
        let mut s = self.scenario(design, tm, None);
        s.beam.youngs_modulus *= k * k;
        if let Some(springs) = &mut s.beam.springs {
            springs.iter_mut().for_each(|sp| sp.stiffness *= k * k);
        }
        s
    }

    fn summary(&self, scenario: &Scenario) -> Result<Summary> {
        if self.cancel.load(Ordering::Relaxed) {
            std::panic::resume_unwind(Box::new(Cancelled));
        }
        let model = scenario.validate()?;
        let s = analysis::summarize(&model)?;
        let n = self.count.fetch_add(1, Ordering::Relaxed) + 1;
        (self.observer)(Event::Simulated(n));
        Ok(s)
    }

    /// The Region-2 residuals of a design.
    fn residuals(
        &self,
        design: &Design,
        tm: f64,
        case: Option<&Perturbation>,
    ) -> Result<Residuals> {
        Ok(Residuals::of(&self.eval(design, tm, case)?.1))
    }

    /// The summary of the unshaped move at `tm` in `case`, simulated once.
    fn reference_summary(&self, tm: f64, case: Option<&Perturbation>) -> Result<Summary> {
        let cell = {
            let mut map = self.unshaped.lock().expect("no panic while held");
            map.entry(case_key(tm, case)).or_default().clone()
        };
        let mut slot = cell.lock().expect("no panic while held");
        if let Some(s) = slot.as_ref() {
            return Ok(s.clone());
        }
        let s = self.summary(&self.scenario(&search::UNSHAPED, tm, case))?;
        *slot = Some(s.clone());
        Ok(s)
    }

    /// The reference residuals of the reductions and of the `both` cost at `tm` in `case`
    /// (module [`cost`]): the unshaped move's girder and (with a payload) sway residuals.
    fn reference(&self, tm: f64, case: Option<&Perturbation>) -> Result<Residuals> {
        Ok(Residuals::of(&self.reference_summary(tm, case)?))
    }

    /// The travel |L_AD − L_AC|, m.
    fn distance(&self) -> f64 {
        (self.stop - self.start).abs()
    }

    /// The symmetric backed-off limits the search spaces are bounded by (None: no drive).
    fn sym(&self) -> Option<bounds::Sym> {
        self.backed.as_ref().map(bounds::Sym::new)
    }

    /// Region-2 deflection rms (m) and the summary of a searched design; a design outside the
    /// backed-off limits (the bounded spaces never generate one) is an internal error, never
    /// simulated.
    fn eval_searched(&self, design: &Design, tm: f64) -> Result<(f64, Summary)> {
        if let Some(d) = &self.backed {
            let model = self.scenario(design, tm, None).validate()?;
            let over = DrivePeaks::of(model.motion(), PEAK_SAMPLES).exceedances(d);
            if let Some(e) = over.first() {
                return Err(Error::numerical(
                    format!(
                        "a searched design ({}, t_m = {tm} s) is outside the drive's limits: {e}",
                        design.describe()
                    ),
                    "an internal inconsistency of tune's bounded search spaces",
                ));
            }
        }
        self.eval(design, tm, None)
    }

    /// The objective's cost (module [`cost`]; the Region-2 deflection rms, m, for `girder`)
    /// and the summary of a design.
    fn eval(
        &self,
        design: &Design,
        tm: f64,
        case: Option<&Perturbation>,
    ) -> Result<(f64, Summary)> {
        let reference = if self.objective.needs_reference() {
            Some(self.reference(tm, case)?)
        } else {
            None
        };
        let s = if self.base.payload.is_some() && *design == search::UNSHAPED {
            self.reference_summary(tm, case)?
        } else {
            match self.summary(&self.scenario(design, tm, case)) {
                // With a payload a hard acceleration can slacken the rope (the model keeps it
                // taut and fails): such a design is infeasible, at an infinite cost.
                Err(Error::Numerical { .. }) if self.base.payload.is_some() => {
                    return Ok((f64::INFINITY, failed_summary()));
                }
                other => other?,
            }
        };
        if s.rms.residual.dynamic_deflection_m.is_none() {
            return Err(Error::Input(InputError::new(
                "profile.residual_time",
                "must be > 0 s for tune (the objective is the residual rms)",
            )));
        }
        let cost = self.objective.cost(Residuals::of(&s), reference);
        Ok((cost, s))
    }

    /// Whether the design at `tm` exceeds the drive's limits (false without limits).
    fn exceeds_drive(&self, design: &Design, tm: f64) -> Result<bool> {
        let Some(drive) = &self.drive else {
            return Ok(false);
        };
        let model = self.scenario(design, tm, None).validate()?;
        let peaks = DrivePeaks::of(model.motion(), PEAK_SAMPLES);
        Ok(!peaks.exceedances(drive).is_empty())
    }

    /// The stop of a perturbed case: clamped to the beam, on a node for the nodal scheme.
    /// A stop of the range cases: on the beam (checked), on the nearest node for the nodal
    /// scheme.
    fn snapped_stop(&self, x: f64) -> f64 {
        match self.nodal_h {
            Some(h) => ((x / h).round() * h).clamp(0.0, self.base.beam.length),
            None => x,
        }
    }

    fn shifted_stop(&self, factor: f64) -> f64 {
        let l = self.base.beam.length;
        let x = (self.stop * factor).clamp(0.0, l);
        match self.nodal_h {
            Some(h) => {
                let mut j = (x / h).round();
                if (j * h - self.start).abs() < 0.5 * h {
                    j += if factor > 1.0 { 1.0 } else { -1.0 };
                }
                (j * h).clamp(0.0, l)
            }
            None => x,
        }
    }
}

/// Designs the profiles of `scenario` (see the module docs). `observer` receives progress
/// events from any thread.
///
/// # Errors
/// [`Error::Input`] for invalid options (the field names the option) or a scenario without a
/// residual region (`profile.residual_time`); the scenario's own validation errors.
pub fn tune(
    scenario: &Scenario,
    opts: &Options,
    observer: &(dyn Fn(Event) + Sync),
) -> Result<Report> {
    run(scenario, opts, observer, &AtomicBool::new(false))
}

/// [`tune`] that stops early once `cancel` is set (from another thread, e.g. on Ctrl-C): the
/// flag is checked before each simulation, and a stopped run returns `Ok(None)`. The stop
/// unwinds out of the search internally (rayon carries it across its workers); nothing of the
/// stopped run is kept.
///
/// # Errors
/// As [`tune`].
pub fn tune_cancellable(
    scenario: &Scenario,
    opts: &Options,
    observer: &(dyn Fn(Event) + Sync),
    cancel: &AtomicBool,
) -> Result<Option<Report>> {
    let stopped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run(scenario, opts, observer, cancel)
    }));
    match stopped {
        Ok(report) => report.map(Some),
        Err(payload) if payload.is::<Cancelled>() => Ok(None),
        Err(payload) => std::panic::resume_unwind(payload),
    }
}

/// The whole of [`tune`], stopping when `cancel` is set.
fn run(
    scenario: &Scenario,
    opts: &Options,
    observer: &(dyn Fn(Event) + Sync),
    cancel: &AtomicBool,
) -> Result<Report> {
    opts.check()?;
    if scenario.moves.is_some() {
        return Err(InputError::new(
            "moves",
            "tune designs one move: give the move to tune as [profile] (a cycle's moves are tuned one at a time)",
        )
        .into());
    }
    let (base, base_model, tm) = unshaped_base(scenario, opts)?;
    if let Some((_, hi)) = opts.stop_range {
        let l = base_model.beam().length;
        if hi > l {
            return Err(Error::Input(InputError::new(
                "stop_range",
                format!("must lie on the beam, 0 ≤ LO ≤ HI ≤ {l} m (got HI = {hi})"),
            )));
        }
    }
    let payload = base_model.payload().is_some();
    let objective = ResidualObjective::resolve(opts.objective, payload)?;
    if opts.max_sway.is_some() && !payload {
        return Err(Error::Input(InputError::new(
            "max_sway",
            "bounds the payload's sway: the scenario has no [payload]",
        )));
    }
    observer(Event::Stage("modal analysis at the stop"));
    let mode = stop_mode(&base_model)?;
    let runner = Runner {
        base: &base,
        start: base_model.load().start,
        stop: base_model.load().stop,
        nodal_h: match base_model.scheme() {
            Scheme::Nodal { .. } => Some(base_model.beam().element_length()),
            Scheme::Continuous { .. } | Scheme::Modal { .. } => None,
        },
        count: AtomicUsize::new(0),
        observer,
        cancel,
        f1: mode.frequency_hz,
        // Only the phase-shaped rows (kind `limits`, under drive limits) use it.
        start_mode: match opts.drive.or(base_model.drive().copied()) {
            Some(_) if opts.kinds.contains(&ProfileKind::Limits) => Some(start_mode(&base_model)?),
            _ => None,
        },
        drive: opts.drive.or(base_model.drive().copied()),
        backed: opts
            .drive
            .or(base_model.drive().copied())
            .map(|d| bounds::backed_off(&d)),
        objective,
        unshaped: Mutex::new(HashMap::new()),
    };
    let (spaces, mut skipped) = usable_spaces(opts, &mode, tm, runner.backed.is_some())?;
    let (objective, mut entries, empty) = search_all(&runner, opts, &mode, &spaces, tm)?;
    skipped.extend(empty);
    if let Some(drive) = runner.drive {
        let (given, notes) = baselines(scenario, &base_model, &drive, &mode)?;
        skipped.extend(notes);
        let fixed: Vec<Entry> = given
            .into_par_iter()
            .map(|(label, design, t)| {
                let found = search::fixed(&runner, design, t)?;
                let feasible =
                    opts.max_residual.is_none() || opts.meets(found.value, &found.summary);
                Ok(Entry {
                    label,
                    role: Role::Baseline,
                    move_time: t,
                    found,
                    feasible,
                })
            })
            .collect::<Result<_>>()?;
        let at = entries.len().min(2);
        entries.splice(at..at, fixed);
    }
    observer(Event::Stage("robustness band"));
    let cases = robustness::cases(&runner, opts);
    let bands = robustness::bands(&runner, &entries, &cases)?;
    observer(Event::Stage("insensitivity band"));
    let freq = robustness::frequency_bands(&runner, opts, &entries)?;
    let rows = entries
        .into_iter()
        .zip(bands)
        .zip(freq)
        .map(|((entry, band), f)| build_row(&runner, entry, band, f))
        .collect::<Result<Vec<_>>>()?;
    let rows = against_baselines(rows);
    let recommended = recommend::recommend(&rows, opts);
    let recommended_within_drive = match (runner.drive, recommended) {
        (Some(d), Some(i)) => {
            let m = rows[i].scenario.validate()?;
            Some(
                DrivePeaks::of(m.motion(), PEAK_SAMPLES)
                    .exceedances(&d)
                    .is_empty(),
            )
        }
        _ => None,
    };
    Ok(Report {
        stop_mode: mode,
        move_time_s: tm,
        rule: RuleNote {
            accel_time: mode.period_s.min(0.5 * tm),
            capped: 2.0 * mode.period_s > tm,
        },
        objective,
        residual_objective: runner.objective,
        rows,
        recommended,
        recommendation_rule: RECOMMENDATION_RULE,
        cases,
        evaluations: runner.count.load(Ordering::Relaxed),
        skipped,
        drive: runner.drive,
        recommended_within_drive,
        options: opts.clone(),
    })
}

/// Each row's reduction against the `time-optimal` and `as-given` rows, when there are.
fn against_baselines(mut rows: Vec<Row>) -> Vec<Row> {
    let of = |label: &str| {
        rows.iter()
            .find(|r| r.label == label)
            .map(Row::residual_rms)
    };
    let (r0, given) = (of(TIME_OPTIMAL), of(AS_GIVEN));
    for r in &mut rows {
        r.reduction_vs_time_optimal = r0.map(|r0| 1.0 - r.residual_rms() / r0);
        r.reduction_vs_as_given = given.map(|g| 1.0 - r.residual_rms() / g);
    }
    rows
}

/// The label of the scenario's own profile among the baselines.
pub const AS_GIVEN: &str = "as-given";

/// The shaper of a shaped design (searched or a baseline), and its base move time, s.
fn shaper_of(design: &Design, tm: f64) -> Option<(crate::profile::Shaper, f64)> {
    let s = search::spec_shaper(&design.spec(tm))?;
    let tb = tm - s.duration();
    Some((s, tb))
}

/// A baseline row before it is run: label, design, move time (s).
type Baseline = (String, Design, f64);

/// The label of the time-optimal baseline.
pub const TIME_OPTIMAL: &str = "time-optimal";

/// The baselines under `drive` (label, design, move time s): the scenario's own profile, the
/// time-optimal move, and that move convolved with each shaper at the design point; with the
/// shapers that cannot take its base (asymmetric limits with a jerk limit) noted.
fn baselines(
    scenario: &Scenario,
    base_model: &Model,
    drive: &DriveLimits,
    mode: &StopMode,
) -> Result<(Vec<Baseline>, Vec<String>)> {
    let own = scenario.validate()?;
    let mut out = vec![(
        AS_GIVEN.to_string(),
        Design::Given {
            spec: scenario.profile.spec.clone(),
        },
        own.move_time(),
    )];
    let distance = (base_model.load().stop - base_model.load().start).abs();
    let plan = Limits::new(distance, *drive)
        .map_err(|e| Error::Input(InputError::new("max_velocity", e.to_string())))?;
    let t_opt = plan.move_time();
    out.push((
        TIME_OPTIMAL.into(),
        Design::Given {
            spec: ProfileSpec::limits(drive),
        },
        t_opt,
    ));
    let Some(base) = plan.as_base() else {
        return Ok((
            out,
            vec![format!(
                "{TIME_OPTIMAL}+zv/zvd/ei: the time-optimal move with unequal acceleration and deceleration ramps is not a shaped profile's base"
            )],
        ));
    };
    for s in ShaperKind::ALL {
        let shaper = search::shaper(s, mode)?;
        let tm = t_opt + shaper.duration();
        // Without a cruise t_a + t_d = t_opt exactly; keep it within the base's time after
        // the rounding of (t_opt + t_last) − t_last.
        let fit = |x: f64| x * (1.0 - 1e-12);
        let (ta, td, tj, base_kind) = match base {
            BaseShape::Trapezoidal {
                accel_time,
                decel_time,
            } => (
                fit(accel_time),
                fit(decel_time),
                None,
                BaseKind::Trapezoidal,
            ),
            BaseShape::SCurve {
                accel_time,
                decel_time,
                jerk_time,
            } => (
                fit(accel_time),
                fit(decel_time),
                Some(fit(jerk_time)),
                BaseKind::SCurve,
            ),
            BaseShape::Cycloidal => unreachable!("a limits base is piecewise cubic"),
        };
        let (single, lists) = shaper_keys(
            mode.frequency_hz,
            mode.damping_ratio,
            mode.pendulum_frequency_hz,
        );
        out.push((
            format!("{TIME_OPTIMAL}+{}", search::shaper_name(s, mode)),
            Design::Given {
                spec: ProfileSpec::Shaped {
                    move_time: Some(tm),
                    accel_time: Some(ta),
                    decel_time: Some(td),
                    jerk_time: tj,
                    base: Some(base_kind),
                    shaper: Some(s),
                    shaper_frequency: single.map(|x| x.0),
                    shaper_damping: single.map(|x| x.1),
                    shaper_frequencies: lists.as_ref().map(|x| x.0.clone()),
                    shaper_dampings: lists.map(|x| x.1),
                },
            },
            tm,
        ));
    }
    Ok((out, Vec::new()))
}

/// The scenario with its profile replaced by the unshaped move at the nominal move time, its
/// model, and that move time (s).
fn unshaped_base(scenario: &Scenario, opts: &Options) -> Result<(Scenario, Model, f64)> {
    let model = scenario.validate()?;
    if model.residual_time() <= 0.0 {
        return Err(Error::Input(InputError::new(
            "profile.residual_time",
            "must be > 0 s for tune (the objective is the Region-2 rms)",
        )));
    }
    let tm = opts.move_time.unwrap_or_else(|| model.move_time());
    let mut base = scenario.clone();
    base.profile.spec = search::UNSHAPED.spec(tm);
    // A table profile's default travel, written out for the designed profiles.
    base.load.start = Some(model.load().start);
    base.load.stop = Some(model.load().stop);
    let base_model = base.validate()?;
    Ok((base, base_model, tm))
}

/// The design spaces of the requested kinds (one per shaper for `shaped`), without the shapers
/// that last as long as the (longest) move; those are listed with the reason.
fn usable_spaces(
    opts: &Options,
    mode: &StopMode,
    tm: f64,
    drive: bool,
) -> Result<(Vec<DesignSpace>, Vec<String>)> {
    let mut spaces = Vec::new();
    for &k in &opts.kinds {
        match k {
            ProfileKind::Shaped => spaces.extend(ShaperKind::ALL.map(DesignSpace::Shaped)),
            // Under drive limits only, and not with a payload (its sway is excited by both
            // phases at the pendulum frequency: the shaped rows cancel it).
            ProfileKind::Limits if drive && mode.pendulum_frequency_hz.is_none() => {
                spaces.extend(ShaperKind::ALL.map(DesignSpace::PhaseShaped))
            }
            k => spaces.extend(DesignSpace::of(k)),
        }
    }
    let longest = tm * opts.max_residual.map_or(1.0, |_| opts.move_time_range.1);
    let mut skipped = Vec::new();
    let mut usable = Vec::with_capacity(spaces.len());
    for space in spaces {
        if let DesignSpace::Shaped(s) = space {
            let d = search::shaper(s, mode)?.duration();
            if d * (1.0 + 1e-6) + opts.tolerance >= longest {
                skipped.push(format!(
                    "{}: the shaper lasts {d:.4} s, not less than t_m = {longest:.4} s",
                    space.label(mode)
                ));
                continue;
            }
        }
        usable.push(space);
    }
    Ok((usable, skipped))
}

/// A row before its robustness band: label, role, move time (s), the design found, and whether
/// it meets the residual bound.
struct Entry {
    label: String,
    role: Role,
    move_time: f64,
    found: Found,
    feasible: bool,
}

/// The unshaped move and the rule, evaluated as given, and the best design of every space, at
/// the nominal move time or (with a residual bound) at the shortest feasible one; with the
/// spaces that have no design within the drive's limits listed with the reason.
fn search_all(
    runner: &Runner,
    opts: &Options,
    mode: &StopMode,
    spaces: &[DesignSpace],
    tm: f64,
) -> Result<(Objective, Vec<Entry>, Vec<String>)> {
    let mut jobs: Vec<(String, Role, Option<DesignSpace>)> = vec![
        ("unshaped".into(), Role::Unshaped, None),
        ("rule".into(), Role::Rule, None),
    ];
    jobs.extend(
        spaces
            .iter()
            .map(|&f| (f.label(mode), Role::Searched(f.kind()), Some(f))),
    );
    let best_at = |role: Role, space: Option<DesignSpace>, t: f64| -> Result<Option<Found>> {
        match (role, space) {
            (Role::Unshaped, _) => search::fixed(runner, search::UNSHAPED, t).map(Some),
            (Role::Rule, _) => {
                search::fixed(runner, search::rule_design(t, mode.period_s), t).map(Some)
            }
            (_, Some(f)) => search::optimise(runner, opts, mode, f, t),
            _ => unreachable!("a searched role has a space"),
        }
    };
    let entry = |label, role, move_time, found, feasible| Entry {
        label,
        role,
        move_time,
        found,
        feasible,
    };
    let none_note = |label: &str, what: String| {
        format!(
            "{label}: no design within the drive's limits (backed off by {}) {what}",
            bounds::DRIVE_MARGIN
        )
    };
    match opts.max_residual {
        None => {
            (runner.observer)(Event::Stage("searching"));
            let found: Vec<(String, Role, Option<Found>)> = jobs
                .into_par_iter()
                .map(|(label, role, space)| Ok((label, role, best_at(role, space, tm)?)))
                .collect::<Result<_>>()?;
            let mut entries = Vec::new();
            let mut skipped = Vec::new();
            for (label, role, f) in found {
                match f {
                    Some(f) => entries.push(entry(label, role, tm, f, true)),
                    None => skipped.push(none_note(&label, format!("at t_m = {tm} s"))),
                }
            }
            Ok((Objective::MinResidual { move_time_s: tm }, entries, skipped))
        }
        Some(bound) => {
            let range = move_time_range(runner, opts, mode, tm)?;
            (runner.observer)(Event::Stage("searching move times"));
            let found: Vec<(String, Role, Option<Shortest>)> = jobs
                .into_par_iter()
                .map(|(label, role, space)| {
                    let mut lo = range.0;
                    if let Some(DesignSpace::Shaped(s)) = space {
                        let d = search::shaper(s, mode)?.duration();
                        lo = lo.max(d * (1.0 + 1e-6) + opts.tolerance);
                    }
                    // A fixed reference outside the drive's limits does not meet the bound
                    // (the searched spaces hold no such design).
                    let within = |t: f64| -> Result<Option<Found>> {
                        let Some(mut f) = best_at(role, space, t)? else {
                            return Ok(None);
                        };
                        if runner.exceeds_drive(&f.design, t)? {
                            f.value = f64::INFINITY;
                        }
                        Ok(Some(f))
                    };
                    let tms =
                        scan_times(opts, runner.backed.is_some(), mode.period_s, (lo, range.1));
                    let meets = |f: &Found| opts.meets(f.value, &f.summary);
                    let r = search::shortest(opts, &within, &tms, &meets)?;
                    Ok((label, role, r))
                })
                .collect::<Result<_>>()?;
            let mut entries = Vec::new();
            let mut skipped = Vec::new();
            for (label, role, r) in found {
                match r {
                    Some((t, f, ok)) => entries.push(entry(label, role, t, f, ok)),
                    None => skipped.push(none_note(
                        &label,
                        format!("at any scanned t_m in [{}, {}] s", range.0, range.1),
                    )),
                }
            }
            let objective = Objective::ShortestMoveTime {
                max_residual_m: bound,
                max_sway_rad: opts.max_sway,
                range_s: range,
            };
            Ok((objective, entries, skipped))
        }
    }
}

/// The result of [`search::shortest`]: move time (s), design, whether it meets the bound.
type Shortest = (f64, Found, bool);

/// The move times searched with a residual bound, s: [`Options::move_time_range`] × t_m; with
/// drive limits from the time-optimal move under the backed-off limits (nothing shorter is
/// admissible) to the larger of the range's top and twice that.
fn move_time_range(
    runner: &Runner,
    opts: &Options,
    mode: &StopMode,
    tm: f64,
) -> Result<(f64, f64)> {
    let _ = mode;
    let range = (tm * opts.move_time_range.0, tm * opts.move_time_range.1);
    let Some(d) = runner.backed else {
        return Ok(range);
    };
    let t0 = Limits::new(runner.distance(), d)
        .map_err(|e| Error::Input(InputError::new("max_velocity", e.to_string())))?
        .move_time();
    Ok((t0, range.1.max(2.0 * t0)))
}

/// The scanned move times on (lo, hi): without a drive [`Options::move_time_scan`] geometric
/// steps; with one, that many steps of T_1m/4 from lo first (the residual's dips recur about
/// every period in t_m, and the shortest admissible moves are the interesting ones), then that
/// many geometric steps on to hi.
fn scan_times(opts: &Options, drive: bool, period: f64, (lo, hi): (f64, f64)) -> Vec<f64> {
    let n = opts.move_time_scan;
    let geometric = |a: f64, b: f64| -> Vec<f64> {
        (0..n)
            .map(|i| a * (b / a).powf(i as f64 / (n - 1) as f64))
            .collect()
    };
    if !drive {
        return geometric(lo, hi);
    }
    let mut t: Vec<f64> = (0..n).map(|k| lo + 0.25 * period * k as f64).collect();
    let last = t[n - 1];
    if last < hi {
        t.extend(geometric(last, hi).into_iter().skip(1));
    }
    t.retain(|&x| x <= hi);
    t
}

/// The row of an entry: its scenario, peaks and bands.
fn build_row(
    runner: &Runner,
    e: Entry,
    robustness: Robustness,
    band: Option<(f64, f64)>,
) -> Result<Row> {
    let sc = runner.scenario(&e.found.design, e.move_time, None);
    let m = sc.validate()?;
    let (pv, pa) = peak_velocity_and_acceleration(m.motion().shape(), PEAK_SAMPLES);
    let distance = (runner.stop - runner.start).abs();
    let peaks = DrivePeaks::of(m.motion(), PEAK_SAMPLES);
    let jumps = e.found.design.has_velocity_jumps() || peaks.acceleration.is_infinite();
    let shaped = shaper_of(&e.found.design, e.move_time);
    let nominal = &robustness.cases[0];
    let sway_reduction = match (
        nominal.residual_sway_rms_rad,
        nominal.reference_residual_sway_rms_rad,
    ) {
        (Some(s), Some(s0)) => Some(1.0 - s / s0),
        _ => None,
    };
    let cost = (runner.objective != ResidualObjective::Girder).then_some(e.found.value);
    Ok(Row {
        reduction: 1.0 - nominal.residual_rms_m / nominal.unshaped_residual_rms_m,
        residual_sway_rms_rad: e.found.summary.rms.residual.sway_angle_rad,
        sway_reduction,
        cost,
        label: e.label,
        role: e.role,
        peak_velocity_m_s: pv * distance,
        peak_acceleration_m_s2: (!jumps).then_some(pa * distance),
        peak_jerk_m_s3: peaks.jerk.is_finite().then_some(peaks.jerk),
        within_drive: runner.drive.map(|d| peaks.exceedances(&d).is_empty()),
        reduction_vs_time_optimal: None,
        reduction_vs_as_given: None,
        shaper_impulses: shaped.as_ref().map(|s| s.0.impulses().to_vec()),
        base_move_time_s: shaped.map(|s| s.1),
        design: e.found.design,
        move_time_s: e.move_time,
        rms: e.found.summary.rms,
        insensitivity_band_hz: band.map(|(a, b)| (a * runner.f1, b * runner.f1)),
        robustness,
        feasible: e.feasible,
        evaluations: e.found.evaluations,
        scenario: sc,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn payload_factors_span_the_range() {
        let o = Options::default();
        let f = o.payload_factors();
        assert_eq!(f.len(), 5);
        assert!((f[0] - 0.8).abs() < 1e-15 && (f[2] - 1.0).abs() < 1e-15);
        assert!((f[4] - 1.2).abs() < 1e-15);
    }

    #[test]
    fn options_read_from_json_with_defaults_for_missing_keys() {
        let o = Options::default();
        let text = serde_json::to_string(&o).unwrap();
        let back: Options = serde_json::from_str(&text).unwrap();
        assert_eq!(back, o);
        let o: Options =
            serde_json::from_str(r#"{"kinds": ["s-curve", "shaped"], "max_residual": 1e-5}"#)
                .unwrap();
        assert_eq!(o.kinds, [ProfileKind::SCurve, ProfileKind::Shaped]);
        assert_eq!(o.max_residual, Some(1e-5));
        assert_eq!(o.payload_range, (0.8, 1.2));
        assert!(serde_json::from_str::<Options>(r#"{"kind": ["s-curve"]}"#).is_err());
        // A kind that cannot be searched is refused by the check, naming the option.
        let o: Options = serde_json::from_str(r#"{"kinds": ["table"]}"#).unwrap();
        assert_eq!(o.check().unwrap_err().field, "kinds");
    }
}
