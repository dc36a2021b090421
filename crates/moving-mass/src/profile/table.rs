//! A profile interpolated from user samples, and the reader of its CSV files (real drive
//! logs).
//!
//! CSV format ([`read_csv`]): a header row naming the columns, then one row per sample, comma
//! separated; blank lines and lines starting with `#` are skipped, fields are trimmed and may
//! be quoted. The columns are `time_s` and one of `position_m` (m from A) or `velocity_m_s`
//! (m/s, signed, positive towards B), in either order (with both, as in a drive table written
//! by `moving-mass profile`, the positions are read, and its `acceleration_m_s2` and
//! `jerk_m_s3` columns are ignored). Times must strictly increase; a log
//! whose first time is not 0 is shifted to start at 0. A velocity log is integrated to
//! positions by the trapezoidal rule, x_{i+1} = x_i + (t_{i+1} − t_i)(v_i + v_{i+1})/2, from
//! `load.start` at the first row, and must start and end at rest (|v| at most 1e-3 of its
//! peak). Files are read up to [`MAX_TABLE_BYTES`].

use std::path::Path;
use std::sync::Arc;

use super::error::ProfileError;
use super::{Motion, UnitMotion};
use crate::error::{InputError, quote};
use crate::scenario::{ProfileSpec, Scenario, read_limited};

/// A motion given as samples (time s, position m), interpolated by a **clamped cubic spline
/// with zero end velocities**: s(t) is a cubic on each interval [t_i, t_{i+1}], passes through
/// every sample, is C² (position, velocity and acceleration continuous at the samples) and has
/// ṡ = 0 where the motion starts and ends, so the move is rest to rest; t_m is the last
/// sample's time.
///
/// **Dwells at the ends.** Rows at the start that repeat the first position (the mass waiting
/// before it moves) and rows at the end that repeat the last position (waiting after it
/// stops) are kept as rest: the spline runs from the last leading dwell row to the first
/// trailing one, and the mass is at rest outside that span (t_m stays the last row's time).
/// A table without dwells gives the same spline as before.
///
/// Consequences of the choice: the velocity and acceleration are the spline's derivatives,
/// not values from the table, and the acceleration where the motion starts and ends is
/// generally not zero (it jumps to zero outside the move, as for the trapezoid).
///
/// **Monotone or not.** Positions may go out and back (any position history, as long as the
/// first and last positions differ): the continuous scheme carries it. The nodal scheme needs
/// the mass to cross each node once, so validation refuses a table that is not monotone there;
/// [`TableProfile::monotone`] tells why a table is not (a row that reverses the direction of
/// travel, or a spline that overshoots backwards between monotone samples, which interior
/// dwells and abrupt changes typically do; sample them more densely or smooth them).
///
/// On each interval, with h = t_{i+1} − t_i, a = t_{i+1} − t, b = t − t_i and the spline's
/// second derivatives M_i (from the tridiagonal clamped-spline system):
/// s = M_i a³/(6h) + M_{i+1} b³/(6h) + (s_i/h − M_i h/6) a + (s_{i+1}/h − M_{i+1} h/6) b.
///
/// As a [`UnitMotion`] it is normalized: u = (s − s_0)/(s_n − s_0), from 0 to 1 (for an
/// out-and-back table u leaves [0, 1] on the way); [`TableProfile::motion`] restores positions.
#[derive(Clone, Debug, PartialEq)]
pub struct TableProfile {
    times: Vec<f64>,
    positions: Vec<f64>,
    /// Normalized positions, 0 → 1.
    unit: Vec<f64>,
    /// Second derivatives of the normalized spline at the samples `lo..=hi`, 1/s² (zero
    /// outside, where the mass dwells).
    m: Vec<f64>,
    /// The row where the motion starts (the last row of a leading dwell, else 0).
    lo: usize,
    /// The row where the motion ends (the first row of a trailing dwell, else the last).
    hi: usize,
    /// Why the motion is not monotone, if it is not.
    monotone: Result<(), ProfileError>,
}

