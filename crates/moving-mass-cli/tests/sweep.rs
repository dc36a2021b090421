//! `moving-mass sweep`: the grid, the files, resuming, refusing a different command, failed
//! points and bad arguments. Small meshes (n_fe = 20) keep every test well under a second.

use std::path::Path;

mod common;

use common::{Run, assert_success, cmd, refused, small_scenario};

const TIE: &str = "profile.accel_time=profile.decel_time";
const HEADER: &str = "profile.decel_time,profile.accel_time,rms_motion_dynamic_deflection_m,\
rms_motion_acceleration_m_s2,rms_residual_dynamic_deflection_m,rms_residual_acceleration_m_s2,\
f1_stop_hz,t1_stop_s,peak_velocity_m_s,peak_acceleration_m_s2,peak_dynamic_deflection_m,error";

fn sweep(scenario: &Path, out: &Path, extra: &[&str]) -> Run {
    let o = cmd()
        .arg("sweep")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    Run::of(o)
}

fn json(run: &Run) -> serde_json::Value {
    serde_json::from_str(&run.stdout).unwrap_or_else(|e| panic!("{e}: {}", run.stdout))
}

const SIX: [&str; 4] = ["--vary", "profile.decel_time=0:0.5:0.1", "--tie", TIE];

#[test]
fn a_small_sweep_writes_the_header_and_one_row_per_point_in_grid_order() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let r = sweep(&scenario, &out, &SIX);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], HEADER);
    assert_eq!(lines.len(), 7);
    for (i, line) in lines[1..].iter().enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 12, "{line}");
        let td = ["0", "0.1", "0.2", "0.3", "0.4", "0.5"][i];
        assert_eq!((f[0], f[1]), (td, td), "{line}");
        for v in &f[2..6] {
            let v: f64 = v.parse().unwrap();
            assert!(v.is_finite() && v > 0.0, "{line}");
        }
        assert_eq!(f[11], "", "{line}");
    }
    for f in ["sweep.json", "rms.svg", "rms.png", ".sweep-journal.csv"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(manifest["points"], 6);
    assert_eq!(manifest["identity"]["tie"][0], TIE);
}

#[test]
fn two_axes_make_a_grid_with_the_first_varying_fastest() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let r = sweep(
        &scenario,
        &out,
        &[
            "--vary",
            "profile.decel_time=0.1,0.2,0.3",
            "--vary",
            "load.mass=50:70:20",
            "--tie",
            TIE,
            "--tie",
            "profile.move_time=2*(profile.accel_time + 1)",
            "--quiet",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let keys: Vec<String> = csv
        .lines()
        .map(|l| l.split(',').take(4).collect::<Vec<_>>().join(","))
        .collect();
    assert_eq!(
        keys,
        [
            "profile.decel_time,load.mass,profile.accel_time,profile.move_time",
            "0.1,50,0.1,2.2",
            "0.2,50,0.2,2.4",
            "0.3,50,0.3,2.6",
            "0.1,70,0.1,2.2",
            "0.2,70,0.2,2.4",
            "0.3,70,0.3,2.6",
        ]
    );
}

#[test]
fn a_resumed_sweep_computes_only_the_missing_points_and_ends_with_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let mut args = SIX.to_vec();
    args.push("--json");
    let first = sweep(&scenario, &out, &args);
    assert_eq!(first.code, 0, "{}", first.stderr);
    assert_eq!(json(&first)["computed"], 6);
    let whole = std::fs::read(out.join("results.csv")).unwrap();

    // As a kill would leave it: the header, three whole lines in completion order, and a line
    // cut short; no results.csv.
    let journal = out.join(".sweep-journal.csv");
    let text = std::fs::read_to_string(&journal).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 7);
    let cut = format!(
        "{}\n{}\n{}\n{}\n{}",
        lines[0],
        lines[5],
        lines[2],
        lines[3],
        &lines[4][..lines[4].len() / 2]
    );
    std::fs::write(&journal, cut).unwrap();
    std::fs::remove_file(out.join("results.csv")).unwrap();

    let resumed = sweep(&scenario, &out, &args);
    assert_eq!(resumed.code, 0, "{}", resumed.stderr);
    let report = json(&resumed);
    assert_eq!(
        (report["computed"].as_u64(), report["reused"].as_u64()),
        (Some(3), Some(3))
    );
    assert!(
        resumed.stderr.contains("computed 3 of 6 points"),
        "{}",
        resumed.stderr
    );
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), whole);

    // Once complete, a re-run computes nothing and writes the same bytes again.
    let again = sweep(&scenario, &out, &args);
    assert_eq!(json(&again)["computed"], 0);
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), whole);
}

