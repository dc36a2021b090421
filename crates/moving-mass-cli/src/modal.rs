//! `moving-mass modal`: natural frequencies against the mass position.

use std::path::Path;

use moving_mass::InputError;
use moving_mass::modal::{self, Family, FrequencyTable, Mode};

use crate::format::{FIGURES, PAPER_FIGURES, sig};
use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Marker, Panel, Series};
use crate::{CliError, ScenarioArgs, input};

/// What `modal` was asked for.
pub struct ModalArgs<'a> {
    /// The scenario.
    pub scenario: &'a ScenarioArgs,
    /// Number of evenly spread positions from the start to the stop.
    pub positions: Option<usize>,
    /// One position instead, m from A.
    pub at: Option<f64>,
    /// Number of modes of each family reported.
    pub modes: usize,
    /// Also report the axial modes, in their own columns.
    pub axial: bool,
    /// Print JSON.
    pub json: bool,
    /// Output directory.
    pub out: Option<&'a Path>,
}

/// A library input error on one of `modal`'s own arguments, under the flag's name.
fn argument_error(e: moving_mass::Error) -> CliError {
    match e {
        moving_mass::Error::Input(InputError { field, message, .. })
            if ["positions", "modes", "position"].contains(&field.as_str()) =>
        {
            let flag = if field == "position" { "at" } else { &field };
            CliError::Input(format!("--{flag}: {message}"))
        }
        other => other.into(),
    }
}

/// The positions asked for: `--at X`, or `--positions N` (default 21) from the start to the stop.
fn positions(a: &ModalArgs, model: &moving_mass::model::Model) -> Result<Vec<f64>, CliError> {
    match (a.at, a.positions) {
        (Some(_), Some(_)) => Err(CliError::Input(
            "give either --at or --positions, not both".into(),
        )),
        (Some(x), None) => Ok(vec![x]),
        (None, n) => {
            modal::travel_positions(model, n.unwrap_or(21)).map_err(|e| argument_error(e.into()))
        }
    }
}

/// modal.csv: `position_m`, `bending_f1_hz` …, then `axial_f1_hz` … with `--axial`.
fn modal_csv(report: &FrequencyTable, modes: usize, axial: bool) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["position_m".to_string()];
    header.extend((1..=modes).map(|k| format!("bending_f{k}_hz")));
    if axial {
        header.extend((1..=modes).map(|k| format!("axial_f{k}_hz")));
    }
    w.write_record(&header)?;
    for r in &report.positions {
        let mut rec = vec![r.position_m.to_string()];
        rec.extend(r.bending_hz.iter().map(|f| f.to_string()));
        rec.extend(r.axial_hz.iter().flatten().map(|f| f.to_string()));
        w.write_record(&rec)?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))
}

/// The table on stdout: bending columns f1 … fK, then axial a1 … aK with `--axial`.
fn print_table(report: &FrequencyTable, modes: usize, axial: bool) {
    print!("{:>12}", "position_m");
    for k in 1..=modes {
        print!(" {:>10}", format!("f{k}"));
    }
    if axial {
        for k in 1..=modes {
            print!(" {:>10}", format!("a{k}"));
        }
    }
    println!();
    for r in &report.positions {
        print!("{:>12}", sig(r.position_m, FIGURES));
        for f in r.bending_hz.iter().chain(r.axial_hz.iter().flatten()) {
            print!(" {:>10}", sig(*f, PAPER_FIGURES));
        }
        println!();
    }
}