impl TableProfile {
    /// A profile from `samples` (time s, position m): at least 4 rows, all finite, times
    /// strictly increasing from exactly 0, first and last positions different. Errors name
    /// the problem and the (0-based) row. The positions need not be monotone: see
    /// [`TableProfile::monotone`].
    pub fn new(samples: &[(f64, f64)]) -> Result<Self, ProfileError> {
        let n = samples.len();
        if n < 4 {
            return Err(ProfileError::TooFewSamples { count: n });
        }
        for (row, &(t, p)) in samples.iter().enumerate() {
            if !t.is_finite() {
                return Err(ProfileError::NonFiniteSample {
                    row,
                    column: "time",
                    value: t,
                });
            }
            if !p.is_finite() {
                return Err(ProfileError::NonFiniteSample {
                    row,
                    column: "position",
                    value: p,
                });
            }
        }
        if samples[0].0 != 0.0 {
            return Err(ProfileError::TableStartTime { time: samples[0].0 });
        }
        for row in 1..n {
            let (time, previous) = (samples[row].0, samples[row - 1].0);
            if time <= previous {
                return Err(ProfileError::NonIncreasingTime {
                    row,
                    time,
                    previous,
                });
            }
        }
        let (p0, pn) = (samples[0].1, samples[n - 1].1);
        let travel = pn - p0;
        if travel == 0.0 {
            return Err(ProfileError::ZeroTravel { position: p0 });
        }
        let times: Vec<f64> = samples.iter().map(|s| s.0).collect();
        let positions: Vec<f64> = samples.iter().map(|s| s.1).collect();
        let mut unit: Vec<f64> = positions.iter().map(|&p| (p - p0) / travel).collect();
        unit[0] = 0.0;
        unit[n - 1] = 1.0;
        let lo = positions.iter().position(|&p| p != p0).unwrap_or(1) - 1;
        let hi = positions.iter().rposition(|&p| p != pn).unwrap_or(n - 2) + 1;
        let mut m = vec![0.0; n];
        m[lo..=hi].copy_from_slice(&clamped_spline(&times[lo..=hi], &unit[lo..=hi]));
        let mut this = Self {
            times,
            positions,
            unit,
            m,
            lo,
            hi,
            monotone: Ok(()),
        };
        this.monotone = this
            .samples_monotone()
            .and_then(|()| this.spline_monotone());
        Ok(this)
    }

    /// `Ok(())` if the motion never reverses its direction of travel, else why it does: a
    /// row whose position goes back ([`ProfileError::NonMonotonePosition`]) or a spline that
    /// overshoots backwards between monotone rows ([`ProfileError::SplineOvershoot`]).
    pub fn monotone(&self) -> Result<(), ProfileError> {
        self.monotone.clone()
    }

    /// Whether the motion never reverses its direction of travel (see [`Self::monotone`]).
    pub fn is_monotone(&self) -> bool {
        self.monotone.is_ok()
    }

    /// The least and greatest position the spline reaches, m: the first and last positions
    /// for a monotone table, beyond them where an out-and-back table turns (exact: the
    /// velocity is quadratic on each interval, so its zeros are found in closed form).
    pub fn position_range(&self) -> (f64, f64) {
        let (p0, pn) = (self.start(), self.stop());
        let mut lo = p0.min(pn);
        let mut hi = p0.max(pn);
        if self.is_monotone() {
            return (lo, hi);
        }
        for i in self.lo..self.hi {
            for b in self.turning_points(i) {
                let p = p0 + (pn - p0) * self.eval(i, self.times[i] + b).0;
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo, hi)
    }

    /// Offsets b ∈ (0, h) on interval `i` where u̇ = 0: the roots of
    /// (M₁ − M₀) b² + 2M₀h b + 2h(c₁ − c₀) − M₀h² = 0.
    fn turning_points(&self, i: usize) -> Vec<f64> {
        let h = self.times[i + 1] - self.times[i];
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let c0 = self.unit[i] / h - m0 * h / 6.0;
        let c1 = self.unit[i + 1] / h - m1 * h / 6.0;
        let (qa, qb, qc) = (m1 - m0, 2.0 * m0 * h, 2.0 * h * (c1 - c0) - m0 * h * h);
        let roots = if qa == 0.0 {
            if qb == 0.0 { vec![] } else { vec![-qc / qb] }
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                vec![]
            } else {
                let r = disc.sqrt();
                vec![(-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa)]
            }
        };
        roots.into_iter().filter(|&b| b > 0.0 && b < h).collect()
    }

    /// Rows that reverse the direction from the first to the last row.
    fn samples_monotone(&self) -> Result<(), ProfileError> {
        let travel = self.stop() - self.start();
        for row in 1..self.positions.len() {
            let (position, previous) = (self.positions[row], self.positions[row - 1]);
            if (position - previous) * travel.signum() < 0.0 {
                return Err(ProfileError::NonMonotonePosition {
                    row,
                    position,
                    previous,
                });
            }
        }
        Ok(())
    }