#[test]
fn results_do_not_depend_on_the_number_of_threads() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(format!("out{threads}"));
        let o = cmd()
            .env("RAYON_NUM_THREADS", threads)
            .arg("sweep")
            .arg(&scenario)
            .arg("--out")
            .arg(&out)
            .args(SIX)
            .args(["--vary", "load.mass=60,70", "--quiet"])
            .output()
            .unwrap();
        assert!(o.status.success());
        outputs.push(std::fs::read(out.join("results.csv")).unwrap());
    }
    assert_eq!(outputs[0], outputs[1]);
}

#[test]
fn a_different_command_against_the_same_dir_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    assert_eq!(sweep(&scenario, &out, &SIX).code, 0);
    let before = std::fs::read(out.join("results.csv")).unwrap();
    let others: [Vec<&str>; 3] = [
        vec!["--vary", "profile.decel_time=0:0.5:0.25", "--tie", TIE],
        vec!["--vary", "profile.decel_time=0:0.5:0.1"],
        vec![
            "--vary",
            "profile.decel_time=0:0.5:0.1",
            "--tie",
            "profile.accel_time=0.5*profile.decel_time",
        ],
    ];
    for args in others {
        let r = sweep(&scenario, &out, &args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert_eq!(r.stderr.trim_end().lines().count(), 1, "{}", r.stderr);
        assert!(r.stderr.contains("different sweep"), "{}", r.stderr);
    }
    // A changed scenario file is a different sweep too.
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(&scenario, text.replacen("mass = 70.0", "mass = 60.0", 1)).unwrap();
    let r = sweep(&scenario, &out, &SIX);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("scenario"), "{}", r.stderr);
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before);
}

#[test]
fn an_invalid_grid_point_is_reported_and_the_others_run() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    // t_a = t_d = 2 s is more than t_m = 3 s allows.
    let r = sweep(
        &scenario,
        &out,
        &["--vary", "profile.decel_time=0:2:0.5", "--tie", TIE],
    );
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(r.stderr.contains("1 of 5 points failed"), "{}", r.stderr);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 5);
    for row in &rows[..4] {
        assert!(row.ends_with(','), "{row}");
    }
    assert!(rows[4].starts_with("2,2,,,,,,,"), "{}", rows[4]);
    assert!(rows[4].contains("profile.decel_time"), "{}", rows[4]);
}

#[test]
fn bad_vary_and_tie_arguments_exit_2_with_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let cases: [(&[&str], &str); 12] = [
        (
            &["--vary", "profile.decel_time"],
            "--vary profile.decel_time",
        ),
        (
            &["--vary", "profile.decel_tme=0:1:0.1"],
            "profile.decel_tme",
        ),
        (&["--vary", "profile.decel_time=0:1"], "FROM:TO:STEP"),
        (&["--vary", "profile.decel_time=0:1:0"], "STEP"),
        (&["--vary", "profile.decel_time=1:0:0.1"], "STEP"),
        (&["--vary", "beam.elements=10:20:2.5"], "beam.elements"),
        (&["--vary", "load.mass=a,b"], "load.mass=a,b"),
        (
            &[
                "--vary",
                "profile.decel_time=0:1:0.5",
                "--tie",
                "profile.accel_time=2*(profile.decel_time",
            ],
            "--tie profile.accel_time=2*(profile.decel_time",
        ),
        (
            &[
                "--vary",
                "profile.decel_time=0:1:0.5",
                "--tie",
                "profile.accel_time=beam.lenght",
            ],
            "beam.lenght",
        ),
        (
            &[
                "--vary",
                "profile.decel_time=0:1:0.5",
                "--tie",
                "profile.accel_tim=1",
            ],
            "profile.accel_tim",
        ),
        (
            &[
                "--vary",
                "profile.decel_time=0:1:0.5",
                "--tie",
                "profile.decel_time=1",
            ],
            "already set",
        ),
        (
            &[
                "--vary",
                "profile.decel_time=0:1:0.5",
                "--tie",
                "profile.accel_time=profile.move_time/2",
                "--tie",
                "profile.move_time=3",
            ],
            "later",
        ),
    ];
    for (args, needle) in cases {
        let r = sweep(&scenario, &out, args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert_eq!(
            r.stderr.trim_end().lines().count(),
            1,
            "{args:?}: {}",
            r.stderr
        );
        assert!(r.stderr.contains(needle), "{args:?}: {}", r.stderr);
        assert!(!out.exists(), "{args:?}: wrote {}", out.display());
    }
}

