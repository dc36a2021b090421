//! Reductions of a run: vibration levels by region, extremes, and the full time series.
//!
//! A run whose samples or summary hold a non-finite value fails with
//! [`crate::Error::Numerical`]: a returned result is finite throughout, and `None` (`null` in
//! JSON) only ever means "not applicable" (e.g. Region-2 rms when t_r = 0).
//!
//! A cycle of moves (`[[moves]]`): Region-1 is 0 ≤ t ≤ t_m with t_m the last arrival (moves
//! and the dwells between them), Region-2 the last move's dwell; each arrival is reported in
//! `stops` ([`stops`]), and `cycle_time_s` is the last arrival plus its dwell.

pub mod reference;
pub mod stops;

pub use stops::StopReport;

use serde::Serialize;

use crate::error::Result;
use crate::integrate::{self, Observer, RunInfo, Sample};
use crate::model::{Model, Scheme, TimeStepBasis};

/// Time-weighted rms over one region, √(∫x² dt / T), accumulated by the trapezoidal rule.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct RmsAccumulator {
    integral: f64,
    duration: f64,
}

impl RmsAccumulator {
    fn add(&mut self, x0: f64, x1: f64, dt: f64) {
        self.integral += 0.5 * (x0 * x0 + x1 * x1) * dt;
        self.duration += dt;
    }

    fn value(&self) -> Option<f64> {
        (self.duration > 0.0).then(|| (self.integral / self.duration).sqrt())
    }
}

/// Vibration levels of one region.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RegionLevels {
    /// rms of the dynamic deflection, m (None if the region is empty).
    pub dynamic_deflection_m: Option<f64>,
    /// rms of the acceleration, m/s².
    pub acceleration_m_s2: Option<f64>,
    /// rms of the payload's sway angle θ, rad (present with a payload).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sway_angle_rad: Option<f64>,
}

/// rms levels in Region-1 (0 ≤ t ≤ t_m, the mass moving) and Region-2 (t_m ≤ t ≤ t_m + t_r).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Levels {
    /// Region-1.
    pub motion: RegionLevels,
    /// Region-2.
    pub residual: RegionLevels,
}

/// Largest magnitudes by region.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Peaks {
    /// max |dynamic deflection| over Region-2, m.
    pub residual_dynamic_deflection_m: Option<f64>,
    /// max |acceleration| over Region-2, m/s².
    pub residual_acceleration_m_s2: Option<f64>,
    /// max |dynamic deflection| over Region-1, m.
    pub motion_dynamic_deflection_m: f64,
    /// The largest rope force over the whole run, N (present with a payload).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rope_force_n: Option<f64>,
    /// max |z̈| of the suspended bodies over the whole run, m/s² (absent without a
    /// suspension).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_acceleration_m_s2: Option<f64>,
    /// Largest contact force P of the suspended axles over the whole run (pressing down
    /// positive), N (absent without a suspension).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_force_n: Option<f64>,
}

