//! Reading a measured (or simulated) log: a CSV with a `time_s` column and a signal column,
//! the window of free vibration to analyse, and a uniform sampling of it.
//!
//! # Format
//!
//! The first line that is neither blank nor a `#` comment is the header; it names the
//! columns, separated by commas (spaces around names are ignored). `time_s` (s) and the
//! signal column (default [`DEFAULT_COLUMN`], `acceleration_m_s2`) are required; other
//! columns are ignored, except `mass_velocity_m_s`, which a simulation's own
//! `timeseries.csv` carries and which sets the default window. Every later non-blank,
//! non-comment line is one sample; every value read must be a finite number and the times
//! strictly increasing. Errors name the column and the line.
//!
//! # Window
//!
//! [`Log::window`] keeps the samples with `from ≤ t ≤ to`. Without `from`, a log with
//! `mass_velocity_m_s` starts at the first sample after the last one at which the mass moves
//! (|v| > 0): the residual, free vibration; without that column it starts at the first sample.
//!
//! # Sampling
//!
//! The window must hold at least [`MIN_SAMPLES`] samples and a signal that is not constant.
//! When its steps differ from their median by more than [`JITTER`] of it, the window is
//! resampled at the median step by linear interpolation, with a warning.

use std::path::Path;

use crate::error::{InputError, quote};
use crate::scenario::read_limited;

/// The signal column read by default.
pub const DEFAULT_COLUMN: &str = "acceleration_m_s2";
/// The time column.
pub const TIME_COLUMN: &str = "time_s";
/// The column of the mass's velocity in a simulation's `timeseries.csv`.
pub const VELOCITY_COLUMN: &str = "mass_velocity_m_s";
/// The fewest samples a window may hold.
pub const MIN_SAMPLES: usize = 16;
/// The most samples a window may hold (a 1 kHz log of 2.8 hours).
pub const MAX_SAMPLES: usize = 10_000_000;
/// Steps that differ from the median step by more than this fraction of it are not uniform.
pub const JITTER: f64 = 1e-3;
/// The largest log file read, bytes (256 MiB).
pub const MAX_LOG_BYTES: u64 = 256 * 1024 * 1024;

/// A log as read: times, the chosen signal and, when the file has it, the mass's velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct Log {
    /// The signal column's name.
    pub column: String,
    /// t, s, strictly increasing.
    pub time: Vec<f64>,
    /// The signal, in the column's unit.
    pub signal: Vec<f64>,
    /// ṡ of the mass, m/s, if the file has [`VELOCITY_COLUMN`].
    pub velocity: Option<Vec<f64>>,
}

/// A uniformly sampled window of a log, ready for [`super::identify`].
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// The signal column's name.
    pub column: String,
    /// Time of the first sample, s (as in the file).
    pub start_time: f64,
    /// f_s, Hz: one over the sampling step.
    pub sample_rate: f64,
    /// The samples, one every 1/f_s.
    pub signal: Vec<f64>,
    /// Notes for the user (resampling), one line each.
    pub warnings: Vec<String>,
}

impl Record {
    /// A record of `signal` sampled at `sample_rate` Hz from `start_time` s, checked as a
    /// window is: at least [`MIN_SAMPLES`] finite samples, not constant, f_s finite and > 0.
    ///
    /// # Errors
    /// An [`InputError`] on `column` saying what is wrong.
    pub fn new(
        column: &str,
        start_time: f64,
        sample_rate: f64,
        signal: Vec<f64>,
    ) -> Result<Self, InputError> {
        if !(sample_rate.is_finite() && sample_rate > 0.0) {
            return Err(InputError::new(
                TIME_COLUMN,
                format!("the sample rate must be a finite positive number (got {sample_rate})"),
            ));
        }
        check_signal(column, &signal)?;
        Ok(Self {
            column: column.to_string(),
            start_time,
            sample_rate,
            signal,
            warnings: Vec::new(),
        })
    }

