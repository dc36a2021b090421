//! Designing a motion profile by simulation: for each profile kind, the parameters that leave
//! the least residual vibration (Region-2 rms of the dynamic deflection at the sensor) at a
//! given move time, or the shortest move time that keeps it under a bound; with the paper's
//! rule t_a = t_d = T_1m and the unshaped move (t_a = t_d = 0) as references, and a
//! robustness band over payload and stop-point perturbations.
//!
//! # Searches
//!
//! Every candidate is a complete [`Scenario`]: the user's scenario with its `[profile]`
//! replaced (`residual_time` and `residual_step` kept), validated and run by
//! [`crate::analysis::summarize`]. So the numbers of a row are exactly those of simulating
//! [`Row::scenario`].
//!
//! - trapezoidal: x = t_a = t_d ∈ [0, t_m/2];
//! - s-curve: x = t_a = t_d ∈ (0, t_m/2] and r = t_j/t_a ∈ (0, 1/2] (2-D);
//! - shaped: for each shaper (ZV, ZVD, EI with 5 % tolerance) designed at f_1m with the modal
//!   damping ratio of mode 1 at the stop, a trapezoidal base with x = t_a = t_d ∈
//!   [0, (t_m − t_last)/2] (the base runs for t_m − t_last);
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
//! cases, the nominal one included.
//!
//! # Recommendation
//!
//! See [`RECOMMENDATION_RULE`]: among the searched kinds, the lowest residual rms (or, with a
//! residual bound, the shortest feasible move time) wins, unless another kind is within
//! [`Options::closeness`] (rms, default 1.25×) or [`Options::move_time_closeness`] (move time,
//! default 1.05×) of it and has a larger robustness band.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::{self, Levels, Summary};
use crate::error::{Error, InputError, Result};
use crate::modal;
use crate::model::{Model, Scheme};
use crate::profile::{Shaper, peak_velocity_and_acceleration};
use crate::scenario::{ProfileSection, Scenario};

/// The jerk-time ratios r = t_j/t_a of the s-curve grid.
pub const SCURVE_RATIOS: [f64; 2] = [0.25, 0.5];

/// Samples used for the peak velocity and acceleration of a profile.
pub const PEAK_SAMPLES: usize = 4001;

/// How the recommendation is chosen (printed by the command line tool).
pub const RECOMMENDATION_RULE: &str = "lowest Region-2 deflection rms among the searched kinds \
(shortest feasible move time with --max-residual); of the kinds close to it (rms ≤ closeness × \
best, or move time ≤ move-time closeness × shortest) the one with the largest robustness band \
(worst reduction over the perturbed cases) wins";

/// A profile kind that tune searches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// Trapezoidal velocity, t_a = t_d searched.
    Trapezoidal,
    /// S-curve, t_a = t_d and t_j searched.
    SCurve,
    /// Input-shaped trapezoid (ZV, ZVD, EI at f_1m), t_a = t_d of the base searched.
    Shaped,
    /// Cycloidal: nothing to search.
    Cycloidal,
}

impl Kind {
    /// All kinds, in table order.
    pub const ALL: [Kind; 4] = [
        Kind::Trapezoidal,
        Kind::SCurve,
        Kind::Shaped,
        Kind::Cycloidal,
    ];

    /// The scenario spelling.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Trapezoidal => "trapezoidal",
            Kind::SCurve => "s-curve",
            Kind::Shaped => "shaped",
            Kind::Cycloidal => "cycloidal",
        }
    }

    /// From the scenario spelling.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// An input shaper family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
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

    /// The shaper designed at `f_hz` (Hz) and damping ratio `zeta`.
    pub fn design(self, f_hz: f64, zeta: f64) -> Result<Shaper> {
        let s = match self {
            ShaperKind::Zv => Shaper::zv(f_hz, zeta),
            ShaperKind::Zvd => Shaper::zvd(f_hz, zeta),
            ShaperKind::Ei => Shaper::ei(f_hz, zeta, Shaper::EI_DEFAULT_TOLERANCE),
        };
        s.map_err(|e| Error::Input(InputError::new("profile.shaper", e.to_string())))
    }
}

/// The free parameters of one profile (all times in s); with a move time it is a
/// `[profile]` section.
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
        /// Design frequency, Hz.
        shaper_frequency: f64,
        /// Design damping ratio.
        shaper_damping: f64,
    },
    /// Cycloidal.
    Cycloidal,
}

