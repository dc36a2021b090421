//! Modal identification from logs made by the tool itself (Example-1 and `midspan-stop`
//! residuals written as the CSV of `timeseries.csv`) and from signals written here, with white
//! Gaussian noise at a signal-to-noise ratio of 20 dB (noise rms = signal rms / 10, seeded).
//!
//! References are independent of the library: the exact frequencies of a simply supported
//! Euler-Bernoulli beam, bare or with a point mass (`reference::frequencies`), the Rayleigh
//! damping ratio ζ = η/(2ω) + βω/2 of the scenario's coefficients, and the parameters of the
//! signals written by the test.
//!
//! Tolerances (the issue's): f within 0.2 %, ζ within 10 % relative for ζ ≥ 0.005, f within
//! 1 % from a record of 3 periods. What the simulated logs themselves carry: Newmark's
//! period elongation ≈ (ωΔt)²/12 (6e-4 at 200 Hz, 2.5e-5 at 1 kHz for Example-1's mode 1)
//! and its numerical damping ≈ γωΔt/2 (γ = 0.005: 2e-4 at 200 Hz, 4e-5 at 1 kHz), and the FE
//! mesh's error of f₁ (< 1e-6): all well inside.

mod reference;

use moving_mass::analysis::{self, TIMESERIES_COLUMNS};
use moving_mass::identify::{self, Identification, log};
use moving_mass::scenario::{Scenario, Value, examples};

