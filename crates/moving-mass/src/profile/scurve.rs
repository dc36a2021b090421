//! Jerk-limited trapezoid (S-curve).

use super::error::{ProfileError, require};
use super::{Trapezoidal, UnitMotion};

/// Jerk-limited trapezoidal profile (seven-segment S-curve).
///
/// Parameters (all s): move time t_m, acceleration phase t_a, deceleration phase t_d, and the
/// jerk time t_j with 0 < t_j ≤ min(t_a, t_d)/2 (so t_a > 0 and t_d > 0 are required) and
/// t_a + t_d ≤ t_m.
///
/// **Construction.** The acceleration phase still occupies [0, t_a], the cruise
/// [t_a, t_m − t_d] and the deceleration phase [t_m − t_d, t_m], exactly as in the
/// [`Trapezoidal`] (t_m, t_a, t_d); each phase begins and ends with a constant-jerk segment of
/// duration t_j, so each of the four velocity corners is rounded within its phase:
///
/// | interval                 | ü (1/s²)                  |
/// |--------------------------|---------------------------|
/// | [0, t_j]                 | A t / t_j                 |
/// | [t_j, t_a − t_j]         | A                         |
/// | [t_a − t_j, t_a]         | A (t_a − t) / t_j         |
/// | [t_a, t_m − t_d]         | 0                         |
/// | [t_m − t_d, t_m − t_d + t_j] | −D (t − t_m + t_d) / t_j |
/// | [t_m − t_d + t_j, t_m − t_j] | −D                    |
/// | [t_m − t_j, t_m]         | −D (t_m − t) / t_j        |
///
/// with A = v₀/(t_a − t_j), D = v₀/(t_d − t_j), and the cruise velocity
/// v₀ = 1/(t_m − t_a/2 − t_d/2) (1/s) — the same as the trapezoid's, so the distance (1) and
/// the move time (t_m) are exactly the trapezoid's. Equivalently, ü is the acceleration of the
/// trapezoid (t_m − t_j, t_a − t_j, t_d − t_j) convolved with a unit-area box of width t_j
/// (u is that trapezoid's u averaged over [t − t_j, t]). The acceleration is continuous and
/// piecewise linear, zero at t = 0 and t = t_m; the jerk ±A/t_j, ±D/t_j is piecewise constant.
///
/// Within the acceleration phase, with s = t_a − t:
/// u = A t³/(6 t_j) on [0, t_j]; u = A (t²/2 − t_j t/2 + t_j²/6) on [t_j, t_a − t_j];
/// u = v₀ t_a/2 − v₀ s + A s³/(6 t_j) on [t_a − t_j, t_a]. The cruise has
/// u = v₀ (t − t_a/2) and the deceleration phase mirrors the acceleration phase:
/// u(t) = 1 − g(t_m − t) where g is the acceleration-phase formula with t_d, D in place of t_a, A.
/// Before the start the state is (0, 0, 0); from t_m on it is (1, 0, 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SCurve {
    move_time: f64,
    accel_time: f64,
    decel_time: f64,
    jerk_time: f64,
}

impl SCurve {
    /// A validated S-curve: `move_time` t_m > 0, `accel_time` t_a > 0, `decel_time` t_d > 0,
    /// t_a + t_d ≤ t_m, `jerk_time` t_j in (0, min(t_a, t_d)/2] (all s, all finite).
    /// t_j = t_a/2 gives a triangular acceleration pulse (no constant-acceleration segment).
    pub fn new(
        move_time: f64,
        accel_time: f64,
        decel_time: f64,
        jerk_time: f64,
    ) -> Result<Self, ProfileError> {
        Trapezoidal::new(move_time, accel_time, decel_time)?;
        require(accel_time > 0.0, "accel_time", accel_time, || {
            format!(
                "in (0, move_time] = (0, {move_time}] s for an S-curve (t_j ≤ t_a/2 needs t_a > 0)"
            )
        })?;
        require(decel_time > 0.0, "decel_time", decel_time, || {
            format!(
                "in (0, move_time − accel_time] = (0, {}] s for an S-curve (t_j ≤ t_d/2 needs t_d > 0)",
                move_time - accel_time
            )
        })?;
        let jmax = 0.5 * accel_time.min(decel_time);
        require(
            jerk_time.is_finite() && jerk_time > 0.0 && jerk_time <= jmax,
            "jerk_time",
            jerk_time,
            || format!("in (0, min(t_a, t_d)/2] = (0, {jmax}] s"),
        )?;
        Ok(Self {
            move_time,
            accel_time,
            decel_time,
            jerk_time,
        })
    }

