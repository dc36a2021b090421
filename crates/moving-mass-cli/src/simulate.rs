//! `moving-mass simulate`.

use std::path::Path;

use moving_mass::analysis::{self, Simulation, Summary};

use crate::format::{self, FIGURES, PAPER_FIGURES, sig};
use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Marker, Panel, Series, Span};
use crate::{CliError, ScenarioArgs, input};

/// Runs `simulate`.
pub fn run(args: &ScenarioArgs, out: Option<&Path>, json: bool) -> Result<(), CliError> {
    let source = args.source()?;
    let (_, model) = input::load(&source)?;
    let sim = analysis::simulate(&model)?;
    for w in &sim.summary.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = out {
        output::ensure_dir(dir)?;
        write_atomic(&dir.join("timeseries.csv"), &output::timeseries_csv(&sim)?)?;
        write_atomic(
            &dir.join("summary.json"),
            &output::json_bytes(&sim.summary)?,
        )?;
        response_plot(&source.name, &sim, &dir.join("response"))?;
    }
    if json {
        print!(
            "{}",
            String::from_utf8_lossy(&output::json_bytes(&sim.summary)?)
        );
    } else {
        print_summary(&source.name, &sim);
        if let Some(dir) = out {
            println!(
                "wrote {}/timeseries.csv, summary.json, response.svg, response.png",
                dir.display()
            );
        }
    }
    Ok(())
}

fn len_or_dash(x: Option<f64>) -> String {
    x.map_or("-".into(), format::length)
}

fn acc_or_dash(x: Option<f64>) -> String {
    x.map_or("-".into(), format::acceleration)
}

/// The short readable summary, in significant figures (see [`format`]).
pub fn print_summary(name: &str, sim: &Simulation) {
    let s: &Summary = &sim.summary;
    println!(
        "{name}: {} scheme, load model \"{}\", {} steps",
        s.scheme, s.load_model, s.steps
    );
    if let (Some(dt), Some(b)) = (s.time_step_s, &s.time_step_basis) {
        println!("  time step            {} s ({b})", sig(dt, FIGURES));
    }
    if let Some(k) = s.modes_used {
        println!("  modes used           {k} bending modes (modal scheme)");
    }
    println!(
        "  sensor at            {} m from A",
        sig(s.sensor_position_m, FIGURES)
    );
    if s.supports != "pinned-pinned" || s.span_lengths_m.len() > 1 {
        let spans: Vec<String> = s.span_lengths_m.iter().map(|l| sig(*l, FIGURES)).collect();
        println!(
            "  structure            {}, spans {} m, beam mass {} kg",
            s.supports,
            spans.join(" + "),
            sig(s.total_beam_mass_kg, FIGURES)
        );
    }
    if let Some(d) = &s.damping {
        println!(
            "  damping              ζ = {} at {} and {} Hz: η = {} 1/s, β = {} s; ζ_1 = {}, ζ_2 = {}",
            sig(d.ratio, FIGURES),
            sig(d.frequencies_hz[0], PAPER_FIGURES),
            sig(d.frequencies_hz[1], PAPER_FIGURES),
            sig(d.mass_coefficient_1_s, FIGURES),
            sig(d.stiffness_coefficient_s, FIGURES),
            sig(d.mode_ratios[0], FIGURES),
            sig(d.mode_ratios[1], FIGURES)
        );
    }
    println!(
        "  initial deflection   {}",
        format::length(s.initial_deflection_m)
    );
    println!(
        "  min deflection       {} at t = {} s",
        format::length(s.min_deflection_m),
        sig(s.min_deflection_time_s, FIGURES)
    );
    if let (Some(f), Some(t)) = (s.f1_stop_hz, s.t1_stop_s) {
        println!(
            "  f_1m = {} Hz, T_1m = {} s (mass at the stop)",
            sig(f, PAPER_FIGURES),
            sig(t, FIGURES)
        );
    }
    println!(
        "  rms while moving     dynamic deflection {}, acceleration {}",
        len_or_dash(s.rms.motion.dynamic_deflection_m),
        acc_or_dash(s.rms.motion.acceleration_m_s2)
    );
    println!(
        "  rms after stopping   dynamic deflection {}, acceleration {}",
        len_or_dash(s.rms.residual.dynamic_deflection_m),
        acc_or_dash(s.rms.residual.acceleration_m_s2)
    );
    print_sway(s);
}

