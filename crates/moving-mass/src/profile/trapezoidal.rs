//! The paper's trapezoidal velocity profile.

use super::UnitMotion;

/// Trapezoidal velocity profile (paper, Fig. 3): constant acceleration over `t_a`, constant
/// velocity over `t_c = t_m − t_a − t_d`, constant deceleration over `t_d`.
///
/// For a unit distance the cruise velocity is v₀ = 1 / (0.5 t_a + t_c + 0.5 t_d) (1/s), and
/// u(t) = v₀ t²/(2 t_a) for t < t_a; v₀ (t − t_a/2) for t_a ≤ t < t_m − t_d;
/// 1 − v₀ (t_m − t)²/(2 t_d) for t_m − t_d ≤ t < t_m. The acceleration follows the paper's
/// half-open intervals: +v₀/t_a on [0, t_a), 0 on the cruise, −v₀/t_d on [t_m − t_d, t_m).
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
        if t <= 0.0 {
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
