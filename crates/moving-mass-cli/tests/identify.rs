//! `identify` and `calibrate` as a user meets them: a simulation's own log in, JSON and files
//! out; garbage and impossible requests refused with one line and exit code 2, nothing
//! written.

mod common;

use common::{assert_success, cmd, example, simulate_into};

/// `midspan-stop` with 4 s of residual and ζ₁ ≈ 0.01 (η = 0.2 1/s), E scaled by `e_factor`.
fn scenario_text(e_factor: f64) -> String {
    let text = example("midspan-stop")
        .replace("residual_time = 2.0", "residual_time = 4.0")
        .replace(
            "youngs_modulus = 206.8e9",
            &format!("youngs_modulus = {}", 206.8e9 * e_factor),
        );
    assert!(text.contains("residual_time = 4.0"));
    format!("{text}\n[damping]\nmass_coefficient = 0.2\n")
}

/// Simulates `text` into `dir/sim`; returns the log's path.
fn simulate(dir: &std::path::Path, text: &str) -> std::path::PathBuf {
    let path = dir.join("machine.toml");
    std::fs::write(&path, text).unwrap();
    let out = simulate_into(&path, &dir.join("sim"));
    assert_success(&out);
    dir.join("sim/timeseries.csv")
}

#[test]
fn identify_reads_a_simulation_log_and_writes_json_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let log = simulate(dir.path(), &scenario_text(1.0));
    let out = cmd()
        .arg("identify")
        .arg(&log)
        .args(["--json", "--modes", "2", "--out"])
        .arg(dir.path().join("id"))
        .output()
        .unwrap();
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["sample_rate_hz"].as_f64(), Some(1000.0));
    // The default window starts when the mass has stopped, at t_m = 3 s.
    assert_eq!(v["start_time_s"].as_f64(), Some(3.0));
    let modes = v["modes"].as_array().unwrap();
    assert!(!modes.is_empty() && modes.len() <= 2);
    for key in [
        "frequency_hz",
        "damping_ratio",
        "amplitude",
        "frequency_std_hz",
        "damping_ratio_std",
    ] {
        assert!(modes[0][key].is_number(), "{key}");
    }
    // f_1m of the scenario: the point-mass frequency equation gives 1.58297 Hz (see the
    // library's identify tests); the simulated log's mode 1 within 0.2 %.
    let f = modes[0]["frequency_hz"].as_f64().unwrap();
    assert!((f / 1.582975 - 1.0).abs() < 2e-3, "{f}");
    for f in ["identify.json", "spectrum.svg", "spectrum.png"] {
        assert!(dir.path().join("id").join(f).exists(), "{f}");
    }
    // simulate's plot has the residual spectrum panel.
    let svg = std::fs::read_to_string(dir.path().join("sim/response.svg")).unwrap();
    assert!(svg.contains("Spectrum of the residual vibration"));
}

/// Runs identify on a log `text`; returns (exit code, stderr, whether `out` got anything).
fn identify_text(text: &str, extra: &[&str]) -> (i32, String, bool) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("log.csv");
    std::fs::write(&path, text).unwrap();
    let out_dir = dir.path().join("out");
    let out = cmd()
        .arg("identify")
        .arg(&path)
        .args(extra)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stderr).unwrap(),
        out_dir.exists(),
    )
}