/// xorshift64* with Box-Muller: standard normal deviates, reproducible.
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        ((x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// `x` plus white noise of rms(x)/10 (SNR 20 dB).
fn noisy(x: &[f64], seed: u64) -> Vec<f64> {
    let mut n = Noise(seed | 1);
    let s = rms(x) / 10.0;
    x.iter().map(|v| v + s * n.normal()).collect()
}

/// A built-in example with keys changed.
fn scenario(name: &str, set: &[(&str, f64)]) -> Scenario {
    let mut s = Scenario::from_toml_str(examples::example_text(name).unwrap()).unwrap();
    for (k, v) in set {
        s.set(k, Value::Num(*v)).unwrap();
    }
    s
}

/// The simulation's `timeseries.csv` text, every `every`-th row, with SNR 20 dB noise added
/// to the acceleration after the stop (where it is identified).
fn timeseries_log(s: &Scenario, every: usize, seed: u64) -> String {
    let model = s.validate().unwrap();
    let sim = analysis::simulate(&model).unwrap();
    let rows: Vec<[f64; 8]> = sim
        .samples
        .iter()
        .step_by(every)
        .map(analysis::timeseries_row)
        .collect();
    let tm = model.move_time();
    let acc = TIMESERIES_COLUMNS
        .iter()
        .position(|c| *c == "acceleration_m_s2")
        .unwrap();
    let after: Vec<usize> = (0..rows.len()).filter(|&i| rows[i][0] > tm).collect();
    let clean: Vec<f64> = after.iter().map(|&i| rows[i][acc]).collect();
    let dirty = noisy(&clean, seed);
    let mut text = TIMESERIES_COLUMNS.join(",") + "\n";
    for (i, row) in rows.iter().enumerate() {
        let mut row = *row;
        if let Some(k) = after.iter().position(|&j| j == i) {
            row[acc] = dirty[k];
        }
        let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    text
}

fn identify_text(text: &str, modes: usize) -> Identification {
    let log = log::read_csv(text.as_bytes(), log::DEFAULT_COLUMN).unwrap();
    let record = log.window(None, None).unwrap();
    identify::identify(&record, modes).unwrap()
}

/// The identified mode nearest to `f` Hz.
fn nearest(id: &Identification, f: f64) -> identify::Mode {
    *id.modes
        .iter()
        .min_by(|a, b| {
            (a.frequency_hz - f)
                .abs()
                .total_cmp(&(b.frequency_hz - f).abs())
        })
        .unwrap()
}

fn check(label: &str, m: identify::Mode, f: f64, zeta: f64) {
    let ef = (m.frequency_hz - f).abs() / f;
    let ez = (m.damping_ratio - zeta).abs() / zeta;
    println!(
        "{label}: f = {:.6} ± {:.2e} Hz (exact {f:.6}, error {ef:.2e}), ζ = {:.5} ± {:.1e} (exact {zeta:.5}, error {:.2} %)",
        m.frequency_hz,
        m.frequency_std_hz,
        m.damping_ratio,
        m.damping_ratio_std,
        100.0 * ez
    );
    assert!(ef < 2e-3, "{label}: f error {ef}");
    assert!(ez < 0.1, "{label}: ζ error {ez}");
}

#[test]
fn example1_residual_at_200_hz_and_1_khz() {
    // Example-1 (nodal): the mass crosses and stays at B, so the residual is the bare beam's.
    let ei = 206.8e9 * 1.04e-6;
    let rho_a = 7820.0 * 9.0024e-4;
    let w1 = reference::bare_frequency(ei, rho_a, 10.0, 1); // rad/s
    let zeta = 0.01;
    let beta = 2.0 * zeta / w1; // stiffness-proportional: ζ_n = β ω_n / 2
    for (step, seed) in [(0.005, 11), (0.001, 12)] {
        let s = scenario(
            "example1",
            &[
                ("profile.residual_time", 8.0),
                ("profile.residual_step", step),
                ("damping.stiffness_coefficient", beta),
            ],
        );
        let id = identify_text(&timeseries_log(&s, 1, seed), 3);
        assert!((id.sample_rate_hz - 1.0 / step).abs() < 1e-6 * id.sample_rate_hz);
        check(
            &format!("Example-1 at {} Hz", 1.0 / step),
            nearest(&id, w1 / (2.0 * std::f64::consts::PI)),
            w1 / (2.0 * std::f64::consts::PI),
            beta * w1 / 2.0,
        );
    }
}

#[test]
fn midspan_stop_residual_at_200_hz_and_1_khz() {
    // The mass (70 kg) rests at mid-span: the exact point-mass frequency equation. Mass-
    // proportional damping ζ₁ = 0.005 (ζ_n = η / (2 ω_n)), so mode 3 rings on in the
    // acceleration too.
    let ei = 206.8e9 * 1.04e-6;
    let rho_a = 7820.0 * 9.0024e-4;
    let w = reference::point_mass_frequencies(ei, rho_a, 10.0, 70.0, 5.0, 3);
    let zeta = 0.005;
    let eta = 2.0 * zeta * w[0];
    let s = scenario(
        "midspan-stop",
        &[
            ("profile.residual_time", 10.0),
            ("damping.mass_coefficient", eta),
        ],
    );
    for (every, seed) in [(5, 21), (1, 22)] {
        let id = identify_text(&timeseries_log(&s, every, seed), 3);
        let f1 = w[0] / (2.0 * std::f64::consts::PI);
        check(
            &format!("midspan-stop at {} Hz", id.sample_rate_hz.round()),
            nearest(&id, f1),
            f1,
            eta / (2.0 * w[0]),
        );
    }
}

/// Two decaying modes and an offset, written here.
fn two_modes(fs: f64, seconds: f64, modes: &[(f64, f64, f64, f64)]) -> Vec<f64> {
    let n = (seconds * fs) as usize;
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            0.05 + modes
                .iter()
                .map(|&(f, zeta, a, phi)| {
                    let wn = 2.0 * std::f64::consts::PI * f;
                    a * (-zeta * wn * t).exp() * (wn * (1.0 - zeta * zeta).sqrt() * t - phi).cos()
                })
                .sum::<f64>()
        })
        .collect()
}

#[test]
fn two_close_modes_are_separated_at_200_hz_and_1_khz() {
    // 10 Hz and 12.5 Hz: 2.5 Hz apart, a few Welch bins; ζ = 0.01 and 0.02.
    let truth = [(10.0, 0.01, 1.0, 0.3), (12.5, 0.02, 0.6, -1.0)];
    for (fs, seed) in [(200.0, 31), (1000.0, 32)] {
        let y = noisy(&two_modes(fs, 4.0, &truth), seed);
        let r = log::Record::new("acceleration_m_s2", 0.0, fs, y).unwrap();
        let id = identify::identify(&r, 2).unwrap();
        assert_eq!(id.modes.len(), 2, "{:?}", id.modes);
        for (k, &(f, zeta, a, _)) in truth.iter().enumerate() {
            let m = id.modes[k];
            check(&format!("two modes at {fs} Hz, mode {}", k + 1), m, f, zeta);
            assert!((m.amplitude - a).abs() < 0.1 * a, "{m:?}");
        }
    }
}

#[test]
fn three_periods_give_f_within_1_percent() {
    let (f, zeta) = (2.0, 0.01);
    for (fs, seed) in [(200.0, 41), (1000.0, 42)] {
        let y = noisy(&two_modes(fs, 3.0 / f, &[(f, zeta, 1.0, 0.7)]), seed);
        let r = log::Record::new("acceleration_m_s2", 0.0, fs, y).unwrap();
        let id = identify::identify(&r, 1).unwrap();
        let m = id.modes[0];
        let e = (m.frequency_hz - f).abs() / f;
        println!(
            "3 periods at {fs} Hz: f = {:.5} ± {:.1e} Hz (exact {f}, error {e:.2e})",
            m.frequency_hz, m.frequency_std_hz
        );
        assert!(e < 0.01);
    }
}

#[test]
fn calibration_from_a_log_of_a_stiffer_beam_recovers_its_ei() {
    // The "machine": midspan-stop with E 7 % higher (and ζ₁ = 0.01); its log, with noise, is
    // identified and the nominal scenario calibrated on it. Only EI enters the frequencies,
    // so adjusting I recovers EI: I_calibrated / I = E_machine / E = 1.07, within 0.5 %.
    let e = 206.8e9;
    let eta = 2.0 * 0.01 * 2.0 * std::f64::consts::PI * 1.64;
    let machine = scenario(
        "midspan-stop",
        &[
            ("beam.youngs_modulus", 1.07 * e),
            ("profile.residual_time", 8.0),
            ("damping.mass_coefficient", eta),
        ],
    );
    let id = identify_text(&timeseries_log(&machine, 1, 51), 3);
    println!("{:?}", id.modes);
    let request = moving_mass::calibrate::Request {
        targets: moving_mass::calibrate::Target::from_identification(&id),
        position: None,
        adjust: vec![moving_mass::calibrate::Adjust::SecondMoment],
    };
    let text = examples::example_text("midspan-stop").unwrap();
    let c = moving_mass::calibrate::calibrate(text, std::path::Path::new("."), &request).unwrap();
    let ratio = c.changes[0].after / 1.04e-6;
    println!(
        "calibrated I / I = {ratio:.6} (E ratio 1.07, error {:.2e}); modes {:?}",
        (ratio / 1.07 - 1.0).abs(),
        c.modes
    );
    assert_eq!(c.changes[0].key, "beam.second_moment");
    assert!((ratio / 1.07 - 1.0).abs() < 5e-3);
}