/// The summary of a run (the `summary.json` of the command line tool).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Sensor position, m from A.
    pub sensor_position_m: f64,
    /// Number of time steps.
    pub steps: usize,
    /// `"nodal"`, `"continuous"` or `"modal"`.
    pub scheme: &'static str,
    /// `"mass"`, `"mass-no-convective"` or `"force"`.
    pub load_model: &'static str,
    /// The continuous scheme's Δt, s (None for nodal).
    pub time_step_s: Option<f64>,
    /// How Δt was chosen.
    pub time_step_basis: Option<String>,
    /// t_m, s.
    pub move_time_s: f64,
    /// Last instant simulated, s.
    pub end_time_s: f64,
    /// Deflection at the sensor at t = 0, m.
    pub initial_deflection_m: f64,
    /// Most negative deflection at the sensor, m.
    pub min_deflection_m: f64,
    /// When it happened, s.
    pub min_deflection_time_s: f64,
    /// Time-weighted rms levels by region.
    pub rms: Levels,
    /// Peaks by region.
    pub peak: Peaks,
    /// f_1m: the first bending frequency with the mass at rest at the stop, Hz. The nodal and
    /// continuous schemes report the FE eigensolution ([`crate::modal::first_bending`]); the
    /// modal scheme its own model's, from the secular equation of its kept modes with the
    /// static flexibility of the rest ([`crate::modal_scheme::stop_frequency`], no FE eigen
    /// solve per run; within 1e-9 of the FE value in `tests/modal_scheme.rs`).
    pub f1_stop_hz: Option<f64>,
    /// T_1m = 1/f_1m, s.
    pub t1_stop_s: Option<f64>,
    /// The number of bending modes the modal scheme kept (absent for the other schemes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes_used: Option<usize>,
    /// f_p = √(g/l)/2π, the payload pendulum's small-angle frequency, Hz (present with a
    /// payload).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pendulum_frequency_hz: Option<f64>,
    /// The largest |θ| of the payload over Region-2, rad (present with a payload and t_r > 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_sway_amplitude_rad: Option<f64>,
    /// The largest |x_p − s| (the payload's horizontal offset from the trolley) over Region-2,
    /// m (present with a payload and t_r > 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_sway_amplitude_m: Option<f64>,
    /// Units-sanity warnings about the inputs, one line each (see
    /// [`crate::model::Model::warnings`]); they never change the numbers.
    pub warnings: Vec<String>,
    /// `beam.supports` as used, e.g. `"pinned-pinned"`.
    pub supports: &'static str,
    /// Span lengths between consecutive supports (a cantilever's overhang last), m.
    pub span_lengths_m: Vec<f64>,
    /// Structural mass, added mass and point masses of the beam, kg.
    pub total_beam_mass_kg: f64,
    /// The Rayleigh damping chosen from `damping.ratio` (absent when the coefficients are
    /// given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping: Option<DampingReport>,
    /// A cycle's arrivals, one report each (absent for one move).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stops: Option<Vec<StopReport>>,
    /// A cycle's whole time, its last arrival plus its dwell, s (absent for one move).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cycle_time_s: Option<f64>,
}

/// The Rayleigh damping of a `damping.ratio`: the η and β used and the modal damping ratio
/// ζᵢ = η/(2ωᵢ) + β ωᵢ/2 they give at the bare structure's first two bending modes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DampingReport {
    /// ζ asked for.
    pub ratio: f64,
    /// f₁, f₂ where ζ holds exactly, Hz.
    pub frequencies_hz: [f64; 2],
    /// η, 1/s.
    pub mass_coefficient_1_s: f64,
    /// β, s.
    pub stiffness_coefficient_s: f64,
    /// The bare structure's first two bending frequencies, Hz.
    pub bending_frequencies_hz: [f64; 2],
    /// ζ₁, ζ₂ at those frequencies.
    pub mode_ratios: [f64; 2],
}

impl Summary {
    /// The key (as in `summary.json`) of the first non-finite number, if any.
    pub fn first_non_finite(&self) -> Option<&'static str> {
        let r = &self.rms;
        let p = &self.peak;
        [
            ("sensor_position_m", Some(self.sensor_position_m)),
            ("time_step_s", self.time_step_s),
            ("move_time_s", Some(self.move_time_s)),
            ("end_time_s", Some(self.end_time_s)),
            ("initial_deflection_m", Some(self.initial_deflection_m)),
            ("min_deflection_m", Some(self.min_deflection_m)),
            ("min_deflection_time_s", Some(self.min_deflection_time_s)),
            (
                "rms.motion.dynamic_deflection_m",
                r.motion.dynamic_deflection_m,
            ),
            ("rms.motion.acceleration_m_s2", r.motion.acceleration_m_s2),
            (
                "rms.residual.dynamic_deflection_m",
                r.residual.dynamic_deflection_m,
            ),
            (
                "rms.residual.acceleration_m_s2",
                r.residual.acceleration_m_s2,
            ),
            (
                "peak.residual_dynamic_deflection_m",
                p.residual_dynamic_deflection_m,
            ),
            (
                "peak.residual_acceleration_m_s2",
                p.residual_acceleration_m_s2,
            ),
            (
                "peak.motion_dynamic_deflection_m",
                Some(p.motion_dynamic_deflection_m),
            ),
            ("peak.body_acceleration_m_s2", p.body_acceleration_m_s2),
            ("peak.contact_force_n", p.contact_force_n),
            ("f1_stop_hz", self.f1_stop_hz),
            ("t1_stop_s", self.t1_stop_s),
            ("rms.motion.sway_angle_rad", r.motion.sway_angle_rad),
            ("rms.residual.sway_angle_rad", r.residual.sway_angle_rad),
            ("peak.rope_force_n", p.rope_force_n),
            ("pendulum_frequency_hz", self.pendulum_frequency_hz),
            (
                "residual_sway_amplitude_rad",
                self.residual_sway_amplitude_rad,
            ),
            ("residual_sway_amplitude_m", self.residual_sway_amplitude_m),
            ("total_beam_mass_kg", Some(self.total_beam_mass_kg)),
            ("cycle_time_s", self.cycle_time_s),
        ]
        .into_iter()
        .chain(self.stops.iter().flatten().flat_map(|s| {
            [
                (
                    "stops.move_peak_dynamic_deflection_m",
                    Some(s.move_peak_dynamic_deflection_m),
                ),
                ("stops.settle_band_m", Some(s.settle_band_m)),
                (
                    "stops.dwell_rms_dynamic_deflection_m",
                    s.dwell_rms_dynamic_deflection_m,
                ),
                ("stops.residual_amplitude_m", s.residual_amplitude_m),
                ("stops.settling_time_s", s.settling_time_s),
            ]
        }))
        .find(|(_, v)| v.is_some_and(|v| !v.is_finite()))
        .map(|(key, _)| key)
    }

    /// `Ok(self)` if every number is finite, else an [`crate::Error::Numerical`] naming the key.
    fn finite(self) -> Result<Self> {
        match self.first_non_finite() {
            None => Ok(self),
            Some(key) => Err(crate::Error::numerical(
                format_args!("summary value {key} is not finite"),
                "a response so large that its squares overflow double precision, from inputs at the extremes of their ranges",
            )),
        }
    }
}

