//! `moving-mass tune` as a user meets it: the paper's case end to end, the files it writes,
//! `simulate` on `recommended.toml` reproducing the reported numbers, and bad flags.

mod common;

use common::{cmd, simulate_json};
use serde_json::Value;

fn rms2(row: &Value) -> f64 {
    row["rms"]["residual"]["dynamic_deflection_m"]
        .as_f64()
        .unwrap()
}

fn row<'a>(report: &'a Value, label: &str) -> &'a Value {
    report["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["label"] == label)
        .unwrap()
}

/// The paper's case with the full continuous model (`--example midspan-stop`: L = 10 m, stop
/// at mid-span, t_m = 3 s, 100 elements, Δt = 1 ms), all kinds.
#[test]
fn paper_case_recommended_profile_is_reproduced_by_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tune");
    let run = cmd()
        .args(["tune", "--example", "midspan-stop", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8(run.stdout).unwrap();
    assert!(run.status.success(), "{stdout}");
    assert!(
        stdout.contains("f_1m = 1.5830 Hz, T_1m = 0.6317 s"),
        "{stdout}"
    );
    assert!(stdout.contains("* recommended: "), "{stdout}");
    assert!(stdout.contains("recommendation rule: "), "{stdout}");
    for f in [
        "recommended.toml",
        "tune.json",
        "residual.svg",
        "residual.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("tune.json")).unwrap()).unwrap();
    let best = &report["rows"][report["recommended"].as_u64().unwrap() as usize];
    let unshaped = row(&report, "unshaped");
    let rule = row(&report, "rule");
    // At least 90 % below the unshaped move, and below the rule t_a = t_d = T_1m.
    assert!(rms2(best) <= 0.1 * rms2(unshaped), "{best}");
    assert!(best["reduction"].as_f64().unwrap() >= 0.9);
    assert!(rms2(best) < rms2(rule), "{best} vs {rule}");
    // `simulate recommended.toml --json` gives exactly the reported levels.
    let summary = simulate_json(&out.join("recommended.toml"));
    assert_eq!(summary["rms"], best["rms"]);
    assert_eq!(summary["move_time_s"], best["move_time_s"]);
    assert_eq!(summary["steps"].as_u64(), Some(5000));
}

/// A small scenario file (the paper's case on a coarse model) for the quick checks.
fn coarse_file(dir: &std::path::Path) -> std::path::PathBuf {
    let out = cmd().args(["example", "midspan-stop"]).output().unwrap();
    let text = String::from_utf8(out.stdout)
        .unwrap()
        .replace("elements = 100", "elements = 20")
        .replace("time_step = 1e-3", "time_step = 5e-3");
    let path = dir.join("coarse.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn json_output_is_tune_json_and_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let file = coarse_file(dir.path());
    let run = |out: &str| {
        let o = cmd()
            .arg("tune")
            .arg(&file)
            .args(["--kinds", "cycloidal,trapezoidal", "--json", "--out"])
            .arg(dir.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success());
        o.stdout
    };
    let a = run("a");
    assert_eq!(a, std::fs::read(dir.path().join("a/tune.json")).unwrap());
    assert_eq!(a, run("b"));
    assert_eq!(
        std::fs::read(dir.path().join("a/recommended.toml")).unwrap(),
        std::fs::read(dir.path().join("b/recommended.toml")).unwrap()
    );
    let report: Value = serde_json::from_slice(&a).unwrap();
    let labels: Vec<&str> = report["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["unshaped", "rule", "trapezoidal", "cycloidal"]);
    // recommended.toml is a full scenario that simulate reproduces.
    let best = &report["rows"][report["recommended"].as_u64().unwrap() as usize];
    let summary = simulate_json(&dir.path().join("a/recommended.toml"));
    assert_eq!(summary["rms"], best["rms"]);
}

#[test]
fn bad_flags_exit_2_with_one_line_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let cases: &[(&[&str], &str)] = &[
        (&["--kinds", "trapezoidal,bang-bang"], "--kinds"),
        (&["--payload-range", "1.2:0.8"], "--payload-range"),
        (&["--payload-range", "0.8"], "--payload-range"),
        (&["--payload-range", "-1:2"], "--payload-range"),
        (&["--max-residual", "-1e-4"], "--max-residual"),
        (&["--max-residual", "abc"], "--max-residual"),
        (&["--move-time", "0"], "--move-time"),
        (&["--move-time", "-3"], "--move-time"),
        (&["--scheme", "fast"], "--scheme"),
        (&["--stop-range", "6:4"], "--stop-range"),
        (&["--stop-range", "4"], "--stop-range"),
        (&["--stop-range", "-1:4"], "--stop-range"),
        (&["--stop-range", "4:x"], "--stop-range"),
        (&["--stop-range", "4:11"], "--stop-range"),
    ];
    for (args, flag) in cases {
        let o = cmd()
            .args(["tune", "--example", "midspan-stop", "--out"])
            .arg(&out)
            .args(*args)
            .output()
            .unwrap();
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote output");
    }
}

/// Issue 14: `--scheme modal` searches with the modal scheme, then simulates the recommendation
/// with the scenario's own (continuous) scheme: the printed verified rms is what `simulate` on
/// `recommended.toml` gives, and that file keeps the continuous scheme.
#[test]
fn scheme_flag_searches_modal_and_verifies_with_the_scenarios_scheme() {
    let dir = tempfile::tempdir().unwrap();
    let file = coarse_file(dir.path());
    let out = dir.path().join("t");
    let o = cmd()
        .arg("tune")
        .arg(&file)
        .args(["--kinds", "trapezoidal", "--scheme", "modal", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(o.status.success(), "{text}");
    let line = text
        .lines()
        .find(|l| l.contains("verified with the scenario's continuous scheme"))
        .unwrap_or_else(|| panic!("no verification line in {text}"));
    assert!(line.contains("searched with modal"), "{line}");
    let rec = std::fs::read_to_string(out.join("recommended.toml")).unwrap();
    assert!(rec.contains("scheme = \"continuous\""), "{rec}");
    let summary = simulate_json(&out.join("recommended.toml"));
    assert_eq!(summary["scheme"], "continuous");
    let mm = summary["rms"]["residual"]["dynamic_deflection_m"]
        .as_f64()
        .unwrap()
        * 1e3;
    // the verification line prints that rms in mm with 4 significant figures
    let printed = line.split("Region-2 rms ").nth(1).unwrap();
    let printed: f64 = printed.split(' ').next().unwrap().parse().unwrap();
    assert!((printed / mm - 1.0).abs() < 1e-3, "{printed} vs {mm}");
}

/// Issue 13's goal on `example` with drive limits (V m/s, A m/s², J m/s³): with the residual
/// bound at 5 % of the time-optimal move's Region-2 rms, the recommended move (searching
/// `kinds`) is shorter than the shortest of time-optimal+zv/zvd/ei that meets the same bound.
/// The search runs with the modal scheme (verified with the continuous one); every searched
/// row and the recommendation keep within the limits, and the recommended scenario's peaks
/// (`profile --format json` on recommended.toml) are within them too. Returns the ratio of
/// the move times and the recommended row's label.
fn drive_goal(example: &str, (v, a, j): (f64, f64, f64), kinds: &str) -> (f64, String) {
    let dir = tempfile::tempdir().unwrap();
    let (vs, as_, js) = (v.to_string(), a.to_string(), j.to_string());
    let limits = [
        "--max-velocity",
        vs.as_str(),
        "--max-acceleration",
        as_.as_str(),
        "--max-jerk",
        js.as_str(),
    ];
    let tune = |extra: &[&str]| -> Value {
        let o = cmd()
            .args(["tune", "--example", example, "--scheme", "modal"])
            .args(limits)
            .args(extra)
            .arg("--json")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    // The time-optimal move's residual (the baselines do not depend on the searched kinds).
    let first = tune(&["--kinds", "cycloidal", "--move-time", "30"]);
    let bound = 0.05 * rms2(row(&first, "time-optimal"));
    let out = dir.path().join("goal");
    let bound_text = format!("{bound:e}");
    let report = tune(&[
        "--kinds",
        kinds,
        "--max-residual",
        &bound_text,
        "--out",
        out.to_str().unwrap(),
    ]);
    let rows = report["rows"].as_array().unwrap();
    let best = &rows[report["recommended"].as_u64().unwrap() as usize];
    let baseline = ["time-optimal+zv", "time-optimal+zvd", "time-optimal+ei"]
        .iter()
        .map(|l| row(&report, l))
        .filter(|r| r["feasible"] == true)
        .map(|r| r["move_time_s"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    let t = best["move_time_s"].as_f64().unwrap();
    println!(
        "{example} goal: bound {bound:e} m; recommended {} t_m = {t} s, best shaped \
         time-optimal meeting it t_m = {baseline} s, ratio {}",
        best["label"],
        t / baseline
    );
    assert!(rms2(best) <= bound);
    // No searched row outside the limits (backed off by the margin, so within them too).
    for r in rows.iter().filter(|r| r["role"].is_object()) {
        assert_eq!(r["within_drive"], true, "{}", r["label"]);
        assert!(r["peak_velocity_m_s"].as_f64().unwrap() <= v);
        assert!(r["peak_acceleration_m_s2"].as_f64().unwrap() <= a);
        assert!(r["peak_jerk_m_s3"].as_f64().unwrap() <= j);
    }
    assert_eq!(report["recommended_within_drive"], true);
    let p = cmd()
        .arg("profile")
        .arg(out.join("recommended.toml"))
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(p.status.success());
    let peaks: Value = serde_json::from_slice(&p.stdout).unwrap();
    assert!(peaks["peak_velocity_m_s"].as_f64().unwrap() <= v);
    assert!(peaks["peak_acceleration_m_s2"].as_f64().unwrap() <= a);
    assert!(peaks["peak_jerk_m_s3"].as_f64().unwrap() <= j);
    // recommended.toml replays the recommendation: the same Region-2 rms from `simulate`
    // with the search's scheme (the table's rms is that simulation's, so to rounding).
    let text = std::fs::read_to_string(out.join("recommended.toml")).unwrap();
    assert!(text.contains("[solver]\n"), "{text}");
    let modal = out.join("recommended-modal.toml");
    std::fs::write(
        &modal,
        text.replace("[solver]\n", "[solver]\nscheme = \"modal\"\n"),
    )
    .unwrap();
    let replay = simulate_json(&modal);
    let r = replay["rms"]["residual"]["dynamic_deflection_m"]
        .as_f64()
        .unwrap();
    assert!((r / rms2(best) - 1.0).abs() < 1e-9, "{r} vs {}", rms2(best));
    (t / baseline, best["label"].as_str().unwrap().to_string())
}

/// The gantry example (a 3 m aluminium cantilever, 20 kg carriage over 2 m, tip sensor,
/// undamped), V = 2 m/s, A = 5 m/s², J = 100 m/s³.
#[test]
fn goal_recommendation_beats_the_shaped_time_optimal_moves_on_the_gantry() {
    let (ratio, _) = drive_goal(
        "gantry-cantilever",
        (2.0, 5.0, 100.0),
        "s-curve,shaped,limits",
    );
    assert!(ratio < 1.0, "ratio {ratio}");
}

/// The crane example (a 16 m clamped girder, 5 t trolley from 2 m to 12 m, ζ = 1.3 % at
/// 13.3 Hz), V = 1 m/s, A = 0.5 m/s², J = 5 m/s³: the vibration the acceleration excites has
/// decayed by the stop, so the time-optimal move with its deceleration alone shaped (a
/// `limits` profile with `shaper`, T_1m/4 longer) beats the whole move shaped (T_1m/2
/// longer).
#[test]
fn goal_recommendation_beats_the_shaped_time_optimal_moves_on_the_crane() {
    let (ratio, label) = drive_goal("crane-clamped", (1.0, 0.5, 5.0), "limits");
    assert!(label.starts_with("phased-"), "{label}");
    assert!(ratio < 1.0, "ratio {ratio}");
}
