//! What a drive needs from a motion: the motion sampled at the drive's cycle
//! ([`sample_drive`]), and its peak velocity, acceleration and jerk against the drive's limits
//! ([`DrivePeaks`]).
//!
//! Samples are taken at t_k = k/f (f the rate, Hz) for k = 0, 1, …, ⌈t_m f⌉, each evaluated
//! from the profile's closed form (never by integrating, so positions carry no drift); the last
//! sample, at or after t_m, is exactly the stop at rest. The jerk column is the profile's
//! s⃛(t) (the right-hand value where it jumps; a trapezoid's corners, where the acceleration
//! jumps, show as 0 and are reported by [`DrivePeaks::jerk`] as infinite).

use super::error::{ProfileError, require};
use super::{DriveLimits, Motion, Segment, UnitMotion, peak_velocity_and_acceleration};

/// The largest number of samples [`sample_drive`] writes (a day at 200 Hz is 1.7e7).
pub const MAX_DRIVE_SAMPLES: usize = 20_000_000;

/// One row of a drive table (SI units, positions in m from A).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DriveSample {
    /// t_k, s.
    pub time_s: f64,
    /// s(t_k), m.
    pub position_m: f64,
    /// ṡ(t_k), m/s.
    pub velocity_m_s: f64,
    /// s̈(t_k), m/s².
    pub acceleration_m_s2: f64,
    /// s⃛(t_k), m/s³.
    pub jerk_m_s3: f64,
}

/// The motion sampled at `rate_hz` (finite, > 0, at most [`MAX_DRIVE_SAMPLES`] rows): rows at
/// k/rate for k = 0..=⌈t_m rate⌉ (module docs); the last row is the stop at rest.
pub fn sample_drive(motion: &Motion, rate_hz: f64) -> Result<Vec<DriveSample>, ProfileError> {
    require(
        rate_hz.is_finite() && rate_hz > 0.0,
        "rate_hz",
        rate_hz,
        || "a finite number > 0 Hz".into(),
    )?;
    let tm = motion.move_time();
    let cycles = tm * rate_hz;
    // A move time that is a whole number of cycles up to rounding ends on that cycle.
    let n = if (cycles - cycles.round()).abs() <= 1e-9 * cycles.max(1.0) {
        cycles.round()
    } else {
        cycles.ceil()
    };
    let max = (MAX_DRIVE_SAMPLES - 1) as f64;
    require(n <= max, "rate_hz", rate_hz, || {
        format!(
            "at most {} Hz for this {tm} s move ({MAX_DRIVE_SAMPLES} rows)",
            max / tm
        )
    })?;
    let n = n as usize;
    Ok((0..=n)
        .map(|k| {
            let t = k as f64 / rate_hz;
            if k == n || t >= tm {
                return DriveSample {
                    time_s: t,
                    position_m: motion.stop(),
                    velocity_m_s: 0.0,
                    acceleration_m_s2: 0.0,
                    jerk_m_s3: 0.0,
                };
            }
            let s = motion.at(t);
            DriveSample {
                time_s: t,
                position_m: s.position,
                velocity_m_s: s.velocity,
                acceleration_m_s2: s.acceleration,
                jerk_m_s3: motion.jerk(t),
            }
        })
        .collect())
}

/// The segments of a piecewise-cubic unit motion (constant u''' between consecutive
/// breakpoints): each starts at a breakpoint with the right-hand state there.
pub(crate) fn piecewise_cubic_segments(shape: &dyn UnitMotion) -> Vec<Segment> {
    let mut bps = shape.breakpoints();
    bps.sort_by(f64::total_cmp);
    bps.dedup();
    bps.windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| {
            let (u, v, a) = shape.unit_state(w[0]);
            Segment {
                start_s: w[0],
                duration_s: w[1] - w[0],
                jerk_m_s3: shape.unit_jerk(w[0]),
                position_m: u,
                velocity_m_s: v,
                acceleration_m_s2: a,
            }
        })
        .collect()
}