    /// The sample times, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The sample positions, m.
    pub fn positions(&self) -> &[f64] {
        &self.positions
    }

    /// The first position, m.
    pub fn start(&self) -> f64 {
        self.positions[0]
    }

    /// The last position, m.
    pub fn stop(&self) -> f64 {
        self.positions[self.positions.len() - 1]
    }

    /// The motion from the first to the last sampled position following this spline; its
    /// position at every sample time equals the sample (to rounding).
    pub fn motion(&self) -> Motion {
        Motion::new(self.start(), self.stop(), Arc::new(self.clone()))
    }

    /// (u, u̇, ü) on interval `i` at offset b = t − t_i.
    fn eval(&self, i: usize, t: f64) -> (f64, f64, f64) {
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let (y0, y1) = (self.unit[i], self.unit[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let h = t1 - t0;
        let (a, b) = (t1 - t, t - t0);
        let c0 = y0 / h - m0 * h / 6.0;
        let c1 = y1 / h - m1 * h / 6.0;
        (
            (m0 * a * a * a + m1 * b * b * b) / (6.0 * h) + c0 * a + c1 * b,
            (m1 * b * b - m0 * a * a) / (2.0 * h) - c0 + c1,
            (m0 * a + m1 * b) / h,
        )
    }

    /// A spline whose velocity becomes negative inside an interval. u̇ is quadratic on each
    /// interval, so its minimum is at an end or where ü = 0.
    fn spline_monotone(&self) -> Result<(), ProfileError> {
        let tm = self.times[self.times.len() - 1];
        let tol = 1e-10 / tm;
        for i in self.lo..self.hi {
            let (t0, t1) = (self.times[i], self.times[i + 1]);
            let (m0, m1) = (self.m[i], self.m[i + 1]);
            let mut vmin = self.eval(i, t0).1.min(self.eval(i, t1).1);
            if m0 != m1 {
                let b = m0 * (t1 - t0) / (m0 - m1);
                if b > 0.0 && b < t1 - t0 {
                    vmin = vmin.min(self.eval(i, t0 + b).1);
                }
            }
            if vmin < -tol {
                return Err(ProfileError::SplineOvershoot {
                    row: i,
                    next: i + 1,
                });
            }
        }
        Ok(())
    }

    /// Upper bound of |u'''| (1/s³): the spline's jerk is constant on each interval.
    #[cfg(test)]
    fn max_jerk(&self) -> f64 {
        (self.lo..self.hi)
            .map(|i| ((self.m[i + 1] - self.m[i]) / (self.times[i + 1] - self.times[i])).abs())
            .fold(0.0, f64::max)
    }
}

/// Second derivatives M of the cubic spline through (x, y) with zero end slopes, from the
/// tridiagonal system (Thomas algorithm; it is strictly diagonally dominant):
/// 2h₀M₀ + h₀M₁ = 6δ₀; h_{i−1}M_{i−1} + 2(h_{i−1}+h_i)M_i + h_iM_{i+1} = 6(δ_i − δ_{i−1});
/// h_{n−2}M_{n−2} + 2h_{n−2}M_{n−1} = −6δ_{n−2}, with δ_i = (y_{i+1} − y_i)/h_i.
fn clamped_spline(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    let (mut sub, mut diag, mut sup, mut rhs) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    diag[0] = 2.0 * h[0];
    sup[0] = h[0];
    rhs[0] = 6.0 * d[0];
    for i in 1..n - 1 {
        sub[i] = h[i - 1];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        sup[i] = h[i];
        rhs[i] = 6.0 * (d[i] - d[i - 1]);
    }
    sub[n - 1] = h[n - 2];
    diag[n - 1] = 2.0 * h[n - 2];
    rhs[n - 1] = -6.0 * d[n - 2];
    for i in 1..n {
        let w = sub[i] / diag[i - 1];
        diag[i] -= w * sup[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    let mut m = vec![0.0; n];
    m[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        m[i] = (rhs[i] - sup[i] * m[i + 1]) / diag[i];
    }
    m
}

/// The largest table CSV file read, bytes (256 MiB); larger files are refused unread.
pub const MAX_TABLE_BYTES: u64 = 256 * 1024 * 1024;

/// The columns a table CSV may have.
pub const COLUMNS: &[&str] = &["time_s", "position_m", "velocity_m_s"];

/// What the second column of a table CSV holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampled {
    /// `position_m`: positions, m from A.
    Position,
    /// `velocity_m_s`: velocities, m/s.
    Velocity,
}

/// The samples of a table CSV file, as read ([`read_csv`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TableSamples {
    /// Sample times, s, from 0, strictly increasing.
    pub times: Vec<f64>,
    /// The sampled values: positions (m) or velocities (m/s), see `sampled`.
    pub values: Vec<f64>,
    /// Which quantity `values` holds.
    pub sampled: Sampled,
}

impl TableSamples {
    /// Positions (m) at the sample times: the values of a position log, or a velocity log
    /// integrated by the trapezoidal rule from `start` (m) at t = 0.
    pub fn positions(&self, start: f64) -> Vec<f64> {
        match self.sampled {
            Sampled::Position => self.values.clone(),
            Sampled::Velocity => {
                let mut x = Vec::with_capacity(self.values.len());
                let mut at = start;
                x.push(at);
                for i in 1..self.values.len() {
                    at += 0.5
                        * (self.times[i] - self.times[i - 1])
                        * (self.values[i] + self.values[i - 1]);
                    x.push(at);
                }
                x
            }
        }
    }
}

fn csv_error(message: impl Into<String>) -> InputError {
    InputError::new("profile.file", message)
}

/// The fields of one CSV line: split at commas, trimmed, surrounding quotes removed.
fn fields(line: &str) -> Vec<&str> {
    line.split(',')
        .map(|f| {
            let f = f.trim();
            f.strip_prefix('"')
                .and_then(|f| f.strip_suffix('"'))
                .unwrap_or(f)
                .trim()
        })
        .collect()
}

/// The column indices (time, value) and what the value is, from the header fields.
fn header(names: &[&str], line: usize) -> Result<(usize, usize, Sampled), InputError> {
    let allowed = "time_s and one of position_m, velocity_m_s";
    let (mut time, mut position, mut velocity) = (None, None, None);
    for (k, name) in names.iter().enumerate() {
        let slot = match *name {
            "time_s" => &mut time,
            "position_m" => &mut position,
            "velocity_m_s" => &mut velocity,
            // A drive table (`moving-mass profile`) also carries these; they are not read.
            "acceleration_m_s2" | "jerk_m_s3" => continue,
            other => {
                return Err(csv_error(format!(
                    "line {line}: unknown column {} (the header must name the columns {allowed})",
                    quote(other)
                )));
            }
        };
        if slot.is_some() {
            return Err(csv_error(format!(
                "line {line}: column {} is given twice (the header must name the columns {allowed})",
                quote(name)
            )));
        }
        *slot = Some(k);
    }
    // With both, the positions are read (a drive table's are exact; the velocities follow).
    let value = match (position, velocity) {
        (Some(p), _) => Some((p, Sampled::Position)),
        (None, Some(v)) => Some((v, Sampled::Velocity)),
        (None, None) => None,
    };
    match (time, value) {
        (Some(t), Some((v, sampled))) => Ok((t, v, sampled)),
        _ => Err(csv_error(format!(
            "line {line}: the header must name the columns {allowed} (got {})",
            quote(&names.join(","))
        ))),
    }
}

/// Reads a table CSV (the format is in the [module docs](self)). Errors are on
/// `profile.file` and name the line and column, or the columns allowed.
pub fn read_csv(bytes: &[u8]) -> Result<TableSamples, InputError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        csv_error(format!(
            "not UTF-8 text (byte {} is not valid)",
            e.valid_up_to()
        ))
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut columns = None;
    let mut width = 0;
    let (mut times, mut values) = (Vec::new(), Vec::new());
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let f = fields(trimmed);
        let Some((t, v, _)) = columns else {
            columns = Some(header(&f, line)?);
            width = f.len();
            continue;
        };
        if f.len() != width {
            return Err(csv_error(format!(
                "line {line}: {} fields, the header has {width}",
                f.len()
            )));
        }
        let num = |i: usize, name: &str| -> Result<f64, InputError> {
            match f[i].parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(csv_error(format!(
                    "line {line}: {name} must be a finite number (got {})",
                    quote(f[i])
                ))),
            }
        };
        let sampled_name = if columns.is_some_and(|c| c.2 == Sampled::Velocity) {
            "velocity_m_s"
        } else {
            "position_m"
        };
        times.push(num(t, "time_s")?);
        values.push(num(v, sampled_name)?);
    }
    let Some((_, _, sampled)) = columns else {
        return Err(csv_error(
            "the file is empty; it needs a header naming the columns time_s and one of position_m, velocity_m_s, then the samples",
        ));
    };
    if let Some(&t0) = times.first() {
        for t in &mut times {
            *t -= t0;
        }
    }
    if sampled == Sampled::Velocity {
        check_rest(&values)?;
    }
    Ok(TableSamples {
        times,
        values,
        sampled,
    })
}