/// What the trapezoidal rms sums keep of the previous sample (not the whole sample, which
/// carries the payload and body columns).
#[derive(Clone, Copy, Debug)]
struct Previous {
    time: f64,
    dynamic_deflection: f64,
    acceleration: f64,
    sway_angle: Option<f64>,
}

/// Accumulates a [`Summary`] from the samples of a run, without storing them.
#[derive(Clone, Debug)]
pub struct SummaryObserver {
    stop_index: usize,
    last: Option<Previous>,
    r1: (RmsAccumulator, RmsAccumulator),
    r2: (RmsAccumulator, RmsAccumulator),
    initial: f64,
    min: (f64, f64),
    peak1: f64,
    peak2: (f64, f64),
    stops: Option<stops::StopsObserver>,
    /// max |z̈| and max P of the bodies, if any.
    body_peaks: Option<(f64, f64)>,
    sway: SwayObserver,
}

/// The payload's part of a [`SummaryObserver`]: sway rms by region, residual amplitudes and
/// the peak rope force.
#[derive(Clone, Debug, Default)]
struct SwayObserver {
    seen: bool,
    r1: RmsAccumulator,
    r2: RmsAccumulator,
    /// Region-2 max |θ| and max |x_p − s|.
    residual: (f64, f64),
    rope_force: f64,
}

impl SwayObserver {
    fn observe(&mut self, s: &Sample, last: Option<&Previous>, stop_index: usize) {
        let Some(p) = s.payload else { return };
        self.seen = true;
        self.rope_force = self.rope_force.max(p.rope_force.abs());
        if s.index >= stop_index {
            let offset = (p.x - s.kinematics.position).abs();
            self.residual = (
                self.residual.0.max(p.sway_angle.abs()),
                self.residual.1.max(offset),
            );
        }
        if let Some(q) = last.and_then(|l| l.sway_angle.map(|q| (l.time, q))) {
            let dt = s.time - q.0;
            let acc = if s.index <= stop_index {
                &mut self.r1
            } else {
                &mut self.r2
            };
            acc.add(q.1, p.sway_angle, dt);
        }
    }
}

impl SummaryObserver {
    /// An observer for a grid whose t_m is at `stop_index`.
    pub fn new(stop_index: usize) -> Self {
        Self {
            stop_index,
            last: None,
            r1: Default::default(),
            r2: Default::default(),
            initial: 0.0,
            min: (f64::INFINITY, 0.0),
            peak1: 0.0,
            peak2: (0.0, 0.0),
            stops: None,
            body_peaks: None,
            sway: SwayObserver::default(),
        }
    }

    /// The observer for `model` run on `grid`: as [`SummaryObserver::new`], and for a cycle of
    /// moves also its stops.
    pub fn for_run(model: &Model, grid: &integrate::TimeGrid) -> Self {
        let mut s = Self::new(grid.stop_index);
        s.stops = model
            .motion()
            .as_cycle()
            .map(|c| stops::StopsObserver::new(c, grid, model.settle_band()));
        s
    }

