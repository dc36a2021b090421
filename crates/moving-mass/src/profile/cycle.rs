//! A cycle of moves (`[[moves]]`): several rest-to-rest moves one after the other, each followed
//! by a dwell at rest, as one [`Motion`] (out and back, pick and place).
//!
//! Leg k departs at τ_k from the previous arrival point x_{k−1} (x_{−1} = `load.start`) and
//! runs its own rest-to-rest motion s_k(t) from x_{k−1} to x_k in t_{m,k}; it arrives at
//! α_k = τ_k + t_{m,k} and dwells at rest until the next departure τ_{k+1} = α_k + w_k
//! (w_k the dwell):
//!
//! s(t) = s_k(t − τ_k) for τ_k ≤ t < τ_{k+1},   τ_0 = 0,
//!
//! so the cycle is at rest at every arrival and departure, continuous in position and
//! velocity, and a move may go backwards (x_k < x_{k−1}: its velocity is negative). The
//! beam is one continuous run: the vibration one move leaves carries into the next.
//!
//! The cycle's move time ([`Motion::move_time`]) is the last arrival α_{n−1}; the last
//! dwell w_{n−1} is the residual time. Its breakpoints are every leg's breakpoints shifted by
//! τ_k plus every arrival and departure. As a [`UnitMotion`] the cycle is scaled by the first
//! leg's signed distance D_0 = x_0 − x_{−1} (≠ 0): u(t) = (s(t) − x_{−1})/D_0, which is not 1
//! at the end when the cycle returns ([`Motion::travel`] gives D_0).

use std::sync::Arc;

use super::{Kinematics, Motion, ProfileError, Segment, UnitMotion};

/// One leg of a cycle: a rest-to-rest move and the dwell after it.
#[derive(Clone, Debug)]
pub struct Leg {
    motion: Motion,
    departure: f64,
    dwell: f64,
}

impl Leg {
    /// The move itself (its own time starts at 0 at the departure).
    pub fn motion(&self) -> &Motion {
        &self.motion
    }
    /// τ_k, the departure time, s.
    pub fn departure(&self) -> f64 {
        self.departure
    }
    /// α_k = τ_k + t_{m,k}, the arrival time, s.
    pub fn arrival(&self) -> f64 {
        self.departure + self.motion.move_time()
    }
    /// w_k, the dwell at rest after the arrival, s.
    pub fn dwell(&self) -> f64 {
        self.dwell
    }
    /// x_{k−1}, where the leg starts, m from A.
    pub fn from(&self) -> f64 {
        self.motion.start()
    }
    /// x_k, where the leg arrives, m from A.
    pub fn to(&self) -> f64 {
        self.motion.stop()
    }
}

/// A sequence of rest-to-rest moves with dwells (module docs).
#[derive(Clone, Debug)]
pub struct Cycle {
    legs: Vec<Leg>,
    departures: Vec<f64>,
    scale: f64,
}

impl Cycle {
    /// The cycle of these moves, each with its dwell (s, finite, ≥ 0). Every move must start
    /// where the previous one stops, must not itself be a cycle and must travel (stop ≠ start).
    pub fn new(moves: Vec<(Motion, f64)>) -> Result<Self, ProfileError> {
        if moves.is_empty() {
            return Err(ProfileError::OutOfRange {
                name: "moves",
                allowed: "at least one move".into(),
                value: 0.0,
            });
        }
        let mut legs: Vec<Leg> = Vec::with_capacity(moves.len());
        let mut departure = 0.0;
        for (k, (motion, dwell)) in moves.into_iter().enumerate() {
            let bad = |allowed: String, value: f64| ProfileError::OutOfRange {
                name: "moves",
                allowed: format!("move {k}: {allowed}"),
                value,
            };
            if motion.as_cycle().is_some() {
                return Err(bad("a single move, not a cycle".into(), k as f64));
            }
            if motion.stop() == motion.start() {
                return Err(bad("a move that travels (to ≠ from)".into(), motion.stop()));
            }
            if let Some(prev) = legs.last() {
                if motion.start() != prev.to() {
                    return Err(bad(
                        format!("starting where the previous move stops, {} m", prev.to()),
                        motion.start(),
                    ));
                }
            }
            if !(dwell.is_finite() && dwell >= 0.0) {
                return Err(bad("a dwell that is finite and >= 0 s".into(), dwell));
            }
            let next = departure + motion.move_time() + dwell;
            legs.push(Leg {
                motion,
                departure,
                dwell,
            });
            departure = next;
        }
        let scale = legs[0].to() - legs[0].from();
        let departures = legs.iter().map(|l| l.departure).collect();
        Ok(Self {
            legs,
            departures,
            scale,
        })
    }

    /// The legs, in order.
    pub fn legs(&self) -> &[Leg] {
        &self.legs
    }

    /// The arrival times α_k, s.
    pub fn arrivals(&self) -> Vec<f64> {
        self.legs.iter().map(Leg::arrival).collect()
    }

    /// The last arrival plus its dwell, s: the whole cycle's time.
    pub fn cycle_time(&self) -> f64 {
        let last = self.legs.last().expect("a cycle has a leg");
        last.arrival() + last.dwell
    }

    /// The least and greatest position the cycle stops at (its start included), m. Each leg
    /// is a rest-to-rest move that does not overshoot, so the cycle stays within them.
    pub fn extent(&self) -> (f64, f64) {
        self.legs
            .iter()
            .fold((self.legs[0].from(), self.legs[0].from()), |(lo, hi), l| {
                (lo.min(l.to()), hi.max(l.to()))
            })
    }

