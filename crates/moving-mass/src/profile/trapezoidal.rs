//! The paper's trapezoidal velocity profile.

use super::UnitMotion;
use super::error::{ProfileError, require};

/// Trapezoidal velocity profile (paper, Fig. 3): constant acceleration over `t_a`, constant
/// velocity over `t_c = t_m − t_a − t_d`, constant deceleration over `t_d`.
///
/// For a unit distance the cruise velocity is v₀ = 1 / (0.5 t_a + t_c + 0.5 t_d) (1/s), and
/// u(t) = v₀ t²/(2 t_a) for t < t_a; v₀ (t − t_a/2) for t_a ≤ t < t_m − t_d;
/// 1 − v₀ (t_m − t)²/(2 t_d) for t_m − t_d ≤ t < t_m. The acceleration follows the paper's
/// half-open intervals: +v₀/t_a on [0, t_a), 0 on the cruise, −v₀/t_d on [t_m − t_d, t_m).
/// Before the start (t < 0) the state is (0, 0, 0); from t_m on it is (1, 0, 0).
///
/// The fields are public (struct-literal construction is unchecked); [`Trapezoidal::new`]
/// validates them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trapezoidal {
    /// t_m, s.
    pub move_time: f64,
    /// t_a, s.
    pub accel_time: f64,
    /// t_d, s.
    pub decel_time: f64,
}

impl Trapezoidal {
    /// A validated trapezoidal profile: `move_time` t_m > 0, `accel_time` t_a ≥ 0,
    /// `decel_time` t_d ≥ 0 and t_a + t_d ≤ t_m (all s, all finite). t_a = t_d = 0 is the
    /// constant-speed move; t_a + t_d = t_m the triangular one.
    pub fn new(move_time: f64, accel_time: f64, decel_time: f64) -> Result<Self, ProfileError> {
        require(
            move_time.is_finite() && move_time > 0.0,
            "move_time",
            move_time,
            || "finite and > 0 s".into(),
        )?;
        require(
            accel_time.is_finite() && accel_time >= 0.0,
            "accel_time",
            accel_time,
            || format!("in [0, move_time] = [0, {move_time}] s"),
        )?;
        require(
            decel_time.is_finite() && decel_time >= 0.0,
            "decel_time",
            decel_time,
            || {
                format!(
                    "in [0, move_time − accel_time] = [0, {}] s",
                    move_time - accel_time
                )
            },
        )?;
        let sum = accel_time + decel_time;
        require(sum <= move_time, "accel_time + decel_time", sum, || {
            format!("≤ move_time = {move_time} s")
        })?;
        Ok(Self {
            move_time,
            accel_time,
            decel_time,
        })
    }

    /// Cruise velocity for unit distance, v₀ = 1 / (t_m − t_a/2 − t_d/2), 1/s.
    pub fn unit_cruise_velocity(&self) -> f64 {
        1.0 / (self.move_time - 0.5 * self.accel_time - 0.5 * self.decel_time)
    }
}

impl UnitMotion for Trapezoidal {
    fn move_time(&self) -> f64 {
        self.move_time
    }

    fn unit_state(&self, t: f64) -> (f64, f64, f64) {
        let (tm, ta, td) = (self.move_time, self.accel_time, self.decel_time);
        let v0 = self.unit_cruise_velocity();
        if t < 0.0 {
            (0.0, 0.0, 0.0)
        } else if t == 0.0 {
            // Half-open interval [0, t_a): the acceleration phase has begun at t = 0.
            (0.0, 0.0, if ta > 0.0 { v0 / ta } else { 0.0 })
        } else if t >= tm {
            (1.0, 0.0, 0.0)
        } else if t < ta {
            (0.5 * v0 * t * t / ta, v0 * t / ta, v0 / ta)
        } else if t < tm - td {
            (v0 * (t - 0.5 * ta), v0, 0.0)
        } else {
            let r = tm - t;
            (1.0 - 0.5 * v0 * r * r / td, v0 * r / td, -v0 / td)
        }
    }