/// The payload's lines of the summary (none without a payload).
fn print_sway(s: &Summary) {
    let Some(fp) = s.pendulum_frequency_hz else {
        return;
    };
    println!(
        "  payload              f_p = {} Hz, T_p = {} s; peak rope force {} N",
        sig(fp, PAPER_FIGURES),
        sig(1.0 / fp, FIGURES),
        s.peak.rope_force_n.map_or("–".into(), |f| sig(f, FIGURES))
    );
    if let (Some(rad), Some(m)) = (s.residual_sway_amplitude_rad, s.residual_sway_amplitude_m) {
        println!(
            "  sway after stopping  {} rad, {} (largest |θ| and offset from the trolley)",
            sig(rad, FIGURES),
            format::length(m)
        );
    }
}

/// Region-1 and Region-2 as shaded spans.
pub fn region_spans(summary: &Summary) -> Vec<Span> {
    let mut spans = vec![Span {
        from: 0.0,
        to: summary.move_time_s,
        label: "Region-1 (moving)".into(),
    }];
    if summary.end_time_s > summary.move_time_s {
        spans.push(Span {
            from: summary.move_time_s,
            to: summary.end_time_s,
            label: "Region-2 (residual)".into(),
        });
    }
    spans
}

/// The prefix that the largest finite magnitude among `columns` calls for.
fn prefix_of(columns: &[&[f64]]) -> format::Prefix {
    let max = columns
        .iter()
        .flat_map(|c| c.iter())
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    format::Prefix::for_magnitude(max)
}

/// `values` multiplied by `k` (base units to the prefixed unit).
fn scaled(values: &[f64], k: f64) -> Vec<f64> {
    values.iter().map(|v| v * k).collect()
}

/// Deflection (total, static, dynamic) and acceleration at the sensor against time, the two
/// regions shaded (the paper's Figs. 5 and 7-9), and the mass's own velocity and acceleration.
/// Deflections are drawn in m, mm, µm or nm, whichever their largest magnitude calls for.
pub fn response_plot(name: &str, sim: &Simulation, stem: &Path) -> anyhow::Result<()> {
    let t: Vec<f64> = sim.samples.iter().map(|s| s.time).collect();
    let col = |f: &dyn Fn(&moving_mass::integrate::Sample) -> f64| {
        sim.samples.iter().map(f).collect::<Vec<f64>>()
    };
    let s = &sim.summary;
    let spans = region_spans(s);
    let mut markers = Vec::new();
    if let Some(t1) = s.t1_stop_s {
        if s.end_time_s > s.move_time_s + t1 {
            markers.push(Marker {
                x: s.move_time_s + t1,
                label: format!("t_m + T_1m (T_1m = {} s)", sig(t1, FIGURES)),
            });
        }
    }
    let panel = |title: String, y_label: String, series: Vec<Series>| Panel {
        title,
        x_label: "time (s)".into(),
        y_label,
        series,
        spans: spans.clone(),
        markers: markers.clone(),
        log_y: false,
    };
    // Total and static deflection share one axis, so one prefix for both.
    let (total, stat) = (col(&|p| p.deflection), col(&|p| p.static_deflection));
    let p = prefix_of(&[&total, &stat]);
    let deflection = panel(
        format!("Deflection at x = {} m", sig(s.sensor_position_m, FIGURES)),
        format!("deflection ({}m)", p.symbol),
        vec![
            Series::new(
                "total",
                t.clone(),
                scaled(&total, p.scale),
                LineStyle::solid(0),
            ),
            Series::new(
                "static (mass held in place)",
                t.clone(),
                scaled(&stat, p.scale),
                LineStyle::dashed(1),
            ),
        ],
    );
    let dynamic = col(&|p| p.dynamic_deflection());
    let p = prefix_of(&[&dynamic]);
    let dynamic = panel(
        "Dynamic deflection (total − static)".into(),
        format!("dynamic deflection ({}m)", p.symbol),
        vec![Series::new(
            "dynamic",
            t.clone(),
            scaled(&dynamic, p.scale),
            LineStyle::solid(2),
        )],
    );
    let accel = panel(
        "Acceleration at the sensor".into(),
        "acceleration (m/s²)".into(),
        vec![Series::new(
            "acceleration",
            t.clone(),
            col(&|p| p.acceleration),
            LineStyle::solid(3),
        )],
    );
    let mass = panel(
        "Motion of the mass (the profile the drive follows)".into(),
        "velocity (m/s), acceleration (m/s²)".into(),
        vec![
            Series::new(
                "velocity of the mass (m/s)",
                t.clone(),
                col(&|p| p.kinematics.velocity),
                LineStyle::solid(4),
            ),
            Series::new(
                "acceleration of the mass (m/s²)",
                t,
                col(&|p| p.kinematics.acceleration),
                LineStyle::dashed(5),
            ),
        ],
    );
    let title = format!(
        "{name}: {} scheme, load model \"{}\"",
        s.scheme, s.load_model
    );
    let mut panels = vec![deflection, dynamic, accel, mass];
    panels.extend(sway_panel(sim, &panel));
    panels.extend(residual_spectrum(sim));
    crate::plot::write_figure(&Figure::new(title, panels), stem)?;
    Ok(())
}

