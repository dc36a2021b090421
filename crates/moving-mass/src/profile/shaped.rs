//! A base unit motion convolved with an input shaper.

use std::sync::Arc;

use super::error::{ProfileError, require};
use super::{Cycloidal, SCurve, Shaper, Trapezoidal, UnitMotion};

/// The base motion of a [`Shaped`] move, described without its move time (which
/// [`Shaped::new`] sets to t_m − t_last).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BaseShape {
    /// [`Trapezoidal`] with these phases (s).
    Trapezoidal {
        /// t_a, s.
        accel_time: f64,
        /// t_d, s.
        decel_time: f64,
    },
    /// [`SCurve`] with these phases (s).
    SCurve {
        /// t_a, s.
        accel_time: f64,
        /// t_d, s.
        decel_time: f64,
        /// t_j, s.
        jerk_time: f64,
    },
    /// [`Cycloidal`].
    Cycloidal,
}

/// A base unit motion u_b, of move time t_m − t_last, convolved with a [`Shaper`]
/// {(t_i, A_i)}:
///
/// u(t) = Σ A_i u_b(t − t_i), u̇(t) = Σ A_i u̇_b(t − t_i), ü(t) = Σ A_i ü_b(t − t_i)
/// (s; 1/s; 1/s²), with u_b at rest (0, 0, 0) for negative arguments. Since Σ A_i = 1 and
/// A_i > 0, u rises monotonically from 0 to 1 and the move ends exactly at
/// t_m = (t_m − t_last) + t_last, at rest. The residual vibration of a mode after the move is
/// that of the base motion multiplied by the shaper's [`Shaper::residual_vibration`] at the
/// mode, so ZV/ZVD designed at a mode leave none there. The price: the base motion is t_last
/// shorter, so its peak velocity and acceleration are higher than an unshaped move's of the
/// same t_m.
#[derive(Clone, Debug)]
pub struct Shaped {
    base: Arc<dyn UnitMotion>,
    shaper: Shaper,
    move_time: f64,
}

impl Shaped {
    /// A shaped move of total `move_time` t_m s (finite, > 0): `base` is built with move time
    /// t_m − t_last, which must be > 0 ([`ProfileError::ShaperTooLong`] otherwise); its
    /// parameters must be valid for that shorter time ([`ProfileError::InvalidBase`]).
    pub fn new(move_time: f64, base: BaseShape, shaper: Shaper) -> Result<Self, ProfileError> {
        require(
            move_time.is_finite() && move_time > 0.0,
            "move_time",
            move_time,
            || "finite and > 0 s".into(),
        )?;
        let shaper_duration = shaper.duration();
        let tb = move_time - shaper_duration;
        if tb <= 0.0 {
            return Err(ProfileError::ShaperTooLong {
                move_time,
                shaper_duration,
            });
        }
        let wrap = |e: ProfileError| ProfileError::InvalidBase {
            base_move_time: tb,
            source: Box::new(e),
        };
        let base: Arc<dyn UnitMotion> = match base {
            BaseShape::Trapezoidal {
                accel_time,
                decel_time,
            } => Arc::new(Trapezoidal::new(tb, accel_time, decel_time).map_err(wrap)?),
            BaseShape::SCurve {
                accel_time,
                decel_time,
                jerk_time,
            } => Arc::new(SCurve::new(tb, accel_time, decel_time, jerk_time).map_err(wrap)?),
            BaseShape::Cycloidal => Arc::new(Cycloidal::new(tb).map_err(wrap)?),
        };
        Ok(Self {
            base,
            shaper,
            move_time,
        })
    }

    /// Shapes an already-built base motion; the move then lasts base t_m + t_last.
    pub fn from_base(base: Arc<dyn UnitMotion>, shaper: Shaper) -> Self {
        let move_time = base.move_time() + shaper.duration();
        Self {
            base,
            shaper,
            move_time,
        }
    }

    /// The base motion (move time t_m − t_last).
    pub fn base(&self) -> &dyn UnitMotion {
        self.base.as_ref()
    }

    /// The shaper.
    pub fn shaper(&self) -> &Shaper {
        &self.shaper
    }
}

impl UnitMotion for Shaped {
    fn move_time(&self) -> f64 {
        self.move_time
    }

    fn unit_state(&self, t: f64) -> (f64, f64, f64) {
        if t < 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t >= self.move_time {
            return (1.0, 0.0, 0.0);
        }
        let mut state = (0.0, 0.0, 0.0);
        for &(ti, a) in self.shaper.impulses() {
            if ti > t {
                break; // impulses are sorted; later copies have not started
            }
            let (u, v, ac) = self.base.unit_state(t - ti);
            state.0 += a * u;
            state.1 += a * v;
            state.2 += a * ac;
        }
        state
    }

    /// Σ A_i u'''_b(t − t_i).
    fn unit_jerk(&self, t: f64) -> f64 {
        if t < 0.0 || t >= self.move_time {
            return 0.0;
        }
        self.shaper
            .impulses()
            .iter()
            .take_while(|&&(ti, _)| ti <= t)
            .map(|&(ti, a)| a * self.base.unit_jerk(t - ti))
            .sum()
    }

    /// Piecewise cubic when its base is (not a cycloidal base).
    fn segments(&self) -> Option<Vec<super::Segment>> {
        self.base.segments()?;
        Some(super::drive::piecewise_cubic_segments(self))
    }