    /// t_a, s.
    pub fn accel_time(&self) -> f64 {
        self.accel_time
    }

    /// t_d, s.
    pub fn decel_time(&self) -> f64 {
        self.decel_time
    }

    /// t_j, s.
    pub fn jerk_time(&self) -> f64 {
        self.jerk_time
    }

    /// The trapezoid (t_m, t_a, t_d) whose corners this S-curve rounds.
    pub fn trapezoid(&self) -> Trapezoidal {
        Trapezoidal {
            move_time: self.move_time,
            accel_time: self.accel_time,
            decel_time: self.decel_time,
        }
    }

    /// Cruise velocity for unit distance, v₀ = 1/(t_m − t_a/2 − t_d/2), 1/s.
    pub fn unit_cruise_velocity(&self) -> f64 {
        1.0 / (self.move_time - 0.5 * self.accel_time - 0.5 * self.decel_time)
    }

    /// Peak acceleration A = v₀/(t_a − t_j) and peak deceleration D = v₀/(t_d − t_j) for unit
    /// distance, 1/s².
    pub fn unit_peak_accelerations(&self) -> (f64, f64) {
        let v0 = self.unit_cruise_velocity();
        (
            v0 / (self.accel_time - self.jerk_time),
            v0 / (self.decel_time - self.jerk_time),
        )
    }
}

/// (g, ġ, g̈) of an acceleration phase of duration `big_t` from rest to `v0` with jerk time `tj`,
/// at `t` ∈ [0, big_t].
fn phase(t: f64, big_t: f64, tj: f64, v0: f64) -> (f64, f64, f64) {
    let a = v0 / (big_t - tj);
    let j = a / tj;
    if t < tj {
        (j * t * t * t / 6.0, 0.5 * j * t * t, j * t)
    } else if t <= big_t - tj {
        (
            a * (0.5 * t * t - 0.5 * tj * t + tj * tj / 6.0),
            a * (t - 0.5 * tj),
            a,
        )
    } else {
        let s = big_t - t;
        (
            0.5 * v0 * big_t - v0 * s + j * s * s * s / 6.0,
            v0 - 0.5 * j * s * s,
            j * s,
        )
    }
}

impl UnitMotion for SCurve {
    fn move_time(&self) -> f64 {
        self.move_time
    }

    fn unit_state(&self, t: f64) -> (f64, f64, f64) {
        let (tm, ta, td, tj) = (
            self.move_time,
            self.accel_time,
            self.decel_time,
            self.jerk_time,
        );
        let v0 = self.unit_cruise_velocity();
        if t <= 0.0 {
            (0.0, 0.0, 0.0)
        } else if t >= tm {
            (1.0, 0.0, 0.0)
        } else if t < ta {
            phase(t, ta, tj, v0)
        } else if t < tm - td {
            (v0 * (t - 0.5 * ta), v0, 0.0)
        } else {
            let (g, dg, ddg) = phase(tm - t, td, tj, v0);
            (1.0 - g, dg, -ddg)
        }
    }

    fn breakpoints(&self) -> Vec<f64> {
        let (tm, ta, td, tj) = (
            self.move_time,
            self.accel_time,
            self.decel_time,
            self.jerk_time,
        );
        vec![0.0, tj, ta - tj, ta, tm - td, tm - td + tj, tm - tj, tm]
    }

    /// ±A/t_j, ±D/t_j or 0, constant on each of the seven segments (the right-hand value at
    /// a breakpoint).
    fn unit_jerk(&self, t: f64) -> f64 {
        let (tm, ta, td, tj) = (
            self.move_time,
            self.accel_time,
            self.decel_time,
            self.jerk_time,
        );
        let (a, d) = self.unit_peak_accelerations();
        if t < 0.0 || t >= tm {
            0.0
        } else if t < tj {
            a / tj
        } else if t < ta - tj {
            0.0
        } else if t < ta {
            -a / tj
        } else if t < tm - td {
            0.0
        } else if t < tm - td + tj {
            -d / tj
        } else if t < tm - tj {
            0.0
        } else {
            d / tj
        }
    }

