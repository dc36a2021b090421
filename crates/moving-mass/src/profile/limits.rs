//! The time-optimal rest-to-rest move under drive limits (`profile.kind = "limits"`).
//!
//! Given the travel D = |stop − start| > 0 (m), a velocity limit V (m/s), an acceleration limit
//! A and a deceleration limit B (m/s², B = A unless given) and optionally a jerk limit J (m/s³),
//! the shortest move from rest to rest is bang-bang in the highest limited derivative: the
//! classical seven-segment profile (jerk +J, 0, −J; cruise; −J, 0, +J) with a jerk limit, or
//! the three-segment trapezoid (accelerate at A, cruise, decelerate at B) without one
//! (e.g. Biagiotti & Melchiorri, *Trajectory Planning for Automatic Machines and Robots*,
//! Springer 2008, §3.4; the same structure as Ruckig's rest-to-rest case). Segments a short
//! move cannot reach are dropped (zero duration).
//!
//! # Closed form
//!
//! One phase from rest to a velocity v with acceleration limit a (jerk J):
//! - without jerk: duration T(v) = v/a;
//! - with jerk, a reached (v ≥ a²/J): ramp t_j = a/J, constant-acceleration t_c = v/a − a/J,
//!   ramp t_j; T(v) = v/a + a/J;
//! - with jerk, a not reached (v < a²/J): a triangular pulse of peak √(vJ), t_j = √(v/J),
//!   t_c = 0; T(v) = 2√(v/J).
//!
//! Each phase's acceleration is symmetric in time, so its distance is v T(v)/2. With
//! S(v) = v (T_A(v) + T_B(v))/2 (both phases, no cruise), strictly increasing in v:
//! - S(V) ≤ D: the peak velocity is V, cruise for (D − S(V))/V;
//! - otherwise the peak velocity v < V solves S(v) = D, no cruise:
//!   - no jerk: v = √(2D AB/(A + B));
//!   - neither a limit reached (S(min(A,B)²/J) ≥ D): 2 v^{3/2}/√J = D, v = (D√J/2)^{2/3};
//!   - both reached (S(max(A,B)²/J) ≤ D): v²(1/A + 1/B)/2 + v (A + B)/(2J) = D, a quadratic,
//!     v = 2D/(b + √(b² + 4cD)) with c = (1/A + 1/B)/2, b = (A + B)/(2J);
//!   - only the smaller limit m = min(A, B) reached: v(v/m + m/J)/2 + v√(v/J) = D, a quartic
//!     in √v with a single root in the bracket [m²/J, max(A,B)²/J], solved by bisection to
//!     the last bit.
//!
//! The move time t_m = T_A(v) + T_B(v) + cruise is derived (the summary's `move_time_s`).
//!
//! The state is evaluated segment by segment from its exact start state (position, velocity,
//! acceleration, all accumulated by the cubic's exact Taylor terms), and from t_m on it is at
//! rest at the stop exactly.

use super::UnitMotion;
use super::error::{ProfileError, require};

/// One constant-jerk segment of a move (physical units, travel in the positive direction).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Segment {
    /// Its start time, s.
    pub start_s: f64,
    /// Its duration, s (> 0).
    pub duration_s: f64,
    /// The jerk within it, m/s³.
    pub jerk_m_s3: f64,
    /// Distance covered at its start, m.
    pub position_m: f64,
    /// Velocity at its start, m/s.
    pub velocity_m_s: f64,
    /// Acceleration at its start (just after the start, where a trapezoid jumps), m/s².
    pub acceleration_m_s2: f64,
}

impl Segment {
    /// (distance, velocity, acceleration) a time `tau` ∈ [0, duration] into the segment.
    fn state(&self, tau: f64) -> (f64, f64, f64) {
        let (p, v, a, j) = (
            self.position_m,
            self.velocity_m_s,
            self.acceleration_m_s2,
            self.jerk_m_s3,
        );
        (
            p + tau * (v + tau * (a / 2.0 + tau * j / 6.0)),
            v + tau * (a + tau * j / 2.0),
            a + tau * j,
        )
    }
}

/// Drive limits of a time-optimal move (all > 0 and finite): `max_velocity` V (m/s),
/// `max_acceleration` A and `max_deceleration` B (m/s²), `max_jerk` J (m/s³, `None`: no
/// jerk limit, the acceleration may jump).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveLimits {
    /// V, m/s.
    pub max_velocity: f64,
    /// A, m/s².
    pub max_acceleration: f64,
    /// B, m/s² (equal to A when not given).
    pub max_deceleration: f64,
    /// J, m/s³, if the drive limits it.
    #[serde(default)]
    pub max_jerk: Option<f64>,
}