#[test]
fn garbage_logs_get_one_line_and_exit_2() {
    let rows = |f: &dyn Fn(usize) -> String| -> String {
        let mut s = String::from("time_s,acceleration_m_s2\n");
        for i in 0..100 {
            s.push_str(&f(i));
            s.push('\n');
        }
        s
    };
    let sine = |i: usize| format!("{},{}", i as f64 * 0.01, (i as f64 * 0.5).sin());
    let cases: Vec<(String, Vec<&str>, &str)> = vec![
        (
            rows(&|i| format!("{},1.5", i as f64 * 0.01)),
            vec![],
            "is constant",
        ),
        (
            rows(&|i| if i == 40 { "0.4,NaN".into() } else { sine(i) }),
            vec![],
            "acceleration_m_s2: line 42: must be a finite number",
        ),
        (
            rows(&|i| if i == 40 { "0.2,1".into() } else { sine(i) }),
            vec![],
            "time_s: line 42: times must increase strictly",
        ),
        (
            "time_s,acceleration_m_s2\n0,1\n0.01,2\n".into(),
            vec![],
            "needs at least 16 samples",
        ),
        (
            rows(&sine),
            vec!["--column", "deflection_m"],
            "no \"deflection_m\" column",
        ),
        (
            rows(&sine),
            vec!["--modes", "0"],
            "--modes: must be a whole number in [1, 10]",
        ),
        (
            rows(&sine),
            vec!["--from", "7"],
            "--from: must be a time in the log",
        ),
    ];
    for (text, extra, want) in cases {
        let (code, err, wrote) = identify_text(&text, &extra);
        assert_eq!(code, 2, "{want}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(want), "want {want:?}, got {err}");
        assert!(
            err.contains("log.csv") || err.starts_with("error: --"),
            "{err}"
        );
        assert!(!wrote, "{want}: wrote output");
    }
}

#[test]
fn calibrate_from_a_stiffer_machine_recovers_ei_and_refuses_the_impossible() {
    let dir = tempfile::tempdir().unwrap();
    // The machine's E is 7 % higher; the nominal scenario is calibrated on its log.
    let log = simulate(dir.path(), &scenario_text(1.07));
    let nominal = dir.path().join("nominal.toml");
    std::fs::write(&nominal, scenario_text(1.0)).unwrap();
    let out_dir = dir.path().join("cal");
    let out = cmd()
        .arg("calibrate")
        .arg(&nominal)
        .arg("--from-log")
        .arg(&log)
        .args(["--adjust", "second_moment", "--json", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let after = v["changes"][0]["after"].as_f64().unwrap();
    // Only EI enters: I must grow by E's factor, 1.07, within 0.5 %.
    println!("calibrated I / I = {} (E ratio 1.07)", after / 1.04e-6);
    assert!((after / 1.04e-6 / 1.07 - 1.0).abs() < 5e-3, "{after}");
    let calibrated = std::fs::read_to_string(out_dir.join("calibrated.toml")).unwrap();
    assert!(calibrated.contains("# The paper's residual-vibration case"));
    let written: f64 = calibrated
        .lines()
        .find_map(|l| l.strip_prefix("second_moment = "))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap();
    assert_eq!(written, after);
    for f in ["calibrate.json", "calibration.svg", "calibration.png"] {
        assert!(out_dir.join(f).exists(), "{f}");
    }
    // The calibrated file simulates.
    let sim = cmd()
        .arg("simulate")
        .arg(out_dir.join("calibrated.toml"))
        .output()
        .unwrap();
    assert!(sim.status.success());

    // No admissible I reaches 1e8 Hz: exit 2, one line, nothing written.
    let refused = dir.path().join("refused");
    let out = cmd()
        .arg("calibrate")
        .arg(&nominal)
        .args(["--frequency", "1e8", "--adjust", "second_moment", "--out"])
        .arg(&refused)
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("--frequency: 1e8 Hz cannot be matched"),
        "{err}"
    );
    assert!(!refused.exists());
    // Damping without a measured ratio, and an unknown --adjust.
    for (args, want) in [
        (
            vec!["--frequency", "1.6", "--adjust", "damping"],
            "--damping-ratio",
        ),
        (
            vec!["--frequency", "1.6", "--adjust", "length"],
            "--adjust: must be one of",
        ),
    ] {
        let out = cmd()
            .arg("calibrate")
            .arg(&nominal)
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(want) && err.lines().count() == 1, "{err}");
    }
}
