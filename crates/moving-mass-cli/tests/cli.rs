//! The command line as a user meets it: exit codes, one-line errors, whole outputs.

mod common;

use common::{assert_success, cmd, example, holds_anything, simulate_into};

/// Writes a scenario edited from `example1` and runs simulate on it with --out; returns
/// (exit code, stderr, whether the output directory holds anything).
fn run_edited(from: &str, to: &str) -> (i32, String, bool) {
    let dir = tempfile::tempdir().unwrap();
    let text = example("table2-unshaped");
    assert!(text.contains(from), "{from}");
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let out_dir = dir.path().join("out");
    let out = simulate_into(&path, &out_dir);
    let wrote = holds_anything(&out_dir);
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stderr).unwrap(),
        wrote,
    )
}

#[test]
fn bad_scenarios_get_one_line_naming_the_field_and_exit_2() {
    let cases = [
        ("length = 10.0", "length = -10.0", "beam.length"),
        ("stop = 10.0", "stop = 12.0", "load.stop"),
        ("decel_time = 0.0", "decel_time = 3.5", "profile.decel_time"),
        ("elements = 200", "elements = 0", "beam.elements"),
        ("elements = 200", "elements = 1000000000", "beam.elements"),
        ("mass = 70.0", "mass = nan", "load.mass"),
        ("length = 10.0", "lenght = 10.0", "beam.lenght"),
        ("gamma = 0.005", "gamma = \"high\"", "solver.gamma"),
        (
            "scheme = \"nodal\"",
            "scheme = \"nodal\"\ntime_step = 0.001",
            "solver.time_step",
        ),
        ("stop = 10.0", "stop = 5.01", "load.stop"),
    ];
    for (from, to, field) in cases {
        let (code, err, wrote) = run_edited(from, to);
        assert_eq!(code, 2, "{to}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{to}: {err}");
        assert!(err.contains(field), "{to}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(!wrote, "{to}: output written");
    }
}

/// Issue 9 items 1 and 3: a step count past usize panicked (exit 101, "capacity overflow"),
/// and g = 1e200 or a denormal t_a ran to exit 0 with NaN in the outputs. Each is now refused
/// up front with a finite range.
#[test]
fn absurd_values_are_refused_with_their_range_not_run() {
    let cases = [
        (
            "residual_step = 0.005",
            "residual_step = 1e-20",
            "profile.residual_step: must be a finite number in [1e-12, 1e4] s (got 1e-20)",
        ),
        (
            "residual_step = 0.005",
            "residual_step = 1e-11",
            "profile.residual_step: gives 2.000e11 steps; at most 20000000 are allowed",
        ),
        (
            "gravity = 9.81",
            "gravity = 1e200",
            "load.gravity: must be a finite number in [0, 100] m/s^2 (got 1e200)",
        ),
        (
            "accel_time = 0.0",
            "accel_time = 5e-324",
            "profile.accel_time: must be 0 or at least 1e-9 t_m = 3e-9 s (got 5e-324 s)",
        ),
        (
            "youngs_modulus = 206.8e9",
            "youngs_modulus = 1e300",
            "beam.youngs_modulus: must be a finite number in [1, 1e14] Pa (got 1e300)",
        ),
    ];
    for (from, to, says) in cases {
        let (code, err, wrote) = run_edited(from, to);
        assert_eq!(code, 2, "{to}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{to}: {err}");
        assert!(err.contains(says), "{to}: {err}");
        assert!(!wrote, "{to}: output written");
    }
}

/// A numerical failure is exit 1 with one line "numerical failure: ... (likely cause: ...)",
/// and nothing written: here a 1 µm beam with the smallest E, ρ, A and I allowed carries
/// 1e7 kg, so the mass matrix's pivots vanish beside the mass.
#[test]
fn a_numerical_failure_exits_1_with_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("extreme.toml");
    std::fs::write(
        &path,
        "[beam]\nlength = 1e-6\nelements = 5000\nyoungs_modulus = 1.0\ndensity = 0.1\n\
         area = 1e-14\nsecond_moment = 1e-30\n[load]\nmass = 1e7\nstart = 0.0\nstop = 1e-6\n\
         gravity = 100.0\n[profile]\nkind = \"trapezoidal\"\nmove_time = 1e-6\n",
    )
    .unwrap();
    let out_dir = dir.path().join("out");
    let out = simulate_into(&path, &out_dir);
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    let errors: Vec<&str> = err
        .lines()
        .filter(|l| !l.starts_with("warning: "))
        .collect();
    assert_eq!(errors.len(), 1, "{err}");
    assert!(
        errors[0].starts_with("error: numerical failure: ")
            && errors[0].contains("(likely cause: "),
        "{err}"
    );
    assert!(!out_dir.exists());
}

