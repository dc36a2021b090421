//! `moving-mass identify`: frequencies, damping ratios and amplitudes of a measured (or
//! simulated) log, by the library's [`moving_mass::identify`].

use std::path::{Path, PathBuf};

use clap::Args;
use moving_mass::error::escape;
use moving_mass::identify::{self, Identification, Record, log};

use crate::CliError;
use crate::format::{FIGURES, PAPER_FIGURES, sig};
use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Marker, Panel, Series};

/// Where the record comes from: a log file, its signal column and the window.
#[derive(Args, Debug, Clone)]
pub struct LogArgs {
    /// The signal column.
    #[arg(long, value_name = "NAME", default_value = log::DEFAULT_COLUMN)]
    pub column: String,
    /// Start of the window, s (default: after the last motion of the mass, if the log has
    /// `mass_velocity_m_s`, else the first sample).
    #[arg(long, value_name = "T0", allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// End of the window, s (default: the last sample).
    #[arg(long, value_name = "T1", allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Most modes identified (1 to 10).
    #[arg(long, value_name = "K", default_value_t = identify::DEFAULT_MODES)]
    pub modes: usize,
}

/// `moving-mass identify FILE …`.
#[derive(Args, Debug, Clone)]
pub struct IdentifyArgs {
    /// The log: a CSV with `time_s` and the signal column.
    pub file: PathBuf,
    #[command(flatten)]
    pub log: LogArgs,
    /// Print identify.json on stdout.
    #[arg(long)]
    pub json: bool,
    /// Directory for identify.json and spectrum.svg/png.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// A library input error: under the flag's name for `from`, `to` and `modes`, else located
/// in the log file.
fn input_error(file: &str, e: moving_mass::InputError) -> CliError {
    if ["from", "to", "modes"].contains(&e.field.as_str()) {
        CliError::Input(format!("--{}: {}", e.field, e.message))
    } else {
        CliError::Input(e.located(file))
    }
}

/// Reads the log's window and identifies its modes.
pub fn identify_log(file: &Path, a: &LogArgs) -> Result<(Record, Identification), CliError> {
    let name = escape(&file.display().to_string());
    identify::check_modes(a.modes).map_err(|e| input_error(&name, e))?;
    let log = log::read_file(file, &a.column).map_err(|e| input_error(&name, e))?;
    let record = log
        .window(a.from, a.to)
        .map_err(|e| input_error(&name, e))?;
    let id = identify::identify(&record, a.modes).map_err(|e| match e {
        moving_mass::Error::Input(i) => input_error(&name, i),
        other => other.into(),
    })?;
    Ok((record, id))
}

/// Runs `identify`.
pub fn run(a: &IdentifyArgs) -> Result<(), CliError> {
    let (record, id) = identify_log(&a.file, &a.log)?;
    for w in &id.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = &a.out {
        output::ensure_dir(dir)?;
        write_atomic(&dir.join("identify.json"), &output::json_bytes(&id)?)?;
        spectrum_plot(
            &a.file.display().to_string(),
            &record,
            &id,
            &dir.join("spectrum"),
        )?;
    }
    if a.json {
        print!("{}", String::from_utf8_lossy(&output::json_bytes(&id)?));
    } else {
        print_modes(&escape(&a.file.display().to_string()), &id);
        if let Some(dir) = &a.out {
            println!(
                "wrote {}/identify.json, spectrum.svg, spectrum.png",
                dir.display()
            );
        }
    }
    Ok(())
}

/// The unit of a column named by the README's convention (`…_m_s2` is m/s²), or the name.
pub fn unit_of(column: &str) -> String {
    for (suffix, unit) in [("_m_s2", "m/s²"), ("_m_s", "m/s"), ("_m", "m")] {
        if column.ends_with(suffix) {
            return unit.to_string();
        }
    }
    column.to_string()
}

/// The readable table.
fn print_modes(name: &str, id: &Identification) {
    println!(
        "{name}: {}, {} samples at {} Hz from t = {} s ({} s)",
        id.column,
        id.samples,
        sig(id.sample_rate_hz, FIGURES),
        sig(id.start_time_s, FIGURES),
        sig(id.duration_s, FIGURES)
    );
    let unit = unit_of(&id.column);
    println!(
        "  {:<4} {:>24} {:>24} {:>28}",
        "mode", "f (Hz)", "damping ratio", "amplitude"
    );
    for (k, m) in id.modes.iter().enumerate() {
        println!(
            "  {:<4} {:>24} {:>24} {:>28}",
            k + 1,
            format!(
                "{} ± {}",
                sig(m.frequency_hz, PAPER_FIGURES),
                sig(m.frequency_std_hz, 2)
            ),
            format!(
                "{} ± {}",
                sig(m.damping_ratio, FIGURES),
                sig(m.damping_ratio_std, 2)
            ),
            format!(
                "{} ± {} {unit}",
                sig(m.amplitude, FIGURES),
                sig(m.amplitude_std, 2)
            )
        );
    }
    println!(
        "  residual rms {} {unit} (signal minus fit)",
        sig(id.residual_rms, FIGURES)
    );
}

/// The PSD up to twice the highest identified mode (at least 20 bins, at most the Nyquist
/// frequency), as a log-y series.
pub fn psd_series(label: &str, s: &identify::Spectrum, f_max: f64, style: LineStyle) -> Series {
    let top = (2.0 * f_max).max(20.0 * s.resolution_hz);
    let n = s.frequency_hz.partition_point(|f| *f <= top).max(2);
    Series::new(
        label,
        s.frequency_hz[..n].to_vec(),
        s.psd[..n].to_vec(),
        style,
    )
}

/// spectrum.svg/png: the PSD with the identified modes marked, and the signal with the fitted
/// decay over it.
fn spectrum_plot(name: &str, r: &Record, id: &Identification, stem: &Path) -> anyhow::Result<()> {
    let unit = unit_of(&id.column);
    let f_max = id.modes.iter().map(|m| m.frequency_hz).fold(0.0, f64::max);
    let markers = id
        .modes
        .iter()
        .map(|m| Marker {
            x: m.frequency_hz,
            label: format!(
                "{} Hz, ζ = {}",
                sig(m.frequency_hz, PAPER_FIGURES),
                sig(m.damping_ratio, 3)
            ),
        })
        .collect();
    let psd = Panel {
        title: format!("Power spectral density of {} (Welch)", id.column),
        x_label: "frequency (Hz)".into(),
        y_label: format!("PSD (({unit})²/Hz)"),
        series: vec![psd_series(
            "measured",
            &id.spectrum,
            f_max,
            LineStyle::solid(0),
        )],
        spans: vec![],
        markers,
        log_y: true,
    };
    let t: Vec<f64> = (0..r.signal.len()).map(|i| r.time(i)).collect();
    let fitted: Vec<f64> = (0..r.signal.len())
        .map(|i| id.fitted(i as f64 / r.sample_rate))
        .collect();
    let time = Panel {
        title: "Signal and the fitted decaying sinusoids".into(),
        x_label: "time (s)".into(),
        y_label: format!("{} ({unit})", id.column),
        series: vec![
            Series::new("measured", t.clone(), r.signal.clone(), LineStyle::solid(0)),
            Series::new("fit", t, fitted, LineStyle::dashed(1)),
        ],
        spans: vec![],
        markers: vec![],
        log_y: false,
    };
    crate::plot::write_figure(
        &Figure::new(
            format!("{}: modal identification", escape(name)),
            vec![psd, time],
        ),
        stem,
    )?;
    Ok(())
}