/// Runs `modal`.
pub fn run(a: &ModalArgs) -> Result<(), CliError> {
    let source = a.scenario.source()?;
    let (_, model) = input::load(&source)?;
    let (stop, length) = (model.load().stop, model.beam().length);
    for w in model.warnings() {
        eprintln!("warning: {w}");
    }
    let positions = positions(a, &model)?;
    let report =
        modal::frequency_table(&model, &positions, a.modes, a.axial).map_err(argument_error)?;
    let f1m = report.stop.bending_hz.first().copied();

    if let Some(dir) = a.out {
        output::ensure_dir(dir)?;
        write_atomic(
            &dir.join("modal.csv"),
            &modal_csv(&report, a.modes, a.axial)?,
        )?;
        write_atomic(&dir.join("modal.json"), &output::json_bytes(&report)?)?;
        // The mode shapes at the stop for the plot (one more position, only with --out).
        let stop_modes = modal::family_sweep(&model, &[stop], Family::Bending, a.modes)?
            .pop()
            .map(|(_, m)| m)
            .unwrap_or_default();
        plots(&source.name, &report, &stop_modes, f1m, length, dir)?;
    }
    if a.json {
        print!("{}", String::from_utf8_lossy(&output::json_bytes(&report)?));
        return Ok(());
    }
    println!(
        "{}: natural frequencies (Hz) with the mass m = {} kg at rest: bending f1 … f{}{}",
        source.name,
        sig(model.load().mass, FIGURES),
        a.modes,
        if a.axial {
            format!(", axial a1 … a{}", a.modes)
        } else {
            String::new()
        }
    );
    let b = model.beam();
    if !b.is_simple_span() {
        let spans: Vec<String> = b.span_lengths().iter().map(|l| sig(*l, FIGURES)).collect();
        println!(
            "structure: {}, spans {} m, {} point masses, {} springs",
            b.supports.name(),
            spans.join(" + "),
            b.point_masses.len(),
            b.springs.len()
        );
    }
    print_table(&report, a.modes, a.axial);
    if let Some(f) = f1m {
        println!(
            "f_1m = {} Hz, T_1m = {} s (mass at the stop, x = {} m)",
            sig(f, PAPER_FIGURES),
            sig(1.0 / f, FIGURES),
            sig(stop, FIGURES)
        );
    }
    print_payload(&model);
    if let Some(dir) = a.out {
        println!(
            "wrote {}/modal.csv, modal.json, frequency.svg/.png, mode-shapes.svg/.png",
            dir.display()
        );
    }
    Ok(())
}

/// The payload's line (none without one): how its mass enters the table, and its sway (and an
/// elastic rope's bounce) frequency on a fixed support.
fn print_payload(model: &moving_mass::model::Model) {
    let Some(p) = model.payload() else { return };
    let g = model.load().gravity;
    let fp = p.pendulum_frequency_hz(g);
    let sway = format!(
        "sway f_p = √(g/l)/2π = {} Hz, T_p = {} s",
        sig(fp, PAPER_FIGURES),
        sig(1.0 / fp, FIGURES)
    );
    match p.rope_stiffness {
        None => println!(
            "payload {} kg on a rigid {} m rope: counted with the trolley's mass above; {sway}",
            sig(p.mass, FIGURES),
            sig(p.rope_length, FIGURES)
        ),
        Some(k) => println!(
            "payload {} kg on an elastic {} m rope: not in the table above; {sway}; bounce √(k/m_p)/2π = {} Hz on a fixed support",
            sig(p.mass, FIGURES),
            sig(p.rope_length, FIGURES),
            sig(
                (k / p.mass).sqrt() / (2.0 * std::f64::consts::PI),
                PAPER_FIGURES
            )
        ),
    }
}

fn plots(
    name: &str,
    r: &FrequencyTable,
    stop_modes: &[Mode],
    f1m: Option<f64>,
    length: f64,
    dir: &Path,
) -> anyhow::Result<()> {
    let x: Vec<f64> = r.positions.iter().map(|p| p.position_m).collect();
    let f1: Vec<f64> = r
        .positions
        .iter()
        .map(|p| p.bending_hz.first().copied().unwrap_or(f64::NAN))
        .collect();
    let markers = f1m
        .map(|f| {
            vec![Marker {
                x: r.stop.position_m,
                label: format!("stop: f_1m = {} Hz", sig(f, PAPER_FIGURES)),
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
                format!(
                    "mode {} ({} Hz)",
                    m.order,
                    sig(m.frequency_hz, PAPER_FIGURES)
                ),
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
