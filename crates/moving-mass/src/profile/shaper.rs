//! Input shapers: sequences of impulses that cancel the residual vibration of a mode.

use std::f64::consts::PI;

use super::error::{ProfileError, require};

/// An input shaper: impulses of amplitude A_i at times t_i (s), with t_0 = 0, t_i strictly
/// increasing, A_i > 0 and Σ A_i = 1. Convolving a command with it (see
/// [`Shaped`](super::Shaped)) delays the command by up to t_last = [`Shaper::duration`] and
/// cancels (ZV, ZVD) or bounds (EI) the residual vibration of a mode at the design frequency.
///
/// Design formulas (Singer & Seering), for the design frequency f (Hz) and damping ratio
/// ζ ∈ [0, 1): K = exp(−ζπ/√(1−ζ²)), damped period T_d = 1/(f√(1−ζ²)) (s).
/// - ZV: A = [1, K]/(1+K) at t = [0, T_d/2];
/// - ZVD: A = [1, 2K, K²]/(1+K)² at t = [0, T_d/2, T_d];
/// - EI (tolerance V): for ζ = 0 the closed form A = [(1+V)/4, (1−V)/2, (1+V)/4] at
///   t = [0, T_d/2, T_d]; for ζ > 0 an exact numerical solve of the same EI conditions, see
///   [`Shaper::ei`].
#[derive(Clone, Debug, PartialEq)]
pub struct Shaper {
    impulses: Vec<(f64, f64)>,
}

impl Shaper {
    /// The default EI vibration tolerance, 5 %.
    pub const EI_DEFAULT_TOLERANCE: f64 = 0.05;

    /// A shaper from user impulses `(time s, amplitude)`: the first time must be 0, times
    /// finite and strictly increasing, amplitudes finite and > 0 (so shaped moves stay
    /// monotone), summing to 1 within 1e-9 (they are then rescaled to sum to 1).
    pub fn new(impulses: Vec<(f64, f64)>) -> Result<Self, ProfileError> {
        let bad =
            |index: usize, reason: String| Err(ProfileError::InvalidImpulse { index, reason });
        if impulses.is_empty() {
            return bad(0, "a shaper needs at least one impulse, got none".into());
        }
        for (i, &(t, a)) in impulses.iter().enumerate() {
            if !t.is_finite() {
                return bad(i, format!("time must be finite, got {t}"));
            }
            if !(a.is_finite() && a > 0.0) {
                return bad(i, format!("amplitude must be finite and > 0, got {a}"));
            }
            if i == 0 && t != 0.0 {
                return bad(0, format!("time must be 0 s (t_0 = 0), got {t} s"));
            }
            if i > 0 && t <= impulses[i - 1].0 {
                return bad(
                    i,
                    format!(
                        "time must be greater than the previous impulse's {} s, got {t} s",
                        impulses[i - 1].0
                    ),
                );
            }
        }
        let sum: f64 = impulses.iter().map(|p| p.1).sum();
        if (sum - 1.0).abs() > 1e-9 {
            return bad(
                impulses.len() - 1,
                format!("amplitudes must sum to 1 (within 1e-9), got a sum of {sum}"),
            );
        }
        Ok(Self::normalized(impulses))
    }

    /// The identity shaper: one impulse of amplitude 1 at t = 0.
    pub fn identity() -> Self {
        Self {
            impulses: vec![(0.0, 1.0)],
        }
    }

    fn normalized(mut impulses: Vec<(f64, f64)>) -> Self {
        let sum: f64 = impulses.iter().map(|p| p.1).sum();
        for p in &mut impulses {
            p.1 /= sum;
        }
        Self { impulses }
    }

    /// Validates the design frequency and damping ratio; returns (K, T_d).
    fn design(f_hz: f64, zeta: f64) -> Result<(f64, f64), ProfileError> {
        require(f_hz.is_finite() && f_hz > 0.0, "f_hz", f_hz, || {
            "finite and > 0 Hz".into()
        })?;
        require((0.0..1.0).contains(&zeta), "zeta", zeta, || {
            "in [0, 1)".into()
        })?;
        let s = (1.0 - zeta * zeta).sqrt();
        Ok(((-zeta * PI / s).exp(), 1.0 / (f_hz * s)))
    }