impl Design {
    /// The `[profile]` section of this design with move time `move_time` (s), keeping
    /// `residual_time` and `residual_step` from `base`.
    pub fn profile(&self, move_time: f64, base: &ProfileSection) -> ProfileSection {
        let mut p = ProfileSection {
            kind: String::new(),
            move_time: Some(move_time),
            residual_time: base.residual_time,
            residual_step: base.residual_step,
            ..Default::default()
        };
        match *self {
            Design::Trapezoidal {
                accel_time,
                decel_time,
            } => {
                p.kind = "trapezoidal".into();
                p.accel_time = Some(accel_time);
                p.decel_time = Some(decel_time);
            }
            Design::SCurve {
                accel_time,
                decel_time,
                jerk_time,
            } => {
                p.kind = "s-curve".into();
                p.accel_time = Some(accel_time);
                p.decel_time = Some(decel_time);
                p.jerk_time = Some(jerk_time);
            }
            Design::Shaped {
                shaper,
                accel_time,
                decel_time,
                shaper_frequency,
                shaper_damping,
            } => {
                p.kind = "shaped".into();
                p.base = Some("trapezoidal".into());
                p.shaper = Some(shaper.name().into());
                p.accel_time = Some(accel_time);
                p.decel_time = Some(decel_time);
                p.shaper_frequency = Some(shaper_frequency);
                p.shaper_damping = Some(shaper_damping);
            }
            Design::Cycloidal => p.kind = "cycloidal".into(),
        }
        p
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
                shaper_frequency,
                shaper_damping,
            } => format!(
                "{} at {shaper_frequency:.4} Hz, ζ = {shaper_damping:.4}; base {}",
                shaper.name().to_uppercase(),
                ad(accel_time, decel_time)
            ),
            Design::Cycloidal => "-".into(),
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

/// Settings of a tune run. [`Options::default`] gives the documented defaults.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Options {
    /// t_m, s (None: the scenario's).
    pub move_time: Option<f64>,
    /// The kinds to search, in table order.
    pub kinds: Vec<Kind>,
    /// Payload factors (LO, HI) of the robustness band; 0 < LO ≤ HI.
    pub payload_range: (f64, f64),
    /// Number of payload factors, evenly spaced over the range (1 if LO = HI).
    pub payload_cases: usize,
    /// Relative shift of the stop point in the robustness band (0.05: stop × {0.95, 1.05}).
    pub stop_shift: f64,
    /// A bound on the residual rms, m: the objective becomes the shortest move time.
    pub max_residual: Option<f64>,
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
}

impl Default for Options {
    fn default() -> Self {
        Self {
            move_time: None,
            kinds: Kind::ALL.to_vec(),
            payload_range: (0.8, 1.2),
            payload_cases: 5,
            stop_shift: 0.05,
            max_residual: None,
            move_time_range: (0.2, 3.0),
            move_time_scan: 12,
            move_time_bisections: 5,
            grid_periods: 0.1,
            min_grid: 12,
            brackets: 4,
            tolerance: 1e-4,
            closeness: 1.25,
            move_time_closeness: 1.05,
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
        if self.kinds.is_empty() {
            return bad("kinds", "must name at least one kind".into());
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
        if let Some(x) = self.max_residual {
            if !(x.is_finite() && x > 0.0) {
                return bad(
                    "max_residual",
                    format!("must be a finite number > 0 m (got {x})"),
                );
            }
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
        if !(self.grid_periods.is_finite() && self.grid_periods > 0.0) {
            return bad("grid_periods", "must be > 0".into());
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
        let (lo, hi) = self.payload_range;
        if lo == hi || self.payload_cases == 1 {
            return vec![if lo == hi { lo } else { 0.5 * (lo + hi) }];
        }
        let n = self.payload_cases;
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect()
    }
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
}

/// A perturbed case of the robustness band.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Perturbation {
    /// Payload factor (mass = factor × nominal).
    pub payload_factor: f64,
    /// The stop used, m from A.
    pub stop_m: f64,
}

/// One perturbed case of a row.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    /// The perturbation.
    pub case: Perturbation,
    /// Region-2 deflection rms of the row's frozen profile, m.
    pub residual_rms_m: f64,
    /// Region-2 deflection rms of the unshaped move of the same case, m.
    pub unshaped_residual_rms_m: f64,
    /// 1 − residual / unshaped.
    pub reduction: f64,
}

/// The robustness band of a row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Robustness {
    /// The smallest reduction over all cases (nominal included).
    pub worst_reduction: f64,
    /// The case where it happens.
    pub worst_case: Perturbation,
    /// Every case, nominal first, then the payload factors, then the stop shifts.
    pub cases: Vec<CaseResult>,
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
    Searched(Kind),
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
    /// Region-1 and Region-2 rms.
    pub rms: Levels,
    /// Region-2 deflection rms reduction against the unshaped move of the same move time.
    pub reduction: f64,
    /// Robustness band.
    pub robustness: Robustness,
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
    let mode = modal::first_bending_at(model, model.load.stop)?;
    Ok(StopMode {
        position_m: model.load.stop,
        frequency_hz: mode.frequency_hz,
        period_s: 1.0 / mode.frequency_hz,
        damping_ratio: model.damping.ratio_at(mode.angular),
    })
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
}

impl Runner<'_> {
    /// The scenario of a design at move time `tm` in case `case`.
    fn scenario(&self, design: &Design, tm: f64, case: Option<&Perturbation>) -> Scenario {
        let mut s = self.base.clone();
        s.profile = design.profile(tm, &self.base.profile);
        if let Some(c) = case {
            s.load.mass = self.base.load.mass * c.payload_factor;
            s.load.stop = Some(c.stop_m);
        }
        s
    }

