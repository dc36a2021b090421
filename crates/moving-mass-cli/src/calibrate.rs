//! `moving-mass calibrate`: a scenario adjusted so that its modes match measured ones, by the
//! library's [`moving_mass::calibrate`].

use std::path::{Path, PathBuf};

use clap::Args;
use moving_mass::calibrate::{self, Adjust, Calibration, Request, Target};
use moving_mass::identify::{self, Identification, Mode, spectrum};

use crate::format::{FIGURES, PAPER_FIGURES, sig};
use crate::identify::{LogArgs, identify_log, psd_series, unit_of};
use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Panel, Series};
use crate::{CliError, ScenarioArgs};

/// `moving-mass calibrate SCENARIO …`.
#[derive(Args, Debug, Clone)]
pub struct CalibrateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A measured natural frequency, Hz; repeat for several modes.
    #[arg(long, value_name = "F")]
    pub frequency: Vec<f64>,
    /// The measured damping ratio of each --frequency, in the same order.
    #[arg(long = "damping-ratio", value_name = "Z")]
    pub damping_ratio: Vec<f64>,
    /// Where the mass rested during the measurement, m from A (default: load.stop).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub at: Option<f64>,
    /// A log to identify instead of --frequency (see `moving-mass identify`).
    #[arg(long = "from-log", value_name = "FILE")]
    pub from_log: Option<PathBuf>,
    #[command(flatten)]
    pub log: LogArgs,
    /// What to adjust: second_moment, added_mass_per_length or damping (repeatable: one
    /// frequency parameter, then damping).
    #[arg(long, value_name = "KEY", required = true)]
    pub adjust: Vec<String>,
    /// Print calibrate.json on stdout.
    #[arg(long)]
    pub json: bool,
    /// Directory for calibrated.toml, calibrate.json and calibration.svg/png.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// A log's window and what was identified in it.
type IdentifiedLog = (identify::Record, Identification);

/// The measured modes: from --frequency/--damping-ratio, or identified from the log.
fn targets(a: &CalibrateArgs) -> Result<(Vec<Target>, Option<IdentifiedLog>), CliError> {
    match (&a.from_log, a.frequency.is_empty()) {
        (Some(_), false) => Err(CliError::Input(
            "give either --frequency or --from-log, not both".into(),
        )),
        (None, true) => Err(CliError::Input(
            "give the measured modes: --frequency F [--damping-ratio Z] (repeatable) or --from-log FILE".into(),
        )),
        (Some(file), true) => {
            if !a.damping_ratio.is_empty() {
                return Err(CliError::Input(
                    "--damping-ratio goes with --frequency; a log's damping ratios are identified".into(),
                ));
            }
            let (record, id) = identify_log(file, &a.log)?;
            Ok((Target::from_identification(&id), Some((record, id))))
        }
        (None, false) => {
            if !a.damping_ratio.is_empty() && a.damping_ratio.len() != a.frequency.len() {
                return Err(CliError::Input(format!(
                    "--damping-ratio: give one per --frequency ({} frequencies, {} damping ratios)",
                    a.frequency.len(),
                    a.damping_ratio.len()
                )));
            }
            Ok((
                a.frequency
                    .iter()
                    .enumerate()
                    .map(|(k, f)| Target {
                        frequency_hz: *f,
                        damping_ratio: a.damping_ratio.get(k).copied(),
                        weight: 1.0,
                    })
                    .collect(),
                None,
            ))
        }
    }
}

/// A library input error on `calibrate`'s own arguments under the flag's name, else located in
/// the scenario.
fn input_error(source: &str, e: moving_mass::Error) -> CliError {
    match e {
        moving_mass::Error::Input(i) => {
            let flag = match i.field.as_str() {
                "frequency" => Some("--frequency"),
                "damping_ratio" => Some("--damping-ratio"),
                "adjust" => Some("--adjust"),
                "position" => Some("--at"),
                _ => None,
            };
            match flag {
                Some(f) => CliError::Input(format!("{f}: {}", i.message)),
                None => CliError::Input(i.located(source)),
            }
        }
        other => other.into(),
    }
}

/// Runs `calibrate`.
pub fn run(a: &CalibrateArgs) -> Result<(), CliError> {
    let source = a.scenario.source()?;
    let adjust = a
        .adjust
        .iter()
        .map(|n| Adjust::parse(n))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::Input(format!("--adjust: {}", e.message)))?;
    let (targets, log) = targets(a)?;
    let request = Request {
        targets,
        position: a.at,
        adjust,
    };
    let c = calibrate::calibrate(&source.text, &source.dir, &request)
        .map_err(|e| input_error(&source.name, e))?;
    if let Some(dir) = &a.out {
        output::ensure_dir(dir)?;
        write_atomic(&dir.join("calibrated.toml"), c.toml.as_bytes())?;
        write_atomic(&dir.join("calibrate.json"), &output::json_bytes(&c)?)?;
        calibration_plot(&source.name, &c, log.as_ref(), &dir.join("calibration"))?;
    }
    if a.json {
        print!("{}", String::from_utf8_lossy(&output::json_bytes(&c)?));
    } else {
        print_calibration(&source.name, &c);
        if let Some(dir) = &a.out {
            println!(
                "wrote {}/calibrated.toml, calibrate.json, calibration.svg, calibration.png",
                dir.display()
            );
        }
    }
    Ok(())
}

