//! The structure examples from the command line (issue 11): each runs in `simulate` and
//! `modal`, its summary names the structure with the masses worked out here by hand, and the
//! structure keys are refused where they do not apply.

mod common;

use common::{cmd, example, simulate_into};

/// (example, supports, span lengths in m, total beam mass in kg = (ρA + added) L + point masses)
const EXAMPLES: [(&str, &str, &[f64], f64); 3] = [
    (
        "crane-clamped",
        "clamped-clamped",
        &[16.0],
        (7850.0 * 0.0224 + 50.0) * 16.0,
    ),
    (
        "gantry-cantilever",
        "clamped-free",
        &[3.0],
        2700.0 * 1.9e-3 * 3.0 + 5.0,
    ),
    (
        "runway-two-span",
        "pinned-pinned",
        &[6.0, 6.0],
        (7850.0 * 1.49e-2 + 30.0) * 12.0,
    ),
];

#[test]
fn structure_examples_simulate_and_report_their_structure() {
    for (name, supports, spans, mass) in EXAMPLES {
        let o = cmd()
            .args(["simulate", "--example", name, "--json"])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["supports"], supports, "{name}");
        let got: Vec<f64> = v["span_lengths_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(got.len(), spans.len(), "{name}");
        for (g, s) in got.iter().zip(spans) {
            assert!((g - s).abs() < 1e-12, "{name}: {got:?}");
        }
        let total = v["total_beam_mass_kg"].as_f64().unwrap();
        assert!(
            (total - mass).abs() < 1e-9 * mass,
            "{name}: {total} vs {mass}"
        );
        assert!(
            v["rms"]["residual"]["dynamic_deflection_m"]
                .as_f64()
                .unwrap()
                > 0.0
        );
        if let Some(d) = v.get("damping") {
            let zeta = d["ratio"].as_f64().unwrap();
            for z in d["mode_ratios"].as_array().unwrap() {
                assert!((z.as_f64().unwrap() - zeta).abs() < 1e-9, "{name}: {d}");
            }
        }
        let o = cmd().args(["modal", "--example", name]).output().unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let text = String::from_utf8(o.stdout).unwrap();
        assert!(text.contains(&format!("structure: {supports}")), "{text}");
        assert!(text.contains("f_1m = "), "{text}");
    }
}

/// The gantry's sensor is its tip, the free end at x = L.
#[test]
fn the_cantilever_sensor_is_its_tip() {
    let o = cmd()
        .args(["simulate", "--example", "gantry-cantilever", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["sensor_position_m"].as_f64(), Some(3.0));
}

/// Runs `simulate` on `example1` edited by `(from, to)`: (exit code, stderr).
fn edited(from: &str, to: &str) -> (i32, String) {
    let text = example("example1");
    assert!(text.contains(from), "{from}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let o = simulate_into(&path, &dir.path().join("out"));
    assert!(!dir.path().join("out").exists(), "nothing is written");
    (
        o.status.code().unwrap(),
        String::from_utf8(o.stderr).unwrap(),
    )
}

#[test]
fn structure_keys_are_refused_in_one_line_with_exit_2() {
    // example1 is the nodal scheme: the paper's pin-roller beam only
    let (code, err) = edited(
        "elements = 200",
        "elements = 200\nsupports = \"clamped-clamped\"",
    );
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("beam.supports") && err.contains("continuous"),
        "{err}"
    );
    let (code, err) = edited("sensor = \"mid\"", "sensor = \"tip\"");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("output.sensor") && err.contains("free end"),
        "{err}"
    );
}