/// What `moving-mass profile --format json` writes: the move, its peaks, its segments where
/// the kind has them (for drives that take segments), and the samples at a rate if asked.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DriveExport {
    /// The profile kind, as spelt in `profile.kind`.
    pub kind: String,
    /// L_AC, m from A.
    pub start_m: f64,
    /// L_AD, m from A.
    pub stop_m: f64,
    /// t_m, s.
    pub move_time_s: f64,
    /// Peak |velocity|, m/s.
    pub peak_velocity_m_s: f64,
    /// Peak |acceleration|, m/s²; `null` when the velocity jumps (infinite acceleration).
    pub peak_acceleration_m_s2: Option<f64>,
    /// Peak |jerk|, m/s³; `null` (JSON) when the acceleration jumps (infinite jerk).
    pub peak_jerk_m_s3: Option<f64>,
    /// The constant-jerk segments (physical units, positions from A), if the kind has them.
    pub segments: Option<Vec<Segment>>,
    /// The sampling rate, Hz, if samples were asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    /// The samples at `rate_hz` ([`sample_drive`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<Vec<DriveSample>>,
}

impl DriveExport {
    /// The export of `motion` (of profile kind `kind`), sampled at `rate_hz` if given.
    pub fn new(kind: &str, motion: &Motion, rate_hz: Option<f64>) -> Result<Self, ProfileError> {
        let peaks = DrivePeaks::of(motion, crate::model::DRIVE_PEAK_SAMPLES);
        let samples = rate_hz.map(|r| sample_drive(motion, r)).transpose()?;
        Ok(Self {
            kind: kind.into(),
            start_m: motion.start(),
            stop_m: motion.stop(),
            move_time_s: motion.move_time(),
            peak_velocity_m_s: peaks.velocity,
            peak_acceleration_m_s2: peaks.acceleration.is_finite().then_some(peaks.acceleration),
            peak_jerk_m_s3: peaks.jerk.is_finite().then_some(peaks.jerk),
            segments: motion.segments(),
            rate_hz,
            samples,
        })
    }
}

/// The columns of a drive table (CSV), in order.
pub const DRIVE_COLUMNS: [&str; 5] = [
    "time_s",
    "position_m",
    "velocity_m_s",
    "acceleration_m_s2",
    "jerk_m_s3",
];

/// The drive table of `motion` at `rate_hz` as CSV text: the header [`DRIVE_COLUMNS`], then
/// one line per [`sample_drive`] row, each number in Rust's shortest round-trip form (it reads
/// back to the same f64). Errors: as [`sample_drive`].
pub fn drive_csv(motion: &Motion, rate_hz: f64) -> Result<String, ProfileError> {
    use std::fmt::Write;
    let samples = sample_drive(motion, rate_hz)?;
    let mut out = DRIVE_COLUMNS.join(",");
    out.push('\n');
    for s in &samples {
        let [t, x, v, a, j] = s.row();
        // Writing to a String cannot fail.
        let _ = writeln!(out, "{t},{x},{v},{a},{j}");
    }
    Ok(out)
}

impl DriveSample {
    /// The row in [`DRIVE_COLUMNS`] order.
    pub fn row(&self) -> [f64; 5] {
        [
            self.time_s,
            self.position_m,
            self.velocity_m_s,
            self.acceleration_m_s2,
            self.jerk_m_s3,
        ]
    }
}

/// Peak |velocity| (m/s), |acceleration| (m/s²) and |jerk| (m/s³) of a motion; the jerk is
/// infinite when the acceleration jumps (a trapezoid's corners, a table's clamped ends), the
/// acceleration (and the jerk) when the velocity jumps (an abrupt stop, t_d = 0).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DrivePeaks {
    /// Peak |ṡ|, m/s.
    pub velocity: f64,
    /// Peak |s̈|, m/s² (infinite when ṡ jumps).
    pub acceleration: f64,
    /// Peak |s⃛|, m/s³ (infinite when s̈ jumps).
    pub jerk: f64,
}

