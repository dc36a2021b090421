//! A rest-to-rest move whose acceleration and deceleration phases are shaped apart.
//!
//! A move with a cruise splits into its phases: ü_b = ü_acc + ü_dec, the acceleration phase on
//! [0, t₁] (raising u̇ from 0 to the cruise rate w) and the deceleration phase on [t₂, T]
//! (lowering it from w to 0), with ü_b = 0 and u̇_b = w on [t₁, t₂] (t₁ = t₂ when the move
//! only touches its peak velocity). Each phase is convolved with its own input shaper,
//! {(t_i, A_i)} for the acceleration and {(s_k, B_k)} for the deceleration (Σ A_i = Σ B_k = 1),
//! and the deceleration is moved by δ so that the travel is unchanged:
//!
//! ü(t) = Σ A_i ü_acc(t − t_i) + Σ B_k ü_dec(t − δ − s_k), δ = c_a − c_d,
//!
//! where c_a = Σ A_i t_i and c_d = Σ B_k s_k are the shapers' centroids (s). The travel of a
//! rest-to-rest move is −∫ t ü dt; shaping a phase of velocity change Δv moves that integral by
//! −Δv c, so the acceleration's shaper shortens the travel by w c_a and the deceleration's
//! lengthens it by w c_d, which the shift δ (a travel change of w δ) cancels. The move ends at
//! t_m = T + δ + s_last; the shapers' impulses are positive, so the peak velocity is w's and
//! the peak |ü| and |u'''| are no larger than the base's: a time-optimal base stays within the
//! drive limits it was planned for.
//!
//! Why: a shaper convolved with the whole move (`kind = "shaped"`) is designed at one
//! frequency and delays every part of the move by t_last. The structure's frequency moves with
//! the load, and the vibration a phase excites is what remains of it at the stop: shaping the
//! deceleration at the frequency with the load at the stop, and the acceleration at the one
//! with the load at the start (or not at all where that vibration has decayed by the stop),
//! cancels each where it is excited, for a delay of s_last − c_d + c_a. For ZV shapers of
//! periods T_a and T_d that is T_a/4 + T_d/4 (T_d/4 with the acceleration unshaped), against
//! T_d/2 for the whole move shaped at the stop. Cf. Singer & Seering, *Preshaping command
//! inputs to reduce system vibration*, J. Dyn. Sys. Meas. Control 112 (1990), for the
//! shapers; the phase split is this module's.
//!
//! The acceleration's last copy must end before the deceleration's first copy begins
//! (t₂ + δ ≥ t₁ + t_last), so the cruise is kept and u̇ ≥ 0 throughout.

use std::sync::Arc;

use super::error::ProfileError;
use super::{Segment, Shaper, UnitMotion};

/// A unit motion with its acceleration and deceleration phases shaped apart (module docs).
#[derive(Clone, Debug)]
pub struct PhaseShaped {
    base: Arc<dyn UnitMotion>,
    /// t₁ and t₂ of the base, s.
    cruise: (f64, f64),
    /// u_b(t₁) and u_b(t₂).
    at_cruise: (f64, f64),
    /// The cruise rate w, 1/s.
    rate: f64,
    accel: Shaper,
    decel: Shaper,
    /// δ = c_a − c_d, s.
    shift: f64,
    move_time: f64,
}

impl PhaseShaped {
    /// Shapes the phases of `base`, which cruises at a constant rate on `[t1, t2]` (s, with
    /// ü_b = 0 there): the acceleration with `accel`, the deceleration with `decel`.
    /// [`ProfileError::PhasesOverlap`] if the shaped phases would overlap (the cruise is
    /// shorter than the delay they need).
    pub fn new(
        base: Arc<dyn UnitMotion>,
        (t1, t2): (f64, f64),
        accel: Shaper,
        decel: Shaper,
    ) -> Result<Self, ProfileError> {
        let (shift, needed) = Self::timing(&accel, &decel);
        if t2 - t1 < needed * (1.0 - 1e-12) {
            return Err(ProfileError::PhasesOverlap {
                cruise: t2 - t1,
                needed,
            });
        }
        let (u1, w, _) = base.unit_state(t1);
        let (u2, _, _) = base.unit_state(t2);
        let move_time = base.move_time() + shift + decel.duration();
        Ok(Self {
            base,
            cruise: (t1, t2),
            at_cruise: (u1, u2),
            rate: w,
            accel,
            decel,
            shift,
            move_time,
        })
    }

    /// (δ, the least cruise) of shaping the phases with `accel` and `decel`, s: the
    /// deceleration's copies move by δ = c_a − c_d, the move lasts δ + t_last,d longer than
    /// its base, and its base must cruise for at least t_last,a − δ.
    pub fn timing(accel: &Shaper, decel: &Shaper) -> (f64, f64) {
        let centroid = |s: &Shaper| s.impulses().iter().map(|&(t, a)| t * a).sum::<f64>();
        let shift = centroid(accel) - centroid(decel);
        (shift, accel.duration() - shift)
    }