/// `reproduce` end to end (about 10 s in release): every file, and the paper's numbers beside
/// ours. (Byte-for-byte repeatability of the sweeps is checked above.)
#[test]
fn reproduce_writes_the_report_with_the_papers_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("reproduce");
    let o = cmd()
        .args(["reproduce", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_success(&o);
    let stdout = String::from_utf8(o.stdout).unwrap();
    for f in [
        "report.md",
        "fig5-example1.png",
        "fig6-f1-position.svg",
        "table2-shaped.png",
        "fig10-distances.csv",
        "fig11-velocities.svg",
        "fig12-lengths.png",
        "mesh-nodal.csv",
        "mesh-continuous.csv",
    ] {
        assert!(out.join(f).is_file(), "{f}");
        assert!(stdout.contains(f), "{f} not printed");
    }
    let r = std::fs::read_to_string(out.join("report.md")).unwrap();
    // Table 2 (plain rms) beside the paper, Example-1's physical initial deflection, f_1.
    for needle in [
        "| 3.32 | 3.317 |",
        "| 1.14 | 1.135 |",
        "| 5.41 | 5.447 |",
        "| 0.37 | 0.376 |",
        "-41.8108",
        "−20.9058",
        "1.5830–2.7455",
        "| 10 | 1.58 | 1.5830 |",
    ] {
        assert!(r.contains(needle), "report lacks {needle}");
    }
}

fn results(out: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(out.join("results.csv"))
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn refused_without_writing(r: &Run, out: &Path, needle: &str) {
    refused(r, needle);
    assert!(!out.exists(), "wrote {}", out.display());
}

/// Issue 9 item 2: a tie of 20 000 nested parentheses or a flat 30 000-term chain crashed
/// with a stack overflow after sweep.json was written.
#[test]
fn huge_tie_expressions_exit_2_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let nested = format!(
        "profile.accel_time={}profile.decel_time{}",
        "(".repeat(20_000),
        ")".repeat(20_000)
    );
    let flat = format!("profile.accel_time={}0.1", "0-".repeat(30_000));
    let deep = format!("profile.accel_time={}0.1{}", "(".repeat(40), ")".repeat(40));
    for tie in [nested, flat, deep] {
        let r = sweep(
            &scenario,
            &out,
            &["--vary", "profile.decel_time=0:0.2:0.1", "--tie", &tie],
        );
        refused_without_writing(&r, &out, "--tie profile.accel_time=");
        assert!(r.stderr.len() < 400, "{}", r.stderr);
    }
}

/// Issue 9 item 4: `1e-20:3e-20:1e-20` ran 0, 0, 0.
#[test]
fn vary_values_are_exactly_as_written_and_print_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let r = sweep(
        &scenario,
        &out,
        &[
            "--vary",
            "damping.stiffness_coefficient=1e-20:3e-20:1e-20",
            "--quiet",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let rows = results(&out);
    let keys: Vec<&str> = rows[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(keys, ["1e-20", "2e-20", "3e-20"]);
    for row in &rows[1..] {
        for v in &row[1..10] {
            let x: f64 = v.parse().unwrap();
            assert!(x.is_finite(), "{row:?}");
        }
    }
}

/// Issue 9 item 5: an invalid base scenario exited 3 after writing sweep.json, the journal
/// and the plots.
#[test]
fn an_invalid_base_scenario_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let text = std::fs::read_to_string(&scenario).unwrap();
    let out = dir.path().join("out");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, text.replacen("length = 10.0", "length = -1.0", 1)).unwrap();
    let r = sweep(&bad, &out, &SIX);
    refused_without_writing(&r, &out, "beam.length");
    let table = dir.path().join("table.toml");
    let start = text.find("kind = ").unwrap();
    let end = text.find("residual_time").unwrap();
    let mut t = text.clone();
    t.replace_range(start..end, "kind = \"table\"\nfile = \"missing.csv\"\n");
    std::fs::write(&table, t).unwrap();
    let r = sweep(&table, &out, &["--vary", "load.mass=60,70"]);
    refused_without_writing(&r, &out, "profile.file");
}

/// Issue 9 item 9: two sweeps into one DIR corrupted each other. A DIR whose lock is held is
/// refused; the journal's key columns are checked against the grid; stale temporary files
/// are removed.
#[test]
fn a_locked_dir_is_refused_and_journal_rows_must_match_their_point() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    let lock = std::fs::File::create(out.join(".sweep.lock")).unwrap();
    lock.lock().unwrap();
    let r = sweep(&scenario, &out, &SIX);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("in use"), "{}", r.stderr);
    assert!(!out.join("sweep.json").exists());
    drop(lock);

    let mut args = SIX.to_vec();
    args.push("--json");
    let first = sweep(&scenario, &out, &args);
    assert_eq!(first.code, 0, "{}", first.stderr);
    let whole = std::fs::read(out.join("results.csv")).unwrap();
    // A journal line whose keys belong to another point, and a stale temporary file.
    let journal = out.join(".sweep-journal.csv");
    let text = std::fs::read_to_string(&journal).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("2,"))
        .unwrap()
        .to_string();
    let forged = line.replacen("2,0.2,0.2,", "2,0.25,0.25,", 1);
    assert_ne!(forged, line);
    std::fs::write(&journal, text.replace(&line, &forged)).unwrap();
    let stale = out.join(".results.csv.tmp-4000000");
    std::fs::write(&stale, "partial").unwrap();
    let again = sweep(&scenario, &out, &args);
    assert_eq!(again.code, 0, "{}", again.stderr);
    assert_eq!(json(&again)["computed"], 1);
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), whole);
    assert!(!stale.exists());
}