    /// Zero-vibration shaper for a mode of `f_hz` Hz (> 0) and damping ratio `zeta` ∈ [0, 1):
    /// A = [1, K]/(1+K) at t = [0, T_d/2].
    pub fn zv(f_hz: f64, zeta: f64) -> Result<Self, ProfileError> {
        let (k, td) = Self::design(f_hz, zeta)?;
        Ok(Self::normalized(vec![(0.0, 1.0), (0.5 * td, k)]))
    }

    /// Zero-vibration-and-derivative shaper for a mode of `f_hz` Hz (> 0) and damping ratio
    /// `zeta` ∈ [0, 1): A = [1, 2K, K²]/(1+K)² at t = [0, T_d/2, T_d].
    pub fn zvd(f_hz: f64, zeta: f64) -> Result<Self, ProfileError> {
        let (k, td) = Self::design(f_hz, zeta)?;
        Ok(Self::normalized(vec![
            (0.0, 1.0),
            (0.5 * td, 2.0 * k),
            (td, k * k),
        ]))
    }

    /// Three-impulse extra-insensitive (EI) shaper for a mode of `f_hz` Hz (> 0), damping ratio
    /// `zeta` ∈ [0, 1) and vibration tolerance `v_tol` ∈ (0, 1) (use
    /// [`Shaper::EI_DEFAULT_TOLERANCE`] = 0.05 for the usual 5 %).
    ///
    /// The EI conditions (Singhose, Seering & Singer): the residual vibration at the design
    /// frequency equals `v_tol` and is a local maximum there (dV/dω = 0), and it vanishes at
    /// two frequencies ω_l < ω < ω_h. For ζ = 0 they give the closed form
    /// A = [(1+V)/4, (1−V)/2, (1+V)/4] at t = [0, T/2, T], which is returned. For ζ > 0 the six
    /// equations in (A_1, A_3, t_2, t_3, ω_l, ω_h) (A_2 = 1 − A_1 − A_3) are solved exactly
    /// (to ~1e-14) by Newton's method with continuation in ζ from the undamped solution, in
    /// steps of at most 0.01; no curve fit is used. The result therefore gives exactly `v_tol`
    /// at the design frequency; for light damping it is close to the common approximation
    /// that weights the undamped amplitudes by [1, K, K²] at [0, T_d/2, T_d] (which does not
    /// give exactly `v_tol`). Returns [`ProfileError::EiNotConverged`] if the solve fails —
    /// for V = 0.05 it converges up to ζ ≈ 0.5 (tested to 0.5) and fails by ζ = 0.7.
    pub fn ei(f_hz: f64, zeta: f64, v_tol: f64) -> Result<Self, ProfileError> {
        Self::design(f_hz, zeta)?;
        require(
            v_tol.is_finite() && v_tol > 0.0 && v_tol < 1.0,
            "v_tol",
            v_tol,
            || "in (0, 1)".into(),
        )?;
        let w0 = 2.0 * PI * f_hz;
        let fail = ProfileError::EiNotConverged { f_hz, zeta, v_tol };
        let x = ei_normalized(zeta, v_tol).ok_or(fail)?;
        let (a1, a3, t2, t3) = (x[0], x[1], x[2], x[3]);
        Ok(Self::normalized(vec![
            (0.0, a1),
            (t2 / w0, 1.0 - a1 - a3),
            (t3 / w0, a3),
        ]))
    }

    /// The impulses as (time s, amplitude), times increasing from 0, amplitudes summing to 1.
    pub fn impulses(&self) -> &[(f64, f64)] {
        &self.impulses
    }

    /// The time of the last impulse t_last, s: the delay the shaper adds to a command.
    pub fn duration(&self) -> f64 {
        self.impulses.last().map_or(0.0, |p| p.0)
    }