/// The time-optimal rest-to-rest move of travel D under [`DriveLimits`] (module docs), as a
/// unit motion u = s/D.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    limits: DriveLimits,
    distance: f64,
    segments: Vec<Segment>,
    move_time: f64,
    peak_velocity: f64,
}

/// (ramp, constant, ramp) durations (s) and the peak acceleration of one phase from rest to `v`
/// with limit `a` and jerk `j` (module docs); without jerk, one constant segment.
fn phase(v: f64, a: f64, j: Option<f64>) -> (f64, f64, f64) {
    match j {
        None => (0.0, v / a, a),
        Some(j) if v * j >= a * a => (a / j, v / a - a / j, a),
        Some(j) => {
            let tj = (v / j).sqrt();
            (tj, 0.0, tj * j)
        }
    }
}

/// Duration of one phase, s.
fn phase_time(v: f64, a: f64, j: Option<f64>) -> f64 {
    let (tj, tc, _) = phase(v, a, j);
    2.0 * tj + tc
}

impl Limits {
    /// The time-optimal move of travel `distance` (m, finite, > 0) under `limits` (each finite
    /// and > 0).
    pub fn new(distance: f64, limits: DriveLimits) -> Result<Self, ProfileError> {
        require(
            distance.is_finite() && distance > 0.0,
            "distance",
            distance,
            || "finite and > 0 m".into(),
        )?;
        let positive = |name, v: f64| {
            require(v.is_finite() && v > 0.0, name, v, || {
                "finite and > 0".into()
            })
        };
        positive("max_velocity", limits.max_velocity)?;
        positive("max_acceleration", limits.max_acceleration)?;
        positive("max_deceleration", limits.max_deceleration)?;
        if let Some(j) = limits.max_jerk {
            positive("max_jerk", j)?;
        }
        let v = peak_velocity(distance, &limits);
        let segments = segments(distance, v, &limits);
        let move_time = segments.last().map_or(0.0, |s| s.start_s + s.duration_s);
        Ok(Self {
            limits,
            distance,
            segments,
            move_time,
            peak_velocity: v,
        })
    }

    /// The time-optimal move of travel `distance` (m) under `limits` with the velocity limit
    /// lowered so that it lasts `move_time` s: None when even the full limits need longer.
    /// The move time is non-increasing in V (and at least D/V), so the lowered V is found by
    /// bisection on [D/t_m, V], to a move time within 1e-13 relative of `move_time` (from
    /// above: the result never lasts less).
    pub fn lasting(
        distance: f64,
        limits: DriveLimits,
        move_time: f64,
    ) -> Result<Option<Self>, ProfileError> {
        let full = Self::new(distance, limits)?;
        if full.move_time > move_time {
            return Ok(None);
        }
        if full.move_time == move_time {
            return Ok(Some(full));
        }
        let at = |v: f64| {
            Self::new(
                distance,
                DriveLimits {
                    max_velocity: v,
                    ..limits
                },
            )
        };
        // Below the time-optimal move's own peak velocity; `lo` lasts at least t_m.
        let (mut lo, mut hi) = (distance / move_time, full.peak_velocity);
        if lo >= hi {
            return Ok(Some(full));
        }
        let mut best = at(lo)?;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let m = at(mid)?;
            if m.move_time >= move_time {
                lo = mid;
                best = m;
            } else {
                hi = mid;
            }
            if best.move_time - move_time <= 1e-13 * move_time {
                break;
            }
        }
        Ok(Some(best))
    }

    /// The limits it was planned for.
    pub fn limits(&self) -> &DriveLimits {
        &self.limits
    }

    /// The travel D, m.
    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// The peak (cruise) velocity reached, m/s (≤ V).
    pub fn peak_velocity(&self) -> f64 {
        self.peak_velocity
    }

    /// The constant-jerk segments in time order (zero-duration ones dropped).
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }
}