/// Issue 9, "a sweep across profile kinds": keys a kind does not use are left out of its
/// points; the new peak columns hold the profile's exact peaks.
#[test]
fn a_sweep_across_profile_kinds_leaves_out_unused_keys() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let r = sweep(
        &scenario,
        &out,
        &["--vary", "profile.kind=trapezoidal,s-curve"],
    );
    refused_without_writing(&r, &out, "profile.jerk_time");
    let r = sweep(
        &scenario,
        &out,
        &[
            "--vary",
            "profile.kind=trapezoidal,cycloidal,s-curve",
            "--vary",
            "profile.decel_time=0.4",
            "--tie",
            TIE,
            "--tie",
            "profile.jerk_time=0.25*profile.decel_time",
            "--quiet",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let rows = results(&out);
    assert_eq!(
        rows[0][..4],
        [
            "profile.kind",
            "profile.decel_time",
            "profile.accel_time",
            "profile.jerk_time"
        ]
    );
    assert_eq!(rows[1][..4], ["trapezoidal", "0.4", "0.4", ""]);
    assert_eq!(rows[2][..4], ["cycloidal", "", "", ""]);
    assert_eq!(rows[3][..4], ["s-curve", "0.4", "0.4", "0.1"]);
    let col = |name: &str| rows[0].iter().position(|c| c == name).unwrap();
    let (v, a, d) = (
        col("peak_velocity_m_s"),
        col("peak_acceleration_m_s2"),
        col("peak_dynamic_deflection_m"),
    );
    let num = |r: usize, c: usize| rows[r][c].parse::<f64>().unwrap();
    // Trapezoid over D = 10 m in t_m = 3 s with t_a = t_d = 0.4 s: v = D/(t_m - t_a),
    // a = v/t_a. Cycloid: v = 2D/t_m, a = 2πD/t_m².
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y;
    let vt = 10.0 / 2.6;
    assert!(close(num(1, v), vt), "{}", num(1, v));
    assert!(close(num(1, a), vt / 0.4), "{}", num(1, a));
    assert!(close(num(2, v), 20.0 / 3.0), "{}", num(2, v));
    assert!(
        close(num(2, a), 2.0 * std::f64::consts::PI * 10.0 / 9.0),
        "{}",
        num(2, a)
    );
    for r in 1..4 {
        assert!(num(r, d) > 0.0 && num(r, d) < 0.1, "{:?}", rows[r]);
        assert_eq!(rows[r].last().unwrap(), "", "{:?}", rows[r]);
    }
}

/// A duration axis coarser than T_1m/8 is warned about in one line (T_1m = 0.364 s here).
#[test]
fn a_coarse_step_on_a_profile_duration_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let r = sweep(
        &scenario,
        &out,
        &["--vary", "profile.decel_time=0:0.5:0.25", "--tie", TIE],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let warnings: Vec<&str> = r.stderr.lines().filter(|l| l.contains("T_1m/8")).collect();
    assert_eq!(warnings.len(), 1, "{}", r.stderr);
    assert!(warnings[0].starts_with("warning: --vary profile.decel_time=0:0.5:0.25"));
    let out2 = dir.path().join("out2");
    let r = sweep(
        &scenario,
        &out2,
        &["--vary", "profile.decel_time=0:0.1:0.02", "--tie", TIE],
    );
    assert!(!r.stderr.contains("T_1m/8"), "{}", r.stderr);
}

/// A point whose result is not finite fails in its error column (issue 9 item 3 in sweeps).
#[test]
fn a_non_finite_point_fills_its_error_column() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    let r = sweep(
        &scenario,
        &out,
        &["--vary", "load.gravity=9.81,1e200", "--quiet"],
    );
    assert_eq!(r.code, 3, "{}", r.stderr);
    let rows = results(&out);
    assert_eq!(rows[1].last().unwrap(), "");
    let bad = &rows[2];
    assert!(!bad.last().unwrap().is_empty(), "{bad:?}");
    assert!(bad[1..10].iter().all(|v| v.is_empty()), "{bad:?}");
}