    /// D_0, the first leg's signed distance, m: the scale of the cycle as a unit motion.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The leg running (or dwelling) at time t: the last whose departure is at or before t
    /// (the first for t < 0).
    fn leg_at(&self, t: f64) -> &Leg {
        let k = self.departures.partition_point(|&d| d <= t);
        &self.legs[k.saturating_sub(1)]
    }

    /// s(t), ṡ(t), s̈(t) at time t (s): the running leg's motion at t − τ_k.
    pub fn at(&self, t: f64) -> Kinematics {
        let leg = self.leg_at(t);
        leg.motion.at(t - leg.departure)
    }

    /// s⃛(t), m/s³ (the right-hand value where it jumps).
    pub fn jerk(&self, t: f64) -> f64 {
        let leg = self.leg_at(t);
        leg.motion.jerk(t - leg.departure)
    }

    /// The constant-jerk segments of the whole cycle up to its last arrival (physical units,
    /// positions from A), where every move has them: each move's shifted to its departure,
    /// and a zero-jerk segment at rest for each dwell between two moves.
    pub fn segments(&self) -> Option<Vec<Segment>> {
        let mut out = Vec::new();
        let last = self.legs.len() - 1;
        for (k, leg) in self.legs.iter().enumerate() {
            out.extend(leg.motion.segments()?.into_iter().map(|s| Segment {
                start_s: s.start_s + leg.departure,
                ..s
            }));
            if k < last && leg.dwell > 0.0 {
                out.push(Segment {
                    start_s: leg.arrival(),
                    duration_s: leg.dwell,
                    jerk_m_s3: 0.0,
                    position_m: leg.to(),
                    velocity_m_s: 0.0,
                    acceleration_m_s2: 0.0,
                });
            }
        }
        Some(out)
    }

    /// The cycle as one [`Motion`] from the first leg's start to the last leg's stop.
    pub fn into_motion(self) -> Motion {
        Motion::cycle(Arc::new(self))
    }
}

impl UnitMotion for Cycle {
    fn move_time(&self) -> f64 {
        self.legs.last().expect("a cycle has a leg").arrival()
    }

    fn unit_state(&self, t: f64) -> (f64, f64, f64) {
        let k = self.at(t);
        let start = self.legs[0].from();
        (
            (k.position - start) / self.scale,
            k.velocity / self.scale,
            k.acceleration / self.scale,
        )
    }

    fn breakpoints(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for leg in &self.legs {
            out.extend(
                leg.motion
                    .shape()
                    .breakpoints()
                    .into_iter()
                    .map(|b| leg.departure + b),
            );
            out.push(leg.departure);
            out.push(leg.arrival());
            out.push(leg.arrival() + leg.dwell);
        }
        let end = self.move_time();
        out.retain(|&b| b <= end);
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }

    fn unit_jerk(&self, t: f64) -> f64 {
        self.jerk(t) / self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::Trapezoidal;

    fn trapezoid(from: f64, to: f64, tm: f64, ta: f64, td: f64) -> Motion {
        Motion::new(
            from,
            to,
            Arc::new(Trapezoidal {
                move_time: tm,
                accel_time: ta,
                decel_time: td,
            }),
        )
    }

    #[test]
    fn legs_follow_each_other_and_refuse_gaps() {
        let c = Cycle::new(vec![
            (trapezoid(1.0, 4.0, 2.0, 0.5, 0.5), 1.0),
            (trapezoid(4.0, 1.0, 3.0, 1.0, 1.0), 0.5),
        ])
        .unwrap();
        assert_eq!(c.arrivals(), vec![2.0, 6.0]);
        assert_eq!(c.cycle_time(), 6.5);
        assert_eq!(c.move_time(), 6.0);
        // At rest at 4 m during the dwell, going back with a negative velocity after it.
        assert_eq!(c.at(2.5).position, 4.0);
        assert_eq!(c.at(2.5).velocity, 0.0);
        assert!(c.at(4.5).velocity < 0.0);
        assert_eq!(c.at(7.0).position, 1.0);
        assert_eq!(
            c.breakpoints(),
            vec![0.0, 0.5, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0]
        );
        // Segments: three per trapezoid, the dwell between them at rest, shifted in time.
        let segs = c.segments().unwrap();
        let starts: Vec<(f64, f64, f64)> = segs
            .iter()
            .map(|s| (s.start_s, s.duration_s, s.position_m))
            .collect();
        let want = [
            (0.0, 0.5, 1.0),
            (0.5, 1.0, 1.5),
            (1.5, 0.5, 3.5),
            (2.0, 1.0, 4.0),
            (3.0, 1.0, 4.0),
            (4.0, 1.0, 3.25),
            (5.0, 1.0, 1.75),
        ];
        assert_eq!(starts.len(), want.len());
        for (g, w) in starts.iter().zip(&want) {
            let close = (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12;
            assert!(close && (g.2 - w.2).abs() < 1e-12, "{g:?} vs {w:?}");
        }
        assert!(segs[4].velocity_m_s == 0.0 && segs[4].acceleration_m_s2 < 0.0);
        let e = Cycle::new(vec![
            (trapezoid(1.0, 4.0, 2.0, 0.5, 0.5), 1.0),
            (trapezoid(3.0, 1.0, 3.0, 1.0, 1.0), 0.5),
        ])
        .unwrap_err();
        assert!(e.to_string().contains("move 1"), "{e}");
    }
}
