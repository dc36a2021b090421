//! `moving-mass simulate`.

use std::path::Path;

use moving_mass::analysis::{self, Simulation, Summary};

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

fn mm(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{:.3} mm", v * 1e3))
}

fn ms2(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.3} m/s²"))
}

/// The short readable summary.
pub fn print_summary(name: &str, sim: &Simulation) {
    let s: &Summary = &sim.summary;
    println!(
        "{name}: {} scheme, load model \"{}\", {} steps",
        s.scheme, s.load_model, s.steps
    );
    if let (Some(dt), Some(b)) = (s.time_step_s, &s.time_step_basis) {
        println!("  time step            {dt:.6} s ({b})");
    }
    println!("  sensor at            {:.4} m from A", s.sensor_position_m);
    println!(
        "  initial deflection   {:.4} mm",
        s.initial_deflection_m * 1e3
    );
    println!(
        "  min deflection       {:.4} mm at t = {:.4} s",
        s.min_deflection_m * 1e3,
        s.min_deflection_time_s
    );
    if let (Some(f), Some(t)) = (s.f1_stop_hz, s.t1_stop_s) {
        println!("  f_1m = {f:.4} Hz, T_1m = {t:.4} s (mass at the stop)");
    }
    println!(
        "  rms while moving     dynamic deflection {}, acceleration {}",
        mm(s.rms.motion.dynamic_deflection_m),
        ms2(s.rms.motion.acceleration_m_s2)
    );
    println!(
        "  rms after stopping   dynamic deflection {}, acceleration {}",
        mm(s.rms.residual.dynamic_deflection_m),
        ms2(s.rms.residual.acceleration_m_s2)
    );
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

/// Deflection (total, static, dynamic) and acceleration at the sensor against time, the two
/// regions shaded (the paper's Figs. 5 and 7-9).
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
                label: format!("t_m + T_1m (T_1m = {t1:.3} s)"),
            });
        }
    }
    let x_label = "time (s)".to_string();
    let deflection = Panel {
        title: format!("Deflection at x = {:.3} m", s.sensor_position_m),
        x_label: x_label.clone(),
        y_label: "deflection (mm)".into(),
        series: vec![
            Series::new(
                "total",
                t.clone(),
                col(&|p| p.deflection * 1e3),
                LineStyle::solid(0),
            ),
            Series::new(
                "static (mass held in place)",
                t.clone(),
                col(&|p| p.static_deflection * 1e3),
                LineStyle::dashed(1),
            ),
        ],
        spans: spans.clone(),
        markers: markers.clone(),
        log_y: false,
    };
    let dynamic = Panel {
        title: "Dynamic deflection (total − static)".into(),
        x_label: x_label.clone(),
        y_label: "dynamic deflection (mm)".into(),
        series: vec![Series::new(
            "dynamic",
            t.clone(),
            col(&|p| p.dynamic_deflection() * 1e3),
            LineStyle::solid(2),
        )],
        spans: spans.clone(),
        markers: markers.clone(),
        log_y: false,
    };
    let accel = Panel {
        title: "Acceleration".into(),
        x_label,
        y_label: "acceleration (m/s²)".into(),
        series: vec![Series::new(
            "acceleration",
            t,
            col(&|p| p.acceleration),
            LineStyle::solid(3),
        )],
        spans,
        markers,
        log_y: false,
    };
    let title = format!(
        "{name}: {} scheme, load model \"{}\"",
        s.scheme, s.load_model
    );
    crate::plot::write_figure(&Figure::new(title, vec![deflection, dynamic, accel]), stem)?;
    Ok(())
}