fn print_calibration(name: &str, c: &Calibration) {
    println!(
        "{name}: calibrated with the mass at x = {} m",
        sig(c.position_m, FIGURES)
    );
    for ch in &c.changes {
        println!(
            "  {:<32} {} -> {}",
            ch.key,
            sig(ch.before, 6),
            sig(ch.after, 6)
        );
    }
    println!(
        "  {:<5} {:>12} {:>12} {:>12} {:>10} {:>10} {:>10}",
        "mode", "measured Hz", "before Hz", "after Hz", "ζ meas.", "ζ before", "ζ after"
    );
    for m in &c.modes {
        println!(
            "  {:<5} {:>12} {:>12} {:>12} {:>10} {:>10} {:>10}",
            m.model_mode,
            sig(m.measured_hz, PAPER_FIGURES),
            sig(m.before_hz, PAPER_FIGURES),
            sig(m.after_hz, PAPER_FIGURES),
            m.measured_damping_ratio.map_or("-".into(), |z| sig(z, 3)),
            sig(m.before_damping_ratio, 3),
            sig(m.after_damping_ratio, 3)
        );
    }
}

/// Sum of `modes` at `t` s.
fn decay(modes: &[Mode], t: f64) -> f64 {
    modes.iter().map(|m| m.value(t)).sum()
}

/// calibration.svg/png: spectrum and time history of the measurement (the log's window, or
/// unit free decays of the stated modes) against the calibrated model's modes with the same
/// amplitudes and phases (and the model before, dashed).
fn calibration_plot(
    name: &str,
    c: &Calibration,
    log: Option<&IdentifiedLog>,
    stem: &Path,
) -> anyhow::Result<()> {
    // The measured modes with the model's (f, ζ) before and after.
    let measured: Vec<Mode> = match log {
        Some((_, id)) => id.modes.clone(),
        None => c
            .modes
            .iter()
            .map(|m| Mode {
                frequency_hz: m.measured_hz,
                damping_ratio: m.measured_damping_ratio.unwrap_or(0.0),
                amplitude: 1.0,
                frequency_std_hz: 0.0,
                damping_ratio_std: 0.0,
                amplitude_std: 0.0,
                phase_rad: 0.0,
            })
            .collect(),
    };
    let model = |after: bool| -> Vec<Mode> {
        measured
            .iter()
            .zip(&c.modes)
            .map(|(m, cm)| Mode {
                frequency_hz: if after { cm.after_hz } else { cm.before_hz },
                damping_ratio: if after {
                    cm.after_damping_ratio
                } else {
                    cm.before_damping_ratio
                },
                ..*m
            })
            .collect()
    };
    let f_max = c.modes.iter().map(|m| m.measured_hz).fold(0.0, f64::max);
    let f_min = c
        .modes
        .iter()
        .map(|m| m.measured_hz)
        .fold(f64::INFINITY, f64::min);
    let (t0, fs, signal, unit) = match log {
        Some((r, id)) => (
            r.start_time,
            r.sample_rate,
            r.signal.clone(),
            unit_of(&id.column),
        ),
        None => {
            let fs = 40.0 * f_max;
            let n = ((10.0 / f_min) * fs) as usize + 1;
            let y = (0..n).map(|i| decay(&measured, i as f64 / fs)).collect();
            (0.0, fs, y, "unit amplitude".to_string())
        }
    };
    let n = signal.len();
    let t: Vec<f64> = (0..n).map(|i| t0 + i as f64 / fs).collect();
    let sampled =
        |modes: &[Mode]| -> Vec<f64> { (0..n).map(|i| decay(modes, i as f64 / fs)).collect() };
    let (after, before) = (sampled(&model(true)), sampled(&model(false)));
    let psd = Panel {
        title: "Spectrum: measured against the model".into(),
        x_label: "frequency (Hz)".into(),
        y_label: format!("PSD (({unit})²/Hz)"),
        series: vec![
            psd_series(
                "measured",
                &spectrum::welch(&signal, fs),
                f_max,
                LineStyle::solid(0),
            ),
            psd_series(
                "model, calibrated",
                &spectrum::welch(&after, fs),
                f_max,
                LineStyle::solid(1),
            ),
            psd_series(
                "model, before",
                &spectrum::welch(&before, fs),
                f_max,
                LineStyle::dashed(2),
            ),
        ],
        spans: vec![],
        markers: vec![],
        log_y: true,
    };
    let time = Panel {
        title: "Free vibration: measured against the model's modes (measured amplitudes)".into(),
        x_label: "time (s)".into(),
        y_label: unit,
        series: vec![
            Series::new("measured", t.clone(), signal, LineStyle::solid(0)),
            Series::new("model, calibrated", t.clone(), after, LineStyle::solid(1)),
            Series::new("model, before", t, before, LineStyle::dashed(2)),
        ],
        spans: vec![],
        markers: vec![],
        log_y: false,
    };
    crate::plot::write_figure(
        &Figure::new(format!("{name}: calibration"), vec![psd, time]),
        stem,
    )?;
    Ok(())
}