    /// The time of sample `i`, s.
    pub fn time(&self, i: usize) -> f64 {
        self.start_time + i as f64 / self.sample_rate
    }

    /// The record's length, s (first to last sample).
    pub fn duration(&self) -> f64 {
        (self.signal.len().saturating_sub(1)) as f64 / self.sample_rate
    }
}

fn csv_error(field: &str, message: impl Into<String>) -> InputError {
    InputError::new(field, message)
}

/// The fields of one CSV line, trimmed (no quoting: the logs are plain numbers).
fn fields(line: &str) -> Vec<&str> {
    line.split(',').map(str::trim).collect()
}

/// Reads a log CSV (see the [module docs](self)) with `column` as the signal.
///
/// # Errors
/// An [`InputError`] whose field is the column at fault (`time_s`, the signal column) or
/// `header`, naming the line.
pub fn read_csv(bytes: &[u8], column: &str) -> Result<Log, InputError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        csv_error(
            "header",
            format!("not UTF-8 text (byte {} is not valid)", e.valid_up_to()),
        )
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut columns: Option<(usize, usize, Option<usize>, usize)> = None;
    let (mut time, mut signal, mut velocity) = (Vec::new(), Vec::new(), Vec::new());
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let f = fields(trimmed);
        let Some((t, s, v, width)) = columns else {
            columns = Some(header(&f, column, line)?);
            continue;
        };
        if f.len() != width {
            return Err(csv_error(
                "header",
                format!("line {line}: {} fields, the header has {width}", f.len()),
            ));
        }
        if time.len() == MAX_SAMPLES {
            return Err(csv_error(
                TIME_COLUMN,
                format!("line {line}: more than {MAX_SAMPLES} samples"),
            ));
        }
        let tv = number(f[t], TIME_COLUMN, line)?;
        if let Some(&prev) = time.last() {
            if tv <= prev {
                return Err(csv_error(
                    TIME_COLUMN,
                    format!(
                        "line {line}: times must increase strictly (got {tv} s after {prev} s)"
                    ),
                ));
            }
        }
        time.push(tv);
        signal.push(number(f[s], column, line)?);
        if let Some(v) = v {
            velocity.push(number(f[v], VELOCITY_COLUMN, line)?);
        }
    }
    let Some((_, _, v, _)) = columns else {
        return Err(csv_error(
            "header",
            format!(
                "the file is empty; it needs a header naming the columns {TIME_COLUMN} and {}, then the samples",
                quote(column)
            ),
        ));
    };
    Ok(Log {
        column: column.to_string(),
        time,
        signal,
        velocity: v.map(|_| velocity),
    })
}

/// Reads the log CSV at `path`, refusing a file over [`MAX_LOG_BYTES`] before reading it.
/// The errors do not repeat the path: [`InputError::located`] adds it.
///
/// # Errors
/// As [`read_csv`], or the file cannot be read (field `log`).
pub fn read_file(path: &Path, column: &str) -> Result<Log, InputError> {
    let bytes = read_limited(path, MAX_LOG_BYTES)
        .map_err(|e| csv_error("log", format!("cannot read the file: {e}")))?;
    read_csv(&bytes, column)
}

fn number(text: &str, column: &str, line: usize) -> Result<f64, InputError> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(csv_error(
            column,
            format!("line {line}: must be a finite number (got {})", quote(text)),
        )),
    }
}

/// Indices of (time, signal, velocity) and the number of fields.
fn header(
    names: &[&str],
    column: &str,
    line: usize,
) -> Result<(usize, usize, Option<usize>, usize), InputError> {
    let find = |name: &str| names.iter().position(|n| *n == name);
    let have = || quote(&names.join(","));
    let time = find(TIME_COLUMN).ok_or_else(|| {
        csv_error(
            "header",
            format!("line {line}: no {TIME_COLUMN} column (got {})", have()),
        )
    })?;
    let signal = find(column).ok_or_else(|| {
        csv_error(
            "header",
            format!(
                "line {line}: no {} column (got {}); choose the signal with --column",
                quote(column),
                have()
            ),
        )
    })?;
    Ok((time, signal, find(VELOCITY_COLUMN), names.len()))
}