impl DrivePeaks {
    /// The peaks from `samples` evenly spaced times plus the breakpoints (both sides), as
    /// [`peak_velocity_and_acceleration`]; a jump of s̈ larger than 1e-6 of its peak across a
    /// breakpoint makes the jerk infinite.
    pub fn of(motion: &Motion, samples: usize) -> Self {
        let shape = motion.shape();
        let d = motion.travel().abs();
        let (v, a) = peak_velocity_and_acceleration(shape, samples);
        let delta = 1e-12 * shape.move_time();
        let velocity_jumps = shape.breakpoints().into_iter().any(|b| {
            (shape.unit_state(b + delta).1 - shape.unit_state(b - delta).1).abs() > 1e-6 * v
        });
        if velocity_jumps {
            return Self {
                velocity: d * v,
                acceleration: f64::INFINITY,
                jerk: f64::INFINITY,
            };
        }
        Self {
            velocity: d * v,
            acceleration: d * a,
            jerk: d * unit_peak_jerk(shape, samples, a),
        }
    }

    /// One warning line for each limit of `drive` this motion exceeds (beyond 1e-9 relative,
    /// rounding of a profile that runs exactly at a limit), naming the `drive.*` key.
    /// `max_deceleration` is checked against the peak |acceleration| when it is smaller than
    /// `max_acceleration`.
    pub fn exceedances(&self, drive: &DriveLimits) -> Vec<String> {
        let over = |peak: f64, limit: f64| peak > limit * (1.0 + 1e-9);
        let mut out = Vec::new();
        let fmt = crate::scenario::validate::ranges::bound;
        if over(self.velocity, drive.max_velocity) {
            out.push(format!(
                "the profile's peak velocity {} m/s exceeds drive.max_velocity = {} m/s",
                fmt(self.velocity),
                fmt(drive.max_velocity)
            ));
        }
        let amax = drive.max_acceleration.max(drive.max_deceleration);
        if self.acceleration.is_infinite() {
            out.push(format!(
                "the profile's velocity jumps (infinite acceleration, e.g. an abrupt stop with decel_time = 0) but drive.max_acceleration = {} m/s^2",
                fmt(drive.max_acceleration)
            ));
        } else if over(self.acceleration, amax) {
            let key = if drive.max_acceleration >= drive.max_deceleration {
                "max_acceleration"
            } else {
                "max_deceleration"
            };
            out.push(format!(
                "the profile's peak acceleration {} m/s^2 exceeds drive.{key} = {} m/s^2",
                fmt(self.acceleration),
                fmt(amax)
            ));
        }
        if let Some(j) = drive.max_jerk {
            if self.jerk.is_infinite() {
                out.push(format!(
                    "the profile's acceleration jumps (infinite jerk, e.g. at a trapezoid's corners) but drive.max_jerk = {} m/s^3: use an s-curve, or kind = \"limits\" with max_jerk",
                    fmt(j)
                ));
            } else if over(self.jerk, j) {
                out.push(format!(
                    "the profile's peak jerk {} m/s^3 exceeds drive.max_jerk = {} m/s^3",
                    fmt(self.jerk),
                    fmt(j)
                ));
            }
        }
        out
    }
}

/// Peak |u'''| (1/s³) on the samples and both sides of each breakpoint; infinite when ü jumps
/// by more than 1e-6 of `peak_acc` (1/s²) across a breakpoint.
fn unit_peak_jerk(shape: &dyn UnitMotion, samples: usize, peak_acc: f64) -> f64 {
    let tm = shape.move_time();
    let n = samples.max(2);
    let mut jmax = 0.0_f64;
    for k in 0..n {
        jmax = jmax.max(shape.unit_jerk(tm * k as f64 / (n - 1) as f64).abs());
    }
    let delta = 1e-12 * tm;
    for b in shape.breakpoints() {
        let left = shape.unit_state(b - delta).2;
        let right = shape.unit_state(b + delta).2;
        if (right - left).abs() > 1e-6 * peak_acc {
            return f64::INFINITY;
        }
        jmax = jmax
            .max(shape.unit_jerk(b).abs())
            .max(shape.unit_jerk(b - delta).abs());
    }
    jmax
}
