//! Motion profiles: position, velocity and acceleration of the mass against time.
//!
//! Every profile is rest to rest: the mass is at `start` with zero velocity at t = 0 and at
//! `stop` with zero velocity from `t_m` (the move time) on. Positions are metres from the pin A,
//! velocities m/s, accelerations m/s². A profile is built from a *unit* motion u(t), rising from
//! 0 to 1 over `[0, t_m]`, scaled by the signed distance D = stop − start:
//! s(t) = start + D·u(t), v(t) = D·u̇(t), a(t) = D·ü(t).

mod trapezoidal;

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
}

/// A motion from `start` to `stop` following a unit motion.
#[derive(Clone, Debug)]
pub struct Motion {
    start: f64,
    stop: f64,
    shape: std::sync::Arc<dyn UnitMotion>,
}

impl Motion {
    /// A motion from `start` to `stop` (m from A) with the given unit shape.
    pub fn new(start: f64, stop: f64, shape: std::sync::Arc<dyn UnitMotion>) -> Self {
        Self { start, stop, shape }
    }

    /// Start position L_AC, m.
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Stop position L_AD, m.
    pub fn stop(&self) -> f64 {
        self.stop
    }

    /// Move time t_m, s.
    pub fn move_time(&self) -> f64 {
        self.shape.move_time()
    }

    /// The unit shape of the motion.
    pub fn shape(&self) -> &dyn UnitMotion {
        self.shape.as_ref()
    }

    /// s(t), ṡ(t), s̈(t) at time t (s).
    pub fn at(&self, t: f64) -> Kinematics {
        let d = self.stop - self.start;
        let (u, du, ddu) = self.shape.unit_state(t);
        Kinematics {
            position: self.start + d * u,
            velocity: d * du,
            acceleration: d * ddu,
        }
    }

    /// The first time (s) at which the mass has covered the fraction `fraction` ∈ [0, 1] of
    /// its travel, found by bisection on the monotone u(t) to within 1e-14 t_m.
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
