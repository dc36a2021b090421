//! The `moving-mass` command: scenario files in, CSV/JSON, plots and reports out.
//!
//! Exit codes: 0 success, 2 bad input (one line on stderr naming the field), 1 anything else.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

mod input;
mod output;
mod plot;
mod simulate;
mod tune;

/// A failure of the command, sorted by exit code.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: exit code 2.
    Input(String),
    /// Anything else: exit code 1.
    Other(anyhow::Error),
}

impl From<anyhow::Error> for CliError {
    fn from(e: anyhow::Error) -> Self {
        CliError::Other(e)
    }
}

impl From<moving_mass::Error> for CliError {
    fn from(e: moving_mass::Error) -> Self {
        match e {
            moving_mass::Error::Input(i) => CliError::Input(i.to_string()),
            other => CliError::Other(other.into()),
        }
    }
}

#[derive(Parser, Debug)]
#[command(
    name = "moving-mass",
    version,
    about = "Simulate a beam carrying a moving mass and design motion profiles that stop it without residual vibration"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// A scenario: a file or a built-in example.
#[derive(Args, Debug, Clone)]
pub struct ScenarioArgs {
    /// Scenario file (TOML, SI units).
    pub file: Option<PathBuf>,
    /// A built-in example instead of a file (see `moving-mass example`).
    #[arg(long, value_name = "NAME")]
    pub example: Option<String>,
}

impl ScenarioArgs {
    /// The scenario's source.
    pub fn source(&self) -> Result<input::Source, CliError> {
        input::Source::from_args(self.file.as_deref(), self.example.as_deref())
    }
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate one scenario: a summary, and with --out a time series, summary.json and plots.
    Simulate {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Directory for timeseries.csv, summary.json and the plots.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print the summary as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Design a profile: search each kind's parameters for the least residual vibration (or,
    /// with --max-residual, the shortest move under a bound), with the paper's rule and the
    /// unshaped move as references and a robustness band over payload and stop shifts.
    Tune(tune::TuneArgs),
    /// Print a built-in scenario's TOML, or list them.
    Example {
        /// Example name; omit to list them.
        name: Option<String>,
    },
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Simulate {
            scenario,
            out,
            json,
        } => simulate::run(&scenario, out.as_deref(), json),
        Command::Tune(args) => tune::run(&args),
        Command::Example { name: None } => {
            for (n, d, _) in input::EXAMPLES {
                println!("{n:<16} {d}");
            }
            Ok(())
        }
        Command::Example { name: Some(n) } => {
            print!("{}", input::example_text(&n)?);
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(CliError::Other(e)) => {
            eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::from(1)
        }
    }
}