    /// The base motion.
    pub fn base(&self) -> &dyn UnitMotion {
        self.base.as_ref()
    }

    /// The acceleration's shaper.
    pub fn accel_shaper(&self) -> &Shaper {
        &self.accel
    }

    /// The deceleration's shaper.
    pub fn decel_shaper(&self) -> &Shaper {
        &self.decel
    }

    /// The time the deceleration's copies are moved by, δ = c_a − c_d, s.
    pub fn shift(&self) -> f64 {
        self.shift
    }

    /// The acceleration phase alone at base time τ: (u, u̇, ü), cruising at w after t₁.
    fn accel_phase(&self, tau: f64) -> (f64, f64, f64) {
        let (t1, _) = self.cruise;
        if tau < 0.0 {
            (0.0, 0.0, 0.0)
        } else if tau <= t1 {
            self.base.unit_state(tau)
        } else {
            (self.at_cruise.0 + self.rate * (tau - t1), self.rate, 0.0)
        }
    }

    /// The deceleration phase alone at base time τ: (u, u̇, ü) relative to the cruise
    /// (0 before t₂, −w after T).
    fn decel_phase(&self, tau: f64) -> (f64, f64, f64) {
        let (_, t2) = self.cruise;
        let (w, u2) = (self.rate, self.at_cruise.1);
        if tau < t2 {
            return (0.0, 0.0, 0.0);
        }
        let t = self.base.move_time();
        if tau <= t {
            let (u, v, a) = self.base.unit_state(tau);
            (u - u2 - w * (tau - t2), v - w, a)
        } else {
            (1.0 - u2 - w * (tau - t2), -w, 0.0)
        }
    }

    /// The copies of both phases: (impulse time or shift, amplitude, is the acceleration).
    fn copies(&self) -> impl Iterator<Item = (f64, f64, bool)> + '_ {
        let acc = self.accel.impulses().iter().map(|&(t, a)| (t, a, true));
        let dec = self
            .decel
            .impulses()
            .iter()
            .map(|&(s, b)| (self.shift + s, b, false));
        acc.chain(dec)
    }
}