    /// The summary of what was observed.
    pub fn finish(&self, model: &Model, info: &RunInfo) -> Summary {
        let (time_step_s, time_step_basis) = match model.scheme().fixed_step() {
            None => (None, None),
            Some((time_step, basis)) => (
                Some(time_step),
                Some(match basis {
                    TimeStepBasis::User => "solver.time_step, rounded to divide t_m".to_string(),
                    TimeStepBasis::Automatic { frequency_hz } => format!(
                        "T/20 of the bare beam's 4th bending mode ({frequency_hz:.4} Hz), at most t_m/100, rounded to divide t_m"
                    ),
                }),
            ),
        };
        let has_r2 = self.r2.0.duration > 0.0;
        let sway = &self.sway;
        let sway_r2 = |v: f64| (sway.seen && has_r2).then_some(v);
        Summary {
            sensor_position_m: model.sensor(),
            steps: info.steps,
            scheme: model.scheme().name(),
            load_model: model.load().model.name(),
            time_step_s,
            time_step_basis,
            move_time_s: model.move_time(),
            end_time_s: info.end_time,
            initial_deflection_m: self.initial,
            min_deflection_m: self.min.0,
            min_deflection_time_s: self.min.1,
            rms: Levels {
                motion: RegionLevels {
                    dynamic_deflection_m: self.r1.0.value(),
                    acceleration_m_s2: self.r1.1.value(),
                    sway_angle_rad: sway.r1.value().filter(|_| sway.seen),
                },
                residual: RegionLevels {
                    dynamic_deflection_m: self.r2.0.value(),
                    acceleration_m_s2: self.r2.1.value(),
                    sway_angle_rad: sway.r2.value().filter(|_| sway.seen),
                },
            },
            peak: Peaks {
                residual_dynamic_deflection_m: has_r2.then_some(self.peak2.0),
                residual_acceleration_m_s2: has_r2.then_some(self.peak2.1),
                motion_dynamic_deflection_m: self.peak1,
                body_acceleration_m_s2: self.body_peaks.map(|p| p.0),
                contact_force_n: self.body_peaks.map(|p| p.1),
                rope_force_n: sway.seen.then_some(sway.rope_force),
            },
            f1_stop_hz: None,
            t1_stop_s: None,
            modes_used: info.modes_used,
            pendulum_frequency_hz: model
                .payload()
                .map(|p| p.pendulum_frequency_hz(model.load().gravity)),
            residual_sway_amplitude_rad: sway_r2(sway.residual.0),
            residual_sway_amplitude_m: sway_r2(sway.residual.1),
            warnings: model.warnings(),
            supports: model.beam().supports.name(),
            span_lengths_m: model.beam().span_lengths(),
            total_beam_mass_kg: model.beam().total_mass(),
            damping: None,
            stops: self.stops.as_ref().map(stops::StopsObserver::reports),
            cycle_time_s: model.motion().as_cycle().map(|c| c.cycle_time()),
        }
    }
}

impl Observer for SummaryObserver {
    fn observe(&mut self, s: &Sample) {
        let (w, a) = (s.dynamic_deflection(), s.acceleration);
        if let Some(stops) = &mut self.stops {
            stops.observe(s);
        }
        if s.index == 0 {
            self.initial = s.deflection;
        }
        if s.deflection < self.min.0 {
            self.min = (s.deflection, s.time);
        }
        if s.index <= self.stop_index {
            self.peak1 = self.peak1.max(w.abs());
        }
        if s.index >= self.stop_index {
            self.peak2 = (self.peak2.0.max(w.abs()), self.peak2.1.max(a.abs()));
        }
        if let Some(b) = &s.body {
            let (mut acc, mut force) = self.body_peaks.unwrap_or((0.0, f64::NEG_INFINITY));
            for (_, v) in b.iter() {
                acc = acc.max(v.acceleration.abs());
                force = force.max(v.contact_force);
            }
            self.body_peaks = Some((acc, force));
        }
        self.sway.observe(s, self.last.as_ref(), self.stop_index);
        if let Some(p) = self.last {
            let dt = s.time - p.time;
            let (pw, pa) = (p.dynamic_deflection, p.acceleration);
            if s.index <= self.stop_index {
                self.r1.0.add(pw, w, dt);
                self.r1.1.add(pa, a, dt);
            } else {
                self.r2.0.add(pw, w, dt);
                self.r2.1.add(pa, a, dt);
            }
        }
        self.last = Some(Previous {
            time: s.time,
            dynamic_deflection: w,
            acceleration: a,
            sway_angle: s.payload.map(|p| p.sway_angle),
        });
    }
}

