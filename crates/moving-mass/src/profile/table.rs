//! A profile interpolated from user samples.

use std::sync::Arc;

use super::error::ProfileError;
use super::{Motion, UnitMotion};

/// A motion given as samples (time s, position m), interpolated by a **clamped cubic spline
/// with zero end velocities**: s(t) is a cubic on each interval [t_i, t_{i+1}], passes through
/// every sample, is C² (position, velocity and acceleration continuous at the samples) and has
/// ṡ(0) = ṡ(t_m) = 0, so the move is rest to rest; t_m is the last sample's time.
///
/// Consequences of the choice: the velocity and acceleration are the spline's derivatives,
/// not values from the table, and the acceleration at t = 0 and t = t_m is generally not zero
/// (it jumps to zero outside the move, as for the trapezoid). A cubic spline can overshoot
/// between monotone samples; [`TableProfile::new`] checks every interval exactly and rejects
/// a spline that reverses direction ([`ProfileError::SplineOvershoot`]). Dwells (repeated
/// positions) and abrupt changes typically overshoot; sample them more densely or smooth them.
///
/// On each interval, with h = t_{i+1} − t_i, a = t_{i+1} − t, b = t − t_i and the spline's
/// second derivatives M_i (from the tridiagonal clamped-spline system):
/// s = M_i a³/(6h) + M_{i+1} b³/(6h) + (s_i/h − M_i h/6) a + (s_{i+1}/h − M_{i+1} h/6) b.
///
/// As a [`UnitMotion`] it is normalized: u = (s − s_0)/(s_n − s_0) (non-decreasing also for a
/// move towards A); [`TableProfile::motion`] restores positions.
#[derive(Clone, Debug, PartialEq)]
pub struct TableProfile {
    times: Vec<f64>,
    positions: Vec<f64>,
    /// Normalized positions, 0 → 1.
    unit: Vec<f64>,
    /// Second derivatives of the normalized spline at the samples, 1/s².
    m: Vec<f64>,
}

impl TableProfile {
    /// A profile from `samples` (time s, position m): at least 4 rows, all finite, times
    /// strictly increasing from exactly 0, positions monotone (non-decreasing or
    /// non-increasing, following the first-to-last direction) with non-zero travel. Errors
    /// name the problem and the (0-based) row.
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
        for row in 1..n {
            let (position, previous) = (samples[row].1, samples[row - 1].1);
            if (position - previous) * travel.signum() < 0.0 {
                return Err(ProfileError::NonMonotonePosition {
                    row,
                    position,
                    previous,
                });
            }
        }
        let times: Vec<f64> = samples.iter().map(|s| s.0).collect();
        let positions: Vec<f64> = samples.iter().map(|s| s.1).collect();
        let mut unit: Vec<f64> = positions.iter().map(|&p| (p - p0) / travel).collect();
        unit[0] = 0.0;
        unit[n - 1] = 1.0;
        let m = clamped_spline(&times, &unit);
        let this = Self {
            times,
            positions,
            unit,
            m,
        };
        this.check_monotone()?;
        Ok(this)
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

    /// Rejects a spline whose velocity becomes negative inside an interval. u̇ is quadratic on
    /// each interval, so its minimum is at an end or where ü = 0.
    fn check_monotone(&self) -> Result<(), ProfileError> {
        let tm = self.times[self.times.len() - 1];
        let tol = 1e-10 / tm;
        for i in 0..self.times.len() - 1 {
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
        (0..self.times.len() - 1)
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

impl UnitMotion for TableProfile {
    fn move_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    fn unit_state(&self, t: f64) -> (f64, f64, f64) {
        if t < 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t == 0.0 {
            // Exactly at rest (the spline gives this to rounding); ü is the spline's M₀.
            return (0.0, 0.0, self.m[0]);
        }
        if t >= self.move_time() {
            return (1.0, 0.0, 0.0);
        }
        let i = self.times.partition_point(|&x| x <= t).saturating_sub(1);
        let i = i.min(self.times.len() - 2);
        self.eval(i, t)
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.times.clone()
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

        let mut r = ok;
        r[2].1 = 0.1;
        let e = TableProfile::new(&r).unwrap_err();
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
        let e = TableProfile::new(&r).unwrap_err();
        assert!(matches!(e, ProfileError::SplineOvershoot { .. }), "{e}");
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
            match TableProfile::new(&rows) {
                Ok(p) => {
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