    /// The shaper applying `self` then `other`: impulses A_i B_j at t_i + s_j (coincident
    /// times within 1e-12 s merged). Use it to cancel several modes at once.
    pub fn convolve(&self, other: &Shaper) -> Shaper {
        let mut v: Vec<(f64, f64)> = self
            .impulses
            .iter()
            .flat_map(|&(t, a)| other.impulses.iter().map(move |&(s, b)| (t + s, a * b)))
            .collect();
        v.sort_by(|p, q| p.0.total_cmp(&q.0));
        let mut out: Vec<(f64, f64)> = Vec::with_capacity(v.len());
        for (t, a) in v {
            match out.last_mut() {
                Some(last) if t - last.0 <= 1e-12 => last.1 += a,
                _ => out.push((t, a)),
            }
        }
        Self::normalized(out)
    }

    /// Percentage residual vibration V(ω, ζ) of a mode of `f_hz` Hz (ω = 2πf) and damping
    /// ratio `zeta` ∈ [0, 1) (NaN outside): the amplitude of the vibration left after the
    /// last impulse, relative to that left by a single unit impulse (or step) applied at
    /// t_last, i.e. with the same delay (Singer & Seering):
    ///
    /// V = e^{−ζω t_n} √(C² + S²), C = Σ A_i e^{ζω t_i} cos(ω_d t_i),
    /// S = Σ A_i e^{ζω t_i} sin(ω_d t_i), ω_d = ω√(1−ζ²), t_n = t_last
    /// (evaluated as Σ A_i e^{−ζω(t_n − t_i)}(…) to avoid overflow). 0 means no residual
    /// vibration, 1 the unshaped level. Plot it against f for robustness curves.
    pub fn residual_vibration(&self, f_hz: f64, zeta: f64) -> f64 {
        let w = 2.0 * PI * f_hz;
        let (c, s) = residual_cs(&self.impulses, zeta, w);
        c.hypot(s)
    }
}

/// (C, S) scaled by e^{−ζω t_n}, for impulses (t_i, A_i) and the mode ω (rad/s), ζ.
fn residual_cs(impulses: &[(f64, f64)], zeta: f64, w: f64) -> (f64, f64) {
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let tn = impulses.last().map_or(0.0, |p| p.0);
    impulses.iter().fold((0.0, 0.0), |(c, s), &(t, a)| {
        let e = a * (-zeta * w * (tn - t)).exp();
        let (sn, cs) = (wd * t).sin_cos();
        (c + e * cs, s + e * sn)
    })
}

/// Residuals of the EI conditions in normalized units (design ω = 1), for
/// x = [A_1, A_3, t_2, t_3, r_l, r_h] (r = ω/ω_design).
fn ei_equations(x: &[f64; 6], zeta: f64, v: f64) -> [f64; 6] {
    let imp = [(0.0, x[0]), (x[2], 1.0 - x[0] - x[1]), (x[3], x[1])];
    let s = (1.0 - zeta * zeta).sqrt();
    let tn = x[3];
    // C, S and their derivatives with respect to r at r = 1.
    let (mut c, mut sn, mut dc, mut ds) = (0.0, 0.0, 0.0, 0.0);
    for &(t, a) in &imp {
        let e = a * (-zeta * (tn - t)).exp();
        let (si, co) = (s * t).sin_cos();
        let de = -zeta * (tn - t);
        c += e * co;
        sn += e * si;
        dc += e * (de * co - s * t * si);
        ds += e * (de * si + s * t * co);
    }
    let (cl, sl) = residual_cs(&imp, zeta, x[4]);
    let (ch, sh) = residual_cs(&imp, zeta, x[5]);
    [
        c * c + sn * sn - v * v,
        2.0 * (c * dc + sn * ds),
        cl,
        sl,
        ch,
        sh,
    ]
}