/// Units sanity: E given in GPa runs (exit 0, same numbers as ever), with a one-line warning on
/// stderr and under `warnings` in summary.json.
#[test]
fn a_unit_slip_is_warned_about_on_stderr_and_in_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let text = example("table2-unshaped").replacen(
        "youngs_modulus = 206.8e9",
        "youngs_modulus = 206.8",
        1,
    );
    let path = dir.path().join("gpa.toml");
    std::fs::write(&path, text).unwrap();
    let out = simulate_into(&path, dir.path());
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(0), "{err}");
    let expected = "warning: beam.youngs_modulus = 206.8 Pa is unusual for a beam (1e8 to 1e13 Pa): did you mean 206.8e9 (given in GPa)?";
    assert_eq!(err.lines().next(), Some(expected), "{err}");
    assert!(err.lines().all(|l| l.starts_with("warning: ")), "{err}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("summary.json")).unwrap()).unwrap();
    let warnings = summary["warnings"].as_array().unwrap();
    assert_eq!(warnings[0], expected.trim_start_matches("warning: "));
    assert_eq!(warnings.len(), err.lines().count());
    // without the slip: no warnings, an empty list
    let out = cmd()
        .args(["simulate", "--example", "table2-unshaped", "--json"])
        .output()
        .unwrap();
    assert!(out.stderr.is_empty());
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["warnings"], serde_json::json!([]));
}

#[test]
fn profile_keys_are_read_by_kind_and_refused_where_the_kind_does_not_use_them() {
    let kind = "kind = \"trapezoidal\"";
    // Each error is on the line of its key: [profile] is line 19, `kind` line 20.
    let cases = [
        (
            format!("{kind}\njerk_time = 0.1"),
            ":21: profile.jerk_time: is not used by kind = \"trapezoidal\"; remove it",
        ),
        (
            format!("{kind}\nshaper = \"zv\""),
            ":21: profile.shaper: is not used by kind = \"trapezoidal\"",
        ),
        (
            "kind = \"trapezoid\"".to_string(),
            ":20: profile.kind: must be \"trapezoidal\", \"s-curve\", \"cycloidal\", \"shaped\", \"table\" or \"limits\" (got \"trapezoid\")",
        ),
        (
            "kind = \"shaped\"\nshaper = \"zx\"".to_string(),
            ":21: profile.shaper: must be \"zv\", \"zvd\" or \"ei\" (got \"zx\")",
        ),
    ];
    for (to, message) in cases {
        let (code, err, wrote) = run_edited(kind, &to);
        assert_eq!(code, 2, "{to}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{to}: {err}");
        assert!(err.contains(message), "{to}: {err}");
        assert!(!wrote, "{to}: output written");
    }
}

