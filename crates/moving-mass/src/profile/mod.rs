//! Motion profiles: position, velocity and acceleration of the mass against time.
//!
//! Every profile is rest to rest: the mass is at `start` with zero velocity at t = 0 and at
//! `stop` with zero velocity from `t_m` (the move time) on. Positions are metres from the pin A,
//! velocities m/s, accelerations m/s². A profile is built from a *unit* motion u(t), rising from
//! 0 to 1 over `[0, t_m]`, scaled by the signed distance D = stop − start:
//! s(t) = start + D·u(t), v(t) = D·u̇(t), a(t) = D·ü(t).
//!
//! Kinds of unit motion (all times in s, u dimensionless, u̇ in 1/s, ü in 1/s²):
//! - [`Trapezoidal`]: the paper's trapezoidal velocity (acceleration jumps at the corners);
//! - [`SCurve`]: the trapezoid with its corners rounded by constant-jerk segments
//!   (continuous, piecewise-linear acceleration);
//! - [`Cycloidal`]: u = t/t_m − sin(2πt/t_m)/(2π) (smooth acceleration, zero at both ends);
//! - [`Shaped`]: a base motion convolved with an input [`Shaper`] (ZV, ZVD, EI or custom)
//!   so that the move leaves no residual vibration at a design frequency;
//! - [`TableProfile`]: a clamped cubic spline through user samples (time, position);
//! - [`Limits`]: the time-optimal move under drive limits (velocity, acceleration,
//!   deceleration, optional jerk), its move time derived;
//! - [`PhaseShaped`]: such a move with its acceleration and deceleration each convolved
//!   with its own shaper (designed where the load is when it runs), for less delay.
//!
//! A [`Cycle`] (`[[moves]]`) strings several such moves with dwells into one [`Motion`]
//! (module [`cycle`]); its velocity may change sign.
//!
//! [`drive`] samples a motion at a drive's cycle (the table a motion controller runs) and
//! measures its peaks against [`DriveLimits`].
//!
//! [`ProfileSpec`] is the scenario's `[profile]` section, which builds a [`Motion`].
//!
//! Constructors validate their parameters and return [`ProfileError`] naming the parameter
//! and its allowed range.

pub mod cycle;
mod cycloidal;
pub mod drive;
mod error;
mod limits;
mod phased;
mod scurve;
mod shaped;
mod shaper;
pub mod spec;
pub mod table;
mod trapezoidal;

#[cfg(test)]
pub(crate) mod testing;

pub use cycle::{Cycle, Leg};
pub use cycloidal::Cycloidal;
pub use drive::{DRIVE_COLUMNS, DriveExport, DrivePeaks, DriveSample, drive_csv, sample_drive};
pub use error::ProfileError;
pub use limits::{DriveLimits, Limits, Segment};
pub use phased::PhaseShaped;
pub use scurve::SCurve;
pub use shaped::{BaseShape, Shaped};
pub use shaper::Shaper;
pub use spec::{BaseKind, DesignPoint, DesignPoints, ProfileKind, ProfileSpec, ShaperKind};
pub use table::TableProfile;
pub use trapezoidal::Trapezoidal;

/// Position (m), velocity (m/s) and acceleration (m/s²) of the mass at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// s(t), m from A.
    pub position: f64,
    /// ṡ(t), m/s.
    pub velocity: f64,
    /// s̈(t), m/s².
    pub acceleration: f64,
}

/// A rest-to-rest unit motion u(t) on [0, t_m]: u(0) = 0, u(t_m) = 1, u̇ = 0 at both ends.
pub trait UnitMotion: Send + Sync + std::fmt::Debug {
    /// The move time t_m, s.
    fn move_time(&self) -> f64;
    /// (u, u̇, ü) at time t (s); for t ≤ 0 the motion is at rest at 0, for t ≥ t_m at rest at 1.
    fn unit_state(&self, t: f64) -> (f64, f64, f64);
    /// Sorted times in [0, t_m] (s) at which u̇, ü or the jerk may be discontinuous (segment
    /// boundaries). Integrators can land steps on them; between two of them the motion is
    /// smooth. The default is [0, t_m].
    fn breakpoints(&self) -> Vec<f64> {
        vec![0.0, self.move_time()]
    }
    /// u'''(t), 1/s³ (the right-hand value where it jumps; 0 outside [0, t_m)). The default is
    /// a central difference of ü with step 1e-7 t_m, for kinds without a closed form.
    fn unit_jerk(&self, t: f64) -> f64 {
        let tm = self.move_time();
        if t < 0.0 || t >= tm {
            return 0.0;
        }
        let h = 1e-7 * tm;
        (self.unit_state(t + h).2 - self.unit_state(t - h).2) / (2.0 * h)
    }
    /// The constant-jerk segments of the unit motion (u, u̇, ü and u''' in 1/s^k), where the
    /// kind is made of them and a drive can take them; `None` otherwise.
    fn segments(&self) -> Option<Vec<Segment>> {
        None
    }
}