    fn breakpoints(&self) -> Vec<f64> {
        let (tm, ta, td) = (self.move_time, self.accel_time, self.decel_time);
        vec![0.0, ta, tm - td, tm]
    }

    /// 0 between the corners; the acceleration jumps at them (an impulse of jerk, which
    /// [`super::DrivePeaks`] reports as infinite).
    fn unit_jerk(&self, _t: f64) -> f64 {
        0.0
    }

    fn segments(&self) -> Option<Vec<super::Segment>> {
        Some(super::drive::piecewise_cubic_segments(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_distance_and_rest_at_ends() {
        let p = Trapezoidal {
            move_time: 3.0,
            accel_time: 0.5,
            decel_time: 0.7,
        };
        assert_eq!(p.unit_state(0.0).0, 0.0);
        assert!((p.unit_state(3.0 - 1e-12).0 - 1.0).abs() < 1e-12);
        assert!(p.unit_state(3.0 - 1e-12).1.abs() < 1e-10);
        // continuity of position at the corners
        for &tc in &[0.5, 2.3] {
            let a = p.unit_state(tc - 1e-12).0;
            let b = p.unit_state(tc + 1e-12).0;
            assert!((a - b).abs() < 1e-10);
        }
    }

    #[test]
    fn trapezoidal_is_a_valid_unit_motion() {
        for &(tm, ta, td) in &[
            (3.0, 0.5, 0.7),
            (2.0, 1.0, 1.0),
            (1.0, 0.1, 0.9),
            (5.0, 2.0, 0.3),
        ] {
            let p = Trapezoidal::new(tm, ta, td).unwrap();
            // Piecewise quadratic: u''' = u'''' = 0 away from the corners.
            crate::profile::testing::check_unit_motion(&p, 0.0, 0.0);
            let (v, a) = crate::profile::peak_velocity_and_acceleration(&p, 1001);
            let v0 = p.unit_cruise_velocity();
            assert!((v - v0).abs() < 1e-12 && (a - v0 / ta.min(td)).abs() < 1e-9 * a);
        }
    }

    #[test]
    fn new_validates() {
        assert_eq!(
            Trapezoidal::new(3.0, 0.5, 0.7).unwrap(),
            Trapezoidal {
                move_time: 3.0,
                accel_time: 0.5,
                decel_time: 0.7
            }
        );
        assert!(Trapezoidal::new(3.0, 0.0, 0.0).is_ok());
        assert!(Trapezoidal::new(3.0, 1.5, 1.5).is_ok());
        for (r, name) in [
            (Trapezoidal::new(0.0, 0.5, 0.7), "move_time"),
            (Trapezoidal::new(f64::INFINITY, 0.5, 0.7), "move_time"),
            (Trapezoidal::new(3.0, -0.1, 0.7), "accel_time"),
            (Trapezoidal::new(3.0, f64::NAN, 0.7), "accel_time"),
            (Trapezoidal::new(3.0, 0.5, -1.0), "decel_time"),
            (Trapezoidal::new(3.0, 2.0, 1.5), "accel_time + decel_time"),
        ] {
            let e = r.unwrap_err().to_string();
            assert!(e.starts_with(name), "{e}");
        }
        assert_eq!(
            Trapezoidal::new(3.0, 2.0, 1.5).unwrap_err().to_string(),
            "accel_time + decel_time must be ≤ move_time = 3 s, got 3.5"
        );
    }

    #[test]
    fn constant_speed_is_linear() {
        let p = Trapezoidal {
            move_time: 3.0,
            accel_time: 0.0,
            decel_time: 0.0,
        };
        let (u, v, a) = p.unit_state(1.5);
        assert!((u - 0.5).abs() < 1e-15 && (v - 1.0 / 3.0).abs() < 1e-15 && a == 0.0);
    }
}