fn norm_inf(f: &[f64; 6]) -> f64 {
    f.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Solves J dx = b by Gaussian elimination with partial pivoting.
fn solve6(mut j: [[f64; 6]; 6], mut b: [f64; 6]) -> Option<[f64; 6]> {
    for col in 0..6 {
        let piv = (col..6).max_by(|&p, &q| j[p][col].abs().total_cmp(&j[q][col].abs()))?;
        if j[piv][col].abs() < 1e-300 {
            return None;
        }
        j.swap(col, piv);
        b.swap(col, piv);
        let pivot = j[col];
        for row in col + 1..6 {
            let f = j[row][col] / pivot[col];
            for (x, p) in j[row][col..].iter_mut().zip(&pivot[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 6];
    for row in (0..6).rev() {
        let s: f64 = (row + 1..6).map(|k| j[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / j[row][row];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Newton's method on the EI equations from `x`, for one ζ.
fn ei_newton(mut x: [f64; 6], zeta: f64, v: f64) -> Option<[f64; 6]> {
    let mut f = ei_equations(&x, zeta, v);
    for _ in 0..60 {
        if norm_inf(&f) < 1e-14 {
            return Some(x);
        }
        let mut jac = [[0.0; 6]; 6];
        for k in 0..6 {
            let h = 1e-7 * x[k].abs().max(1.0);
            let (mut xp, mut xm) = (x, x);
            xp[k] += h;
            xm[k] -= h;
            let (fp, fm) = (ei_equations(&xp, zeta, v), ei_equations(&xm, zeta, v));
            for (row, jr) in jac.iter_mut().enumerate() {
                jr[k] = (fp[row] - fm[row]) / (2.0 * h);
            }
        }
        let dx = solve6(jac, f.map(|y| -y))?;
        // Backtracking line search on the max-norm of the residuals.
        let mut lambda = 1.0;
        loop {
            let mut xn = x;
            for k in 0..6 {
                xn[k] += lambda * dx[k];
            }
            let fn_ = ei_equations(&xn, zeta, v);
            if norm_inf(&fn_) < norm_inf(&f) || lambda < 1e-3 {
                x = xn;
                f = fn_;
                break;
            }
            lambda *= 0.5;
        }
    }
    (norm_inf(&f) < 1e-12).then_some(x)
}

/// EI solution [A_1, A_3, t_2, t_3, r_l, r_h] in normalized units (design ω = 1 rad/s).
fn ei_normalized(zeta: f64, v: f64) -> Option<[f64; 6]> {
    let a = 0.25 * (1.0 + v);
    // Undamped: V(r) = |(1−V)/2 + 2a cos(rπ)|, zero where cos(rπ) = −(1−V)/(1+V).
    let rl = (-(1.0 - v) / (1.0 + v)).acos() / PI;
    let mut x = [a, a, PI, 2.0 * PI, rl, 2.0 - rl];
    if zeta == 0.0 {
        return Some(x);
    }
    let steps = (zeta / 0.01).ceil().max(1.0) as usize;
    for k in 1..=steps {
        let z = zeta * k as f64 / steps as f64;
        x = ei_newton(x, z, v)?;
    }
    let ok = x[0] > 0.0
        && x[1] > 0.0
        && 1.0 - x[0] - x[1] > 0.0
        && 0.0 < x[2]
        && x[2] < x[3]
        && 0.0 < x[4]
        && x[4] < 1.0
        && x[5] > 1.0;
    ok.then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sum(s: &Shaper) -> f64 {
        s.impulses().iter().map(|p| p.1).sum()
    }

    /// Free-vibration amplitude, about the final value 1, at t ≥ t_last of the SDOF oscillator
    /// x'' + 2ζω x' + ω² x = ω² u(t) driven from rest by the shaped step u = Σ A_i H(t − t_i),
    /// computed analytically as the superposition of shifted step responses
    /// x_step(τ) = 1 − e^{−ζωτ}(cos ω_d τ + ζ/√(1−ζ²) sin ω_d τ). Returns the ratio to the
    /// amplitude of the vibration left by a single unit step applied at t_last (the same
    /// delay as the shaper), e^{−ζω(t − t_last)}/√(1−ζ²): this is the ratio V(ω, ζ) measures.
    fn sdof_step_ratio(s: &Shaper, f_hz: f64, zeta: f64, t: f64) -> f64 {
        let w = 2.0 * PI * f_hz;
        let q = (1.0 - zeta * zeta).sqrt();
        let wd = w * q;
        let (mut e, mut de) = (0.0, 0.0);
        for &(ti, a) in s.impulses() {
            let tau = t - ti;
            let env = (-zeta * w * tau).exp();
            let (sn, cs) = (wd * tau).sin_cos();
            // e = x − 1 = −Σ A_i env (cos + ζ/q sin); ė = Σ A_i env (w/q) sin
            e -= a * env * (cs + zeta / q * sn);
            de += a * env * (w / q) * sn;
        }
        let amp = (e * e + ((de + zeta * w * e) / wd).powi(2)).sqrt();
        let unshaped = (-zeta * w * (t - s.duration())).exp() / q;
        amp / unshaped
    }

    /// The same ratio from a numerical RK4 integration of the SDOF with steps that land on
    /// every impulse time (the impulses of ZV and ZVD are at multiples of t_last/2, so 4000 steps land on them).
    fn sdof_step_ratio_rk4(s: &Shaper, f_hz: f64, zeta: f64) -> f64 {
        let w = 2.0 * PI * f_hz;
        let q = (1.0 - zeta * zeta).sqrt();
        let tn = s.duration();
        let n = 4000;
        let h = tn / n as f64;
        let input = |k: usize| -> f64 {
            // u on step k (the input is piecewise constant; impulse times are multiples of h).
            let t = (k as f64 + 0.5) * h;
            s.impulses().iter().filter(|p| p.0 <= t).map(|p| p.1).sum()
        };
        let (mut x, mut v) = (0.0, 0.0);
        for k in 0..n {
            let u = input(k);
            let f = |x: f64, v: f64| (v, w * w * (u - x) - 2.0 * zeta * w * v);
            let (k1x, k1v) = f(x, v);
            let (k2x, k2v) = f(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
            let (k3x, k3v) = f(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
            let (k4x, k4v) = f(x + h * k3x, v + h * k3v);
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        // From t_last on the input is 1: measure the free vibration about 1.
        let e = x - 1.0;
        let amp = (e * e + ((v + zeta * w * e) / (w * q)).powi(2)).sqrt();
        amp * q
    }

    #[test]
    fn zv_zvd_cancel_at_design_frequency() {
        for &f in &[0.37, 1.0, 4.2, 31.0] {
            for &z in &[0.0, 0.01, 0.05, 0.2, 0.5] {
                for s in [Shaper::zv(f, z).unwrap(), Shaper::zvd(f, z).unwrap()] {
                    assert!((sum(&s) - 1.0).abs() < 1e-15);
                    assert_eq!(s.impulses()[0].0, 0.0);
                    let v = s.residual_vibration(f, z);
                    assert!(v < 1e-12, "f {f} z {z}: V = {v}");
                    // The SDOF driven by the shaped step: analytic superposition after the
                    // last impulse, at several later times (tolerance 1e-12, rounding only).
                    for k in 0..5 {
                        let t = s.duration() + 0.37 * k as f64 / f;
                        assert!(sdof_step_ratio(&s, f, z, t) < 1e-12);
                    }
                }
            }
        }
    }

    #[test]
    fn sdof_rk4_confirms_cancellation() {
        // RK4 with 4000 steps over t_last (ω h ≤ 2π/4000·…): global error ~ (ωh)⁴ ≈ 1e-12.
        for &z in &[0.0, 0.05] {
            let f = 1.7;
            for s in [Shaper::zv(f, z).unwrap(), Shaper::zvd(f, z).unwrap()] {
                let r = sdof_step_ratio_rk4(&s, f, z);
                assert!(r < 1e-9, "ζ {z}: ratio {r}");
            }
            // and the identity shaper leaves the full vibration
            let r = sdof_step_ratio(&Shaper::identity(), f, z, 1.0);
            assert!((r - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn zv_values() {
        let s = Shaper::zv(2.0, 0.0).unwrap();
        assert_eq!(s.impulses(), &[(0.0, 0.5), (0.25, 0.5)]);
        let z = 0.1;
        let s = Shaper::zvd(1.0, z).unwrap();
        let k = (-z * PI / (1.0 - z * z).sqrt()).exp();
        let td = 1.0 / (1.0 - z * z).sqrt();
        let d = (1.0 + k) * (1.0 + k);
        let expect = [(0.0, 1.0 / d), (td / 2.0, 2.0 * k / d), (td, k * k / d)];
        for (a, b) in s.impulses().iter().zip(expect) {
            assert!((a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-15);
        }
        assert_eq!(s.duration(), td);
    }

    #[test]
    fn ei_undamped_closed_form() {
        let v = Shaper::EI_DEFAULT_TOLERANCE;
        let s = Shaper::ei(2.0, 0.0, v).unwrap();
        let expect = [(0.0, 0.2625), (0.25, 0.475), (0.5, 0.2625)];
        for (a, b) in s.impulses().iter().zip(expect) {
            assert!(
                (a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-15,
                "{a:?} {b:?}"
            );
        }
        // V at the design frequency equals V_tol (by construction), and it is a maximum.
        assert!((s.residual_vibration(2.0, 0.0) - v).abs() < 1e-15);
        assert!(s.residual_vibration(2.0 * 1.01, 0.0) < v);
        assert!(s.residual_vibration(2.0 * 0.99, 0.0) < v);
    }

    #[test]
    fn ei_damped_meets_its_conditions() {
        for &v in &[0.01, 0.05, 0.1] {
            for &z in &[0.001, 0.02, 0.05, 0.1, 0.2, 0.3] {
                let f = 1.5;
                let s = Shaper::ei(f, z, v).unwrap();
                assert!((sum(&s) - 1.0).abs() < 1e-15);
                assert_eq!(s.impulses().len(), 3);
                let at = s.residual_vibration(f, z);
                assert!((at - v).abs() < 1e-12, "v {v} z {z}: V(f) = {at}");
                // a local maximum at f
                let dv = s.residual_vibration(f * (1.0 + 1e-4), z)
                    - s.residual_vibration(f * (1.0 - 1e-4), z);
                assert!(dv.abs() < 1e-9, "slope {dv}");
                // Two zeros, one either side: the grid minima on [0.5f, f) and (f, 1.5f] are
                // cusps down to ~slope·step (< 1e-4); between them V ≤ V_tol.
                let n = 20_000;
                let grid = |r0: f64, r1: f64| -> (f64, f64) {
                    (0..=n)
                        .map(|k| r0 + (r1 - r0) * k as f64 / n as f64)
                        .map(|r| (r, s.residual_vibration(r * f, z)))
                        .fold((0.0, f64::INFINITY), |m, p| if p.1 < m.1 { p } else { m })
                };
                let (rl, vl) = grid(0.5, 0.999);
                let (rh, vh) = grid(1.001, 1.5);
                assert!(
                    vl < 1e-4 && vh < 1e-4,
                    "v {v} z {z}: minima {vl} at {rl}, {vh} at {rh}"
                );
                for k in 0..=1000 {
                    let r = rl + (rh - rl) * k as f64 / 1000.0;
                    assert!(s.residual_vibration(r * f, z) <= v + 1e-12);
                }
                let zv = Shaper::zv(f, z).unwrap();
                assert!(zv.residual_vibration(0.8 * f, z) > s.residual_vibration(0.8 * f, z));
                // SDOF superposition confirms V_tol at the design frequency.
                let r = sdof_step_ratio(&s, f, z, s.duration() + 0.3);
                assert!((r - v).abs() < 1e-12, "SDOF ratio {r}");
            }
        }
        // continuity in ζ at 0
        let a = Shaper::ei(1.0, 0.0, 0.05).unwrap();
        let b = Shaper::ei(1.0, 1e-7, 0.05).unwrap();
        for (p, q) in a.impulses().iter().zip(b.impulses()) {
            assert!((p.0 - q.0).abs() < 1e-5 && (p.1 - q.1).abs() < 1e-5);
        }
    }

    #[test]
    fn ei_damped_close_to_k_weighted_approximation() {
        // The common approximation weights the undamped EI amplitudes by [1, K, K²] at
        // [0, T_d/2, T_d]; the exact solve should differ only slightly for light damping.
        let (f, z, v) = (1.0, 0.05, 0.05);
        let s = Shaper::ei(f, z, v).unwrap();
        let q = (1.0 - z * z).sqrt();
        let k = (-z * PI / q).exp();
        let td = 1.0 / (f * q);
        let a = [
            0.25 * (1.0 + v),
            0.5 * (1.0 - v) * k,
            0.25 * (1.0 + v) * k * k,
        ];
        let n: f64 = a.iter().sum();
        let approx = [(0.0, a[0] / n), (td / 2.0, a[1] / n), (td, a[2] / n)];
        for (p, q) in s.impulses().iter().zip(approx) {
            assert!(
                (p.0 - q.0).abs() < 0.01 * td && (p.1 - q.1).abs() < 0.01,
                "{p:?} {q:?}"
            );
        }
        // but only the exact one meets V(f) = V_tol exactly
        let approx = Shaper::new(approx.to_vec()).unwrap();
        assert!((approx.residual_vibration(f, z) - v).abs() > 1e-4);
        // heavier damping still converges
        let s = Shaper::ei(f, 0.5, v).unwrap();
        assert!((s.residual_vibration(f, 0.5) - v).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_parameters() {
        for (r, name) in [
            (Shaper::zv(0.0, 0.0), "f_hz"),
            (Shaper::zv(f64::NAN, 0.0), "f_hz"),
            (Shaper::zvd(1.0, 1.0), "zeta"),
            (Shaper::zvd(1.0, -0.1), "zeta"),
            (Shaper::ei(1.0, 0.0, 0.0), "v_tol"),
            (Shaper::ei(1.0, 0.0, 1.0), "v_tol"),
        ] {
            let e = r.unwrap_err().to_string();
            assert!(e.starts_with(name), "{e}");
        }
        assert!(Shaper::new(vec![]).is_err());
        assert!(Shaper::new(vec![(0.1, 1.0)]).is_err());
        assert!(Shaper::new(vec![(0.0, 0.5), (0.0, 0.5)]).is_err());
        assert!(Shaper::new(vec![(0.0, 0.5), (0.1, 0.4)]).is_err());
        assert!(Shaper::new(vec![(0.0, 1.5), (0.1, -0.5)]).is_err());
        let e = Shaper::new(vec![(0.0, 0.5), (0.1, 0.4)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("sum to 1"), "{e}");
        assert!(Shaper::new(vec![(0.0, 0.5), (0.1, 0.5)]).is_ok());
    }

    #[test]
    fn convolution_cancels_both_modes() {
        let s = Shaper::zv(1.0, 0.02)
            .unwrap()
            .convolve(&Shaper::zvd(3.3, 0.05).unwrap());
        assert!((sum(&s) - 1.0).abs() < 1e-15);
        assert!(s.residual_vibration(1.0, 0.02) < 1e-12);
        assert!(s.residual_vibration(3.3, 0.05) < 1e-12);
        // ZV at f convolved with itself is ZVD at f.
        let zv = Shaper::zv(2.0, 0.1).unwrap();
        let zvd = Shaper::zvd(2.0, 0.1).unwrap();
        for (p, q) in zv.convolve(&zv).impulses().iter().zip(zvd.impulses()) {
            assert!((p.0 - q.0).abs() < 1e-15 && (p.1 - q.1).abs() < 1e-15);
        }
    }

    proptest! {
        #[test]
        fn designed_shapers_cancel(f in 0.05..100.0_f64, z in 0.0..0.9_f64) {
            for s in [Shaper::zv(f, z).unwrap(), Shaper::zvd(f, z).unwrap()] {
                prop_assert!((sum(&s) - 1.0).abs() < 1e-15);
                prop_assert!(s.residual_vibration(f, z) < 1e-12);
            }
        }
    }
}
