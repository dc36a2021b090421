//! The `moving-mass` command: scenario files in, CSV/JSON, plots and reports out.
//!
//! Exit codes: 0 success, 2 bad input or bad arguments (one line on stderr naming the field
//! or the argument), 3 a sweep ran but some of its points failed (their rows say why), 1
//! anything else.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, CommandFactory, Parser, Subcommand};

mod calibrate;
mod format;
mod identify;
mod input;
mod merge;
mod modal;
mod output;
mod plot;
mod profile;
mod reproduce;
mod serve;
mod simulate;
mod sweep;
mod tune;

/// A failure of the command, sorted by exit code.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: exit code 2.
    Input(String),
    /// A sweep finished but some points failed: exit code 3.
    Partial(String),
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
    /// Run a scenario over a grid of parameter values, in parallel; resumable.
    ///
    /// The first --vary varies fastest; rows of DIR/results.csv are in grid order. Exit code 3
    /// when some points failed (see their `error` column).
    Sweep {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// KEY=FROM:TO:STEP (TO included) or KEY=v1,v2,...; repeat for a grid.
        #[arg(long, value_name = "KEY=VALUES", required = true)]
        vary: Vec<String>,
        /// KEY=EXPR: set a key from others (numbers, keys, + - * /, parentheses), in order.
        #[arg(long, value_name = "KEY=EXPR")]
        tie: Vec<String>,
        /// Directory for results.csv, the plots, sweep.json and the journal.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Print what the sweep did as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// No progress bar and no progress messages.
        #[arg(long)]
        quiet: bool,
        /// Run only shard I of N (0 <= I < N; `slurm`: from SLURM_ARRAY_TASK_ID and
        /// SLURM_ARRAY_TASK_COUNT); `moving-mass merge` joins the shards' DIRs.
        #[arg(long, value_name = "I/N|slurm")]
        shard: Option<String>,
    },
    /// Join the shards of one sweep (each `sweep --shard I/N` into its own DIR) into the whole
    /// sweep's results.csv and plots, byte for byte as an unsharded run writes them.
    Merge {
        /// The shards' directories (every shard of the sweep, once each).
        #[arg(value_name = "DIR", required = true)]
        dirs: Vec<PathBuf>,
        /// New (or empty) directory for results.csv, the plots, sweep.json and the journal.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Print what the merge did as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Rerun the paper's results (Example-1, Fig. 6, Table 2, Figs. 10-12) into DIR with a
    /// report.md setting our numbers beside the paper's.
    Reproduce {
        /// Directory for the plots, CSV files and report.md.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
    },
    /// Natural frequencies against the mass position (and f_1m, T_1m at the stop).
    Modal {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Number of positions evenly spread from the start to the stop (default 21).
        #[arg(long, value_name = "N")]
        positions: Option<usize>,
        /// One position instead, m from A.
        #[arg(long, value_name = "X", allow_negative_numbers = true)]
        at: Option<f64>,
        /// Number of bending modes (lowest first); with --axial also of axial modes.
        #[arg(long, value_name = "K", default_value_t = 3)]
        modes: usize,
        /// Also report the axial modes, in their own columns (a1 …, `axial_f1_hz` …).
        #[arg(long)]
        axial: bool,
        /// Print JSON on stdout.
        #[arg(long)]
        json: bool,
        /// Directory for modal.csv, modal.json and the plots.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Design a profile: search each kind's parameters for the least residual vibration (or,
    /// with --max-residual, the shortest move under a bound), with the paper's rule and the
    /// unshaped move as references and a robustness band over payload and stop shifts.
    Tune(tune::TuneArgs),
    /// The scenario's motion as a drive runs it: a table sampled at --rate HZ (time_s,
    /// position_m, velocity_m_s, acceleration_m_s2, jerk_m_s3; positions exact, the last row
    /// the stop at rest), or with --format json its segments and peaks.
    Profile(profile::ProfileArgs),
    /// Identify frequencies, damping ratios and amplitudes of a log's free vibration (a CSV
    /// with time_s and a signal column; a simulation's own timeseries.csv works too).
    Identify(identify::IdentifyArgs),
    /// Adjust a scenario's second_moment, added_mass_per_length or damping so that its modes
    /// at the load position match measured ones; writes calibrated.toml.
    Calibrate(calibrate::CalibrateArgs),
    /// Serve a web page (and its JSON API) to explore a design with sliders, on loopback by
    /// default; prints the URL. Ctrl-C stops it.
    Serve {
        /// Address to listen on; anything but loopback (127.0.0.1, ::1) is reachable from
        /// other machines (a warning is printed).
        #[arg(long, value_name = "HOST", default_value = "127.0.0.1")]
        host: String,
        /// Port to listen on (0: any free port, printed in the URL).
        #[arg(long, value_name = "PORT", default_value_t = 8080)]
        port: u16,
    },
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
        Command::Sweep {
            scenario,
            vary,
            tie,
            out,
            json,
            quiet,
            shard,
        } => sweep::run(&sweep::SweepArgs {
            scenario: &scenario,
            vary: &vary,
            tie: &tie,
            out: &out,
            json,
            quiet,
            shard: shard.as_deref(),
        }),
        Command::Merge { dirs, out, json } => merge::run(&merge::MergeArgs {
            dirs: &dirs,
            out: &out,
            json,
        }),
        Command::Reproduce { out, quiet } => reproduce::run(&out, quiet),
        Command::Modal {
            scenario,
            positions,
            at,
            modes,
            axial,
            json,
            out,
        } => modal::run(&modal::ModalArgs {
            scenario: &scenario,
            positions,
            at,
            modes,
            axial,
            json,
            out: out.as_deref(),
        }),
        Command::Tune(args) => tune::run(&args),
        Command::Profile(args) => profile::run(&args),
        Command::Identify(args) => identify::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::Serve { host, port } => serve::run(&host, port),
        Command::Example { name: None } => {
            for e in moving_mass::scenario::examples::EXAMPLES {
                println!("{:<16} {}", e.name, e.description);
            }
            Ok(())
        }
        Command::Example { name: Some(n) } => {
            print!("{}", input::example_text(&n)?);
            Ok(())
        }
    }
}