    fn summary(&self, scenario: &Scenario) -> Result<Summary> {
        let model = scenario.validate()?;
        let s = analysis::summarize(&model)?;
        let n = self.count.fetch_add(1, Ordering::Relaxed) + 1;
        (self.observer)(Event::Simulated(n));
        Ok(s)
    }

    /// Region-2 deflection rms of a design, m.
    fn residual(&self, design: &Design, tm: f64, case: Option<&Perturbation>) -> Result<f64> {
        Ok(self.eval(design, tm, case)?.0)
    }

    /// Region-2 deflection rms (m) and the summary of a design.
    fn eval(
        &self,
        design: &Design,
        tm: f64,
        case: Option<&Perturbation>,
    ) -> Result<(f64, Summary)> {
        let s = self.summary(&self.scenario(design, tm, case))?;
        let r = s.rms.residual.dynamic_deflection_m.ok_or_else(|| {
            Error::Input(InputError::new(
                "profile.residual_time",
                "must be > 0 s for tune (the objective is the residual rms)",
            ))
        })?;
        Ok((r, s))
    }

    /// The stop of a perturbed case: clamped to the beam, on a node for the nodal scheme.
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

/// A point of a search: the design and its objective.
#[derive(Clone, Debug)]
struct Found {
    design: Design,
    value: f64,
    summary: Summary,
    evaluations: usize,
}

/// Bounded Brent minimisation (golden sections and parabolic steps, as in Forsythe, Malcolm
/// & Moler's `fmin`) of `f` on [a, b] to an x tolerance `xtol`; returns the best (x, f(x))
/// evaluated. Callers pass the squared rms: near a residual minimum it is smooth (the rms is
/// |complex amplitude|, V-shaped, its square a parabola), where the parabolic steps converge
/// fast.
fn brent(
    f: &dyn Fn(f64) -> Result<f64>,
    a: f64,
    b: f64,
    xtol: f64,
    evals: &mut usize,
) -> Result<(f64, f64)> {
    let c = 0.5 * (3.0 - 5.0_f64.sqrt());
    let sqrt_eps = f64::EPSILON.sqrt();
    let (mut a, mut b) = (a, b);
    let mut v = a + c * (b - a);
    let (mut w, mut x) = (v, v);
    let mut fx = f(x)?;
    *evals += 1;
    let (mut fv, mut fw) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    let sign = |y: f64| if y >= 0.0 { 1.0 } else { -1.0 };
    for _ in 0..200 {
        let xm = 0.5 * (a + b);
        let tol1 = sqrt_eps * x.abs() + xtol / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_old = e;
            e = d;
            if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1 * sign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = c * e;
        }
        let u = x + sign(d) * d.abs().max(tol1);
        let fu = f(u)?;
        *evals += 1;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    Ok((x, fx))
}

/// Indices of the `count` best local minima of `values` (ends included), best first; ties by
/// index.
fn local_minima(values: &[f64], count: usize) -> Vec<usize> {
    let n = values.len();
    let mut idx: Vec<usize> = (0..n)
        .filter(|&i| {
            (i == 0 || values[i] <= values[i - 1]) && (i + 1 == n || values[i] <= values[i + 1])
        })
        .collect();
    idx.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
    idx.truncate(count);
    idx
}

/// The best of several results, first one on ties.
fn best_of(found: Vec<Found>) -> Found {
    let evaluations = found.iter().map(|f| f.evaluations).sum();
    let mut best = found
        .into_iter()
        .reduce(|a, b| if b.value < a.value { b } else { a })
        .expect("at least one candidate");
    best.evaluations = evaluations;
    best
}

/// Minimises the residual rms of `make(x)` on [a, b] by [`brent`] on its square; returns
/// (x, rms).
fn refine(
    runner: &Runner,
    tm: f64,
    make: &(dyn Fn(f64) -> Design + Sync),
    (a, b): (f64, f64),
    xtol: f64,
    evals: &mut usize,
) -> Result<(f64, f64, Summary)> {
    let seen = std::cell::RefCell::new(Vec::new());
    let f = |x: f64| {
        let (r, s) = runner.eval(&make(x), tm, None)?;
        seen.borrow_mut().push((x, s));
        Ok(r * r)
    };
    let (x, v) = brent(&f, a, b, xtol, evals)?;
    let summary = seen
        .into_inner()
        .into_iter()
        .find(|p| p.0 == x)
        .expect("brent returns an evaluated point")
        .1;
    Ok((x, v.sqrt(), summary))
}

/// A 1-D search of x ∈ [lo, hi] for `make(x)`: a uniform grid, then [`refine`] on
/// [x_{i−1}, x_{i+1}] around each of the best `brackets` local minima of the grid.
fn search_1d(
    runner: &Runner,
    opts: &Options,
    period: f64,
    tm: f64,
    (lo, hi): (f64, f64),
    make: &(dyn Fn(f64) -> Design + Sync),
) -> Result<Found> {
    let n = (((hi - lo) / (opts.grid_periods * period)).ceil() as usize + 1).max(opts.min_grid);
    // Clamped: the last point is hi exactly (a shaped base with 2x = t_b must not round over).
    let xs: Vec<f64> = (0..n)
        .map(|i| (lo + (hi - lo) * i as f64 / (n - 1) as f64).min(hi))
        .collect();
    let grid: Vec<(f64, Summary)> = xs
        .par_iter()
        .map(|&x| runner.eval(&make(x), tm, None))
        .collect::<Result<_>>()?;
    let values: Vec<f64> = grid.iter().map(|g| g.0).collect();
    let refined: Vec<Found> = local_minima(&values, opts.brackets)
        .into_par_iter()
        .map(|i| {
            let mut evals = 0;
            let bracket = (xs[i.saturating_sub(1)], xs[(i + 1).min(n - 1)]);
            let (x, v, s) = refine(runner, tm, make, bracket, opts.tolerance, &mut evals)?;
            let (x, v, summary) = if values[i] <= v {
                (xs[i], values[i], grid[i].1.clone())
            } else {
                (x, v, s)
            };
            Ok(Found {
                design: make(x),
                value: v,
                summary,
                evaluations: evals,
            })
        })
        .collect::<Result<_>>()?;
    let mut best = best_of(refined);
    best.evaluations += n;
    Ok(best)
}

/// The s-curve search: x = t_a = t_d ∈ (0, t_m/2] and r = t_j/t_a ∈ (0, 1/2]. A grid of x
/// (as the 1-D searches) at each r of [`SCURVE_RATIOS`]; from each of the best
/// ⌈brackets/2⌉ local minima in x of the columns, [`refine`] in x (its grid cell), then in r
/// (between the neighbouring r levels), then in x again (half a cell either side).
fn search_scurve(runner: &Runner, opts: &Options, period: f64, tm: f64) -> Result<Found> {
    let hi = 0.5 * tm;
    let n = ((hi / (opts.grid_periods * period)).ceil() as usize).max(opts.min_grid);
    let xs: Vec<f64> = (1..=n)
        .map(|i| (hi * i as f64 / n as f64).min(hi))
        .collect();
    let make = |x: f64, r: f64| Design::SCurve {
        accel_time: x,
        decel_time: x,
        jerk_time: r * x,
    };
    let nr = SCURVE_RATIOS.len();
    let cells: Vec<(usize, usize)> = (0..n).flat_map(|i| (0..nr).map(move |j| (i, j))).collect();
    let grid: Vec<(f64, Summary)> = cells
        .par_iter()
        .map(|&(i, j)| runner.eval(&make(xs[i], SCURVE_RATIOS[j]), tm, None))
        .collect::<Result<_>>()?;
    let values: Vec<f64> = grid.iter().map(|g| g.0).collect();
    let starts_wanted = opts.brackets.div_ceil(2);
    let mut starts: Vec<(usize, usize)> = Vec::new();
    for j in 0..nr {
        let col: Vec<f64> = (0..n).map(|i| values[i * nr + j]).collect();
        starts.extend(
            local_minima(&col, starts_wanted)
                .into_iter()
                .map(|i| (i, j)),
        );
    }
    starts.sort_by(|a, b| {
        values[a.0 * nr + a.1]
            .total_cmp(&values[b.0 * nr + b.1])
            .then(a.cmp(b))
    });
    starts.truncate(starts_wanted);
    let refined: Vec<Found> = starts
        .into_par_iter()
        .map(|(i, j)| {
            let mut evals = 0;
            let tol = opts.tolerance;
            let xa = if i == 0 { 0.5 * xs[0] } else { xs[i - 1] };
            let xb = xs[(i + 1).min(n - 1)];
            let r0 = SCURVE_RATIOS[j];
            let (x1, v1, s1) = refine(runner, tm, &|x| make(x, r0), (xa, xb), tol, &mut evals)?;
            let ra = if j == 0 {
                0.5 * r0
            } else {
                SCURVE_RATIOS[j - 1]
            };
            let rb = SCURVE_RATIOS[(j + 1).min(nr - 1)];
            let (r1, v2, s2) =
                refine(runner, tm, &|r| make(x1, r), (ra, rb), tol / x1, &mut evals)?;
            let (r1, v2, s2) = if v1 <= v2 { (r0, v1, s1) } else { (r1, v2, s2) };
            let dx = 0.5 * (xb - xa);
            let bracket = ((x1 - 0.5 * dx).max(0.5 * xs[0]), (x1 + 0.5 * dx).min(hi));
            let (x2, v3, s3) = refine(runner, tm, &|x| make(x, r1), bracket, tol, &mut evals)?;
            // The best point seen: the grid point and the refinements.
            let best = [
                (xs[i], r0, values[i * nr + j], grid[i * nr + j].1.clone()),
                (x1, r1, v2, s2),
                (x2, r1, v3, s3),
            ]
            .into_iter()
            .reduce(|a, b| if b.2 < a.2 { b } else { a })
            .expect("three candidates");
            Ok(Found {
                design: make(best.0, best.1),
                value: best.2,
                summary: best.3,
                evaluations: evals,
            })
        })
        .collect::<Result<_>>()?;
    let mut best = best_of(refined);
    best.evaluations += cells.len();
    Ok(best)
}

/// The label and design family of one searched row.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Family {
    Trapezoidal,
    SCurve,
    Shaped(ShaperKind),
    Cycloidal,
}

