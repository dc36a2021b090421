//! The cycloidal (sine-acceleration) profile.

use std::f64::consts::PI;

use super::UnitMotion;
use super::error::{ProfileError, require};

/// Cycloidal profile over the move time t_m (s), with θ = 2πt/t_m:
///
/// u(t) = t/t_m − sin θ/(2π), u̇(t) = (1 − cos θ)/t_m (1/s), ü(t) = 2π sin θ / t_m² (1/s²).
///
/// Velocity and acceleration are both continuous and zero at t = 0 and t = t_m (the jerk
/// jumps there). Peak u̇ = 2/t_m at t_m/2; peak |ü| = 2π/t_m² at t_m/4 and 3t_m/4.
/// Before the start the state is (0, 0, 0); from t_m on it is (1, 0, 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycloidal {
    move_time: f64,
}

impl Cycloidal {
    /// A cycloidal move of `move_time` t_m s (finite, > 0).
    pub fn new(move_time: f64) -> Result<Self, ProfileError> {
        require(
            move_time.is_finite() && move_time > 0.0,
            "move_time",
            move_time,
            || "finite and > 0 s".into(),
        )?;
        Ok(Self { move_time })
    }
}

impl UnitMotion for Cycloidal {
    fn move_time(&self) -> f64 {
        self.move_time
    }

    fn unit_state(&self, t: f64) -> (f64, f64, f64) {
        let tm = self.move_time;
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t >= tm {
            return (1.0, 0.0, 0.0);
        }
        let (s, c) = (2.0 * PI * t / tm).sin_cos();
        (
            t / tm - s / (2.0 * PI),
            (1.0 - c) / tm,
            2.0 * PI * s / (tm * tm),
        )
    }

    /// u''' = 4π² cos θ / t_m³ (1/s³) inside the move; it jumps from 0 at both ends.
    fn unit_jerk(&self, t: f64) -> f64 {
        let tm = self.move_time;
        if t < 0.0 || t >= tm {
            return 0.0;
        }
        4.0 * PI * PI * (2.0 * PI * t / tm).cos() / (tm * tm * tm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::testing::check_unit_motion;

    #[test]
    fn cycloidal_is_a_valid_unit_motion() {
        for &tm in &[0.3, 1.0, 3.0, 17.0] {
            let p = Cycloidal::new(tm).unwrap();
            // |u'''| ≤ 4π²/t_m³, |u''''| ≤ 8π³/t_m⁴.
            check_unit_motion(
                &p,
                4.0 * PI * PI / tm.powi(3),
                8.0 * PI.powi(3) / tm.powi(4),
            );
        }
    }

    #[test]
    fn peaks() {
        let p = Cycloidal::new(2.0).unwrap();
        let (v, a) = crate::profile::peak_velocity_and_acceleration(&p, 4001);
        assert!((v - 1.0).abs() < 1e-12);
        assert!((a - 2.0 * PI / 4.0).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_move_time() {
        for &tm in &[0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = Cycloidal::new(tm).unwrap_err();
            assert!(e.to_string().contains("move_time"), "{e}");
        }
    }
}