#[test]
fn unknown_example_and_missing_file_are_input_errors() {
    let out = cmd()
        .args(["simulate", "--example", "nope"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = cmd()
        .args(["simulate", "/nonexistent/scenario.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = cmd().args(["simulate"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn simulate_writes_whole_deterministic_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let run = |sub: &str| {
        let out = dir.path().join(sub);
        let o = cmd()
            .args(["simulate", "--example", "table2-shaped", "--json", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert_success(&o);
        (o.stdout, out)
    };
    let (json_a, a) = run("a");
    let (json_b, b) = run("b");
    assert_eq!(json_a, json_b);
    let v: serde_json::Value = serde_json::from_slice(&json_a).unwrap();
    for key in [
        "sensor_position_m",
        "steps",
        "initial_deflection_m",
        "min_deflection_m",
        "min_deflection_time_s",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    let r = &v["rms"];
    for region in ["motion", "residual"] {
        assert!(r[region]["dynamic_deflection_m"].as_f64().unwrap() > 0.0);
        assert!(r[region]["acceleration_m_s2"].as_f64().unwrap() > 0.0);
    }
    let mut names: Vec<_> = std::fs::read_dir(&a)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert!(
        names.contains(&"timeseries.csv".to_string())
            && names.contains(&"summary.json".to_string()),
        "{names:?}"
    );
    assert!(
        names.iter().all(|n| !n.starts_with('.')),
        "temporary files left: {names:?}"
    );
    for n in &names {
        assert_eq!(
            std::fs::read(a.join(n)).unwrap(),
            std::fs::read(b.join(n)).unwrap(),
            "{n} differs"
        );
    }
    let csv = std::fs::read_to_string(a.join("timeseries.csv")).unwrap();
    assert!(csv.starts_with("time_s,mass_position_m,mass_velocity_m_s,mass_acceleration_m_s2,deflection_m,static_deflection_m,dynamic_deflection_m,acceleration_m_s2\n"));
    assert_eq!(csv.lines().count(), 1 + 601);
}

#[test]
fn examples_are_listed_and_valid() {
    let out = cmd().arg("example").output().unwrap();
    let list = String::from_utf8(out.stdout).unwrap();
    for name in ["example1", "table2-unshaped", "table2-shaped"] {
        assert!(list.contains(name));
        let o = cmd()
            .args(["simulate", "--example", name])
            .output()
            .unwrap();
        assert!(o.status.success());
    }
}

#[test]
fn modal_reports_the_stop_and_the_positions() {
    let o = cmd()
        .args([
            "modal",
            "--example",
            "midspan-stop",
            "--positions",
            "5",
            "--modes",
            "2",
            "--json",
        ])
        .output()
        .unwrap();
    assert_success(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // the paper's Fig. 6 range: 2.7455 Hz with the mass on the pin, 1.5830 Hz at mid-span
    let stop = &v["stop"];
    assert_eq!(stop["position_m"].as_f64(), Some(5.0));
    assert!(
        stop.get("axial_hz").is_none(),
        "axial modes only with --axial"
    );
    let f1m = stop["bending_hz"][0].as_f64().unwrap();
    assert!((f1m - 1.58297).abs() < 1e-4, "{f1m}");
    let positions = v["positions"].as_array().unwrap();
    assert_eq!(positions.len(), 5);
    let f_pin = positions[0]["bending_hz"][0].as_f64().unwrap();
    assert!((f_pin - 2.74555).abs() < 1e-4, "{f_pin}");
    let dir = tempfile::tempdir().unwrap();
    let o = cmd()
        .args(["modal", "--example", "example1", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("f_1m = 2.7455 Hz, T_1m = 0.3642 s"), "{text}");
    let csv = std::fs::read_to_string(dir.path().join("modal.csv")).unwrap();
    assert!(csv.starts_with("position_m,bending_f1_hz,bending_f2_hz,bending_f3_hz\n"));
    for f in [
        "frequency.svg",
        "frequency.png",
        "mode-shapes.svg",
        "mode-shapes.png",
    ] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
}

#[test]
fn modal_keeps_bending_and_axial_modes_apart() {
    // A 0.8 m Example-1 beam: bending 429, 1716, 3861 Hz; axial (held at A only) 1607 Hz,
    // which a merged list would report as its second mode.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("short.toml");
    let text = example("midspan-stop")
        .replacen("length = 10.0", "length = 0.8", 1)
        .replacen("elements = 100", "elements = 40", 1)
        .replacen("stop = 5.0", "stop = 0.4", 1);
    std::fs::write(&path, text).unwrap();
    let run = |extra: &[&str]| {
        let o = cmd()
            .arg("modal")
            .arg(&path)
            .args(["--at", "0", "--modes", "3", "--json"])
            .args(extra)
            .output()
            .unwrap();
        assert_success(&o);
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    // Bare-beam closed forms (the mass sits on the pin at x = 0).
    let (e, rho, a, i, l) = (206.8e9_f64, 7820.0_f64, 9.0024e-4, 1.04e-6, 0.8_f64);
    let f1 = std::f64::consts::PI / (2.0 * l * l) * (e * i / (rho * a)).sqrt();
    let axial1 = (e / rho).sqrt() / (4.0 * l);
    let bending_only = run(&[]);
    let p = &bending_only["positions"][0];
    assert!(p.get("axial_hz").is_none());
    for k in 0..3 {
        let f = p["bending_hz"][k].as_f64().unwrap();
        let exact = ((k + 1) * (k + 1)) as f64 * f1;
        assert!(
            ((f - exact) / exact).abs() < 1e-5,
            "bending mode {}: {f}",
            k + 1
        );
    }
    let both = run(&["--axial"]);
    let p = &both["positions"][0];
    assert_eq!(p["bending_hz"], bending_only["positions"][0]["bending_hz"]);
    let a1 = p["axial_hz"][0].as_f64().unwrap();
    assert!(((a1 - axial1) / axial1).abs() < 1e-3, "axial mode 1: {a1}");
    let out = dir.path().join("out");
    let o = cmd()
        .arg("modal")
        .arg(&path)
        .args(["--modes", "2", "--axial", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    let csv = std::fs::read_to_string(out.join("modal.csv")).unwrap();
    assert!(
        csv.starts_with("position_m,bending_f1_hz,bending_f2_hz,axial_f1_hz,axial_f2_hz\n"),
        "{csv}"
    );
}

#[test]
fn modal_bad_input_exits_2() {
    for (args, field) in [
        (vec!["--at", "12"], "--at"),
        (vec!["--at", "-1"], "--at"),
        (vec!["--modes", "0"], "--modes"),
        (vec!["--modes", "1000000"], "--modes"),
        (vec!["--positions", "1"], "--positions"),
    ] {
        let o = cmd()
            .args(["modal", "--example", "example1"])
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(field) && err.trim_end().lines().count() == 1,
            "{args:?}: {err}"
        );
    }
}

#[test]
fn simulate_summary_has_the_stop_frequency() {
    let o = cmd()
        .args(["simulate", "--example", "midspan-stop", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = v["f1_stop_hz"].as_f64().unwrap();
    assert!(
        (f - 1.58297).abs() < 1e-4 && (v["t1_stop_s"].as_f64().unwrap() - 1.0 / f).abs() < 1e-12
    );
}

/// A measured-drive table sampled from a cycloid reproduces the cycloidal profile's residual
/// vibration (the spline through 31 samples differs from the cycloid by O(h⁴) in position), and
/// its CSV file is found relative to the scenario file.
#[test]
fn table_profile_from_a_csv_file_matches_the_profile_it_samples() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("time_s,position_m\n");
    for i in 0..=30 {
        let t = 3.0 * i as f64 / 30.0;
        let u =
            t / 3.0 - (2.0 * std::f64::consts::PI * t / 3.0).sin() / (2.0 * std::f64::consts::PI);
        csv.push_str(&format!("{t},{}\n", 5.0 * u));
    }
    std::fs::write(dir.path().join("drive.csv"), csv).unwrap();
    let base = example("midspan-stop");
    let strip = |s: &str| {
        s.lines()
            .filter(|l| {
                !l.starts_with("move_time")
                    && !l.starts_with("accel_time")
                    && !l.starts_with("decel_time")
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    let table = strip(&base).replace(
        "kind = \"trapezoidal\"",
        "kind = \"table\"\nfile = \"drive.csv\"",
    );
    let cyc = strip(&base).replace(
        "kind = \"trapezoidal\"",
        "kind = \"cycloidal\"\nmove_time = 3.0",
    );
    std::fs::write(dir.path().join("table.toml"), table).unwrap();
    std::fs::write(dir.path().join("cyc.toml"), cyc).unwrap();
    let rms2 = |name: &str| {
        let o = cmd()
            .current_dir("/")
            .arg("simulate")
            .arg(dir.path().join(name))
            .arg("--json")
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["rms"]["residual"]["dynamic_deflection_m"]
            .as_f64()
            .unwrap()
    };
    let (t, c) = (rms2("table.toml"), rms2("cyc.toml"));
    assert!((t - c).abs() < 0.05 * c, "table {t} vs cycloidal {c}");
}

/// Every scenario file shipped in `scenarios/` (one per profile kind among them) simulates
/// cleanly: exit 0, the files written, and a summary whose rms are finite numbers.
#[test]
fn every_shipped_scenario_simulates() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let mut kinds = std::collections::BTreeSet::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let table: toml::Table = text.parse().unwrap();
        // One [profile], or a cycle of [[moves]] each with its kind.
        let profiles = match table.get("moves").and_then(toml::Value::as_array) {
            Some(moves) => moves.clone(),
            None => vec![table["profile"].clone()],
        };
        for p in profiles {
            kinds.insert(p["kind"].as_str().unwrap().to_string());
        }
        let out = tempfile::tempdir().unwrap();
        let o = cmd()
            .arg("simulate")
            .arg(path)
            .arg("--json")
            .arg("--out")
            .arg(out.path())
            .output()
            .unwrap();
        let name = path.display();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let rms = v["rms"]["motion"]["dynamic_deflection_m"].as_f64();
        assert!(rms.is_some_and(f64::is_finite), "{name}: {v}");
        for f in ["timeseries.csv", "summary.json", "response.png"] {
            assert!(out.path().join(f).exists(), "{name}: {f}");
        }
    }
    for kind in ["trapezoidal", "s-curve", "cycloidal", "shaped", "table"] {
        assert!(
            kinds.contains(kind),
            "no scenario of kind {kind} in scenarios/"
        );
    }
}

/// Readable at any scale: a 3 m aluminium gantry sags by a quarter of a millimetre and its
/// residual vibration is tens of nanometres; the summary prints them with significant figures
/// and a fitting prefix, never as `0.000 mm`.
#[test]
fn tiny_deflections_print_with_significant_figures() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/gantry.toml");
    let o = cmd().arg("simulate").arg(&path).output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    // Mid-span sag under self-weight with the mass on the pin: 5 q L⁴ / (384 E I),
    // q = ρ A g = 2700 · 1.9e-3 · 9.81 N/m, L = 3 m, E I = 70e9 · 2.9e-6 N·m² → 261.465 µm.
    let q = 2700.0 * 1.9e-3 * 9.81;
    let exact_um = 5.0 * q * 3.0_f64.powi(4) / (384.0 * 70e9 * 2.9e-6) * 1e6;
    assert!((exact_um - 261.465).abs() < 1e-3, "{exact_um}");
    assert!(text.contains("initial deflection   -261.5 µm"), "{text}");
    let residual = text
        .lines()
        .find(|l| l.contains("rms after stopping"))
        .unwrap();
    assert!(residual.contains(" nm,"), "{residual}");
    assert!(
        !text.contains("0.000 mm") && !text.contains(" 0.000 "),
        "{text}"
    );
}

/// Runs `args` in `dir` with `--out dir/out`; returns (exit code, stderr, whether anything
/// was written to `out`).
fn run_in(dir: &std::path::Path, args: &[&str]) -> (i32, String, bool) {
    let out_dir = dir.join("out");
    let out = cmd()
        .current_dir(dir)
        .args(args)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    let wrote = holds_anything(&out_dir);
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stderr).unwrap(),
        wrote,
    )
}

/// Issue 9 item 6: TOML errors name the real key path and line, in a user's words.
#[test]
fn toml_errors_name_the_real_key_and_line() {
    let base = example("midspan-stop");
    let cases = [
        (
            base.replace("mass = 70.0\n", ""),
            "bad.toml:13: load.mass: is required in [load]",
        ),
        (
            format!("{base}\n[beam]\nlength = 2.0\n"),
            "bad.toml:33: beam: is given twice",
        ),
        (
            format!("{base}\n[extra]\nx = 1\n"),
            "bad.toml:33: extra: unknown section or key (allowed sections: beam, load, profile, moves, damping, solver, output, drive, payload)",
        ),
        (
            base.replace("[beam]", "[[beam]]"),
            "bad.toml:5: beam: must be a table [beam], not an array of tables [[beam]]",
        ),
        (
            base.replace("[load]", "[[load]]"),
            "bad.toml:13: load: must be a table [load], not an array of tables [[load]]",
        ),
        (
            base.replace("sensor = \"mid\"", "sensor = [\"mid\", 4.0]"),
            "bad.toml:31: output.sensor: must be \"mid\", \"stop\" or a position in m (got an array)",
        ),
        // Validation errors are located too.
        (
            base.replace("length = 10.0", "length = -10.0"),
            "bad.toml:6: beam.length: must be a finite number in [1e-6, 1e4] m (got -10)",
        ),
    ];
    for (text, expected) in cases {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("bad.toml"), &text).unwrap();
        let (code, err, wrote) = run_in(dir.path(), &["simulate", "bad.toml"]);
        assert_eq!(code, 2, "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with(&format!("error: {expected}")), "{err}");
        for word in ["f64", "u64", "struct", "untagged", "variant"] {
            assert!(!err.contains(word), "{err}");
        }
        assert!(!wrote);
    }
}

/// Issue 9 item 7: argument errors are one line naming the argument and where to look.
#[test]
fn argument_errors_are_one_line_with_a_pointer_to_help() {
    for (args, expected) in [
        (
            &["simulate", "base.toml", "--bogus"][..],
            "error: unexpected argument '--bogus' found; see 'moving-mass simulate --help'",
        ),
        (
            &[],
            "error: a command is required (one of: simulate, sweep, merge, reproduce, modal, tune, profile, identify, calibrate, serve, example); see 'moving-mass --help'",
        ),
        (
            &["sweep", "--example", "example1"],
            "error: the following required arguments were not provided: --vary <KEY=VALUES> --out <DIR>; see 'moving-mass sweep --help'",
        ),
        (
            &["modal", "--example", "example1", "--modes", "x"],
            "error: invalid value 'x' for '--modes <K>': invalid digit found in string; see 'moving-mass modal --help'",
        ),
        (
            &["frobnicate"],
            "error: unrecognized subcommand 'frobnicate'; see 'moving-mass --help'",
        ),
    ] {
        let o = cmd().args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(
            String::from_utf8(o.stderr).unwrap(),
            format!("{expected}\n")
        );
        assert!(o.stdout.is_empty());
    }
    for args in [&["--help"][..], &["--version"], &["simulate", "--help"]] {
        let o = cmd().args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        assert!(!o.stdout.is_empty() && o.stderr.is_empty(), "{args:?}");
    }
}

/// Issue 9 item 8: an endless or oversized input is refused by size, unread.
#[cfg(unix)]
#[test]
fn endless_and_oversized_inputs_are_refused_by_size() {
    let start = std::time::Instant::now();
    let o = cmd().args(["simulate", "/dev/zero"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(
        err,
        "error: /dev/zero: cannot read the scenario file: larger than the limit of 16777216 bytes\n"
    );
    assert!(start.elapsed().as_secs() < 20);

    // A sparse 257 MiB table CSV: refused by its size, before reading.
    let dir = tempfile::tempdir().unwrap();
    let f = std::fs::File::create(dir.path().join("big.csv")).unwrap();
    f.set_len(257 * 1024 * 1024).unwrap();
    let text = example("midspan-stop")
        .replace("move_time = 3.0\naccel_time = 0.3\ndecel_time = 0.3\n", "")
        .replace(
            "kind = \"trapezoidal\"",
            "kind = \"table\"\nfile = \"big.csv\"",
        );
    std::fs::write(dir.path().join("t.toml"), text).unwrap();
    let (code, err, wrote) = run_in(dir.path(), &["simulate", "t.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.starts_with("error: profile.file: cannot read \"")
            && err.ends_with("big.csv\": larger than the limit of 268435456 bytes\n"),
        "{err}"
    );
    assert!(!wrote);
}

/// A scenario of `midspan-stop` with a table profile read from `csv` (written as
/// `drive.csv`), `load.start`/`load.stop` left out, in `scheme`.
fn table_scenario(dir: &std::path::Path, csv: &str, scheme: &str) {
    std::fs::write(dir.join("drive.csv"), csv).unwrap();
    let text = example("midspan-stop")
        .replace("move_time = 3.0\naccel_time = 0.3\ndecel_time = 0.3\n", "")
        .replace("start = 0.0\nstop = 5.0\n", "")
        .replace(
            "kind = \"trapezoidal\"",
            "kind = \"table\"\nfile = \"drive.csv\"",
        )
        .replace("scheme = \"continuous\"\ntime_step = 1e-3", scheme);
    std::fs::write(dir.join("t.toml"), text).unwrap();
}

/// Real logs: a velocity log with dwells at both ends, and an out-and-back position log,
/// run in the continuous scheme; the out-and-back log is refused in the nodal scheme; an
/// unknown header names the allowed columns.
#[test]
fn table_profiles_take_real_logs() {
    let continuous = "scheme = \"continuous\"\ntime_step = 1e-3";
    // Dwell 0.5 s, accelerate at 1 m/s² to 1 m/s, cruise, decelerate, dwell 0.5 s:
    // 0.5 + 4 + 0.5 = 5 m of travel.
    let mut csv = String::from("# drive log\ntime_s,velocity_m_s\n");
    for k in 0..=120 {
        let t = 0.05 * k as f64;
        let v = ((t - 0.5).clamp(0.0, 1.0)).min((5.5 - t).clamp(0.0, 1.0));
        csv.push_str(&format!("{},{v}\n", t + 100.0));
    }
    let dir = tempfile::tempdir().unwrap();
    table_scenario(dir.path(), &csv, continuous);
    // A velocity log needs the start position.
    let (code, err, _) = run_in(dir.path(), &["simulate", "t.toml"]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: load.start: is required with a velocity log"),
        "{err}"
    );
    let text = std::fs::read_to_string(dir.path().join("t.toml")).unwrap();
    std::fs::write(
        dir.path().join("t.toml"),
        text.replace("mass = 70.0\n", "mass = 70.0\nstart = 1.0\n"),
    )
    .unwrap();
    let o = cmd()
        .current_dir(dir.path())
        .args(["simulate", "t.toml", "--json"])
        .output()
        .unwrap();
    assert_success(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        v["rms"]["residual"]["dynamic_deflection_m"]
            .as_f64()
            .unwrap()
            > 0.0
    );

    // Out to 6 m and back to 4 m.
    let mut csv = String::from("time_s,position_m\n");
    for k in 0..=40 {
        let t = 0.1 * k as f64;
        let u =
            t / 4.0 - (2.0 * std::f64::consts::PI * t / 4.0).sin() / (2.0 * std::f64::consts::PI);
        let x = 6.0 * (std::f64::consts::PI * u).sin() + 4.0 * u * u;
        csv.push_str(&format!("{t},{}\n", x.max(0.0)));
    }
    let dir = tempfile::tempdir().unwrap();
    table_scenario(dir.path(), &csv, continuous);
    let (code, err, wrote) = run_in(dir.path(), &["simulate", "t.toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(wrote);
    let dir = tempfile::tempdir().unwrap();
    table_scenario(dir.path(), &csv, "scheme = \"nodal\"");
    let (code, err, wrote) = run_in(dir.path(), &["simulate", "t.toml"]);
    assert_eq!((code, err.lines().count(), wrote), (2, 1, false), "{err}");
    assert!(
        err.starts_with("error: t.toml:17: profile.positions: table row ")
            && err.contains("the nodal scheme needs a motion that never reverses"),
        "{err}"
    );

    let dir = tempfile::tempdir().unwrap();
    table_scenario(dir.path(), "t,x\n0,0\n1,1\n", continuous);
    let (code, err, wrote) = run_in(dir.path(), &["simulate", "t.toml"]);
    assert_eq!((code, wrote), (2, false));
    assert!(
        err.starts_with("error: profile.file: \"")
            && err.contains("drive.csv\": line 1: unknown column \"t\" (the header must name the columns time_s and one of position_m, velocity_m_s)"),
        "{err}"
    );
}

/// `moving-mass simulate … | head -1` closed the pipe and the process panicked (exit 101) in
/// `println!`. A reader that goes away must end the command quietly.
#[test]
fn a_closed_stdout_pipe_ends_quietly() {
    use std::process::Stdio;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_moving-mass"))
        .args(["modal", "--example", "example1", "--positions", "50"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader is gone before anything is printed
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}
