//! Modal identification from a measured record: natural frequency, damping ratio and
//! amplitude of the dominant modes of a free vibration, with standard uncertainties.
//!
//! # Pipeline
//!
//! 1. [`log`]: a CSV with `time_s` and a signal column (an accelerometer's
//!    `acceleration_m_s2`, or any column of a simulation's `timeseries.csv`), the window of
//!    free vibration (by default after the last motion of the mass when the log records it),
//!    uniformly sampled ([`log::Record`]).
//! 2. [`spectrum`]: Welch's power spectral density (`realfft`) and its highest peaks, the
//!    start of the fit and the frequency band of interest.
//! 3. [`fit`]: the matrix pencil (faer's SVD) on the record decimated to that band gives a
//!    pole near each peak; Levenberg-Marquardt then fits K decaying sinusoids and an offset to
//!    every sample, and the covariance of the fit gives the uncertainties. A mode whose
//!    amplitude is less than [`SIGNIFICANCE`] standard uncertainties (noise, leakage) is
//!    dropped and the others fitted again.
//!
//! The frequency reported is the undamped natural frequency f = ω_n/2π (what
//! [`crate::modal`] computes for the model), from the damped one by ω_n = √(σ² + ω_d²); the
//! damping ratio is ζ = σ/ω_n, i.e. the logarithmic decrement δ = 2πζ/√(1 − ζ²).
//!
//! A record shorter than about two periods of a mode cannot place a spectral peak there
//! (the peak would fall inside the leakage lobe at 0 Hz), so such a mode is not found.

pub mod fit;
pub mod log;
pub mod spectrum;

use serde::Serialize;

pub use log::{Log, Record};
pub use spectrum::{Peak, Spectrum};

use crate::error::{Error, InputError, Result};

/// The most modes identified at once.
pub const MAX_MODES: usize = 10;
/// The number of modes identified by default (up to; fewer when the spectrum has fewer
/// peaks).
pub const DEFAULT_MODES: usize = 3;
/// A fitted mode is kept when its amplitude is at least this many standard uncertainties.
pub const SIGNIFICANCE: f64 = 3.0;
/// ζ used to start a mode that the matrix pencil did not place.
pub const START_DAMPING: f64 = 0.01;

/// One identified mode.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Mode {
    /// f = ω_n / 2π, Hz.
    pub frequency_hz: f64,
    /// ζ.
    pub damping_ratio: f64,
    /// A, the amplitude at the record's start, in the signal's unit.
    pub amplitude: f64,
    /// Standard uncertainty of f, Hz.
    pub frequency_std_hz: f64,
    /// Standard uncertainty of ζ.
    pub damping_ratio_std: f64,
    /// Standard uncertainty of A, in the signal's unit.
    pub amplitude_std: f64,
    /// φ, rad: the mode is A e^{−ζ ω_n t} cos(ω_d t − φ), t from the record's start.
    pub phase_rad: f64,
}

impl Mode {
    /// ω_n = 2π f, rad/s.
    pub fn omega(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.frequency_hz
    }
    /// ω_d = ω_n √(1 − ζ²), rad/s.
    pub fn damped_omega(&self) -> f64 {
        self.omega()
            * (1.0 - self.damping_ratio * self.damping_ratio)
                .max(0.0)
                .sqrt()
    }
    /// The mode's contribution at `t` s from the record's start.
    pub fn value(&self, t: f64) -> f64 {
        self.amplitude
            * (-self.damping_ratio * self.omega() * t).exp()
            * (self.damped_omega() * t - self.phase_rad).cos()
    }
}

/// The result of [`identify`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identification {
    /// f_s, Hz.
    pub sample_rate_hz: f64,
    /// The window's first sample, s (as in the log).
    pub start_time_s: f64,
    /// The window's length, s.
    pub duration_s: f64,
    /// Samples in the window.
    pub samples: usize,
    /// The signal column.
    pub column: String,
    /// The modes, ascending in frequency.
    pub modes: Vec<Mode>,
    /// The fitted offset c, in the signal's unit.
    pub offset: f64,
    /// rms of the signal minus the fit, in the signal's unit.
    pub residual_rms: f64,
    /// The spectral peaks that started the fit, highest first.
    pub peaks: Vec<Peak>,
    /// Notes (resampling), one line each.
    pub warnings: Vec<String>,
    /// Welch's PSD of the window.
    #[serde(skip)]
    pub spectrum: Spectrum,
}

impl Identification {
    /// The fitted signal at `t` s from the window's start: offset plus every mode.
    pub fn fitted(&self, t: f64) -> f64 {
        self.offset + self.modes.iter().map(|m| m.value(t)).sum::<f64>()
    }
}

/// Checks a requested number of modes.
///
/// # Errors
/// An [`InputError`] on `modes` unless 1 ≤ `modes` ≤ [`MAX_MODES`].
pub fn check_modes(modes: usize) -> Result<(), InputError> {
    if (1..=MAX_MODES).contains(&modes) {
        Ok(())
    } else {
        Err(InputError::new(
            "modes",
            format!("must be a whole number in [1, {MAX_MODES}] (got {modes})"),
        ))
    }
}