impl Family {
    fn label(self) -> String {
        match self {
            Family::Shaped(s) => format!("shaped-{}", s.name()),
            Family::Trapezoidal => "trapezoidal".into(),
            Family::SCurve => "s-curve".into(),
            Family::Cycloidal => "cycloidal".into(),
        }
    }
    fn kind(self) -> Kind {
        match self {
            Family::Trapezoidal => Kind::Trapezoidal,
            Family::SCurve => Kind::SCurve,
            Family::Shaped(_) => Kind::Shaped,
            Family::Cycloidal => Kind::Cycloidal,
        }
    }
}

/// The rule's t_a = t_d at move time `tm`: T_1m, capped at t_m/2.
fn rule_design(tm: f64, period: f64) -> Design {
    let x = period.min(0.5 * tm);
    Design::Trapezoidal {
        accel_time: x,
        decel_time: x,
    }
}

const UNSHAPED: Design = Design::Trapezoidal {
    accel_time: 0.0,
    decel_time: 0.0,
};

/// The best design of a family at move time `tm`.
fn optimise(
    runner: &Runner,
    opts: &Options,
    mode: &StopMode,
    family: Family,
    tm: f64,
) -> Result<Found> {
    let period = mode.period_s;
    match family {
        Family::Trapezoidal => search_1d(runner, opts, period, tm, (0.0, 0.5 * tm), &|x| {
            Design::Trapezoidal {
                accel_time: x,
                decel_time: x,
            }
        }),
        Family::SCurve => search_scurve(runner, opts, period, tm),
        Family::Shaped(s) => {
            let (f, z) = (mode.frequency_hz, mode.damping_ratio);
            let tb = tm - s.design(f, z)?.duration();
            if tb <= 0.0 {
                return Err(Error::Input(InputError::new(
                    "move_time",
                    format!("{tm} s is shorter than the {} shaper", s.name()),
                )));
            }
            search_1d(runner, opts, period, tm, (0.0, 0.5 * tb), &|x| {
                Design::Shaped {
                    shaper: s,
                    accel_time: x,
                    decel_time: x,
                    shaper_frequency: f,
                    shaper_damping: z,
                }
            })
        }
        Family::Cycloidal => fixed(runner, Design::Cycloidal, tm),
    }
}

