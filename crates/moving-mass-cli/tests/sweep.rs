//! `moving-mass sweep`: the grid, the files, resuming, refusing a different command, failed
//! points and bad arguments. Small meshes (n_fe = 20) keep every test well under a second.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

const TIE: &str = "profile.accel_time=profile.decel_time";
const HEADER: &str = "profile.decel_time,profile.accel_time,rms_motion_dynamic_deflection_m,\
rms_motion_acceleration_m_s2,rms_residual_dynamic_deflection_m,rms_residual_acceleration_m_s2,\
f1_stop_hz,t1_stop_s,error";

fn cmd() -> Command {
    Command::cargo_bin("moving-mass").unwrap()
}

/// `table2-unshaped` with n_fe = 20, written into `dir`.
fn small_scenario(dir: &Path) -> PathBuf {
    let out = cmd().args(["example", "table2-unshaped"]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("elements = 200"));
    let path = dir.join("small.toml");
    std::fs::write(&path, text.replacen("elements = 200", "elements = 20", 1)).unwrap();
    path
}

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn sweep(scenario: &Path, out: &Path, extra: &[&str]) -> Run {
    let o = cmd()
        .arg("sweep")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    Run {
        code: o.status.code().unwrap(),
        stdout: String::from_utf8(o.stdout).unwrap(),
        stderr: String::from_utf8(o.stderr).unwrap(),
    }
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
        assert_eq!(f.len(), 9, "{line}");
        let td = ["0", "0.1", "0.2", "0.3", "0.4", "0.5"][i];
        assert_eq!((f[0], f[1]), (td, td), "{line}");
        for v in &f[2..6] {
            let v: f64 = v.parse().unwrap();
            assert!(v.is_finite() && v > 0.0, "{line}");
        }
        assert_eq!(f[8], "", "{line}");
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
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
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