impl UnitMotion for PhaseShaped {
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
        self.copies().fold((0.0, 0.0, 0.0), |s, (ti, a, acc)| {
            let (u, v, ac) = if acc {
                self.accel_phase(t - ti)
            } else {
                self.decel_phase(t - ti)
            };
            (s.0 + a * u, s.1 + a * v, s.2 + a * ac)
        })
    }

    /// Σ A_i u'''_acc(t − t_i) + Σ B_k u'''_dec(t − δ − s_k).
    fn unit_jerk(&self, t: f64) -> f64 {
        if t < 0.0 || t >= self.move_time {
            return 0.0;
        }
        let (t1, t2) = self.cruise;
        let tb = self.base.move_time();
        self.copies()
            .map(|(ti, a, acc)| {
                let tau = t - ti;
                let inside = if acc {
                    (0.0..t1).contains(&tau)
                } else {
                    (t2..tb).contains(&tau)
                };
                if inside {
                    a * self.base.unit_jerk(tau)
                } else {
                    0.0
                }
            })
            .sum()
    }

    fn breakpoints(&self) -> Vec<f64> {
        let (t1, t2) = self.cruise;
        let base = self.base.breakpoints();
        let mut v: Vec<f64> = self
            .copies()
            .flat_map(|(ti, _, acc)| {
                let phase: Vec<f64> = if acc {
                    base.iter()
                        .copied()
                        .filter(|&b| b <= t1)
                        .chain([t1])
                        .collect()
                } else {
                    base.iter()
                        .copied()
                        .filter(|&b| b >= t2)
                        .chain([t2])
                        .collect()
                };
                phase.into_iter().map(move |b| ti + b)
            })
            .filter(|&t| (0.0..=self.move_time).contains(&t))
            .collect();
        v.push(self.move_time);
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// Piecewise cubic when its base is.
    fn segments(&self) -> Option<Vec<Segment>> {
        self.base.segments()?;
        Some(super::drive::piecewise_cubic_segments(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::testing::{check_unit_motion, sdof_residual};
    use crate::profile::{DriveLimits, Limits};

    /// A jerk-limited time-optimal move with a long cruise: D = 5 m, V = 1 m/s, A = 0.5 m/s²,
    /// J = 5 m/s³ (phases of 2.1 s, cruise 2.9 s, T = 7.1 s).
    fn base() -> Limits {
        let l = DriveLimits {
            max_velocity: 1.0,
            max_acceleration: 0.5,
            max_deceleration: 0.5,
            max_jerk: Some(5.0),
        };
        Limits::new(5.0, l).unwrap()
    }

    fn phased(accel: Shaper, decel: Shaper) -> PhaseShaped {
        let b = base();
        let c = b.cruise();
        PhaseShaped::new(Arc::new(b), c, accel, decel).unwrap()
    }

    #[test]
    fn phase_shaped_moves_are_valid_unit_motions() {
        let j = 5.0 / 5.0; // J/D, 1/s³
        for (a, d) in [
            (Shaper::identity(), Shaper::zv(2.0, 0.0).unwrap()),
            (
                Shaper::zv(3.0, 0.02).unwrap(),
                Shaper::zvd(2.0, 0.01).unwrap(),
            ),
            (
                Shaper::ei(1.5, 0.0, 0.05).unwrap(),
                Shaper::ei(2.5, 0.03, 0.05).unwrap(),
            ),
        ] {
            let p = phased(a, d);
            check_unit_motion(&p, j, 0.0);
            // The shapers' impulses are positive: no larger jerk, acceleration or speed than
            // the base's.
            let (v, acc) = crate::profile::peak_velocity_and_acceleration(&p, 20_001);
            assert!(v <= 1.0 / 5.0 * (1.0 + 1e-12), "peak u̇ {v}");
            assert!(acc <= 0.5 / 5.0 * (1.0 + 1e-9), "peak ü {acc}");
        }
    }

    #[test]
    fn move_time_grows_by_the_shapers_delay() {
        // ZV at T_d = 0.5 s on the deceleration only: T_d/4 longer. With ZV at T_a = 0.25 s
        // on the acceleration too: T_a/4 + T_d/4.
        let t = base().move_time();
        let p = phased(Shaper::identity(), Shaper::zv(2.0, 0.0).unwrap());
        assert!(
            (p.move_time() - (t + 0.125)).abs() < 1e-14,
            "{}",
            p.move_time()
        );
        let p = phased(Shaper::zv(4.0, 0.0).unwrap(), Shaper::zv(2.0, 0.0).unwrap());
        assert!((p.move_time() - (t + 0.0625 + 0.125)).abs() < 1e-14);
        // Identity shapers give the base back exactly.
        let p = phased(Shaper::identity(), Shaper::identity());
        let b = base();
        assert_eq!(p.move_time(), b.move_time());
        for k in 0..=700 {
            let t = 0.01 * k as f64;
            let (u, v, a) = p.unit_state(t);
            let (ub, vb, ab) = b.unit_state(t);
            assert!((u - ub).abs() < 1e-15 && (v - vb).abs() < 1e-15 && (a - ab).abs() < 1e-15);
        }
    }

    #[test]
    fn each_phase_is_cancelled_at_its_own_frequency() {
        // The residual of the base move at a mode is the sum of what its two phases leave:
        // both shaped at the mode leave nothing, one alone (or one at another frequency)
        // leaves the other's part.
        // (Not at 2 Hz: the base's phases last 2 s between their ramps' centres, a whole
        // number of periods, and leave nothing there.)
        for &(f, z) in &[(2.3, 0.0), (1.7, 0.02)] {
            let r0 = sdof_residual(&base(), f, z);
            assert!(r0 > 1e-3, "the base move leaves {r0}");
            let both = phased(Shaper::zv(f, z).unwrap(), Shaper::zv(f, z).unwrap());
            let r = sdof_residual(&both, f, z);
            // Exact cancellation in theory; the RK4 error bound is ~1e-10 here.
            assert!(r < 1e-8, "f {f}: both phases shaped leave {r} (base {r0})");
            // A shaper on one phase only leaves the other phase's part: not zero.
            let dec = phased(Shaper::identity(), Shaper::zv(f, z).unwrap());
            assert!(sdof_residual(&dec, f, z) > 1e-2 * r0);
            // Shaping the acceleration at another frequency does not cancel it at f.
            let off = phased(Shaper::zv(1.3 * f, z).unwrap(), Shaper::zv(f, z).unwrap());
            assert!(sdof_residual(&off, f, z) > 1e-2 * r0);
        }
    }

    #[test]
    fn too_short_a_cruise_is_refused() {
        // A 0.5 s cruise cannot hold a ZV acceleration at 0.4 Hz: t_last = 1.25 s, δ = 0.625 s,
        // so the cruise must last t_last − δ = 0.625 s (at 0.5 Hz it would need exactly 0.5 s).
        let l = DriveLimits {
            max_velocity: 1.0,
            max_acceleration: 0.5,
            max_deceleration: 0.5,
            max_jerk: Some(5.0),
        };
        let b = Limits::new(2.6, l).unwrap();
        let c = b.cruise();
        assert!((c.1 - c.0 - 0.5).abs() < 1e-12, "{c:?}");
        let e = PhaseShaped::new(
            Arc::new(b),
            c,
            Shaper::zv(0.4, 0.0).unwrap(),
            Shaper::identity(),
        )
        .unwrap_err();
        assert!(matches!(e, ProfileError::PhasesOverlap { .. }), "{e}");
    }
}
