//! `moving-mass profile`: the scenario's motion as a drive runs it — a table sampled at the
//! drive's cycle (`time_s, position_m, velocity_m_s, acceleration_m_s2, jerk_m_s3`), or with
//! `--format json` its segments and peaks. Sampling and the CSV are the library's
//! ([`moving_mass::profile::drive_csv`], [`moving_mass::profile::DriveExport`]).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use moving_mass::model::Model;
use moving_mass::profile::{self, DriveExport, ProfileError};

use crate::output::{self, write_atomic};
use crate::{CliError, ScenarioArgs, input};

/// The output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// The sampled table (needs --rate).
    Csv,
    /// Segments (durations, jerks) and peaks; the samples too with --rate.
    Json,
}

/// Arguments of `profile`.
#[derive(Args, Debug)]
pub struct ProfileArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// The drive's cycle rate, Hz: one row every 1/HZ s, the last at the stop, at rest.
    #[arg(long, value_name = "HZ")]
    rate: Option<f64>,
    /// Output file (default: stdout).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// `csv` (default) or `json`.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
}

/// Runs `profile`.
pub fn run(args: &ProfileArgs) -> Result<(), CliError> {
    let source = args.scenario.source()?;
    let (scenario, model) = input::load(&source)?;
    for w in model.warnings() {
        eprintln!("warning: {w}");
    }
    let kind = scenario.profile.spec.kind().name();
    let bytes = match args.format {
        Format::Csv => {
            let rate = args.rate.ok_or_else(|| {
                CliError::Input("--rate: is required for a CSV table (Hz > 0)".into())
            })?;
            drive_csv(&model, rate)?
        }
        Format::Json => {
            let export = DriveExport::new(kind, model.motion(), args.rate).map_err(rate_error)?;
            output::json_bytes(&export)?
        }
    };
    emit(args.out.as_deref(), &bytes)
}

/// The drive table of a model at `rate` Hz, as CSV bytes ([`moving_mass::profile::drive_csv`]).
pub fn drive_csv(model: &Model, rate: f64) -> Result<Vec<u8>, CliError> {
    Ok(profile::drive_csv(model.motion(), rate)
        .map_err(rate_error)?
        .into_bytes())
}

/// A bad rate as a one-line input error on `--rate`.
fn rate_error(e: ProfileError) -> CliError {
    let text = e.to_string();
    CliError::Input(format!(
        "--rate: {}",
        text.strip_prefix("rate_hz ").unwrap_or(&text)
    ))
}

/// Writes to `out` whole, or to stdout.
fn emit(out: Option<&Path>, bytes: &[u8]) -> Result<(), CliError> {
    match out {
        Some(p) => Ok(write_atomic(p, bytes)?),
        None => {
            print!("{}", String::from_utf8_lossy(bytes));
            Ok(())
        }
    }
}