    fn segments(&self) -> Option<Vec<super::Segment>> {
        Some(super::drive::piecewise_cubic_segments(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::testing::check_unit_motion;
    use proptest::prelude::*;

    fn jerk(p: &SCurve) -> f64 {
        let (a, d) = p.unit_peak_accelerations();
        a.max(d) / p.jerk_time()
    }

    #[test]
    fn scurve_is_a_valid_unit_motion() {
        for &(tm, ta, td, tj) in &[
            (3.0, 0.5, 0.7, 0.1),
            (3.0, 0.5, 0.7, 0.25),
            (2.0, 1.0, 1.0, 0.5),
            (1.0, 0.2, 0.8, 0.1),
            (10.0, 2.0, 3.0, 0.01),
        ] {
            let p = SCurve::new(tm, ta, td, tj).unwrap();
            // Piecewise cubic: |u'''| ≤ jerk, u'''' = 0 between breakpoints.
            check_unit_motion(&p, jerk(&p), 0.0);
        }
    }

    #[test]
    fn equals_box_filtered_trapezoid() {
        // ü = (u̇_base(t) − u̇_base(t − t_j))/t_j and u̇ = (u_base(t) − u_base(t − t_j))/t_j
        // for the trapezoid (t_m − t_j, t_a − t_j, t_d − t_j).
        let (tm, ta, td, tj) = (3.0, 0.5, 0.7, 0.2);
        let p = SCurve::new(tm, ta, td, tj).unwrap();
        let b = Trapezoidal::new(tm - tj, ta - tj, td - tj).unwrap();
        for k in 1..1000 {
            let t = tm * k as f64 / 1000.0;
            let (_, v, _) = p.unit_state(t);
            let dv = (b.unit_state(t).0 - b.unit_state(t - tj).0) / tj;
            assert!((v - dv).abs() < 1e-12, "t = {t}: {v} vs {dv}");
        }
        assert_eq!(
            p.unit_cruise_velocity(),
            p.trapezoid().unit_cruise_velocity()
        );
    }

    #[test]
    fn rejects_bad_parameters() {
        let cases = [
            (SCurve::new(3.0, 0.5, 0.7, 0.3), "jerk_time"),
            (SCurve::new(3.0, 0.5, 0.7, 0.0), "jerk_time"),
            (SCurve::new(3.0, 0.5, 0.7, f64::NAN), "jerk_time"),
            (SCurve::new(3.0, 0.0, 0.7, 0.1), "accel_time"),
            (SCurve::new(3.0, 0.5, 0.0, 0.1), "decel_time"),
            (SCurve::new(1.0, 0.5, 0.7, 0.1), "accel_time + decel_time"),
            (SCurve::new(-1.0, 0.5, 0.7, 0.1), "move_time"),
        ];
        for (r, name) in cases {
            let e = r.unwrap_err();
            assert!(e.to_string().starts_with(name), "{e}");
        }
        let e = SCurve::new(3.0, 0.5, 0.7, 0.3).unwrap_err().to_string();
        assert_eq!(
            e,
            "jerk_time must be in (0, min(t_a, t_d)/2] = (0, 0.25] s, got 0.3"
        );
    }

    proptest! {
        #[test]
        fn scurve_properties(tm in 0.1..20.0_f64, fa in 0.01..0.99_f64, fd in 0.01..0.999_f64,
                             fj in 0.01..=1.0_f64) {
            let ta = fa * tm;
            let td = fd * (tm - ta);
            let tj = fj * 0.5 * ta.min(td);
            let p = SCurve::new(tm, ta, td, tj).unwrap();
            prop_assert_eq!(p.unit_state(tm), (1.0, 0.0, 0.0));
            // continuity of u, u̇, ü across every breakpoint
            let d = 1e-9 * tm;
            // Over 2δ the changes are bounded by 2δ·(peak of the next derivative) + rounding.
            let (a, dd) = p.unit_peak_accelerations();
            let (v0, amax, j) = (p.unit_cruise_velocity(), a.max(dd), jerk(&p));
            for b in p.breakpoints() {
                let l = p.unit_state(b - d);
                let r = p.unit_state(b + d);
                prop_assert!((l.0 - r.0).abs() <= 2.0 * d * v0 * 1.01 + 1e-15);
                prop_assert!((l.1 - r.1).abs() <= 2.0 * d * amax * 1.01 + 1e-14 * v0);
                prop_assert!((l.2 - r.2).abs() <= 2.0 * d * j * 1.01 + 1e-12 * amax);
            }
            // monotone
            let mut prev = 0.0;
            for k in 0..=500 {
                let u = p.unit_state(tm * k as f64 / 500.0).0;
                prop_assert!(u >= prev - 1e-15);
                prev = u;
            }
        }
    }
}