/// A velocity log starts and ends at rest: |v| at most 1e-3 of its peak at both ends.
fn check_rest(v: &[f64]) -> Result<(), InputError> {
    let peak = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for (which, x) in [("first", v.first()), ("last", v.last())] {
        if let Some(&x) = x {
            if x.abs() > 1e-3 * peak {
                return Err(csv_error(format!(
                    "the {which} velocity is {x} m/s; a velocity log must start and end at rest (|v| <= 1e-3 of its peak {peak} m/s)"
                )));
            }
        }
    }
    Ok(())
}

/// Reads the table CSV at `path`, refusing a file over [`MAX_TABLE_BYTES`] before reading it.
pub fn read_file(path: &Path) -> Result<TableSamples, InputError> {
    let bytes = read_limited(path, MAX_TABLE_BYTES).map_err(|e| {
        csv_error(format!(
            "cannot read {}: {e}",
            quote(&path.display().to_string())
        ))
    })?;
    read_csv(&bytes).map_err(|e| {
        InputError::new(
            e.field,
            format!("{}: {}", quote(&path.display().to_string()), e.message),
        )
    })
}

/// Replaces a table profile's `profile.file` by the samples it holds (`profile.times`,
/// `profile.positions`), the path taken relative to `dir` (the scenario file's directory).
/// A velocity log is integrated from `load.start`, which it then requires. Without
/// `profile.file` nothing changes.
pub fn resolve_file(scenario: &mut Scenario, dir: &Path) -> Result<(), InputError> {
    let start = scenario.load.start;
    let ProfileSpec::Table {
        times,
        positions,
        file,
        ..
    } = &mut scenario.profile.spec
    else {
        return Ok(());
    };
    let Some(name) = file.clone() else {
        return Ok(());
    };
    if times.is_some() || positions.is_some() {
        return Err(InputError::new(
            "profile.file",
            "give either file or times/positions, not both",
        ));
    }
    let samples = read_file(&dir.join(&name))?;
    let start = match (samples.sampled, start) {
        (Sampled::Position, _) => 0.0,
        (Sampled::Velocity, Some(x)) => x,
        (Sampled::Velocity, None) => {
            return Err(InputError::new(
                "load.start",
                "is required with a velocity log (the position at its first row, m from A)",
            ));
        }
    };
    *positions = Some(samples.positions(start));
    *times = Some(samples.times);
    *file = None;
    Ok(())
}

