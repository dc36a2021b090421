//! The moving-load side of the command line: the `bridge-two-axle` example (two axles that
//! drive onto a 20 m span and off again) and the refusals of the nodal scheme.

mod common;

use common::{assert_success, cmd, example, simulate_into};

/// `simulate --example bridge-two-axle`: the deck starts and ends empty, so its initial
/// deflection is the bare self-weight sag 5 q L⁴ / (384 EI) (nodally exact: 1e-9) and f_1m at
/// the stop (the vehicle gone) the bare span's (π/2L²)√(EI/ρA) (40 elements: 1e-6); while
/// the vehicle crosses, the deck sags further; after it has left, the free vibration decays
/// (2 % damping) but is there. The timeseries is whole.
#[test]
fn bridge_two_axle_crosses_on_and_off_the_span() {
    let dir = tempfile::tempdir().unwrap();
    let out = cmd()
        .args([
            "simulate",
            "--example",
            "bridge-two-axle",
            "--json",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (l, e, i, rho, a, g) = (20.0_f64, 35e9_f64, 0.23, 2500.0, 2.0, 9.81);
    let (ei, rho_a) = (e * i, rho * a);
    let sag = -5.0 * rho_a * g * l.powi(4) / (384.0 * ei);
    let w0 = v["initial_deflection_m"].as_f64().unwrap();
    println!("initial deflection {w0} m vs −5qL⁴/384EI = {sag} m");
    assert!(((w0 - sag) / sag).abs() < 1e-9);
    let f1 = v["f1_stop_hz"].as_f64().unwrap();
    let bare = std::f64::consts::PI / (2.0 * l * l) * (ei / rho_a).sqrt();
    println!("f_1m at the stop {f1} Hz vs the bare span {bare} Hz");
    assert!(((f1 - bare) / bare).abs() < 1e-6);
    let min = v["min_deflection_m"].as_f64().unwrap();
    // with the leading axle at mid-span the deck carries at least that axle's static
    // P L³/(48 EI) more than its sag (the rear one adds more)
    let one_axle = 3500.0 * g * l.powi(3) / (48.0 * ei);
    assert!(min < sag - one_axle, "{min} vs {sag}");
    let residual = v["rms"]["residual"]["dynamic_deflection_m"]
        .as_f64()
        .unwrap();
    assert!(residual > 1e-6 && residual < one_axle);
    let csv = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
    let steps = v["steps"].as_u64().unwrap() as usize;
    assert_eq!(csv.lines().count(), 1 + steps + 1);
}

/// The nodal scheme is the paper's single mass on the beam: axles and travel off the beam
/// are refused with one line naming the key, exit 2, nothing written.
#[test]
fn nodal_scheme_refuses_axles_and_off_beam_travel() {
    let text = example("bridge-two-axle")
        .replace("scheme = \"continuous\"", "scheme = \"nodal\"")
        .replace("camber = \"self-weight\"", "");
    for (edit, key) in [
        (text.clone(), "load.axles"),
        (
            text.replace(
                "axles = [{ offset = 0.0, mass = 3500.0 }, { offset = -4.2, mass = 3500.0 }]",
                "mass = 7000.0",
            ),
            "load.start",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        std::fs::write(&path, edit).unwrap();
        let out_dir = dir.path().join("out");
        let out = simulate_into(&path, &out_dir);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(key), "{err}");
        assert!(!out_dir.exists());
    }
}
