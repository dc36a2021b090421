//! The search spaces bounded by the drive: with drive limits, each searched kind's free
//! parameters are confined, before any candidate is generated, to the region where the move
//! keeps within the limits backed off by the relative margin [`DRIVE_MARGIN`]; the bounds
//! come from the closed-form peaks of the symmetric profiles (D the travel, m; x = t_a = t_d):
//!
//! - trapezoidal: v = D/(t_m − x), a = v/x (infinite jerk: none with a jerk limit), so
//!   x ≤ t_m − D/V and x (t_m − x) ≥ D/A;
//! - s-curve (t_j = r x, r ∈ (0, 1/2]): v = D/(t_m − x), a = v/(x (1 − r)),
//!   j = v/(x² r (1 − r)); for each x the admissible r form the interval
//!   [r_j, min(1/2, 1 − v/(A x))] with r_j (1 − r_j) = v/(J x²);
//! - shaped (a base of duration t_b = t_m − t_last convolved with the shaper): the base's
//!   peaks bound the shaped move's (a convex combination of shifted copies of the base), so the
//!   base is bounded as above with t_b for t_m; with a jerk limit the base is an s-curve with
//!   the least admissible jerk time, r = r_j (a trapezoid's corners are infinite jerk);
//! - cycloidal: v = 2D/t_m, a = 2πD/t_m², j = 4π²D/t_m³, admissible or not.
//!
//! A = min(max_acceleration, max_deceleration): the designs are symmetric. Every candidate is
//! also checked against the backed-off limits by its sampled peaks ([`crate::profile::DrivePeaks`])
//! before it is simulated; one outside is not simulated.
//!
//! The margin: the recommendation's peaks stay 1e-4 (relative) inside every limit, so that the
//! rounding of `recommended.toml` — which holds the full-precision values, written by the
//! shortest round-trip form, then read back as f64 — or of the peaks' sampled evaluation cannot
//! carry it over a limit; the recommended scenario is re-checked against the limits themselves
//! ([`super::Report::recommended_within_drive`]). The margin is small on purpose: on a long move
//! a relative margin ε costs ε t_m of move time (1.2 ms on the 12 s crane move), against savings
//! of a fraction of the period T_1m. Printed parameters (4 decimals) are for reading; a drive
//! should take the table of `--export-drive` or the file's values.

use crate::profile::DriveLimits;

/// Relative margin by which the searched designs keep inside the drive's limits.
pub const DRIVE_MARGIN: f64 = 1e-4;

/// The drive's limits backed off by [`DRIVE_MARGIN`].
pub fn backed_off(d: &DriveLimits) -> DriveLimits {
    let k = 1.0 - DRIVE_MARGIN;
    DriveLimits {
        max_velocity: d.max_velocity * k,
        max_acceleration: d.max_acceleration * k,
        max_deceleration: d.max_deceleration * k,
        max_jerk: d.max_jerk.map(|j| j * k),
    }
}

/// Symmetric limits (v, a, j) for the symmetric designs, already backed off.
#[derive(Clone, Copy, Debug)]
pub(super) struct Sym {
    v: f64,
    a: f64,
    j: Option<f64>,
}

impl Sym {
    /// From backed-off limits.
    pub(super) fn new(d: &DriveLimits) -> Self {
        Self {
            v: d.max_velocity,
            a: d.max_acceleration.min(d.max_deceleration),
            j: d.max_jerk,
        }
    }
}

/// Admissible x = t_a = t_d of a trapezoid of duration `tm` over `dist` m, within [0, tm/2].
pub(super) fn trapezoid(dist: f64, tm: f64, s: &Sym) -> Option<(f64, f64)> {
    if s.j.is_some() {
        return None;
    }
    let hi = (tm - dist / s.v).min(0.5 * tm);
    let disc = tm * tm - 4.0 * dist / s.a;
    if disc < 0.0 {
        return None;
    }
    // The smaller root of x (tm − x) = D/A, in the cancellation-free form.
    let lo = 2.0 * dist / s.a / (tm + disc.sqrt());
    (lo <= hi).then_some((lo, hi))
}

/// The least r_hi of an admissible s-curve (r = t_j/t_a that small is a trapezoid for the
/// profile's own checks).
const R_MIN: f64 = 1e-4;

/// Admissible r = t_j/t_a of an s-curve (t_m `tm`, t_a = t_d = `x`) over `dist` m.
pub(super) fn scurve_r(dist: f64, tm: f64, x: f64, s: &Sym) -> Option<(f64, f64)> {
    if !(x > 0.0 && x <= 0.5 * tm) {
        return None;
    }
    let v = dist / (tm - x);
    if v > s.v {
        return None;
    }
    let hi = (1.0 - v / (s.a * x)).min(0.5);
    let lo = match s.j {
        None => 0.0,
        Some(j) => {
            let c = v / (j * x * x);
            if c > 0.25 {
                return None;
            }
            // The smaller root of r (1 − r) = c.
            2.0 * c / (1.0 + (1.0 - 4.0 * c).sqrt())
        }
    };
    // r = 0 itself is not an s-curve: the interval must reach R_MIN at least.
    (lo <= hi && hi >= R_MIN).then_some((lo, hi))
}