impl UnitMotion for TableProfile {
    fn move_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    fn unit_state(&self, t: f64) -> (f64, f64, f64) {
        if t < 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let (t_lo, t_hi) = (self.times[self.lo], self.times[self.hi]);
        if t < t_lo {
            return (0.0, 0.0, 0.0);
        }
        if t == t_lo {
            // Exactly at rest (the spline gives this to rounding); ü is the spline's M there.
            return (0.0, 0.0, self.m[self.lo]);
        }
        if t >= t_hi {
            return (1.0, 0.0, 0.0);
        }
        let i = self.times.partition_point(|&x| x <= t).saturating_sub(1);
        let i = i.clamp(self.lo, self.hi - 1);
        self.eval(i, t)
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.times.clone()
    }

    /// The spline's ü is linear on each interval: u''' = (M_{i+1} − M_i)/h_i there.
    fn unit_jerk(&self, t: f64) -> f64 {
        let (t_lo, t_hi) = (self.times[self.lo], self.times[self.hi]);
        if t < t_lo || t >= t_hi {
            return 0.0;
        }
        let i = self.times.partition_point(|&x| x <= t).saturating_sub(1);
        let i = i.clamp(self.lo, self.hi - 1);
        (self.m[i + 1] - self.m[i]) / (self.times[i + 1] - self.times[i])
    }

