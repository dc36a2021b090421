//! `moving-mass tune` with a hoisted payload (issue 12): the `crane-payload` example's
//! recommendation cuts both residuals (girder deflection and payload sway) by at least 90 %,
//! its shaper cancels f_1m and the pendulum's f_p, and `simulate recommended.toml` replays it
//! exactly; the payload-only options are refused without a payload.

mod common;

use common::{cmd, simulate_json};
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The shaped kinds only (the two-frequency shapers; the other kinds cost the run time), the
/// payload band at its nominal value: the default objective `both`, the default rope band.
#[test]
fn crane_payload_recommendation_cuts_both_residuals_and_replays() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tune");
    let run = cmd()
        .args([
            "tune",
            "--example",
            "crane-payload",
            "--kinds",
            "shaped",
            "--payload-range",
            "1:1",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8(run.stdout).unwrap();
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("residual objective: both"), "{stdout}");
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("tune.json")).unwrap()).unwrap();
    assert_eq!(report["residual_objective"], "both");
    let best = &report["rows"][report["recommended"].as_u64().unwrap() as usize];
    // The goal: both residuals at least 90 % below the unshaped move's.
    assert!(f(&best["reduction"]) >= 0.9, "{best}");
    assert!(f(&best["sway_reduction"]) >= 0.9, "{best}");
    // Every row shows both residuals.
    for row in report["rows"].as_array().unwrap() {
        assert!(row["residual_sway_rms_rad"].is_number(), "{row}");
        assert!(row["sway_reduction"].is_number(), "{row}");
    }
    // The shaper is the product of the same shaper at f_1m and at f_p = √(g/l)/2π
    // (g = 9.81 m/s², l = 4 m): its impulses come in pairs of clusters 1/(2 f_p) apart
    // for ZV, and it starts with an impulse at 0.
    let label = best["label"].as_str().unwrap();
    assert!(
        label.starts_with("shaped-") && label.contains('×'),
        "{label}"
    );
    let fp = (9.81_f64 / 4.0).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        (f(&report["stop_mode"]["pendulum_frequency_hz"]) - fp).abs() < 1e-9 * fp,
        "{}",
        report["stop_mode"]
    );
    let impulses = best["shaper_impulses"].as_array().unwrap();
    let last = f(&impulses.last().unwrap()[0]);
    // ZV×ZV lasts 1/(2 f_p) + 1/(2 f_d1) > 1/(2 f_p); ZVD and EI twice that.
    assert!(last > 0.5 / fp, "{last}");
    // `simulate recommended.toml --json` gives exactly the row's levels, sway included.
    let toml = std::fs::read_to_string(out.join("recommended.toml")).unwrap();
    assert!(toml.contains("shaper_frequencies = ["), "{toml}");
    let summary = simulate_json(&out.join("recommended.toml"));
    assert_eq!(summary["rms"], best["rms"]);
    assert_eq!(
        summary["rms"]["residual"]["sway_angle_rad"],
        best["residual_sway_rms_rad"]
    );
    assert_eq!(summary["move_time_s"], best["move_time_s"]);
}

/// `--objective sway|both` and `--max-sway` need a payload; bad values name the flag; all exit
/// 2 with one line on stderr.
#[test]
fn payload_options_are_checked() {
    for (args, flag) in [
        (
            vec!["--example", "midspan-stop", "--objective", "sway"],
            "--objective",
        ),
        (
            vec!["--example", "midspan-stop", "--objective", "deck"],
            "--objective",
        ),
        (
            vec!["--example", "crane-payload", "--rope-range", "0:1.1"],
            "--rope-range",
        ),
        (
            vec!["--example", "crane-payload", "--max-sway", "0.01"],
            "--max-sway",
        ),
        (
            vec![
                "--example",
                "midspan-stop",
                "--max-residual",
                "1e-4",
                "--max-sway",
                "0.01",
            ],
            "--max-sway",
        ),
    ] {
        let run = cmd().arg("tune").args(&args).output().unwrap();
        let err = String::from_utf8(run.stderr).unwrap();
        assert_eq!(run.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
}