/// The payload's sway angle θ and its horizontal offset from the trolley x_p − s against time;
/// none without a payload.
fn sway_panel(
    sim: &Simulation,
    panel: &dyn Fn(String, String, Vec<Series>) -> Panel,
) -> Option<Panel> {
    let rows: Vec<(f64, f64, f64)> = sim
        .samples
        .iter()
        .map(|s| {
            s.payload
                .map(|p| (s.time, p.sway_angle, p.x - s.kinematics.position))
        })
        .collect::<Option<_>>()?;
    let t: Vec<f64> = rows.iter().map(|r| r.0).collect();
    Some(panel(
        "Payload sway".into(),
        "sway angle (rad), offset from the trolley (m)".into(),
        vec![
            Series::new(
                "sway angle θ (rad)",
                t.clone(),
                rows.iter().map(|r| r.1).collect(),
                LineStyle::solid(6),
            ),
            Series::new(
                "payload offset x_p − s (m)",
                t,
                rows.iter().map(|r| r.2).collect(),
                LineStyle::dashed(7),
            ),
        ],
    ))
}

/// The PSD (Welch, [`moving_mass::identify::spectrum`]) of the acceleration at the sensor
/// after the stop, with f_1m marked; none when Region-2 has fewer than
/// [`moving_mass::identify::log::MIN_SAMPLES`] samples or no vibration.
fn residual_spectrum(sim: &Simulation) -> Option<Panel> {
    use moving_mass::identify::{log, spectrum};
    let residual = sim.samples.get(sim.stop_index..)?;
    let (first, last) = (residual.first()?.time, residual.last()?.time);
    let acc: Vec<f64> = residual.iter().map(|p| p.acceleration).collect();
    let fs = (acc.len().saturating_sub(1)) as f64 / (last - first);
    let record = log::Record::new("acceleration_m_s2", first, fs, acc).ok()?;
    let psd = spectrum::welch(&record.signal, fs);
    let markers = sim
        .summary
        .f1_stop_hz
        .map(|f| Marker {
            x: f,
            label: format!("f_1m = {} Hz", sig(f, PAPER_FIGURES)),
        })
        .into_iter()
        .collect();
    let f1 = sim.summary.f1_stop_hz.unwrap_or(0.0);
    Some(Panel {
        title: "Spectrum of the residual vibration (acceleration after the stop)".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "PSD ((m/s²)²/Hz)".into(),
        series: vec![crate::identify::psd_series(
            "acceleration at the sensor",
            &psd,
            8.0 * f1,
            LineStyle::solid(3),
        )],
        spans: vec![],
        markers,
        log_y: true,
    })
}
