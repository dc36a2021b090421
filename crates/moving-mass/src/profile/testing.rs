//! Shared checks for unit motions (tests only).

use super::UnitMotion;

/// Checks every property a rest-to-rest unit motion must have:
/// u(0) = 0, u(t_m) = 1, u̇ = 0 at both ends (also as left limit at t_m), u non-decreasing on
/// a dense grid, the state constant outside [0, t_m], u̇ = central difference of u and ü =
/// central difference of u̇.
///
/// `d3` bounds |u'''| and `d4` bounds |u''''| between breakpoints. With step h the central
/// difference of a C³ function has error ≤ h²·max|f'''|/6 (O(h²)); the rounding error of the
/// difference is ≤ ~4ε·max|f|/h. Points within 2h of a breakpoint (where derivatives jump
/// and the error is only O(h) or O(1)) are skipped.
pub(crate) fn check_unit_motion(shape: &dyn UnitMotion, d3: f64, d4: f64) {
    let tm = shape.move_time();
    let eps = f64::EPSILON;
    let (u0, v0, _) = shape.unit_state(0.0);
    assert_eq!(u0, 0.0, "u(0)");
    assert_eq!(v0, 0.0, "u̇(0)");
    let (u1, v1, a1) = shape.unit_state(tm);
    assert_eq!((u1, v1, a1), (1.0, 0.0, 0.0), "state at t_m");
    let (ul, vl, _) = shape.unit_state(tm * (1.0 - 1e-12));
    assert!((ul - 1.0).abs() < 1e-9, "u(t_m⁻) = {ul}");
    assert!(vl.abs() < 1e-6 / tm, "u̇(t_m⁻) = {vl}");
    let (_, vr, _) = shape.unit_state(tm * 1e-12);
    assert!(vr.abs() < 1e-6 / tm, "u̇(0⁺) = {vr}");

    // Constant outside [0, t_m].
    for &t in &[-1e300, -10.0 * tm, -tm, -1e-9 * tm, -f64::MIN_POSITIVE] {
        assert_eq!(shape.unit_state(t), (0.0, 0.0, 0.0), "state at t = {t}");
    }
    for &t in &[tm * (1.0 + 1e-15), tm + 1e-9, 2.0 * tm, 1e300] {
        assert_eq!(shape.unit_state(t), (1.0, 0.0, 0.0), "state at t = {t}");
    }

    // Monotone on a dense grid, with u̇ ≥ 0.
    let n = 20_000;
    let mut prev = 0.0;
    let mut vmax = 0.0_f64;
    for k in 0..=n {
        let t = tm * k as f64 / n as f64;
        let (u, v, _) = shape.unit_state(t);
        assert!(
            u >= prev - 4.0 * eps,
            "u decreases at t = {t}: {u} < {prev}"
        );
        assert!(v >= -1e-12 / tm, "u̇ < 0 at t = {t}: {v}");
        assert!(
            (-1e-15..=1.0 + 1e-15).contains(&u),
            "u out of [0, 1] at t = {t}: {u}"
        );
        prev = u;
        vmax = vmax.max(v.abs());
    }

    // Derivatives against central differences.
    let bps = shape.breakpoints();
    let h = 1e-4 * tm;
    let tol_v = h * h * d3 / 6.0 * 1.5 + 16.0 * eps / h;
    let tol_a = h * h * d4 / 6.0 * 1.5 + 16.0 * eps * vmax / h;
    let m = 3000;
    let mut checked = 0;
    for k in 1..m {
        let t = tm * k as f64 / m as f64;
        if bps.iter().any(|&b| (t - b).abs() < 2.0 * h) {
            continue;
        }
        let (_, v, a) = shape.unit_state(t);
        let (up, vp, _) = shape.unit_state(t + h);
        let (um, vm, _) = shape.unit_state(t - h);
        let dv = (up - um) / (2.0 * h);
        let da = (vp - vm) / (2.0 * h);
        assert!(
            (v - dv).abs() <= tol_v,
            "u̇ at t = {t}: {v} vs {dv} (tol {tol_v})"
        );
        assert!(
            (a - da).abs() <= tol_a,
            "ü at t = {t}: {a} vs {da} (tol {tol_a})"
        );
        checked += 1;
    }
    assert!(checked > m / 2, "too few points checked: {checked}");
}

/// Residual-vibration amplitude of the SDOF oscillator x'' + 2ζω x' + ω² x = ω² u(t) driven by
/// the unit motion from rest at x = 0, measured at t_m as the envelope amplitude of the free
/// vibration about x = 1: √(e² + ((ė + ζω e)/ω_d)²), e = x − 1.
///
/// Integrated with classical RK4 on each interval between breakpoints (so the forcing is
/// smooth within every step and the method keeps its 4th order), with steps ≤ 2π/(ω·4000):
/// global error ~ (ω h)⁴ ≈ 1e-12 relative.
pub(crate) fn sdof_residual(shape: &dyn UnitMotion, f_hz: f64, zeta: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let f = |t: f64, x: f64, v: f64| -> (f64, f64) {
        let u = shape.unit_state(t).0;
        (v, w * w * (u - x) - 2.0 * zeta * w * v)
    };
    let mut bps = shape.breakpoints();
    bps.sort_by(f64::total_cmp);
    bps.dedup();
    let hmax = 2.0 * std::f64::consts::PI / w / 4000.0;
    let (mut x, mut v) = (0.0, 0.0);
    for seg in bps.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        if b <= a {
            continue;
        }
        let n = ((b - a) / hmax).ceil().max(1.0) as usize;
        let h = (b - a) / n as f64;
        // Evaluate the forcing strictly inside the segment so a jump at an end is not seen.
        let inside = |t: f64| t.clamp(a + 1e-13 * (b - a), b - 1e-13 * (b - a));
        for k in 0..n {
            let t = a + k as f64 * h;
            let (k1x, k1v) = f(inside(t), x, v);
            let (k2x, k2v) = f(inside(t + 0.5 * h), x + 0.5 * h * k1x, v + 0.5 * h * k1v);
            let (k3x, k3v) = f(inside(t + 0.5 * h), x + 0.5 * h * k2x, v + 0.5 * h * k2v);
            let (k4x, k4v) = f(inside(t + h), x + h * k3x, v + h * k3v);
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
    let e = x - 1.0;
    (e * e + ((v + zeta * w * e) / wd).powi(2)).sqrt()
}