/// A fixed design (the references).
fn fixed(runner: &Runner, design: Design, tm: f64) -> Result<Found> {
    let (value, summary) = runner.eval(&design, tm, None)?;
    Ok(Found {
        value,
        summary,
        design,
        evaluations: 1,
    })
}

/// The shortest move time of a family meeting the bound: scan, then bisection.
fn shortest(
    opts: &Options,
    best_at: &(dyn Fn(f64) -> Result<Found> + Sync),
    (lo, hi): (f64, f64),
    bound: f64,
) -> Result<(f64, Found, bool)> {
    let n = opts.move_time_scan;
    let tms: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    const CHUNK: usize = 4;
    let mut evaluations = 0;
    let mut last: Option<(f64, Found)> = None;
    let mut first_ok: Option<usize> = None;
    for chunk in (0..n).collect::<Vec<_>>().chunks(CHUNK) {
        let found: Vec<Found> = chunk
            .par_iter()
            .map(|&i| best_at(tms[i]))
            .collect::<Result<_>>()?;
        for (&i, f) in chunk.iter().zip(found) {
            evaluations += f.evaluations;
            if first_ok.is_none() {
                if f.value <= bound {
                    first_ok = Some(i);
                }
                last = Some((tms[i], f));
            }
        }
        if first_ok.is_some() {
            break;
        }
    }
    let (mut t_ok, mut f_ok) = last.expect("at least one scan point");
    let Some(k) = first_ok else {
        f_ok.evaluations = evaluations;
        return Ok((t_ok, f_ok, false));
    };
    if k > 0 {
        let mut t_bad = tms[k - 1];
        for _ in 0..opts.move_time_bisections {
            let t = (t_bad * t_ok).sqrt();
            let f = best_at(t)?;
            evaluations += f.evaluations;
            if f.value <= bound {
                t_ok = t;
                f_ok = f;
            } else {
                t_bad = t;
            }
        }
    }
    f_ok.evaluations = evaluations;
    Ok((t_ok, f_ok, true))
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
    opts.check()?;
    let model = scenario.validate()?;
    if model.residual_time <= 0.0 {
        return Err(Error::Input(InputError::new(
            "profile.residual_time",
            "must be > 0 s for tune (the objective is the Region-2 rms)",
        )));
    }
    let tm = opts.move_time.unwrap_or_else(|| model.move_time());
    let mut base = scenario.clone();
    base.profile = UNSHAPED.profile(tm, &scenario.profile);
    // The travel of a table profile's defaults, written out for the designed profiles.
    base.load.start = Some(model.load.start);
    base.load.stop = Some(model.load.stop);
    let base_model = base.validate()?;
    observer(Event::Stage("modal analysis at the stop"));
    let mode = stop_mode(&base_model)?;
    let runner = Runner {
        base: &base,
        start: base_model.load.start,
        stop: base_model.load.stop,
        nodal_h: match base_model.scheme {
            Scheme::Nodal { .. } => Some(base_model.beam.element_length()),
            Scheme::Continuous { .. } => None,
        },
        count: AtomicUsize::new(0),
        observer,
    };

    let mut families = Vec::new();
    for &k in &opts.kinds {
        match k {
            Kind::Trapezoidal => families.push(Family::Trapezoidal),
            Kind::SCurve => families.push(Family::SCurve),
            Kind::Shaped => families.extend(ShaperKind::ALL.map(Family::Shaped)),
            Kind::Cycloidal => families.push(Family::Cycloidal),
        }
    }
    // Shapers longer than the (longest) move time cannot be used.
    let longest = tm * opts.max_residual.map_or(1.0, |_| opts.move_time_range.1);
    let mut skipped = Vec::new();
    let mut usable = Vec::with_capacity(families.len());
    for f in families {
        if let Family::Shaped(s) = f {
            let d = s.design(mode.frequency_hz, mode.damping_ratio)?.duration();
            if d * (1.0 + 1e-6) + opts.tolerance >= longest {
                skipped.push(format!(
                    "{}: the shaper lasts {d:.4} s, not less than t_m = {longest:.4} s",
                    f.label()
                ));
                continue;
            }
        }
        usable.push(f);
    }
    let families = usable;
    let rule = rule_design(tm, mode.period_s);
    let rule_note = RuleNote {
        accel_time: mode.period_s.min(0.5 * tm),
        capped: 2.0 * mode.period_s > tm,
    };

    // (label, role, move time, found, feasible)
    type Entry = (String, Role, f64, Found, bool);
    let entries: Vec<Entry>;
    let objective;
    // The unshaped move and the rule are evaluated as given; every family is searched.
    let mut jobs: Vec<(String, Role, Option<Family>)> = vec![
        ("unshaped".into(), Role::Unshaped, None),
        ("rule".into(), Role::Rule, None),
    ];
    jobs.extend(
        families
            .iter()
            .map(|&f| (f.label(), Role::Searched(f.kind()), Some(f))),
    );
    match opts.max_residual {
        None => {
            objective = Objective::MinResidual { move_time_s: tm };
            observer(Event::Stage("searching"));
            entries = jobs
                .into_par_iter()
                .map(|(label, role, fam)| {
                    let found = match (role, fam) {
                        (Role::Unshaped, _) => fixed(&runner, UNSHAPED, tm)?,
                        (Role::Rule, _) => fixed(&runner, rule.clone(), tm)?,
                        (_, Some(f)) => optimise(&runner, opts, &mode, f, tm)?,
                        _ => unreachable!(),
                    };
                    Ok((label, role, tm, found, true))
                })
                .collect::<Result<_>>()?;
        }
        Some(bound) => {
            let range = (tm * opts.move_time_range.0, tm * opts.move_time_range.1);
            objective = Objective::ShortestMoveTime {
                max_residual_m: bound,
                range_s: range,
            };
            observer(Event::Stage("searching move times"));
            entries = jobs
                .into_par_iter()
                .map(|(label, role, fam)| {
                    let mut lo = range.0;
                    if let Some(Family::Shaped(s)) = fam {
                        let d = s.design(mode.frequency_hz, mode.damping_ratio)?.duration();
                        lo = lo.max(d * (1.0 + 1e-6) + opts.tolerance);
                    }
                    let best_at = |t: f64| -> Result<Found> {
                        match (role, fam) {
                            (Role::Unshaped, _) => fixed(&runner, UNSHAPED, t),
                            (Role::Rule, _) => fixed(&runner, rule_design(t, mode.period_s), t),
                            (_, Some(f)) => optimise(&runner, opts, &mode, f, t),
                            _ => unreachable!(),
                        }
                    };
                    let (t, found, ok) = shortest(opts, &best_at, (lo, range.1), bound)?;
                    Ok((label, role, t, found, ok))
                })
                .collect::<Result<_>>()?;
        }
    }

    // Robustness: every row frozen, in every case, against the unshaped move of that case
    // at the row's move time.
    observer(Event::Stage("robustness band"));
    let nominal = Perturbation {
        payload_factor: 1.0,
        stop_m: runner.stop,
    };
    let mut cases = vec![nominal];
    for f in opts.payload_factors() {
        let c = Perturbation {
            payload_factor: f,
            stop_m: runner.stop,
        };
        if !cases.contains(&c) {
            cases.push(c);
        }
    }
    if opts.stop_shift > 0.0 {
        for f in [1.0 - opts.stop_shift, 1.0 + opts.stop_shift] {
            let c = Perturbation {
                payload_factor: 1.0,
                stop_m: runner.shifted_stop(f),
            };
            if c.stop_m != runner.start && !cases.contains(&c) {
                cases.push(c);
            }
        }
    }
    let mut move_times: Vec<f64> = entries.iter().map(|e| e.2).collect();
    move_times.sort_by(f64::total_cmp);
    move_times.dedup();
    // Unshaped references: (move time, case) → rms.
    let ref_jobs: Vec<(usize, usize)> = (0..move_times.len())
        .flat_map(|i| (0..cases.len()).map(move |c| (i, c)))
        .collect();
    let refs: Vec<f64> = ref_jobs
        .par_iter()
        .map(|&(i, c)| runner.residual(&UNSHAPED, move_times[i], Some(&cases[c])))
        .collect::<Result<_>>()?;
    let reference = |t: f64, c: usize| {
        let i = move_times.iter().position(|&m| m == t).expect("listed");
        refs[i * cases.len() + c]
    };
    // Perturbed runs of every row (the nominal case is the summary below).
    let row_jobs: Vec<(usize, usize)> = (0..entries.len())
        .flat_map(|r| (1..cases.len()).map(move |c| (r, c)))
        .collect();
    let perturbed: Vec<f64> = row_jobs
        .par_iter()
        .map(|&(r, c)| {
            let e = &entries[r];
            runner.residual(&e.3.design, e.2, Some(&cases[c]))
        })
        .collect::<Result<_>>()?;

    let distance = (runner.stop - runner.start).abs();
    let mut rows = Vec::with_capacity(entries.len());
    for (r, (label, role, t, found, feasible)) in entries.into_iter().enumerate() {
        let sc = runner.scenario(&found.design, t, None);
        let sum = &found.summary;
        let m = sc.validate()?;
        let (pv, pa) = peak_velocity_and_acceleration(m.motion.shape(), PEAK_SAMPLES);
        let nominal_rms = sum.rms.residual.dynamic_deflection_m.unwrap_or(f64::NAN);
        let mut results = Vec::with_capacity(cases.len());
        for (c, case) in cases.iter().enumerate() {
            let rms = if c == 0 {
                nominal_rms
            } else {
                perturbed[r * (cases.len() - 1) + c - 1]
            };
            let un = reference(t, c);
            results.push(CaseResult {
                case: *case,
                residual_rms_m: rms,
                unshaped_residual_rms_m: un,
                reduction: 1.0 - rms / un,
            });
        }
        let worst = results
            .iter()
            .copied()
            .reduce(|a, b| if b.reduction < a.reduction { b } else { a })
            .expect("nominal case");
        rows.push(Row {
            label,
            role,
            peak_velocity_m_s: pv * distance,
            peak_acceleration_m_s2: (!found.design.has_velocity_jumps()).then_some(pa * distance),
            design: found.design,
            move_time_s: t,
            rms: sum.rms,
            reduction: results[0].reduction,
            robustness: Robustness {
                worst_reduction: worst.reduction,
                worst_case: worst.case,
                cases: results,
            },
            feasible,
            evaluations: found.evaluations,
            scenario: sc,
        });
    }

    let recommended = recommend(&rows, opts);
    Ok(Report {
        stop_mode: mode,
        move_time_s: tm,
        rule: rule_note,
        objective,
        rows,
        recommended,
        recommendation_rule: RECOMMENDATION_RULE,
        cases,
        evaluations: runner.count.load(Ordering::Relaxed),
        skipped,
        options: opts.clone(),
    })
}