/// The x range of s-curves (t_m `tm`) with an admissible r, within (0, tm/2]: where
/// [`scurve_r`] is not empty, found on a grid of 400 and its edges bisected (60 times). The
/// admissible x form one interval (v rises with x, the least a and j at fixed x fall with it
/// up to t_m/2 as long as v stays below V); it is taken as the hull of the grid's admissible
/// points.
pub(super) fn scurve_x(dist: f64, tm: f64, s: &Sym) -> Option<(f64, f64)> {
    let ok = |x: f64| scurve_r(dist, tm, x, s).is_some();
    edges(&ok, 0.0, 0.5 * tm)
}

/// The admissible hull of `ok` on (a, b]: the first and last admissible of 400 grid points,
/// each edge bisected towards its inadmissible neighbour; the returned ends are admissible.
fn edges(ok: &dyn Fn(f64) -> bool, a: f64, b: f64) -> Option<(f64, f64)> {
    const N: usize = 400;
    let x = |i: usize| {
        if i == N {
            b
        } else {
            a + (b - a) * i as f64 / N as f64
        }
    };
    let first = (1..=N).find(|&i| ok(x(i)))?;
    let last = (first..=N).rev().find(|&i| ok(x(i)))?;
    let bisect = |mut good: f64, mut bad: f64| {
        for _ in 0..60 {
            let m = 0.5 * (good + bad);
            if ok(m) {
                good = m;
            } else {
                bad = m;
            }
        }
        good
    };
    let lo = if first == 1 && ok(x(0)) {
        x(0)
    } else {
        bisect(x(first), x(first - 1))
    };
    let hi = if last == N {
        b
    } else {
        bisect(x(last), x(last + 1))
    };
    Some((lo, hi))
}

/// The shaped base: the admissible x = t_a = t_d of a base of duration `tb`, and for each x the
/// jerk time (None: a trapezoidal base, no jerk limit).
pub(super) fn shaped_base(dist: f64, tb: f64, s: &Sym) -> Option<(f64, f64)> {
    match s.j {
        None => trapezoid(dist, tb, s),
        Some(_) => scurve_x(dist, tb, s),
    }
}

/// The base jerk time at x for a shaped base of duration `tb` under a jerk limit: the least
/// admissible, r_j x (None without a jerk limit or when x is not admissible).
pub(super) fn shaped_jerk_time(dist: f64, tb: f64, x: f64, s: &Sym) -> Option<f64> {
    s.j?;
    scurve_r(dist, tb, x, s).map(|(lo, _)| lo * x)
}

/// Whether the cycloidal move of duration `tm` is admissible.
pub(super) fn cycloidal(dist: f64, tm: f64, s: &Sym) -> bool {
    use std::f64::consts::PI;
    let v = 2.0 * dist / tm;
    let a = 2.0 * PI * dist / (tm * tm);
    let j = 4.0 * PI * PI * dist / (tm * tm * tm);
    v <= s.v && a <= s.a && s.j.is_none_or(|lim| j <= lim)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// V = 1 m/s, A = 2 m/s², J = 8 m/s³ (not backed off), 2 m of travel.
    const S: Sym = Sym {
        v: 1.0,
        a: 2.0,
        j: Some(8.0),
    };

    #[test]
    fn trapezoid_bounds_are_the_closed_form_roots() {
        let s = Sym { j: None, ..S };
        // tm = 3 s: x ≤ 3 − 2/1 = 1; x (3 − x) ≥ 1: x ≥ (3 − √5)/2 = 0.381966.
        let (lo, hi) = trapezoid(2.0, 3.0, &s).unwrap();
        assert!((lo - (3.0 - 5f64.sqrt()) / 2.0).abs() < 1e-15, "{lo}");
        assert!((hi - 1.0).abs() < 1e-15, "{hi}");
        // Too short to reach 2 m at 1 m/s: nothing.
        assert!(trapezoid(2.0, 1.9, &s).is_none());
        // A jerk limit excludes every trapezoid.
        assert!(trapezoid(2.0, 3.0, &S).is_none());
    }

    #[test]
    fn scurve_ratio_bounds_meet_the_limits_with_equality() {
        // tm = 3, x = 0.8: v = 2/2.2; a = v/(0.8 (1 − r)) ≤ 2 → r ≤ 1 − v/1.6;
        // j = v/(0.64 r (1 − r)) ≤ 8 → r (1 − r) ≥ v/5.12.
        let v = 2.0 / 2.2;
        let (lo, hi) = scurve_r(2.0, 3.0, 0.8, &S).unwrap();
        assert!((hi - 0.5_f64.min(1.0 - v / 1.6)).abs() < 1e-15);
        assert!((lo * (1.0 - lo) - v / 5.12).abs() < 1e-15);
        let (xa, xb) = scurve_x(2.0, 3.0, &S).unwrap();
        assert!(scurve_r(2.0, 3.0, xa, &S).is_some() && scurve_r(2.0, 3.0, xb, &S).is_some());
        assert!(scurve_r(2.0, 3.0, xa * (1.0 - 1e-9), &S).is_none());
        // x ≤ tm − D/V = 1 binds at the top.
        assert!((xb - 1.0).abs() < 1e-12, "{xb}");
    }
}