/// The peak velocity: V if the move can reach it, else the root of S(v) = D (module docs).
fn peak_velocity(d: f64, l: &DriveLimits) -> f64 {
    let (a, b, j) = (l.max_acceleration, l.max_deceleration, l.max_jerk);
    let s = |v: f64| 0.5 * v * (phase_time(v, a, j) + phase_time(v, b, j));
    if s(l.max_velocity) <= d {
        return l.max_velocity;
    }
    let Some(j) = j else {
        return (2.0 * d * a * b / (a + b)).sqrt();
    };
    let (lo, hi) = (a.min(b), a.max(b));
    let (v_lo, v_hi) = (lo * lo / j, hi * hi / j);
    if s(v_lo) >= d {
        return (0.5 * d * j.sqrt()).powf(2.0 / 3.0);
    }
    if s(v_hi) <= d {
        let c = 0.5 * (1.0 / a + 1.0 / b);
        let bq = 0.5 * (a + b) / j;
        return 2.0 * d / (bq + (bq * bq + 4.0 * c * d).sqrt());
    }
    // One limit reached: S is continuous and increasing on [v_lo, v_hi]; bisect to the last bit.
    let (mut x0, mut x1) = (v_lo, v_hi);
    loop {
        let mid = 0.5 * (x0 + x1);
        if mid <= x0 || mid >= x1 {
            return mid;
        }
        if s(mid) < d {
            x0 = mid;
        } else {
            x1 = mid;
        }
    }
}

/// The segments of the move with peak velocity `v`, start states accumulated exactly.
fn segments(d: f64, v: f64, l: &DriveLimits) -> Vec<Segment> {
    let (a, b, j) = (l.max_acceleration, l.max_deceleration, l.max_jerk);
    let (tja, tca, pa) = phase(v, a, j);
    let (tjb, tcb, pb) = phase(v, b, j);
    let (ta, tb) = (2.0 * tja + tca, 2.0 * tjb + tcb);
    let cruise = ((d - 0.5 * v * (ta + tb)) / v).max(0.0);
    // (duration, jerk, acceleration set at the start: Some for the jumps of a trapezoid).
    let plan: Vec<(f64, f64, Option<f64>)> = match j {
        Some(j) => vec![
            (tja, j, None),
            (tca, 0.0, None),
            (tja, -j, None),
            (cruise, 0.0, None),
            (tjb, -j, None),
            (tcb, 0.0, None),
            (tjb, j, None),
        ],
        None => vec![
            (tca, 0.0, Some(pa)),
            (cruise, 0.0, Some(0.0)),
            (tcb, 0.0, Some(-pb)),
        ],
    };
    let mut out: Vec<Segment> = Vec::with_capacity(plan.len());
    let (mut t, mut p, mut vel, mut acc) = (0.0, 0.0, 0.0, 0.0);
    for (dur, jerk, set) in plan {
        if dur <= 0.0 {
            continue;
        }
        if let Some(a0) = set {
            acc = a0;
        }
        let seg = Segment {
            start_s: t,
            duration_s: dur,
            jerk_m_s3: jerk,
            position_m: p,
            velocity_m_s: vel,
            acceleration_m_s2: acc,
        };
        (p, vel, acc) = seg.state(dur);
        t += dur;
        out.push(seg);
    }
    out
}

impl Limits {
    /// The same move as a shaped profile's base, where one exists: without a jerk limit the
    /// trapezoid (t_a, t_d) = (v/A, v/B); with one, the s-curve (t_a, t_d, t_j) when both
    /// phases have the same ramp t_j (A = B, or neither limit reached). Times in s; the move
    /// time of that base is [`UnitMotion::move_time`].
    pub fn as_base(&self) -> Option<super::BaseShape> {
        let v = self.peak_velocity;
        let (a, b, j) = (
            self.limits.max_acceleration,
            self.limits.max_deceleration,
            self.limits.max_jerk,
        );
        let (tja, tca, _) = phase(v, a, j);
        let (tjb, tcb, _) = phase(v, b, j);
        match j {
            None => Some(super::BaseShape::Trapezoidal {
                accel_time: tca,
                decel_time: tcb,
            }),
            Some(_) if tja == tjb => Some(super::BaseShape::SCurve {
                accel_time: 2.0 * tja + tca,
                decel_time: 2.0 * tjb + tcb,
                jerk_time: tja,
            }),
            Some(_) => None,
        }
    }

    /// The cruise (t₁, t₂), s: the end of the acceleration phase and the start of the
    /// deceleration, t₁ = t₂ when the move only touches its peak velocity.
    pub fn cruise(&self) -> (f64, f64) {
        let (v, j) = (self.peak_velocity, self.limits.max_jerk);
        let t1 = phase_time(v, self.limits.max_acceleration, j);
        let t2 = self.move_time - phase_time(v, self.limits.max_deceleration, j);
        (t1, t2.max(t1))
    }

