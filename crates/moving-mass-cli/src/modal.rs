//! `moving-mass modal`: natural frequencies against the mass position.

use std::path::Path;

use moving_mass::modal::{self, Family, Mode};
use serde::Serialize;

use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Marker, Panel, Series};
use crate::{CliError, ScenarioArgs, input};

/// One position's frequencies, as printed in JSON.
#[derive(Serialize)]
struct PositionModes {
    position_m: f64,
    frequencies_hz: Vec<f64>,
    families: Vec<&'static str>,
}

#[derive(Serialize)]
struct ModalReport {
    stop: PositionModes,
    positions: Vec<PositionModes>,
}

fn row(position: f64, modes: &[Mode]) -> PositionModes {
    PositionModes {
        position_m: position,
        frequencies_hz: modes.iter().map(|m| m.frequency_hz).collect(),
        families: modes.iter().map(|m| m.family.name()).collect(),
    }
}

/// What `modal` was asked for.
pub struct ModalArgs<'a> {
    /// The scenario.
    pub scenario: &'a ScenarioArgs,
    /// Number of evenly spread positions from the start to the stop.
    pub positions: Option<usize>,
    /// One position instead, m from A.
    pub at: Option<f64>,
    /// Number of modes.
    pub modes: usize,
    /// Print JSON.
    pub json: bool,
    /// Output directory.
    pub out: Option<&'a Path>,
}

/// Runs `modal`.
pub fn run(a: &ModalArgs) -> Result<(), CliError> {
    let source = a.scenario.source()?;
    let (_, model) = input::load(&source)?;
    let (start, stop, length) = (model.load().start, model.load().stop, model.beam().length);
    if a.modes == 0 {
        return Err(CliError::Input(format!(
            "--modes: must be a whole number in [1, {}] (got 0)",
            3 * model.beam().elements
        )));
    }
    let positions: Vec<f64> = match (a.at, a.positions) {
        (Some(_), Some(_)) => {
            return Err(CliError::Input(
                "give either --at or --positions, not both".into(),
            ));
        }
        (Some(x), None) => {
            if !(x.is_finite() && (0.0..=length).contains(&x)) {
                return Err(CliError::Input(format!(
                    "--at: must be a position in [0, {length}] m on the beam (got {x})"
                )));
            }
            vec![x]
        }
        (None, n) => {
            let n = n.unwrap_or(21);
            if !(2..=100_000).contains(&n) {
                return Err(CliError::Input(format!(
                    "--positions: must be a whole number in [2, 100000] (got {n})"
                )));
            }
            (0..n)
                .map(|i| start + (stop - start) * i as f64 / (n - 1) as f64)
                .collect()
        }
    };
    let mut all = positions.clone();
    all.push(stop);
    let results = modal::frequency_sweep(&model, &all, a.modes).map_err(|e| match e {
        moving_mass::Error::Input(i) if i.field == "modes" => {
            CliError::Input(format!("--modes: {}", i.message))
        }
        other => other.into(),
    })?;
    let (stop_pos, stop_modes) = results.last().expect("the stop was added");
    for w in model.warnings() {
        eprintln!("warning: {w}");
    }
    let report = ModalReport {
        stop: row(*stop_pos, stop_modes),
        positions: results[..positions.len()]
            .iter()
            .map(|(x, m)| row(*x, m))
            .collect(),
    };
    let first_bending = |m: &[Mode]| {
        m.iter()
            .find(|m| m.family == Family::Bending)
            .map(|m| m.frequency_hz)
    };
    let f1m = first_bending(stop_modes);

    if let Some(dir) = a.out {
        output::ensure_dir(dir)?;
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["position_m".to_string()];
        header.extend((1..=a.modes).map(|k| format!("f{k}_hz")));
        w.write_record(&header).map_err(anyhow::Error::from)?;
        for r in &report.positions {
            let mut rec = vec![r.position_m.to_string()];
            rec.extend(r.frequencies_hz.iter().map(|f| f.to_string()));
            w.write_record(&rec).map_err(anyhow::Error::from)?;
        }
        write_atomic(
            &dir.join("modal.csv"),
            &w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
        )?;
        write_atomic(&dir.join("modal.json"), &output::json_bytes(&report)?)?;
        plots(&source.name, &report, stop_modes, f1m, length, dir)?;
    }
    if a.json {
        print!("{}", String::from_utf8_lossy(&output::json_bytes(&report)?));
        return Ok(());
    }
    println!(
        "{}: natural frequencies (Hz) with the mass m = {} kg at rest",
        source.name,
        model.load().mass
    );
    print!("{:>12}", "position_m");
    for k in 1..=a.modes {
        print!(" {:>10}", format!("f{k}"));
    }
    println!();
    for r in &report.positions {
        print!("{:>12.4}", r.position_m);
        for (f, fam) in r.frequencies_hz.iter().zip(&r.families) {
            print!(
                " {:>10}",
                format!("{f:.4}{}", if *fam == "axial" { "a" } else { "" })
            );
        }
        println!();
    }
    if report.stop.families.contains(&"axial")
        || report
            .positions
            .iter()
            .any(|r| r.families.contains(&"axial"))
    {
        println!("(a: an axial mode)");
    }
    if let Some(f) = f1m {
        println!(
            "f_1m = {f:.4} Hz, T_1m = {:.4} s (mass at the stop, x = {stop} m)",
            1.0 / f
        );
    }
    if let Some(dir) = a.out {
        println!(
            "wrote {}/modal.csv, modal.json, frequency.svg/.png, mode-shapes.svg/.png",
            dir.display()
        );
    }
    Ok(())
}