    fn segments(&self) -> Option<Vec<super::Segment>> {
        Some(super::drive::piecewise_cubic_segments(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::testing::check_unit_motion;
    use crate::profile::{Cycloidal, SCurve};
    use proptest::prelude::*;

    fn sampled(shape: &dyn UnitMotion, start: f64, stop: f64, n: usize) -> Vec<(f64, f64)> {
        let tm = shape.move_time();
        (0..n)
            .map(|k| {
                let t = if k == n - 1 {
                    tm
                } else {
                    tm * k as f64 / (n - 1) as f64
                };
                (t, start + (stop - start) * shape.unit_state(t).0)
            })
            .collect()
    }

    #[test]
    fn table_is_a_valid_unit_motion() {
        let cyc = Cycloidal::new(2.0).unwrap();
        let sc = SCurve::new(3.0, 0.8, 0.8, 0.3).unwrap();
        for (shape, n) in [(&cyc as &dyn UnitMotion, 21), (&sc, 31), (&cyc, 4)] {
            for &(a, b) in &[(0.5, 3.5), (3.5, 0.5)] {
                let p = TableProfile::new(&sampled(shape, a, b, n)).unwrap();
                check_unit_motion(&p, p.max_jerk(), 0.0);
            }
        }
    }

    #[test]
    fn motion_reproduces_samples() {
        let cyc = Cycloidal::new(2.0).unwrap();
        for &(a, b) in &[(0.5, 3.5), (3.5, 0.5)] {
            let rows = sampled(&cyc, a, b, 21);
            let p = TableProfile::new(&rows).unwrap();
            let m = p.motion();
            assert_eq!((m.start(), m.stop(), m.move_time()), (a, b, 2.0));
            for &(t, s) in &rows {
                assert!((m.at(t).position - s).abs() < 1e-14, "t {t}");
            }
            // Approximates the sampled cycloid: spline error O(h⁴) in position.
            let d = b - a;
            for k in 0..200 {
                let t = 2.0 * k as f64 / 200.0;
                let exact = cyc.unit_state(t);
                let k = m.at(t);
                assert!((k.position - (a + d * exact.0)).abs() < 1e-4);
                assert!((k.velocity - d * exact.1).abs() < 5e-3);
            }
            assert_eq!(m.at(2.0).velocity, 0.0);
            assert_eq!(m.at(0.0).velocity, 0.0);
        }
    }

    #[test]
    fn errors_name_problem_and_row() {
        let ok = [(0.0, 0.0), (1.0, 0.2), (2.0, 0.8), (3.0, 1.0)];
        assert!(TableProfile::new(&ok).is_ok());
        let e = TableProfile::new(&ok[..3]).unwrap_err();
        assert_eq!(e, ProfileError::TooFewSamples { count: 3 });
        assert!(e.to_string().contains("at least 4"), "{e}");

        let mut r = ok;
        r[2].1 = f64::NAN;
        let e = TableProfile::new(&r).unwrap_err();
        assert!(matches!(
            e,
            ProfileError::NonFiniteSample {
                row: 2,
                column: "position",
                ..
            }
        ));
        assert!(
            e.to_string()
                .starts_with("table row 2: position must be finite"),
            "{e}"
        );

        let mut r = ok;
        r[1].0 = f64::NAN;
        assert!(matches!(
            TableProfile::new(&r).unwrap_err(),
            ProfileError::NonFiniteSample {
                row: 1,
                column: "time",
                ..
            }
        ));

        let mut r = ok;
        r[2].0 = 1.0;
        let e = TableProfile::new(&r).unwrap_err();
        assert!(
            matches!(e, ProfileError::NonIncreasingTime { row: 2, .. }),
            "{e}"
        );
        assert!(e.to_string().contains("table row 2"), "{e}");

        let mut r = ok;
        r[0].0 = 0.1;
        assert!(matches!(
            TableProfile::new(&r).unwrap_err(),
            ProfileError::TableStartTime { .. }
        ));

        // Out and back is a profile, but not a monotone one.
        let mut r = ok;
        r[2].1 = 0.1;
        let e = TableProfile::new(&r).unwrap().monotone().unwrap_err();
        assert!(
            matches!(e, ProfileError::NonMonotonePosition { row: 2, .. }),
            "{e}"
        );
        assert!(e.to_string().contains("table row 2"), "{e}");

        let r = [(0.0, 1.0), (1.0, 1.0), (2.0, 1.0), (3.0, 1.0)];
        assert!(matches!(
            TableProfile::new(&r).unwrap_err(),
            ProfileError::ZeroTravel { .. }
        ));

        // A dwell in the middle makes the spline overshoot backwards.
        let r = [(0.0, 0.0), (1.0, 0.5), (2.0, 0.5), (3.0, 0.5), (4.0, 1.0)];
        let p = TableProfile::new(&r).unwrap();
        let e = p.monotone().unwrap_err();
        assert!(matches!(e, ProfileError::SplineOvershoot { .. }), "{e}");
        assert!(!p.is_monotone() && TableProfile::new(&ok).unwrap().is_monotone());
    }

    /// Rows that repeat the first (last) position are rest before (after) the motion: the
    /// table equals the same samples without the dwells, delayed by the leading dwell.
    #[test]
    fn dwells_at_the_ends_are_rest() {
        let cyc = Cycloidal::new(2.0).unwrap();
        let moving = sampled(&cyc, 0.5, 3.5, 21);
        let plain = TableProfile::new(&moving).unwrap();
        let mut rows = vec![(0.0, 0.5), (0.5, 0.5)];
        rows.extend(moving.iter().map(|&(t, x)| (t + 1.0, x)));
        rows.extend([(3.5, 3.5), (4.0, 3.5)]);
        let p = TableProfile::new(&rows).unwrap();
        assert!(p.is_monotone());
        assert_eq!(p.move_time(), 4.0);
        assert_eq!(p.unit_state(0.5), (0.0, 0.0, 0.0));
        assert_eq!(p.unit_state(3.2), (1.0, 0.0, 0.0));
        for k in 0..=400 {
            let t = 2.0 * k as f64 / 400.0;
            let (a, b) = (p.unit_state(t + 1.0), plain.unit_state(t));
            assert!((a.0 - b.0).abs() < 1e-12, "t {t}: {a:?} vs {b:?}");
            assert!((a.1 - b.1).abs() < 1e-10, "t {t}: {a:?} vs {b:?}");
        }
    }

    /// Out and back: accepted as a profile, not monotone, and its exact range covers every
    /// point of the spline (checked on a dense grid to 1e-12 m) and the turning sample.
    #[test]
    fn out_and_back_range_is_exact() {
        let rows = [(0.0, 1.0), (1.0, 3.0), (2.0, 4.0), (3.0, 2.0), (4.0, 2.5)];
        let p = TableProfile::new(&rows).unwrap();
        assert!(matches!(
            p.monotone(),
            Err(ProfileError::NonMonotonePosition { row: 3, .. })
        ));
        let (lo, hi) = p.position_range();
        let m = p.motion();
        let (mut dlo, mut dhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..=200_000 {
            let x = m.at(4.0 * k as f64 / 200_000.0).position;
            dlo = dlo.min(x);
            dhi = dhi.max(x);
        }
        assert!(hi >= 4.0 && lo <= 1.0, "{lo} {hi}");
        assert!(dhi <= hi + 1e-12 && dhi > hi - 1e-9, "{dhi} vs {hi}");
        assert!(dlo >= lo - 1e-12 && dlo < lo + 1e-9, "{dlo} vs {lo}");
        assert_eq!(m.at(4.0).position, 2.5);
    }

    #[test]
    fn csv_header_is_read_by_name() {
        let text = b"# drive log\n\"time_s\" , position_m\n0, 1\n1,1.5\n\n2,3.5\r\n3,4\n";
        let s = read_csv(text).unwrap();
        assert_eq!(s.sampled, Sampled::Position);
        assert_eq!(s.times, [0.0, 1.0, 2.0, 3.0]);
        assert_eq!(s.positions(0.0), [1.0, 1.5, 3.5, 4.0]);
        let s = read_csv(b"position_m,time_s\n1,10\n2,10.5\n").unwrap();
        assert_eq!((s.times, s.values), (vec![0.0, 0.5], vec![1.0, 2.0]));
    }

    /// Piecewise-linear velocity: the trapezoidal rule integrates it exactly.
    #[test]
    fn csv_velocity_is_integrated_by_the_trapezoidal_rule() {
        let s = read_csv(b"time_s,velocity_m_s\n0,0\n1,1\n2,2\n3,1\n4,0\n").unwrap();
        assert_eq!(s.sampled, Sampled::Velocity);
        assert_eq!(s.positions(2.0), [2.0, 2.5, 4.0, 5.5, 6.0]);
        let e = read_csv(b"time_s,velocity_m_s\n0,0\n1,1\n2,2\n").unwrap_err();
        assert_eq!(e.field, "profile.file");
        assert!(e.message.contains("must start and end at rest"), "{e}");
    }

    #[test]
    fn csv_errors_name_the_allowed_columns_and_the_line() {
        let allowed = "time_s and one of position_m, velocity_m_s";
        for (text, starts) in [
            (&b"t,x\n0,0\n"[..], "line 1: unknown column \"t\""),
            (b"0,0\n1,1\n", "line 1: unknown column \"0\""),
            (b"time_s\n0\n", "line 1: the header must name the columns"),
            (
                b"time_s,position_m,position_m\n",
                "line 1: column \"position_m\" is given twice",
            ),
            (b"", "the file is empty"),
        ] {
            let e = read_csv(text).unwrap_err();
            assert_eq!(e.field, "profile.file");
            assert!(e.message.starts_with(starts), "{e}");
            assert!(e.message.contains(allowed), "{e}");
        }
        // A drive table (moving-mass profile): positions read, the other columns ignored.
        let s = read_csv(
            b"time_s,position_m,velocity_m_s,acceleration_m_s2,jerk_m_s3\n\
              0,0,0,0,0\n1,0.5,1,0,0\n2,2,1,0,0\n3,2.5,0,0,0\n",
        )
        .unwrap();
        assert_eq!(s.sampled, Sampled::Position);
        assert_eq!(s.positions(0.0), [0.0, 0.5, 2.0, 2.5]);
        let e = read_csv(b"time_s,position_m\n0,0\n1,abc\n").unwrap_err();
        assert_eq!(
            e.message,
            "line 3: position_m must be a finite number (got \"abc\")"
        );
        let e = read_csv(b"time_s,position_m\n0,0,1\n").unwrap_err();
        assert_eq!(e.message, "line 2: 3 fields, the header has 2");
        let e = read_csv(b"time_s,position_m\n0,\xff\n").unwrap_err();
        assert!(e.message.contains("not UTF-8"), "{e}");
    }

    #[test]
    fn resolve_file_reads_relative_to_the_directory() {
        let dir = std::env::temp_dir().join(format!("mm-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("v.csv"), "time_s,velocity_m_s\n0,0\n1,1\n2,0\n").unwrap();
        let table = |file: &str| ProfileSpec::Table {
            move_time: None,
            times: None,
            positions: None,
            file: Some(file.into()),
        };
        let mut s = Scenario::default();
        s.profile.spec = table("v.csv");
        let e = resolve_file(&mut s.clone(), &dir).unwrap_err();
        assert_eq!(e.field, "load.start");
        s.load.start = Some(1.0);
        resolve_file(&mut s, &dir).unwrap();
        assert_eq!(
            s.profile.spec,
            ProfileSpec::Table {
                move_time: None,
                times: Some(vec![0.0, 1.0, 2.0]),
                positions: Some(vec![1.0, 1.5, 2.0]),
                file: None,
            }
        );
        s.profile.spec = table("missing.csv");
        let e = resolve_file(&mut s, &dir).unwrap_err();
        assert!(e.message.starts_with("cannot read \""), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    proptest! {
        /// Random monotone tables: either the spline is accepted and then monotone on a dense
        /// grid and through the samples, or it is rejected for overshoot (never another error).
        #[test]
        fn random_monotone_tables(steps in proptest::collection::vec((0.05..2.0_f64, 0.0..1.0_f64), 3..12),
                                  down in any::<bool>()) {
            let mut rows = vec![(0.0, 0.0)];
            for &(dt, dp) in &steps {
                let (t, p) = *rows.last().unwrap();
                rows.push((t + dt, p + dp + 1e-3));
            }
            if down {
                for r in &mut rows { r.1 = -r.1; }
            }
            let p = TableProfile::new(&rows).unwrap();
            match p.monotone() {
                Ok(()) => {
                    let tm = p.move_time();
                    let mut prev = 0.0;
                    for k in 0..=4000 {
                        let (u, v, _) = p.unit_state(tm * k as f64 / 4000.0);
                        prop_assert!(u >= prev - 1e-14 && v >= -1e-9 / tm);
                        prev = u;
                    }
                    let m = p.motion();
                    for &(t, s) in &rows {
                        prop_assert!((m.at(t).position - s).abs() < 1e-12 * (1.0 + s.abs()));
                    }
                }
                Err(e) => prop_assert!(matches!(e, ProfileError::SplineOvershoot { .. }), "{}", e),
            }
        }
    }
}