/// The recommendation (see [`RECOMMENDATION_RULE`]).
fn recommend(rows: &[Row], opts: &Options) -> Option<usize> {
    let searched: Vec<usize> = (0..rows.len())
        .filter(|&i| matches!(rows[i].role, Role::Searched(_)) && rows[i].feasible)
        .collect();
    let score = |i: usize| match opts.max_residual {
        None => rows[i].residual_rms(),
        Some(_) => rows[i].move_time_s,
    };
    let best = searched
        .iter()
        .copied()
        .reduce(|a, b| if score(b) < score(a) { b } else { a })?;
    let limit = score(best)
        * match opts.max_residual {
            None => opts.closeness,
            Some(_) => opts.move_time_closeness,
        };
    searched
        .iter()
        .copied()
        .filter(|&i| score(i) <= limit)
        .reduce(|a, b| {
            if rows[b].robustness.worst_reduction > rows[a].robustness.worst_reduction {
                b
            } else {
                a
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_minima() {
        let mut n = 0;
        let f = |x: f64| Ok((x - 0.3).powi(2) + 1.0);
        let (x, v) = brent(&f, 0.0, 1.0, 1e-8, &mut n).unwrap();
        assert!((x - 0.3).abs() < 1e-7 && (v - 1.0).abs() < 1e-14, "{x}");
        assert!(n < 12, "parabola in {n} evaluations");
        // A V shape (not smooth) and a minimum at the bound.
        let f = |x: f64| Ok((x - 0.71).abs());
        let (x, _) = brent(&f, 0.0, 1.0, 1e-6, &mut n).unwrap();
        assert!((x - 0.71).abs() < 1e-5, "{x}");
        let f = |x: f64| Ok(x);
        let (x, _) = brent(&f, 0.2, 1.0, 1e-6, &mut n).unwrap();
        assert!(x - 0.2 < 1e-5, "{x}");
    }

    #[test]
    fn local_minima_best_first() {
        let v = [3.0, 1.0, 2.0, 0.5, 0.7, 0.2];
        assert_eq!(local_minima(&v, 2), vec![5, 3]);
        assert_eq!(local_minima(&v, 5), vec![5, 3, 1]);
    }

    #[test]
    fn payload_factors_span_the_range() {
        let o = Options::default();
        let f = o.payload_factors();
        assert_eq!(f.len(), 5);
        assert!((f[0] - 0.8).abs() < 1e-15 && (f[2] - 1.0).abs() < 1e-15);
        assert!((f[4] - 1.2).abs() < 1e-15);
    }
}