    /// The segment holding time `t` ∈ (0, t_m).
    fn segment_at(&self, t: f64) -> &Segment {
        let k = self.segments.partition_point(|s| s.start_s <= t);
        &self.segments[k.saturating_sub(1)]
    }
}

impl UnitMotion for Limits {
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
        let seg = self.segment_at(t);
        let (p, v, a) = seg.state(t - seg.start_s);
        let d = self.distance;
        ((p / d).min(1.0), v / d, a / d)
    }

    fn unit_jerk(&self, t: f64) -> f64 {
        if t < 0.0 || t >= self.move_time {
            return 0.0;
        }
        self.segment_at(t).jerk_m_s3 / self.distance
    }

    fn breakpoints(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.segments.iter().map(|s| s.start_s).collect();
        v.push(self.move_time);
        v
    }

    fn segments(&self) -> Option<Vec<Segment>> {
        let d = self.distance;
        Some(
            self.segments
                .iter()
                .map(|s| Segment {
                    start_s: s.start_s,
                    duration_s: s.duration_s,
                    jerk_m_s3: s.jerk_m_s3 / d,
                    position_m: s.position_m / d,
                    velocity_m_s: s.velocity_m_s / d,
                    acceleration_m_s2: s.acceleration_m_s2 / d,
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::testing::check_unit_motion;

    fn lim(v: f64, a: f64, b: f64, j: Option<f64>) -> DriveLimits {
        DriveLimits {
            max_velocity: v,
            max_acceleration: a,
            max_deceleration: b,
            max_jerk: j,
        }
    }

    #[test]
    fn limits_moves_are_valid_unit_motions() {
        for (d, l) in [
            (5.0, lim(1.0, 0.5, 0.5, Some(0.5))),
            (5.0, lim(1.0, 0.5, 0.8, Some(2.0))),
            (0.01, lim(1.0, 0.5, 0.8, Some(2.0))),
            (5.0, lim(2.0, 0.5, 0.3, None)),
            (0.2, lim(2.0, 0.5, 0.3, None)),
        ] {
            let p = Limits::new(d, l).unwrap();
            let j = l.max_jerk.unwrap_or(0.0) / d;
            check_unit_motion(&p, j, 0.0);
        }
    }

    #[test]
    fn lasting_lowers_the_velocity_to_fill_the_move_time() {
        // D = 5 m, V = 1 m/s, A = 0.5 m/s², J = 5 m/s³: T = D/V + V/A + A/J = 7.1 s. At
        // t_m = 9 s with A and J reached the velocity v solves D/v + v/A + A/J = t_m:
        // v²/A − (t_m − A/J) v + D = 0; T(v) is decreasing below √(DA) = 1.58 m/s > V, so
        // v is the smaller root.
        let l = lim(1.0, 0.5, 0.5, Some(5.0));
        let full = Limits::lasting(5.0, l, 7.1).unwrap().unwrap();
        assert!((full.move_time() - 7.1).abs() < 1e-12);
        assert!(Limits::lasting(5.0, l, 7.0).unwrap().is_none());
        let tm = 9.0;
        let (a, j, d): (f64, f64, f64) = (0.5, 5.0, 5.0);
        let b = tm - a / j;
        let v = 0.5 * a * (b - (b * b - 4.0 * d / a).sqrt());
        let slow = Limits::lasting(5.0, l, tm).unwrap().unwrap();
        assert!(slow.move_time() >= tm && slow.move_time() - tm <= 1e-12 * tm);
        assert!(
            (slow.peak_velocity() - v).abs() < 1e-9 * v,
            "{} vs {v}",
            slow.peak_velocity()
        );
        // A move too short to reach V: the full plan fills t_m only if t_m is its own time.
        let short = Limits::new(0.01, l).unwrap();
        let t = short.move_time();
        let same = Limits::lasting(0.01, l, t).unwrap().unwrap();
        assert_eq!(same.move_time(), t);
        let longer = Limits::lasting(0.01, l, 2.0 * t).unwrap().unwrap();
        assert!((longer.move_time() - 2.0 * t).abs() <= 1e-12 * t);
    }

    #[test]
    fn rejects_bad_limits() {
        assert!(Limits::new(0.0, lim(1.0, 1.0, 1.0, None)).is_err());
        let e = Limits::new(1.0, lim(f64::NAN, 1.0, 1.0, None)).unwrap_err();
        assert!(e.to_string().starts_with("max_velocity"), "{e}");
        let e = Limits::new(1.0, lim(1.0, 1.0, 1.0, Some(0.0))).unwrap_err();
        assert!(e.to_string().starts_with("max_jerk"), "{e}");
    }
}
