//! `moving-mass simulate`.

use std::path::Path;

use moving_mass::analysis::{self, Simulation, Summary};

use crate::output::{self, write_atomic};
use crate::{CliError, ScenarioArgs, input};

/// Runs `simulate`.
pub fn run(args: &ScenarioArgs, out: Option<&Path>, json: bool) -> Result<(), CliError> {
    let source = args.source()?;
    let (_, model) = input::load(&source)?;
    let sim = analysis::simulate(&model)?;
    if let Some(dir) = out {
        output::ensure_dir(dir)?;
        write_atomic(&dir.join("timeseries.csv"), &output::timeseries_csv(&sim)?)?;
        write_atomic(
            &dir.join("summary.json"),
            &output::json_bytes(&sim.summary)?,
        )?;
    }
    if json {
        print!(
            "{}",
            String::from_utf8_lossy(&output::json_bytes(&sim.summary)?)
        );
    } else {
        print_summary(&source.name, &sim);
        if let Some(dir) = out {
            println!("wrote {}/timeseries.csv, summary.json", dir.display());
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