/// A whole run: every sample and the summary.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// One sample per instant of the grid.
    pub samples: Vec<Sample>,
    /// The reductions.
    pub summary: Summary,
    /// Index of t_m in `samples`.
    pub stop_index: usize,
}

/// The columns of the time series (`timeseries.csv`), units in the names; see
/// [`timeseries_row`] for the values. A model with a payload adds [`PAYLOAD_COLUMNS`].
pub const TIMESERIES_COLUMNS: [&str; 8] = [
    "time_s",
    "mass_position_m",
    "mass_velocity_m_s",
    "mass_acceleration_m_s2",
    "deflection_m",
    "static_deflection_m",
    "dynamic_deflection_m",
    "acceleration_m_s2",
];

/// The payload's columns of the time series, after [`TIMESERIES_COLUMNS`] when the model has
/// a payload (see [`payload_row`]).
pub const PAYLOAD_COLUMNS: [&str; 4] = [
    "sway_angle_rad",
    "payload_x_m",
    "payload_y_m",
    "rope_force_n",
];

/// The payload's part of a row, in the order of [`PAYLOAD_COLUMNS`]: θ, x_p, y_p and the rope
/// force; `None` without a payload.
pub fn payload_row(s: &Sample) -> Option<[f64; 4]> {
    s.payload.map(|p| [p.sway_angle, p.x, p.y, p.rope_force])
}

/// One sample as a row of the time series, in the order of [`TIMESERIES_COLUMNS`]: t, s(t),
/// ṡ(t), s̈(t), then the deflection, static and dynamic deflection and acceleration at the sensor.
pub fn timeseries_row(s: &Sample) -> [f64; 8] {
    let k = s.kinematics;
    [
        s.time,
        k.position,
        k.velocity,
        k.acceleration,
        s.deflection,
        s.static_deflection,
        s.dynamic_deflection(),
        s.acceleration,
    ]
}

/// The body columns of one suspended axle: `body_displacement_m`, `body_acceleration_m_s2`,
/// `contact_force_n` when a single axle is suspended; with several, each name gains the axle's
/// number in `load.axles` counted from 1, `body_displacement_m_1`, `contact_force_n_2`, ...
const BODY_COLUMNS: [[&str; 3]; 9] = [
    [
        "body_displacement_m",
        "body_acceleration_m_s2",
        "contact_force_n",
    ],
    [
        "body_displacement_m_1",
        "body_acceleration_m_s2_1",
        "contact_force_n_1",
    ],
    [
        "body_displacement_m_2",
        "body_acceleration_m_s2_2",
        "contact_force_n_2",
    ],
    [
        "body_displacement_m_3",
        "body_acceleration_m_s2_3",
        "contact_force_n_3",
    ],
    [
        "body_displacement_m_4",
        "body_acceleration_m_s2_4",
        "contact_force_n_4",
    ],
    [
        "body_displacement_m_5",
        "body_acceleration_m_s2_5",
        "contact_force_n_5",
    ],
    [
        "body_displacement_m_6",
        "body_acceleration_m_s2_6",
        "contact_force_n_6",
    ],
    [
        "body_displacement_m_7",
        "body_acceleration_m_s2_7",
        "contact_force_n_7",
    ],
    [
        "body_displacement_m_8",
        "body_acceleration_m_s2_8",
        "contact_force_n_8",
    ],
];

/// The columns a sample adds to [`TIMESERIES_COLUMNS`] (none without a suspension, so the
/// time series of every other run is unchanged): each suspended axle's z, z̈ and contact force
/// P, in the order of [`timeseries_extra_values`]: `body_displacement_m`,
/// `body_acceleration_m_s2`, `contact_force_n` for a single suspended axle; with several, each
/// name gains the axle's number in `load.axles` from 1 (`body_displacement_m_1`, ...).
pub fn timeseries_extra_columns(s: &Sample) -> Vec<&'static str> {
    let Some(b) = &s.body else {
        return Vec::new();
    };
    let several = b.iter().count() > 1;
    b.iter()
        .flat_map(|(i, _)| BODY_COLUMNS[if several { i + 1 } else { 0 }])
        .collect()
}

/// The values of [`timeseries_extra_columns`] for one sample.
pub fn timeseries_extra_values(s: &Sample) -> Vec<f64> {
    s.body
        .iter()
        .flat_map(|b| b.iter())
        .flat_map(|(_, v)| [v.displacement, v.acceleration, v.contact_force])
        .collect()
}

