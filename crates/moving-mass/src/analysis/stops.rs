//! The stops of a cycle of moves (`[[moves]]`): for each arrival, how the beam rests during
//! the dwell that follows it.
//!
//! Move k runs over the grid instants [d_k, a_k] (departure to arrival) and dwells over
//! [a_k, e_k] (e_k the next departure; for the last move the end of the run, its dwell being
//! the residual time). With w(t) the dynamic deflection at the sensor:
//! - the move's peak P_k = max |w| over [d_k, a_k];
//! - the dwell rms √(∫w² dt / T) over [a_k, e_k] (trapezoidal rule, as the Region rms) and the
//!   residual amplitude max |w| over it;
//! - the settling time: with the band B_k (`output.settle_band_m`, default 0.05 P_k), the
//!   first grid instant t* ≥ α_k from which every sample of the dwell has |w| ≤ B_k, minus the
//!   arrival α_k; `None` when the dwell's last sample is outside the band (it does not settle
//!   within the dwell).
//!
//! - with a payload, its largest |sway angle| over the dwell.
//!
//! A stop with no dwell (the move departs again at once) has no dwell values (`None`).

use serde::Serialize;

use super::RmsAccumulator;
use crate::integrate::{Sample, TimeGrid};
use crate::profile::Cycle;

/// The default settling band as a fraction of the move's peak |dynamic deflection|.
pub const DEFAULT_SETTLE_FRACTION: f64 = 0.05;

/// One arrival of a cycle (`summary.json`'s `stops`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StopReport {
    /// Where the move arrived, m from A.
    pub position_m: f64,
    /// When, s.
    pub arrival_time_s: f64,
    /// The dwell at rest that follows, s (the last stop's: the residual time).
    pub dwell_s: f64,
    /// max |dynamic deflection| while the move ran (departure to arrival), m.
    pub move_peak_dynamic_deflection_m: f64,
    /// The settling band used, m.
    pub settle_band_m: f64,
    /// rms of the dynamic deflection over the dwell, m (None without a dwell).
    pub dwell_rms_dynamic_deflection_m: Option<f64>,
    /// max |dynamic deflection| over the dwell, m (None without a dwell).
    pub residual_amplitude_m: Option<f64>,
    /// Time after the arrival from which |dynamic deflection| stays within the band, s (None
    /// without a dwell, or when it does not settle within the dwell).
    pub settling_time_s: Option<f64>,
    /// The payload's largest |sway angle| over the dwell, rad, when the scenario has a payload
    /// (and the stop a dwell).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_sway_amplitude_rad: Option<f64>,
}

/// What is accumulated for one move and its dwell.
#[derive(Clone, Debug)]
struct LegTrack {
    departure: usize,
    arrival: usize,
    end: usize,
    position: f64,
    arrival_time: f64,
    dwell: f64,
    band: Option<f64>,
    peak: f64,
    rms: RmsAccumulator,
    amplitude: f64,
    settled_at: Option<f64>,
    sway: Option<f64>,
}

impl LegTrack {
    /// Sample `i` at time `t` with dynamic deflection `w` and the payload's sway angle `sway`
    /// (rad, when there is a payload); `previous` the sample before it.
    fn see(&mut self, i: usize, t: f64, w: f64, sway: Option<f64>, previous: Option<(f64, f64)>) {
        if i < self.departure || i > self.end {
            return;
        }
        if i <= self.arrival {
            self.peak = self.peak.max(w.abs());
        }
        if i < self.arrival || self.end == self.arrival {
            return;
        }
        if let (true, Some((t0, w0))) = (i > self.arrival, previous) {
            self.rms.add(w0, w, t - t0);
        }
        self.amplitude = self.amplitude.max(w.abs());
        if let Some(theta) = sway {
            self.sway = Some(self.sway.unwrap_or(0.0).max(theta.abs()));
        }
        if w.abs() > self.band() {
            self.settled_at = None;
        } else if self.settled_at.is_none() {
            self.settled_at = Some(t);
        }
    }

    fn band(&self) -> f64 {
        self.band.unwrap_or(DEFAULT_SETTLE_FRACTION * self.peak)
    }

    fn report(&self) -> StopReport {
        let has_dwell = self.end > self.arrival;
        StopReport {
            position_m: self.position,
            arrival_time_s: self.arrival_time,
            dwell_s: self.dwell,
            move_peak_dynamic_deflection_m: self.peak,
            settle_band_m: self.band(),
            dwell_rms_dynamic_deflection_m: self.rms.value(),
            residual_amplitude_m: has_dwell.then_some(self.amplitude),
            settling_time_s: if has_dwell {
                self.settled_at.map(|t| t - self.arrival_time)
            } else {
                None
            },
            residual_sway_amplitude_rad: self.sway,
        }
    }
}

/// Accumulates the [`StopReport`]s of a cycle from the samples of its run.
#[derive(Clone, Debug)]
pub(crate) struct StopsObserver {
    legs: Vec<LegTrack>,
    current: usize,
    previous: Option<(f64, f64)>,
}

impl StopsObserver {
    /// An observer for `cycle` run on `grid`, with the band `band` (m) or the default.
    pub(crate) fn new(cycle: &Cycle, grid: &TimeGrid, band: Option<f64>) -> Self {
        let last = grid.times.len() - 1;
        let legs = cycle
            .legs()
            .iter()
            .zip(&grid.legs)
            .enumerate()
            .map(|(k, (leg, &(departure, arrival)))| LegTrack {
                departure,
                arrival,
                end: grid.legs.get(k + 1).map_or(last, |next| next.0),
                position: leg.to(),
                arrival_time: leg.arrival(),
                dwell: leg.dwell(),
                band,
                peak: 0.0,
                rms: RmsAccumulator::default(),
                amplitude: 0.0,
                settled_at: None,
                sway: None,
            })
            .collect();
        Self {
            legs,
            current: 0,
            previous: None,
        }
    }

    /// Takes one sample (in time order).
    pub(crate) fn observe(&mut self, s: &Sample) {
        let i = s.index;
        while self.current + 1 < self.legs.len() && i > self.legs[self.current].end {
            self.current += 1;
        }
        let w = s.dynamic_deflection();
        let sway = s.payload.map(|p| p.sway_angle);
        // The instant that ends one dwell starts the next move.
        let upto = (self.current + 2).min(self.legs.len());
        for leg in &mut self.legs[self.current..upto] {
            leg.see(i, s.time, w, sway, self.previous);
        }
        self.previous = Some((s.time, w));
    }

    /// The reports, one per arrival.
    pub(crate) fn reports(&self) -> Vec<StopReport> {
        self.legs.iter().map(LegTrack::report).collect()
    }
}