/// The dominant modes (at most `modes`) of the free vibration in `record` (module docs).
///
/// # Errors
/// [`Error::Input`] on `modes` outside [1, [`MAX_MODES`]] or a record without a spectral
/// peak; [`Error::Numerical`] when the fit breaks down.
pub fn identify(record: &Record, modes: usize) -> Result<Identification> {
    check_modes(modes)?;
    let fs = record.sample_rate;
    let y = &record.signal;
    let spectrum = spectrum::welch(y, fs);
    let peaks = spectrum::peaks(&spectrum, modes);
    if peaks.is_empty() {
        return Err(InputError::new(
            &record.column,
            "has no spectral peak above 0 Hz in the window: too short (under two periods) or without vibration",
        )
        .into());
    }
    let mut start = start_poles(y, fs, &peaks, spectrum.resolution_hz)?;
    let mut f = fit::fit(y, 1.0 / fs, &start)?;
    let mut out = modes_of(&f);
    // A mode whose amplitude is within SIGNIFICANCE standard uncertainties of zero is noise
    // or leakage: fit again without it.
    while out.len() > 1 {
        let Some(weakest) = (0..out.len())
            .filter(|&k| out[k].amplitude < SIGNIFICANCE * out[k].amplitude_std)
            .min_by(|&a, &b| out[a].amplitude.total_cmp(&out[b].amplitude))
        else {
            break;
        };
        start.remove(weakest);
        f = fit::fit(y, 1.0 / fs, &start)?;
        out = modes_of(&f);
    }
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    if let Some(m) = out
        .iter()
        .find(|m| !(m.frequency_hz > 0.0 && m.damping_ratio < 1.0))
    {
        return Err(Error::numerical(
            format!(
                "the decaying-sinusoid fit (a mode went to f = {} Hz, ζ = {})",
                m.frequency_hz, m.damping_ratio
            ),
            "modes too close, too weak or too few periods in the record to tell apart",
        ));
    }
    Ok(Identification {
        sample_rate_hz: fs,
        start_time_s: record.start_time,
        duration_s: record.duration(),
        samples: y.len(),
        column: record.column.clone(),
        modes: out,
        offset: f.offset,
        residual_rms: f.residual_rms,
        peaks,
        warnings: record.warnings.clone(),
        spectrum,
    })
}

/// The pole that starts each peak's mode: the pencil's nearest in frequency, or the peak's
/// own frequency with ζ = [`START_DAMPING`].
fn start_poles(y: &[f64], fs: f64, peaks: &[Peak], resolution_hz: f64) -> Result<Vec<fit::Pole>> {
    let f_top = peaks.iter().map(|p| p.frequency_hz).fold(0.0, f64::max);
    let r = ((fs / (fit::SAMPLES_PER_PERIOD * f_top)).floor() as usize)
        .min(y.len() / 60)
        .max(1);
    let mut low = fit::decimate(y, r);
    low.truncate(fit::PENCIL_SAMPLES);
    let order = 2 * peaks.len() + fit::EXTRA_ORDER;
    let mut poles = fit::matrix_pencil(&low, r as f64 / fs, order)?;
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut start = Vec::new();
    for p in peaks {
        let w = two_pi * p.frequency_hz;
        let tolerance = two_pi * (2.0 * resolution_hz).max(0.1 * p.frequency_hz);
        let nearest = poles
            .iter()
            .enumerate()
            .filter(|(_, q)| (q.omega - w).abs() <= tolerance && q.sigma > -0.1 * q.omega)
            .min_by(|a, b| (a.1.omega - w).abs().total_cmp(&(b.1.omega - w).abs()))
            .map(|(i, _)| i);
        match nearest {
            Some(i) => start.push(poles.remove(i)),
            None => start.push(fit::Pole {
                sigma: START_DAMPING * w,
                omega: w,
            }),
        }
    }
    Ok(start)
}

/// f, ζ, A, φ and their uncertainties from the fitted parameters (module docs of [`fit`]).
fn modes_of(f: &fit::Fit) -> Vec<Mode> {
    let two_pi = 2.0 * std::f64::consts::PI;
    f.modes
        .iter()
        .enumerate()
        .map(|(k, &[sigma, omega, a, b])| {
            let i = 1 + 4 * k;
            let wn = sigma.hypot(omega);
            let amp = a.hypot(b);
            // Gradients of ω_n, ζ (in σ, ω) and A (in a, b).
            let g_wn = [sigma / wn, omega / wn];
            let wn3 = wn * wn * wn;
            let g_zeta = [omega * omega / wn3, -sigma * omega / wn3];
            let g_amp = [a / amp.max(1e-300), b / amp.max(1e-300)];
            let quad = |g: [f64; 2], o: usize| {
                (g[0] * g[0] * f.cov(o, o)
                    + 2.0 * g[0] * g[1] * f.cov(o, o + 1)
                    + g[1] * g[1] * f.cov(o + 1, o + 1))
                .max(0.0)
                .sqrt()
            };
            Mode {
                frequency_hz: wn / two_pi,
                damping_ratio: sigma / wn,
                amplitude: amp,
                frequency_std_hz: quad(g_wn, i) / two_pi,
                damping_ratio_std: quad(g_zeta, i),
                amplitude_std: quad(g_amp, i + 2),
                phase_rad: b.atan2(a),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_exact_mode_is_identified_exactly() {
        let (f, zeta, fs): (f64, f64, f64) = (3.0, 0.02, 200.0);
        let wn = 2.0 * std::f64::consts::PI * f;
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let y: Vec<f64> = (0..2000)
            .map(|i| {
                let t = i as f64 / fs;
                1e-3 * (-zeta * wn * t).exp() * (wd * t - 0.4).cos()
            })
            .collect();
        let r = Record::new("acceleration_m_s2", 0.0, fs, y).unwrap();
        let id = identify(&r, 3).unwrap();
        let m = id
            .modes
            .iter()
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
            .unwrap();
        assert!((m.frequency_hz - f).abs() < 1e-9 * f, "{m:?}");
        assert!((m.damping_ratio - zeta).abs() < 1e-8, "{m:?}");
        assert!(
            (m.amplitude - 1e-3).abs() < 1e-12 && (m.phase_rad - 0.4).abs() < 1e-8,
            "{m:?}"
        );
    }
}