    fn breakpoints(&self) -> Vec<f64> {
        let base = self.base.breakpoints();
        let mut v: Vec<f64> = self
            .shaper
            .impulses()
            .iter()
            .flat_map(|&(ti, _)| base.iter().map(move |&b| ti + b))
            .filter(|&t| t <= self.move_time)
            .collect();
        v.push(self.move_time);
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::testing::{check_unit_motion, sdof_residual};
    use std::f64::consts::PI;

    fn trap() -> BaseShape {
        BaseShape::Trapezoidal {
            accel_time: 0.5,
            decel_time: 0.7,
        }
    }

    #[test]
    fn shaped_kinds_are_valid_unit_motions() {
        let tm = 3.0;
        for shaper in [
            Shaper::zv(1.3, 0.0).unwrap(),
            Shaper::zvd(1.3, 0.05).unwrap(),
            Shaper::ei(1.3, 0.02, 0.05).unwrap(),
        ] {
            let p = Shaped::new(tm, trap(), shaper.clone()).unwrap();
            check_unit_motion(&p, 0.0, 0.0);
            let sc = BaseShape::SCurve {
                accel_time: 0.5,
                decel_time: 0.7,
                jerk_time: 0.1,
            };
            let p = Shaped::new(tm, sc, shaper.clone()).unwrap();
            let b = SCurve::new(tm - shaper.duration(), 0.5, 0.7, 0.1).unwrap();
            let (a, d) = b.unit_peak_accelerations();
            check_unit_motion(&p, a.max(d) / 0.1, 0.0);
            let p = Shaped::new(tm, BaseShape::Cycloidal, shaper.clone()).unwrap();
            let tb = tm - shaper.duration();
            check_unit_motion(
                &p,
                4.0 * PI * PI / tb.powi(3),
                8.0 * PI.powi(3) / tb.powi(4),
            );
        }
    }

    #[test]
    fn ends_exactly_at_move_time() {
        let s = Shaper::zvd(0.8, 0.03).unwrap();
        let p = Shaped::new(3.0, trap(), s.clone()).unwrap();
        assert_eq!(p.move_time(), 3.0);
        assert_eq!(p.unit_state(3.0), (1.0, 0.0, 0.0));
        assert!((p.base().move_time() + s.duration() - 3.0).abs() < 1e-15);
        let (u, v, _) = p.unit_state(3.0 - 1e-12);
        assert!((u - 1.0).abs() < 1e-12 && v.abs() < 1e-10);
        // still moving just before: the last copy of the base motion ends at t_m
        assert!(p.unit_state(3.0 - 0.1).1 > 0.0);
    }

    #[test]
    fn shaping_suppresses_sdof_residual_vibration() {
        // Trapezoid t_m = 3 s, t_a = 0.5, t_d = 0.7; mode at 0.6 Hz, where the unshaped
        // trapezoid leaves ~4.6 % of the travel as residual amplitude.
        for &z in &[0.0, 0.05] {
            let f = 0.6;
            let plain = Trapezoidal::new(3.0, 0.5, 0.7).unwrap();
            let r0 = sdof_residual(&plain, f, z);
            for shaper in [Shaper::zv(f, z).unwrap(), Shaper::zvd(f, z).unwrap()] {
                let p = Shaped::new(3.0, trap(), shaper).unwrap();
                let r = sdof_residual(&p, f, z);
                // Exact cancellation in theory; the RK4 error bound is ~1e-10 here.
                assert!(r < 1e-8, "ζ {z}: shaped residual {r}");
                assert!(r < 1e-5 * r0, "ζ {z}: shaped {r} vs unshaped {r0}");
            }
            assert!(r0 > 1e-2, "unshaped residual {r0} should be sizeable");
            // EI: residual = V_tol × (residual of its base trapezoid), far below unshaped.
            let ei = Shaper::ei(f, z, 0.05).unwrap();
            let base = Trapezoidal::new(3.0 - ei.duration(), 0.5, 0.7).unwrap();
            let p = Shaped::new(3.0, trap(), ei).unwrap();
            let r = sdof_residual(&p, f, z);
            let rb = sdof_residual(&base, f, z);
            assert!((r - 0.05 * rb).abs() < 1e-8, "EI {r} vs 0.05·{rb}");
        }
    }

    #[test]
    fn residual_factorizes_over_frequency() {
        // Residual of shaped = |shaper V(f)| × residual of its base, at any mode.
        let s = Shaper::zv(1.3, 0.0).unwrap();
        let p = Shaped::new(3.0, trap(), s.clone()).unwrap();
        for &f in &[0.9, 1.7, 2.4] {
            let r = sdof_residual(&p, f, 0.0);
            let rb = sdof_residual(p.base(), f, 0.0);
            assert!((r - s.residual_vibration(f, 0.0) * rb).abs() < 1e-8);
        }
    }

    #[test]
    fn errors() {
        let s = Shaper::zv(0.2, 0.0).unwrap(); // t_last = 2.5 s
        let e = Shaped::new(2.5, trap(), s.clone()).unwrap_err();
        assert!(matches!(e, ProfileError::ShaperTooLong { .. }), "{e}");
        let e = Shaped::new(2.6, trap(), s.clone()).unwrap_err();
        assert!(matches!(e, ProfileError::InvalidBase { .. }), "{e}");
        assert!(e.to_string().contains("accel_time + decel_time"), "{e}");
        assert!(Shaped::new(f64::NAN, trap(), s).is_err());
    }

    #[test]
    fn from_base_adds_the_shaper_duration() {
        let s = Shaper::zv(1.0, 0.0).unwrap();
        let p = Shaped::from_base(Arc::new(Cycloidal::new(2.0).unwrap()), s);
        assert_eq!(p.move_time(), 2.5);
        check_unit_motion(&p, 4.0 * PI * PI / 8.0, 8.0 * PI.powi(3) / 16.0);
    }
}