impl Log {
    /// The time after which the mass no longer moves: the first sample after the last one with
    /// nonzero velocity, if the log has a velocity column and the mass moves in it.
    pub fn motion_end(&self) -> Option<f64> {
        let v = self.velocity.as_ref()?;
        let last = v.iter().rposition(|x| *x != 0.0)?;
        self.time.get(last + 1).copied()
    }

    /// The samples with `from ≤ t ≤ to` (defaults in the [module docs](self)), uniformly
    /// sampled.
    ///
    /// # Errors
    /// An [`InputError`] on `from`/`to` (a window outside the log or empty), on the signal
    /// column (fewer than [`MIN_SAMPLES`] samples, a constant signal).
    pub fn window(&self, from: Option<f64>, to: Option<f64>) -> Result<Record, InputError> {
        let (first, last) = match (self.time.first(), self.time.last()) {
            (Some(a), Some(b)) => (*a, *b),
            _ => {
                return Err(csv_error(
                    &self.column,
                    format!("needs at least {MIN_SAMPLES} samples (got 0)"),
                ));
            }
        };
        for (name, v) in [("from", from), ("to", to)] {
            if let Some(v) = v {
                if !(v.is_finite() && (first..=last).contains(&v)) {
                    return Err(csv_error(
                        name,
                        format!("must be a time in the log, [{first}, {last}] s (got {v})"),
                    ));
                }
            }
        }
        let from = from.or_else(|| self.motion_end()).unwrap_or(first);
        let to = to.unwrap_or(last);
        if to <= from {
            return Err(csv_error(
                "to",
                format!("must be later than the window's start {from} s (got {to})"),
            ));
        }
        let lo = self.time.partition_point(|t| *t < from);
        let hi = self.time.partition_point(|t| *t <= to);
        let (t, x) = (&self.time[lo..hi], &self.signal[lo..hi]);
        if t.len() < MIN_SAMPLES {
            return Err(csv_error(
                &self.column,
                format!(
                    "needs at least {MIN_SAMPLES} samples in the window [{from}, {to}] s (got {})",
                    t.len()
                ),
            ));
        }
        uniform(&self.column, t, x)
    }
}

/// The median of the steps of `t` (at least two samples).
fn median_step(t: &[f64]) -> f64 {
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    steps[steps.len() / 2]
}