impl Simulation {
    /// The time series as named columns (`timeseries.csv` by column), in the order of
    /// [`TIMESERIES_COLUMNS`], then [`PAYLOAD_COLUMNS`] with a payload, then
    /// [`timeseries_extra_columns`] (the suspended bodies).
    pub fn columns(&self) -> Vec<(&'static str, Vec<f64>)> {
        let rows: Vec<[f64; 8]> = self.samples.iter().map(timeseries_row).collect();
        let mut out: Vec<(&'static str, Vec<f64>)> = TIMESERIES_COLUMNS
            .iter()
            .enumerate()
            .map(|(j, &name)| (name, rows.iter().map(|r| r[j]).collect()))
            .collect();
        let payload: Option<Vec<[f64; 4]>> = self.samples.iter().map(payload_row).collect();
        if let Some(rows) = payload.filter(|r| !r.is_empty()) {
            out.extend(
                PAYLOAD_COLUMNS
                    .iter()
                    .enumerate()
                    .map(|(j, &name)| (name, rows.iter().map(|r| r[j]).collect())),
            );
        }
        let Some(first) = self.samples.first() else {
            return out;
        };
        let extra: Vec<Vec<f64>> = self.samples.iter().map(timeseries_extra_values).collect();
        for (j, name) in timeseries_extra_columns(first).into_iter().enumerate() {
            out.push((name, extra.iter().map(|r| r[j]).collect()));
        }
        out
    }
}

/// Runs a model, handing each sample to `each` as well as to the summary, and adds f_1m from
/// the same matrices.
fn run_summarized(model: &Model, each: &mut dyn FnMut(&Sample)) -> Result<(Summary, RunInfo)> {
    let grid = integrate::TimeGrid::of(model)?;
    let matrices = crate::assembly::BeamMatrices::assemble(model.beam(), model.load().gravity);
    let mut summary = SummaryObserver::for_run(model, &grid);
    let info = integrate::run_on(model, &matrices, &grid, &mut |s: &Sample| {
        summary.observe(s);
        each(s);
    })?;
    let mut summary = summary.finish(model, &info);
    let f = match model.scheme() {
        // the modal model's own f_1m, from the basis the run used (no second eigensolve)
        Scheme::Modal { modes, .. } => {
            crate::modal_scheme::stop_frequency(model, &matrices, modes)?
        }
        _ => {
            let coupling =
                crate::modal::mass_coupling_anywhere(model, &matrices, model.load().stop);
            crate::modal::first_bending(&matrices, &coupling)?.frequency_hz
        }
    };
    summary.f1_stop_hz = Some(f);
    summary.t1_stop_s = Some(1.0 / f);
    summary.damping = damping_report(model, &matrices)?;
    Ok((summary.finite()?, info))
}

/// The [`DampingReport`] of a model whose damping came from a ratio.
fn damping_report(
    model: &Model,
    matrices: &crate::assembly::BeamMatrices,
) -> Result<Option<DampingReport>> {
    let d = model.damping();
    let Some(r) = d.from_ratio else {
        return Ok(None);
    };
    let modes = crate::modal::ModalSolver::new(matrices)?.family_modes(
        &[],
        crate::modal::Family::Bending,
        2,
    )?;
    Ok(Some(DampingReport {
        ratio: r.ratio,
        frequencies_hz: r.frequencies_hz,
        mass_coefficient_1_s: d.mass_coefficient,
        stiffness_coefficient_s: d.stiffness_coefficient,
        bending_frequencies_hz: [modes[0].frequency_hz, modes[1].frequency_hz],
        mode_ratios: [d.ratio_at(modes[0].angular), d.ratio_at(modes[1].angular)],
    }))
}

/// Runs a model and keeps every sample.
pub fn simulate(model: &Model) -> Result<Simulation> {
    let mut samples = Vec::with_capacity(integrate::TimeGrid::of(model)?.times.len());
    let (summary, info) = run_summarized(model, &mut |s| samples.push(*s))?;
    Ok(Simulation {
        samples,
        summary,
        stop_index: info.stop_index,
    })
}

/// The first bending mode with the mass at rest at the stop: f_1m, Hz, and ω, rad/s.
pub fn stop_frequency(model: &Model) -> Result<(f64, f64)> {
    let m = crate::modal::first_bending_at(model, model.load().stop)?;
    Ok((m.frequency_hz, m.angular))
}

/// Runs a model and keeps only the summary (for sweeps: no time series in memory).
pub fn summarize(model: &Model) -> Result<Summary> {
    Ok(run_summarized(model, &mut |_| {})?.0)
}