/// Peak |u̇| (1/s) and peak |ü| (1/s²) of a unit motion, from `samples` evenly spaced times on
/// [0, t_m] (at least 2 are used) plus the motion's [`UnitMotion::breakpoints`], where
/// trapezoidal peaks sit. Multiply by |D| for m/s and m/s². For smooth peaks between samples
/// the relative error is O((t_m/samples)²).
pub fn peak_velocity_and_acceleration(shape: &dyn UnitMotion, samples: usize) -> (f64, f64) {
    let tm = shape.move_time();
    let n = samples.max(2);
    let mut vmax = 0.0_f64;
    let mut amax = 0.0_f64;
    let mut visit = |t: f64| {
        let (_, v, a) = shape.unit_state(t);
        vmax = vmax.max(v.abs());
        amax = amax.max(a.abs());
    };
    for k in 0..n {
        visit(tm * k as f64 / (n - 1) as f64);
    }
    for t in shape.breakpoints() {
        visit(t);
        // Just before a jump, the left-side value.
        visit(t - 1e-12 * tm);
    }
    (vmax, amax)
}

/// A motion from `start` to `stop` following a unit motion, or a [`Cycle`] of such moves.
#[derive(Clone, Debug)]
pub struct Motion {
    start: f64,
    stop: f64,
    shape: std::sync::Arc<dyn UnitMotion>,
    cycle: Option<std::sync::Arc<Cycle>>,
}

impl Motion {
    /// A motion from `start` to `stop` (m from A) with the given unit shape.
    pub fn new(start: f64, stop: f64, shape: std::sync::Arc<dyn UnitMotion>) -> Self {
        Self {
            start,
            stop,
            shape,
            cycle: None,
        }
    }

    /// The motion of a cycle of moves: from its first leg's start to its last leg's stop,
    /// [`Motion::at`] and [`Motion::jerk`] those of the running leg, the shape the cycle as
    /// a unit motion scaled by [`Motion::travel`].
    pub fn cycle(cycle: std::sync::Arc<Cycle>) -> Self {
        let legs = cycle.legs();
        Self {
            start: legs[0].from(),
            stop: legs[legs.len() - 1].to(),
            shape: cycle.clone(),
            cycle: Some(cycle),
        }
    }

    /// The cycle of moves this motion runs, if it is one.
    pub fn as_cycle(&self) -> Option<&Cycle> {
        self.cycle.as_deref()
    }

    /// The signed distance the unit shape is scaled by, m: stop − start for one move, the
    /// first leg's distance for a cycle (which may return to its start). Peak |u̇| and |ü| of
    /// [`Motion::shape`] times its magnitude are the motion's peak speed and acceleration.
    pub fn travel(&self) -> f64 {
        match &self.cycle {
            Some(c) => c.scale(),
            None => self.stop - self.start,
        }
    }

    /// Start position L_AC, m.
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Stop position L_AD, m.
    pub fn stop(&self) -> f64 {
        self.stop
    }

    /// Move time t_m, s (a cycle's: its last arrival).
    pub fn move_time(&self) -> f64 {
        self.shape.move_time()
    }

    /// The unit shape of the motion.
    pub fn shape(&self) -> &dyn UnitMotion {
        self.shape.as_ref()
    }

    /// s(t), ṡ(t), s̈(t) at time t (s).
    pub fn at(&self, t: f64) -> Kinematics {
        if let Some(c) = &self.cycle {
            return c.at(t);
        }
        let d = self.stop - self.start;
        let (u, du, ddu) = self.shape.unit_state(t);
        Kinematics {
            position: self.start + d * u,
            velocity: d * du,
            acceleration: d * ddu,
        }
    }

    /// The jerk s⃛(t), m/s³ (the right-hand value where it jumps).
    pub fn jerk(&self, t: f64) -> f64 {
        if let Some(c) = &self.cycle {
            return c.jerk(t);
        }
        (self.stop - self.start) * self.shape.unit_jerk(t)
    }

    /// The motion's constant-jerk segments in physical units (m, m/s, m/s², m/s³, signed
    /// along the travel; positions from A), where its kind has them (a cycle: where every
    /// move has them, each shifted to its departure, with a zero-jerk segment at rest for each
    /// dwell before the last arrival).
    pub fn segments(&self) -> Option<Vec<Segment>> {
        if let Some(c) = &self.cycle {
            return c.segments();
        }
        let d = self.stop - self.start;
        self.shape.segments().map(|segs| {
            segs.into_iter()
                .map(|s| Segment {
                    start_s: s.start_s,
                    duration_s: s.duration_s,
                    jerk_m_s3: d * s.jerk_m_s3,
                    position_m: self.start + d * s.position_m,
                    velocity_m_s: d * s.velocity_m_s,
                    acceleration_m_s2: d * s.acceleration_m_s2,
                })
                .collect()
        })
    }

    /// The first time (s) at which the mass has covered the fraction `fraction` ∈ [0, 1] of
    /// its travel, found by bisection on the monotone u(t) to within 1e-14 t_m (one move;
    /// a cycle is not monotone, and the nodal scheme that asks this refuses cycles).
    pub fn time_at_fraction(&self, fraction: f64) -> f64 {
        let tm = self.move_time();
        if fraction <= 0.0 {
            return 0.0;
        }
        if fraction >= 1.0 {
            return tm;
        }
        let (mut lo, mut hi) = (0.0_f64, tm);
        while hi - lo > 1e-14 * tm {
            let mid = 0.5 * (lo + hi);
            if self.shape.unit_state(mid).0 < fraction {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}