/// A uniform record of the samples (t, x): as they are when their steps are uniform within
/// [`JITTER`], else linearly interpolated at the median step, with a warning.
fn uniform(column: &str, t: &[f64], x: &[f64]) -> Result<Record, InputError> {
    let dt = median_step(t);
    let uneven = t
        .windows(2)
        .map(|w| ((w[1] - w[0]) - dt).abs())
        .fold(0.0_f64, f64::max);
    let mut record;
    if uneven <= JITTER * dt {
        // The rate from the whole span, so that long uniform logs keep their exact rate.
        let rate = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
        record = Record::new(column, t[0], rate, x.to_vec())?;
    } else {
        // A hair of slack so that a span of exactly n steps keeps its last sample.
        let n = ((t[t.len() - 1] - t[0]) / dt + 1e-9).floor() as usize + 1;
        let mut out = Vec::with_capacity(n);
        let mut j = 0;
        for i in 0..n {
            let ti = t[0] + i as f64 * dt;
            while j + 2 < t.len() && t[j + 1] < ti {
                j += 1;
            }
            let w = ((ti - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0);
            out.push(x[j] + w * (x[j + 1] - x[j]));
        }
        record = Record::new(column, t[0], 1.0 / dt, out)?;
        record.warnings.push(format!(
            "{TIME_COLUMN}: the sampling is not uniform (steps differ from the median {dt} s by up to {uneven:.3e} s); resampled at {} Hz by linear interpolation",
            1.0 / dt
        ));
    }
    Ok(record)
}

/// At least [`MIN_SAMPLES`] finite samples that are not all equal.
fn check_signal(column: &str, x: &[f64]) -> Result<(), InputError> {
    if x.len() < MIN_SAMPLES {
        return Err(csv_error(
            column,
            format!("needs at least {MIN_SAMPLES} samples (got {})", x.len()),
        ));
    }
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(csv_error(
            column,
            format!("sample {i} is not a finite number"),
        ));
    }
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()) {
        return Err(csv_error(
            column,
            format!("is constant ({lo}) over the window: there is no vibration to identify"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(text: &str) -> Result<Log, InputError> {
        read_csv(text.as_bytes(), DEFAULT_COLUMN)
    }

    #[test]
    fn garbage_gets_errors_naming_column_and_line() {
        let e = log("time_s,acceleration_m_s2\n0,1\n0.1,NaN\n").unwrap_err();
        assert_eq!(e.field, "acceleration_m_s2");
        assert!(e.message.contains("line 3"), "{e}");
        let e = log("time_s,acceleration_m_s2\n0,1\n0.1,2\n0.1,3\n").unwrap_err();
        assert_eq!(e.field, "time_s");
        assert!(
            e.message.contains("line 4") && e.message.contains("increase"),
            "{e}"
        );
        let e = log("time_s,x\n0,1\n").unwrap_err();
        assert!(e.message.contains("--column"), "{e}");
        let two = log("time_s,acceleration_m_s2\n0,1\n0.1,2\n").unwrap();
        let e = two.window(None, None).unwrap_err();
        assert!(
            e.message.contains("at least 16 samples") && e.message.contains("got 2"),
            "{e}"
        );
        let mut text = String::from("time_s,acceleration_m_s2\n");
        for i in 0..100 {
            text.push_str(&format!("{},{}\n", i as f64 * 0.01, 0.5));
        }
        let e = log(&text).unwrap().window(None, None).unwrap_err();
        assert!(e.message.contains("constant"), "{e}");
    }

    #[test]
    fn window_starts_after_the_motion_and_resamples_uneven_steps() {
        let mut text = String::from("# a comment\ntime_s,mass_velocity_m_s,acceleration_m_s2\n");
        // Uneven steps while moving, 10 ms steps after t = 1.
        let mut times: Vec<f64> = vec![0.0, 0.3, 0.5, 0.9];
        times.extend((0..=100).map(|i| 1.0 + i as f64 * 0.01));
        for &t in &times {
            let v = if t < 1.0 { 1.0 } else { 0.0 };
            text.push_str(&format!("{t},{v},{}\n", (7.0 * t).sin()));
        }
        let l = log(&text).unwrap();
        assert_eq!(l.motion_end(), Some(1.0));
        let r = l.window(None, None).unwrap();
        assert_eq!(r.signal.len(), 101);
        assert!((r.sample_rate - 100.0).abs() < 1e-9 && r.warnings.is_empty());
        assert_eq!(r.start_time, 1.0);
        // The whole log: uneven, so resampled at the median step (10 ms), with a warning.
        let r = l.window(Some(0.0), None).unwrap();
        assert_eq!(r.warnings.len(), 1);
        assert!((r.sample_rate - 100.0).abs() < 1e-9);
        assert_eq!(r.signal.len(), 201);
        // Linear interpolation between 0.5 and 0.9 at t = 0.7: the mean of the two.
        let want = 0.5 * ((7.0_f64 * 0.5).sin() + (7.0_f64 * 0.9).sin());
        assert!(
            (r.signal[70] - want).abs() < 1e-12,
            "{} {want}",
            r.signal[70]
        );
    }
}
