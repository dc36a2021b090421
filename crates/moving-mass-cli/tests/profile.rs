//! `moving-mass profile`: the drive table, its JSON segments, and `[drive]` warnings.

mod common;

use common::{assert_success, cmd};

/// The README's gantry beam (3 m aluminium box, 5 kg carriage to mid-span), with `profile` as
/// its [profile] body and `extra` appended.
fn gantry(profile: &str, extra: &str) -> String {
    format!(
        "[beam]\nlength = 3.0\nelements = 20\nyoungs_modulus = 70e9\ndensity = 2700.0\n\
         area = 1.9e-3\nsecond_moment = 2.9e-6\n[load]\nmass = 5.0\nstart = 0.0\nstop = 1.5\n\
         [profile]\n{profile}\nresidual_time = 0.2\n[solver]\ntime_step = 2e-4\n{extra}"
    )
}

const LIMITS: &str =
    "kind = \"limits\"\nmax_velocity = 2.0\nmax_acceleration = 8.0\nmax_jerk = 160.0";

fn summary(path: &std::path::Path) -> serde_json::Value {
    let out = cmd()
        .arg("simulate")
        .arg(path)
        .arg("--json")
        .output()
        .unwrap();
    assert_success(&out);
    serde_json::from_slice(&out.stdout).unwrap()
}

fn residual_rms(s: &serde_json::Value) -> f64 {
    s["rms"]["residual"]["dynamic_deflection_m"]
        .as_f64()
        .unwrap()
}

