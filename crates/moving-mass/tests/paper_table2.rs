//! The paper's Table 2 (vibration levels for q_p = [10, 0, 10]) with the paper's nodal scheme.
//!
//! Tolerances: the issue asks for the first column within 5 % and the four reductions within
//! 10 percentage points. The paper prints plain sample rms; we report the time-weighted rms,
//! which equals it on the uniform steps of the unshaped case. The independent NumPy
//! re-implementation in `docs/paper-notes.md` gives 3.317 / 0.617 / 5.447 / 1.651 for
//! the unshaped column, and the time-weighted 1.099 / 0.191 / 1.258 / 0.376 for the shaped one;
//! we also hold our numbers to those within 1 % (a different code of the same equations should
//! agree far more closely than the paper's rounding).

mod common;

use moving_mass::analysis::{Summary, summarize};

fn levels(s: &Summary) -> [f64; 4] {
    [
        s.rms.motion.dynamic_deflection_m.unwrap() * 1e3,
        s.rms.motion.acceleration_m_s2.unwrap(),
        s.rms.residual.dynamic_deflection_m.unwrap() * 1e3,
        s.rms.residual.acceleration_m_s2.unwrap(),
    ]
}

#[test]
fn table2_unshaped_column_within_5_percent_of_the_paper() {
    let s = summarize(&common::model("table2-unshaped")).unwrap();
    let ours = levels(&s);
    let paper = [3.32, 0.62, 5.41, 1.64];
    let reimpl = [3.317, 0.617, 5.447, 1.651];
    for i in 0..4 {
        let rel = (ours[i] - paper[i]).abs() / paper[i];
        assert!(rel < 0.05, "row {i}: ours {} paper {}", ours[i], paper[i]);
        let rel = (ours[i] - reimpl[i]).abs() / reimpl[i];
        assert!(
            rel < 0.01,
            "row {i}: ours {} re-implementation {}",
            ours[i],
            reimpl[i]
        );
    }
}

#[test]
fn table2_reductions_within_10_points_of_the_paper() {
    let u = levels(&summarize(&common::model("table2-unshaped")).unwrap());
    let s = levels(&summarize(&common::model("table2-shaped")).unwrap());
    let shaped_reimpl = [1.099, 0.191, 1.258, 0.376];
    let paper = [66.0, 68.0, 77.0, 77.0];
    for i in 0..4 {
        let reduction = 100.0 * (u[i] - s[i]) / u[i];
        assert!(
            (reduction - paper[i]).abs() < 10.0,
            "row {i}: {reduction:.1} % vs {} %",
            paper[i]
        );
        assert!(
            (s[i] - shaped_reimpl[i]).abs() / shaped_reimpl[i] < 0.01,
            "row {i}: {}",
            s[i]
        );
    }
}

#[test]
fn example1_starts_from_the_exact_self_weight_sag() {
    // Erratum 1: the paper prints −20.9058 mm, half of 5qL⁴/(384EI) = 41.811 mm.
    let s = summarize(&common::model("example1")).unwrap();
    let q = 7820.0 * 9.0024e-4 * 9.81;
    let exact = -5.0 * q * 1e4 / (384.0 * 206.8e9 * 1.04e-6);
    assert!(((s.initial_deflection_m - exact) / exact).abs() < 1e-9);
    assert_eq!(s.steps, 200);
    // The mass crossing adds a dynamic sag; the largest total deflection is well beyond the
    // static sag with the mass at mid-span (exact: self-weight + m g L³/(48 EI) = 41.8 + 66.5 = 108.3 mm).
    let with_mass = exact - 70.0 * 9.81 * 1e3 / (48.0 * 206.8e9 * 1.04e-6);
    assert!(s.min_deflection_m < with_mass);
}