/// One line for an argument error: clap's first paragraph (which names the argument) joined
/// into one line, control characters escaped, then where to look. `args` are the command
/// line's arguments after the program name.
fn argument_error(e: &clap::Error, args: &[String]) -> String {
    let command = Cli::command();
    let sub = args.iter().find_map(|a| {
        command
            .get_subcommands()
            .find(|s| s.get_name() == a)
            .map(|s| s.get_name().to_string())
    });
    let see = match &sub {
        Some(s) => format!("see 'moving-mass {s} --help'"),
        None => "see 'moving-mass --help'".to_string(),
    };
    if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        let names: Vec<&str> = command.get_subcommands().map(|s| s.get_name()).collect();
        return format!(
            "a command is required (one of: {}); {see}",
            names.join(", ")
        );
    }
    let rendered = e.render().to_string();
    let paragraph: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .collect();
    let text = paragraph.join(" ");
    let text = text.strip_prefix("error: ").unwrap_or(&text);
    let mut line = String::new();
    for c in text.chars().take(300) {
        if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}') {
            line.extend(c.escape_debug());
        } else {
            line.push(c);
        }
    }
    format!("{line}; {see}")
}

/// A reader that stops early (`moving-mass simulate … | head -1`) closes the pipe; `println!`
/// then panics on the broken pipe. Every file is already written whole (temporary file and
/// rename), so the right end is a quiet stop, as other Unix tools do: exit 0, no panic message.
/// Any other panic keeps the default report.
fn quiet_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if text.contains("failed printing to stdout") && text.contains("Broken pipe") {
            std::process::exit(0);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_on_broken_pipe();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if !e.use_stderr() => {
            // --help and --version: printed as clap formats them, exit 0.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let args: Vec<String> = std::env::args().skip(1).collect();
            eprintln!("error: {}", argument_error(&e, &args));
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(CliError::Partial(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(3)
        }
        Err(CliError::Other(e)) => {
            eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::from(1)
        }
    }
}
