//! `[[moves]]` on the command line: the per-stop table, `stops` in summary.json, and bad cycles
//! refused with one line naming the key (exit 2, nothing written).

mod common;

use common::{cmd, example, simulate_into};

#[test]
fn simulate_prints_the_stops_and_writes_them() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    let out = cmd()
        .args(["simulate", "--example", "crane-cycle", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    print!("{text}");
    assert!(
        text.contains("cycle                2 stops, cycle time 31.00 s"),
        "{text}"
    );
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| l.trim_start().starts_with(['1', '2']))
        .collect();
    assert_eq!(rows.len(), 2, "{text}");
    assert!(
        rows[0]
            .split_whitespace()
            .take(4)
            .eq(["1", "12.00", "12.00", "3.000"])
    );
    assert!(
        rows[1]
            .split_whitespace()
            .take(4)
            .eq(["2", "2.000", "27.00", "4.000"])
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("summary.json")).unwrap()).unwrap();
    let stops = summary["stops"].as_array().unwrap();
    assert_eq!(stops.len(), 2);
    assert_eq!(stops[1]["position_m"], 2.0);
    assert!(summary["cycle_time_s"].as_f64().unwrap() > 30.99);
    // A single move's summary has neither key.
    let single = cmd()
        .args(["simulate", "--example", "crane-clamped", "--json"])
        .output()
        .unwrap();
    let single: serde_json::Value = serde_json::from_slice(&single.stdout).unwrap();
    assert!(single.get("stops").is_none() && single.get("cycle_time_s").is_none());
}

#[test]
fn bad_cycles_exit_2_with_one_line_and_write_nothing() {
    let base = example("crane-cycle");
    let cases = [
        ("to = 2.0  ", "to = 12.0  ", "moves[1].to"),
        ("dwell = 3.0", "dwell = -3.0", "moves[0].dwell"),
        ("start = 2.0 ", "start = 2.0\nstop = 5.0 ", "load.stop"),
        (
            "[damping]",
            "[profile]\nresidual_time = 2.0\n[damping]",
            "profile.residual_time",
        ),
        (
            "max_velocity = 1.0 ",
            "max_velocity = 1e9 ",
            "moves[0].max_velocity",
        ),
    ];
    for (from, to, field) in cases {
        assert!(base.contains(from), "{from}");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, base.replacen(from, to, 1)).unwrap();
        let out_dir = dir.path().join("out");
        let out = simulate_into(&path, &out_dir);
        let stderr = String::from_utf8(out.stderr).unwrap();
        println!("{stderr}");
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(&format!("{field}: ")), "{field}: {stderr}");
        assert!(!out_dir.exists(), "{field}: wrote output");
    }
    // tune designs one move.
    let out = cmd()
        .args(["tune", "--example", "crane-cycle"])
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("moves: tune designs one move"), "{stderr}");
}