#[test]
fn drive_table_is_exact_and_replays_as_a_table_profile() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("limits.toml");
    std::fs::write(&src, gantry(LIMITS, "")).unwrap();
    let csv = dir.path().join("drive.csv");
    let out = cmd()
        .arg("profile")
        .arg(&src)
        .args(["--rate", "1000", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    assert_success(&out);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,position_m,velocity_m_s,acceleration_m_s2,jerk_m_s3"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    // 1.5 m under V = 2, A = 8, J = 160: V/A + A/J = 0.3 s per phase covering 0.3 m, cruise
    // 0.9 m at 2 m/s = 0.45 s; t_m = 1.05 s, so 1051 rows at 1 kHz, the last at 1.05 s.
    assert_eq!(rows.len(), 1051);
    let last = rows.last().unwrap();
    assert!((last[0] - 1.05).abs() < 1e-12, "{last:?}");
    assert_eq!(&last[1..], &[1.5, 0.0, 0.0, 0.0]);
    // Exact positions: at t = 0.15 s (end of the constant-acceleration segment ... the first
    // ramp is 0.05 s, position J t³/6 = 160·0.05³/6 = 1/300 m).
    let at = |t: f64| {
        rows.iter()
            .find(|r| (r[0] - t).abs() < 1e-9)
            .unwrap()
            .clone()
    };
    assert!((at(0.05)[1] - 1.0 / 300.0).abs() < 1e-15, "{:?}", at(0.05));
    // Cruise: x(t) = 0.3 + 2 (t − 0.3) on [0.3, 0.75].
    assert!((at(0.5)[1] - 0.7).abs() < 1e-14 && (at(0.5)[2] - 2.0).abs() < 1e-14);
    assert_eq!(at(0.01)[4], 160.0);
    // Replay: the table through every sample reproduces the residual of the limits profile.
    let table = dir.path().join("table.toml");
    std::fs::write(&table, gantry("kind = \"table\"\nfile = \"drive.csv\"", "")).unwrap();
    let (a, b) = (residual_rms(&summary(&src)), residual_rms(&summary(&table)));
    println!(
        "residual rms: limits {a:e} m, replayed drive.csv {b:e} m, ratio {}",
        b / a
    );
    assert!((b / a - 1.0).abs() < 0.01, "{a} vs {b}");
}

#[test]
fn json_lists_the_seven_segments_and_the_peaks() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("limits.toml");
    std::fs::write(&src, gantry(LIMITS, "")).unwrap();
    let out = cmd()
        .arg("profile")
        .arg(&src)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let segs = j["segments"].as_array().unwrap();
    let durations: Vec<f64> = segs
        .iter()
        .map(|s| s["duration_s"].as_f64().unwrap())
        .collect();
    let jerks: Vec<f64> = segs
        .iter()
        .map(|s| s["jerk_m_s3"].as_f64().unwrap())
        .collect();
    let expect_d = [0.05, 0.2, 0.05, 0.45, 0.05, 0.2, 0.05];
    let expect_j = [160.0, 0.0, -160.0, 0.0, -160.0, 0.0, 160.0];
    assert_eq!(segs.len(), 7);
    for k in 0..7 {
        assert!((durations[k] - expect_d[k]).abs() < 1e-12, "{durations:?}");
        assert_eq!(jerks[k], expect_j[k]);
    }
    assert!((j["move_time_s"].as_f64().unwrap() - 1.05).abs() < 1e-12);
    assert!((j["peak_velocity_m_s"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert!((j["peak_jerk_m_s3"].as_f64().unwrap() - 160.0).abs() < 1e-9);
    // A bad rate is one line naming --rate, exit 2, nothing written.
    let csv = dir.path().join("x.csv");
    let out = cmd()
        .arg("profile")
        .arg(&src)
        .args(["--rate", "0", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("error: --rate: must be") && err.lines().count() == 1,
        "{err}"
    );
    assert!(!csv.exists());
}

#[test]
fn simulate_warns_when_the_profile_exceeds_the_drive() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("trap.toml");
    // The README's gantry move: 1.5 m in 0.5 s, t_a = 0.1 s, abrupt stop: cruise 1.5/0.45 =
    // 3.333 m/s, and the velocity jumps at the stop (infinite acceleration and jerk).
    let trap = "kind = \"trapezoidal\"\nmove_time = 0.5\naccel_time = 0.1\ndecel_time = 0.0";
    let drive = "[drive]\nmax_velocity = 3.0\nmax_acceleration = 40.0\nmax_jerk = 500.0\n";
    std::fs::write(&src, gantry(trap, drive)).unwrap();
    let out = cmd()
        .arg("simulate")
        .arg(&src)
        .arg("--json")
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let w: Vec<&str> = s["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(w.len(), 3, "{w:?}");
    assert!(
        w[0].contains("peak velocity 3.33333 m/s exceeds drive.max_velocity = 3 m/s"),
        "{w:?}"
    );
    assert!(
        w[1].contains("infinite acceleration") && w[1].contains("drive.max_acceleration = 40"),
        "{w:?}"
    );
    assert!(
        w[2].contains("infinite jerk") && w[2].contains("drive.max_jerk = 500"),
        "{w:?}"
    );
    for line in &w {
        assert!(err.contains(&format!("warning: {line}")), "{err}");
    }
    // With t_d = 0.1 s (3.75 m/s, 37.5 m/s²) the velocity and the jerk remain.
    std::fs::write(
        &src,
        gantry(&trap.replace("decel_time = 0.0", "decel_time = 0.1"), drive),
    )
    .unwrap();
    let w = summary(&src)["warnings"].clone();
    assert_eq!(w.as_array().unwrap().len(), 2, "{w}");
    assert!(w[1].as_str().unwrap().contains("infinite jerk"), "{w}");
    // The limits profile under the same drive draws none.
    std::fs::write(&src, gantry(LIMITS, drive)).unwrap();
    assert_eq!(summary(&src)["warnings"].as_array().unwrap().len(), 0);
    // A [drive] without its velocity limit is refused on that key.
    std::fs::write(&src, gantry(LIMITS, "[drive]\nmax_acceleration = 4.0\n")).unwrap();
    let out = cmd().arg("simulate").arg(&src).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("drive.max_velocity"));
}
