//! The payload on the command line: `simulate --example crane-payload` writes the payload's
//! columns and summary fields, and a bad `[payload]` key is refused with one line, exit 2,
//! nothing written.

mod common;

use common::{assert_success, cmd, example, simulate_into};

/// crane-payload: the summary's sway fields are there and consistent with the time series
/// (the largest |θ| after the stop, f_p = √(g/l)/2π for l = 4 m), the rope force starts at
/// m_p g (at rest at t = 0 the rope carries the payload: 1e-6 of it, the trolley's first
/// acceleration moving the contact by µm/s²), and the columns follow today's eight.
#[test]
fn crane_payload_writes_sway_columns_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = cmd()
        .args(["simulate", "--example", "crane-payload", "--json", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let fp = v["pendulum_frequency_hz"].as_f64().unwrap();
    let exact = (9.81f64 / 4.0).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((fp - exact).abs() < 1e-12 * exact);
    let csv = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[8..],
        [
            "sway_angle_rad",
            "payload_x_m",
            "payload_y_m",
            "rope_force_n"
        ]
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), v["steps"].as_u64().unwrap() as usize + 1);
    assert!((rows[0][11] - 2000.0 * 9.81).abs() < 1e-6 * 2000.0 * 9.81);
    let tm = v["move_time_s"].as_f64().unwrap();
    let largest = rows
        .iter()
        .filter(|r| r[0] >= tm - 1e-9)
        .map(|r| r[8].abs())
        .fold(0.0, f64::max);
    let amp = v["residual_sway_amplitude_rad"].as_f64().unwrap();
    println!("residual sway {amp} rad, from the columns {largest} rad");
    assert_eq!(amp, largest);
    assert!(v["residual_sway_amplitude_m"].as_f64().unwrap() > 0.5);
    assert!(v["peak"]["rope_force_n"].as_f64().unwrap() > 2000.0 * 9.81);
    assert!(v["rms"]["residual"]["sway_angle_rad"].as_f64().unwrap() > 0.0);
}

/// A bad payload key: one line on stderr naming it and its range, exit 2, nothing written.
#[test]
fn bad_payload_key_is_refused_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = example("crane-payload").replace("rope_length = 4.0", "rope_length = -4.0");
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let out_dir = dir.path().join("out");
    let out = simulate_into(&file, &out_dir);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("payload.rope_length") && err.contains("[0.001, 1000] m"),
        "{err}"
    );
    assert!(!out_dir.exists());
}