fn plots(
    name: &str,
    r: &ModalReport,
    stop_modes: &[Mode],
    f1m: Option<f64>,
    length: f64,
    dir: &Path,
) -> anyhow::Result<()> {
    let x: Vec<f64> = r.positions.iter().map(|p| p.position_m).collect();
    let f1: Vec<f64> = r
        .positions
        .iter()
        .map(|p| {
            p.frequencies_hz
                .iter()
                .zip(&p.families)
                .find(|(_, f)| **f == "bending")
                .map_or(f64::NAN, |(f, _)| *f)
        })
        .collect();
    let markers = f1m
        .map(|f| {
            vec![Marker {
                x: r.stop.position_m,
                label: format!("stop: f_1m = {f:.4} Hz"),
            }]
        })
        .unwrap_or_default();
    let panel = Panel {
        title: "First natural frequency against the position of the mass (the paper's Fig. 6)"
            .into(),
        x_label: "mass position (m from A)".into(),
        y_label: "f_1 (Hz)".into(),
        series: vec![Series::new("f_1", x, f1, LineStyle::solid(0))],
        spans: vec![],
        markers,
        log_y: false,
    };
    crate::plot::write_figure(
        &Figure::new(format!("{name}: modal analysis"), vec![panel]),
        &dir.join("frequency"),
    )?;
    let xs: Vec<f64> = (0..=400).map(|i| length * i as f64 / 400.0).collect();
    let series = stop_modes
        .iter()
        .filter(|m| m.family == Family::Bending)
        .enumerate()
        .map(|(i, m)| {
            Series::new(
                format!("mode {} ({:.4} Hz)", m.order, m.frequency_hz),
                xs.clone(),
                m.shape_on(&xs),
                LineStyle::solid(i),
            )
        })
        .collect();
    let panel = Panel {
        title: format!(
            "Bending mode shapes with the mass at the stop (x = {} m)",
            r.stop.position_m
        ),
        x_label: "x (m from A)".into(),
        y_label: "w / max |w|".into(),
        series,
        spans: vec![],
        markers: vec![Marker {
            x: r.stop.position_m,
            label: "mass".into(),
        }],
        log_y: false,
    };
    crate::plot::write_figure(
        &Figure::new(format!("{name}: mode shapes"), vec![panel]),
        &dir.join("mode-shapes"),
    )?;
    Ok(())
}
