//! `moving-mass tune`: search each profile kind for the least residual vibration (or the
//! shortest move under a residual bound), print the table and the recommendation, and with
//! `--out` write `recommended.toml`, `tune.json` and the residual-response plot.

use std::path::{Path, PathBuf};

use clap::Args;
use moving_mass::analysis::{self, Simulation};
use moving_mass::design::{self as tune, Event, Objective, Options, Report, Role, Row};
use moving_mass::profile::{DriveLimits, ProfileKind};
use rayon::prelude::*;

use crate::format::{FIGURES, PAPER_FIGURES, sig, sig_or_dash};
use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Marker, Panel, Series, Span};
use crate::{CliError, ScenarioArgs};

/// The flags of `tune`.
#[derive(Args, Debug, Clone)]
pub struct TuneArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Move time t_m, s (default: the scenario's).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub move_time: Option<String>,
    /// Kinds to search, comma-separated: trapezoidal, s-curve, shaped, limits (the time-optimal
    /// move with its phases shaped apart; under drive limits only), cycloidal (default: all).
    #[arg(long, value_name = "LIST")]
    pub kinds: Option<String>,
    /// Payload factors of the robustness band, LO:HI (default 0.8:1.2).
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub payload_range: Option<String>,
    /// The stop anywhere in LO:HI (m from A, on the beam) in the robustness band, instead of
    /// the ±5 % stop shifts (3 stops over the range).
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub stop_range: Option<String>,
    /// Bound on the Region-2 deflection rms, m: search the shortest move time that meets it.
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub max_residual: Option<String>,
    /// With --max-residual and a [payload]: a bound on the Region-2 sway-angle rms too, rad
    /// in (0, π/2].
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub max_sway: Option<String>,
    /// The residual minimised: girder (deflection rms), sway (sway-angle rms) or both (the
    /// larger of the two, each over the unshaped move's); default both with a [payload],
    /// girder without.
    #[arg(long, value_name = "OBJ")]
    pub objective: Option<String>,
    /// With a [payload]: rope-length factors of the robustness band, LO:HI (default 0.9:1.1;
    /// 0 < LO ≤ HI ≤ 10).
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub rope_range: Option<String>,
    /// Directory for recommended.toml, tune.json and residual.svg/png.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the report as JSON on stdout (the tune.json content).
    #[arg(long)]
    pub json: bool,
    /// Search with this scheme (continuous, nodal or modal; default: the scenario's), then
    /// verify the recommendation with the scenario's own scheme; recommended.toml keeps it.
    #[arg(long, value_name = "SCHEME")]
    pub scheme: Option<String>,
    /// The drive's velocity limit, m/s (overrides `drive.max_velocity`).
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub max_velocity: Option<String>,
    /// The drive's acceleration limit, m/s² (overrides `drive.max_acceleration`).
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub max_acceleration: Option<String>,
    /// The drive's jerk limit, m/s³ (overrides `drive.max_jerk`).
    #[arg(long, value_name = "J", allow_hyphen_values = true)]
    pub max_jerk: Option<String>,
    /// Also write the recommended motion as a drive table (CSV, see `moving-mass profile`).
    #[arg(long, value_name = "FILE", requires = "rate")]
    pub export_drive: Option<PathBuf>,
    /// The drive's cycle rate for --export-drive, Hz.
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub rate: Option<String>,
}

/// The drive limits: the scenario's `[drive]`, each limit overridden by its flag
/// ([`tune::drive_limits`]); each flag a number > 0.
fn drive_limits(
    args: &TuneArgs,
    scenario: Option<DriveLimits>,
) -> Result<Option<DriveLimits>, CliError> {
    let flag = |name: &str, text: &Option<String>, unit: &str| {
        text.as_deref()
            .map(|t| {
                let v = number(name, t, &format!("a number > 0 {unit}"))?;
                if v > 0.0 {
                    Ok(v)
                } else {
                    Err(CliError::Input(format!(
                        "{name}: must be > 0 {unit} (got {v})"
                    )))
                }
            })
            .transpose()
    };
    let v = flag("--max-velocity", &args.max_velocity, "m/s")?;
    let a = flag("--max-acceleration", &args.max_acceleration, "m/s^2")?;
    let j = flag("--max-jerk", &args.max_jerk, "m/s^3")?;
    tune::drive_limits(scenario, v, a, j).map_err(|e| CliError::Input(flag_error(&e)))
}

fn number(flag: &str, text: &str, what: &str) -> Result<f64, CliError> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| CliError::Input(format!("{flag}: must be {what} (got \"{text}\")")))
}

/// The library options from the flags; each error is one line naming the flag.
pub fn options(args: &TuneArgs) -> Result<Options, CliError> {
    let mut o = Options::default();
    if let Some(t) = &args.move_time {
        let v = number("--move-time", t, "a number of seconds > 0")?;
        if v <= 0.0 {
            return Err(CliError::Input(format!(
                "--move-time: must be > 0 s (got {v})"
            )));
        }
        o.move_time = Some(v);
    }
    if let Some(list) = &args.kinds {
        let mut asked = Vec::new();
        for name in list.split(',').map(str::trim) {
            let k = ProfileKind::parse(name)
                .filter(|k| tune::SEARCHABLE.contains(k))
                .ok_or_else(|| {
                    let names: Vec<&str> = tune::SEARCHABLE.iter().map(|k| k.name()).collect();
                    CliError::Input(format!(
                        "--kinds: unknown kind \"{name}\" (one of: {})",
                        names.join(", ")
                    ))
                })?;
            asked.push(k);
        }
        o.kinds = tune::SEARCHABLE
            .into_iter()
            .filter(|k| asked.contains(k))
            .collect();
    }
    if let Some(r) = &args.payload_range {
        o.payload_range = factors("--payload-range", r, "0.8:1.2", f64::INFINITY)?;
    }
    if let Some(r) = &args.rope_range {
        o.rope_range = factors("--rope-range", r, "0.9:1.1", 10.0)?;
    }
    if let Some(name) = &args.objective {
        o.objective = Some(tune::ResidualObjective::parse(name.trim()).ok_or_else(|| {
            CliError::Input(format!(
                "--objective: must be girder, sway or both (got \"{name}\")"
            ))
        })?);
    }
    if let Some(x) = &args.max_sway {
        let v = number("--max-sway", x, "a sway rms in rad, in (0, π/2]")?;
        if !(v > 0.0 && v <= std::f64::consts::FRAC_PI_2) {
            return Err(CliError::Input(format!(
                "--max-sway: must be a sway rms in (0, π/2] rad (got {v})"
            )));
        }
        if args.max_residual.is_none() {
            return Err(CliError::Input(
                "--max-sway: bounds the sway beside the girder: give --max-residual too".into(),
            ));
        }
        o.max_sway = Some(v);
    }
    if let Some(r) = &args.stop_range {
        let (lo, hi) = r.split_once(':').ok_or_else(|| {
            CliError::Input(format!(
                "--stop-range: must be LO:HI in m from A, e.g. 10:12 (got \"{r}\")"
            ))
        })?;
        let lo = number("--stop-range", lo, "LO:HI with numbers (m)")?;
        let hi = number("--stop-range", hi, "LO:HI with numbers (m)")?;
        if lo < 0.0 || lo > hi {
            return Err(CliError::Input(format!(
                "--stop-range: must be LO:HI with 0 ≤ LO ≤ HI ≤ the beam's length, m (got {lo}:{hi})"
            )));
        }
        o.stop_range = Some((lo, hi));
    }
    if let Some(x) = &args.max_residual {
        let v = number("--max-residual", x, "a residual rms in m > 0")?;
        if v <= 0.0 {
            return Err(CliError::Input(format!(
                "--max-residual: must be a residual rms > 0 m (got {v})"
            )));
        }
        o.max_residual = Some(v);
    }
    Ok(o)
}

/// Factors LO:HI of a robustness range, 0 < LO ≤ HI ≤ `top`; errors name `flag`.
fn factors(flag: &str, text: &str, example: &str, top: f64) -> Result<(f64, f64), CliError> {
    let (lo, hi) = text.split_once(':').ok_or_else(|| {
        CliError::Input(format!(
            "{flag}: must be LO:HI, e.g. {example} (got \"{text}\")"
        ))
    })?;
    let lo = number(flag, lo, "LO:HI with numbers")?;
    let hi = number(flag, hi, "LO:HI with numbers")?;
    if lo <= 0.0 || lo > hi || hi > top {
        let most = if top.is_finite() {
            format!(" ≤ {top}")
        } else {
            String::new()
        };
        return Err(CliError::Input(format!(
            "{flag}: must be LO:HI with 0 < LO ≤ HI{most} (got {lo}:{hi})"
        )));
    }
    Ok((lo, hi))
}

/// Runs `tune`.
pub fn run(args: &TuneArgs) -> Result<(), CliError> {
    let mut opts = options(args)?;
    let rate = args
        .rate
        .as_deref()
        .map(|r| number("--rate", r, "a rate in Hz > 0"))
        .transpose()?;
    if let Some(r) = rate.filter(|&r| r <= 0.0) {
        return Err(CliError::Input(format!("--rate: must be > 0 Hz (got {r})")));
    }
    let source = args.scenario.source()?;
    let (scenario, model) = crate::input::load(&source)?;
    opts.drive = drive_limits(args, model.drive().copied())?;
    let search = match &args.scheme {
        Some(name) => {
            tune::with_scheme(&scenario, name).map_err(|e| CliError::Input(flag_error(&e)))?
        }
        None => scenario.clone(),
    };

    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    let observer = |e: Event| match e {
        Event::Stage(s) => bar.set_message(s),
        Event::Simulated(n) => bar.set_position(n as u64),
    };
    if let Ok(style) = indicatif::ProgressStyle::with_template("{spinner} {msg}: {pos} runs") {
        bar.set_style(style);
    }
    let mut report = tune::tune(&search, &opts, &observer).map_err(|e| match e {
        moving_mass::Error::Input(i) => CliError::Input(flag_error(&i)),
        other => CliError::Other(other.into()),
    })?;
    bar.finish_and_clear();
    // --scheme: the recommendation again with the scenario's own scheme; recommended.toml
    // gets that scheme
    let verified = match &args.scheme {
        Some(_) => tune::verify_recommended(&scenario, &mut report)?,
        None => None,
    };

    let drive_table = match (&args.export_drive, report.recommended, rate) {
        (Some(_), Some(i), Some(rate)) => {
            let model = report.rows[i]
                .scenario
                .validate()
                .map_err(|e| CliError::Input(e.to_string()))?;
            Some(crate::profile::drive_csv(&model, rate)?)
        }
        _ => None,
    };
    if let Some(dir) = &args.out {
        write_outputs(&source.name, &source.text, &report, dir)?;
    }
    if let (Some(path), Some(bytes)) = (&args.export_drive, &drive_table) {
        write_atomic(path, bytes)?;
    }
    if args.json {
        print!("{}", String::from_utf8_lossy(&output::json_bytes(&report)?));
    } else {
        print_report(&source.name, &report);
        if let (Some(v), Some(name)) = (&verified, &args.scheme) {
            let (searched, summary) = (&v.searched_rms_m, &v.summary);
            let own = summary.rms.residual.dynamic_deflection_m;
            println!(
                "  verified with the scenario's {} scheme: Region-2 rms {} mm (searched with {name}: {} mm)",
                summary.scheme,
                mm(own),
                mm(*searched)
            );
        }
        if let Some(dir) = &args.out {
            if report.recommended.is_some() {
                println!(
                    "wrote {}/recommended.toml, tune.json, residual.svg, residual.png",
                    dir.display()
                );
            } else {
                println!("wrote {}/tune.json", dir.display());
            }
        }
    }
    if report.recommended.is_none() {
        return Err(CliError::Other(anyhow::anyhow!(
            "no searched kind keeps the residual rms under the bound within the move-time range"
        )));
    }
    Ok(())
}

/// A library option error as the flag it came from.
fn flag_error(e: &moving_mass::InputError) -> String {
    let flag = match e.field.as_str() {
        "move_time" => "--move-time",
        "kinds" => "--kinds",
        "payload_range" => "--payload-range",
        "stop_range" => "--stop-range",
        "max_residual" => "--max-residual",
        "max_sway" => "--max-sway",
        "objective" => "--objective",
        "rope_range" => "--rope-range",
        "max_velocity" => "--max-velocity",
        "max_acceleration" | "max_deceleration" => "--max-acceleration",
        "max_jerk" => "--max-jerk",
        "scheme" => "--scheme",
        _ => return e.to_string(),
    };
    format!("{flag}: {}", e.message)
}

/// The parameters column: the design, and for a shaped row its impulses (time s, amplitude)
/// and base move time.
fn parameters(row: &Row) -> String {
    let mut text = row.design.describe();
    if let (Some(imp), Some(tb)) = (&row.shaper_impulses, row.base_move_time_s) {
        let list: Vec<String> = imp
            .iter()
            .map(|(t, a)| format!("{} s × {}", sig(*t, FIGURES), sig(*a, FIGURES)))
            .collect();
        text += &format!(
            "; impulses {}; base t_m = {} s",
            list.join(", "),
            sig(tb, FIGURES)
        );
    }
    text
}

fn mm(x: Option<f64>) -> String {
    sig_or_dash(x.map(|v| v * 1e3), FIGURES)
}

fn num(x: Option<f64>) -> String {
    sig_or_dash(x, FIGURES)
}

fn pct(x: f64) -> String {
    format!("{} %", sig(100.0 * x, FIGURES))
}

/// "X % below" (or "X % above" for a negative reduction).
fn below(x: f64) -> String {
    if x >= 0.0 {
        format!("{} below", pct(x))
    } else {
        format!("{} above", pct(-x))
    }
}

/// Prints the modal line, the rule, the table and the recommendation.
pub fn print_report(name: &str, r: &Report) {
    let m = &r.stop_mode;
    println!(
        "{name}: f_1m = {} Hz, T_1m = {} s, ζ_1m = {} (mode 1 with the mass at the stop, {} m)",
        sig(m.frequency_hz, PAPER_FIGURES),
        sig(m.period_s, FIGURES),
        sig(m.damping_ratio, FIGURES),
        sig(m.position_m, FIGURES)
    );
    if r.rule.capped {
        println!(
            "  rule t_a = t_d = T_1m: 2·T_1m = {} s > t_m = {} s, capped at t_a = t_d = t_m/2 = {} s",
            sig(2.0 * m.period_s, FIGURES),
            sig(r.move_time_s, FIGURES),
            sig(r.rule.accel_time, FIGURES)
        );
    } else {
        println!(
            "  rule: t_a = t_d = T_1m = {} s",
            sig(r.rule.accel_time, FIGURES)
        );
    }
    match r.objective {
        Objective::MinResidual { move_time_s } => println!(
            "  objective: lowest {} at t_m = {} s",
            match r.residual_objective {
                tune::ResidualObjective::Girder => "Region-2 dynamic-deflection rms",
                _ => "residual cost",
            },
            sig(move_time_s, FIGURES)
        ),
        Objective::ShortestMoveTime {
            max_residual_m,
            range_s,
            ..
        } => println!(
            "  objective: shortest t_m with Region-2 dynamic-deflection rms ≤ {} mm; t_m searched in [{}, {}] s \
             ({}{} move times, then {} bisections below the first feasible one)",
            sig(max_residual_m * 1e3, FIGURES),
            sig(range_s.0, FIGURES),
            sig(range_s.1, FIGURES),
            if r.drive.is_some() {
                "from the time-optimal move, steps of T_1m/4, then geometric: "
            } else {
                "geometric scan of "
            },
            r.options.move_time_scan,
            r.options.move_time_bisections
        ),
    }
    match r.residual_objective {
        tune::ResidualObjective::Girder => {}
        tune::ResidualObjective::Sway => {
            println!("  residual objective: sway (Region-2 rms of the payload's sway angle)")
        }
        tune::ResidualObjective::Both => println!(
            "  residual objective: both (the larger of the Region-2 deflection and sway rms, each over the unshaped move's)"
        ),
    }
    if let Some(fp) = m.pendulum_frequency_hz {
        println!(
            "  payload: f_p = {} Hz; shaped rows convolve each shaper at f_1m with the same shaper at f_p (ζ = 0)",
            sig(fp, FIGURES)
        );
    }
    if let Objective::ShortestMoveTime {
        max_sway_rad: Some(b),
        ..
    } = r.objective
    {
        println!("  and Region-2 sway rms ≤ {} mrad", sig(b * 1e3, FIGURES));
    }
    let cases: Vec<String> = r
        .cases
        .iter()
        .map(|c| {
            let rope = c
                .rope_factor
                .map_or(String::new(), |f| format!("@{}×l", sig(f, 3)));
            format!(
                "{}×m@{}m{rope}",
                sig(c.payload_factor, 3),
                sig(c.stop_m, FIGURES)
            )
        })
        .collect();
    println!(
        "  robustness band: worst reduction over {} cases, profiles frozen: {}",
        cases.len(),
        cases.join(", ")
    );
    if let Some(d) = &r.drive {
        println!(
            "  drive: V = {} m/s, A = {} m/s², B = {} m/s², J = {}; rows outside it (x) are never recommended",
            sig(d.max_velocity, FIGURES),
            sig(d.max_acceleration, FIGURES),
            sig(d.max_deceleration, FIGURES),
            d.max_jerk.map_or("not limited".into(), |j| format!(
                "{} m/s³",
                sig(j, FIGURES)
            ))
        );
    }
    println!();
    let drive = r.drive.is_some();
    let sway = r.rows.iter().any(|x| x.residual_sway_rms_rad.is_some());
    let sway_head = if sway {
        format!(" {:>9} {:>9}", "R2 θ mrad", "sway red.")
    } else {
        String::new()
    };
    println!(
        "  {:<16} {:>7} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}{sway_head} {:>8} {:>15}{}  parameters",
        "kind",
        "t_m s",
        "v_pk m/s",
        "a_pk m/s²",
        "j_pk m/s³",
        "R1 w mm",
        "R1 a m/s²",
        "R2 w mm",
        "R2 a m/s²",
        if drive { "vs given" } else { "reduction" },
        "robust",
        "band Hz",
        if drive { "  vs t-opt" } else { "" }
    );
    for (i, row) in r.rows.iter().enumerate() {
        let mark = if Some(i) == r.recommended {
            "*"
        } else if row.within_drive == Some(false) {
            "x"
        } else if !row.feasible {
            "!"
        } else {
            " "
        };
        let vs = match row.reduction_vs_time_optimal {
            Some(x) if drive => format!(" {:>9}", pct(x)),
            _ => String::new(),
        };
        let sway_cols = if sway {
            format!(
                " {:>9} {:>9}",
                sig_or_dash(row.residual_sway_rms_rad.map(|x| x * 1e3), FIGURES),
                row.sway_reduction.map_or("-".into(), pct)
            )
        } else {
            String::new()
        };
        println!(
            "{mark} {:<16} {:>7} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}{sway_cols} {:>8} {:>15}{vs}  {}",
            row.label,
            sig(row.move_time_s, FIGURES),
            sig(row.peak_velocity_m_s, FIGURES),
            row.peak_acceleration_m_s2
                .map_or("∞".to_string(), |a| sig(a, FIGURES)),
            row.peak_jerk_m_s3
                .map_or("∞".to_string(), |a| sig(a, FIGURES)),
            mm(row.rms.motion.dynamic_deflection_m),
            num(row.rms.motion.acceleration_m_s2),
            mm(row.rms.residual.dynamic_deflection_m),
            num(row.rms.residual.acceleration_m_s2),
            pct(match row.reduction_vs_as_given {
                Some(x) if drive => x,
                _ => row.reduction,
            }),
            pct(row.robustness.worst_reduction),
            row.insensitivity_band_hz
                .map_or("-".to_string(), |(a, b)| format!(
                    "{}-{}",
                    sig(a, FIGURES),
                    sig(b, FIGURES)
                )),
            parameters(row)
        );
    }
    println!();
    if drive {
        println!(
            "  vs given: reduction of the Region-2 deflection rms against the as-given row (the scenario's own profile); \
             robust: the worst reduction over the cases above (each against its own unshaped move)"
        );
    } else {
        println!(
            "  reduction: of the Region-2 deflection rms against the unshaped move (t_a = t_d = 0) of the same t_m; \
             robust: the worst reduction over the cases above (each against its own unshaped move)"
        );
    }
    println!(
        "  band: the frequencies (structure's stiffness scaled) over which the row's residual stays below {} of the {}'s at the same frequency (-: above it at f_1m)",
        pct(r.options.band_threshold),
        if drive {
            "time-optimal move"
        } else {
            "unshaped move"
        }
    );
    if sway {
        println!(
            "  R2 θ: Region-2 rms of the payload's sway angle; sway red.: its reduction against the unshaped move of the same t_m; \
             robust: the worst reduction of the objective's cost"
        );
    }
    for note in &r.skipped {
        println!("  skipped {note}");
    }
    if drive {
        println!(
            "  vs t-opt: reduction of the Region-2 deflection rms against the time-optimal move under the drive's limits"
        );
    }
    if r.rows.iter().any(|row| row.within_drive == Some(false)) {
        println!("  x : exceeds the drive's limits (never recommended)");
    }
    if r.rows.iter().any(|row| !row.feasible) {
        println!("  ! : does not meet the bound within the range (shown at the longest move time)");
    }
    println!(
        "  recommendation rule: {} (closeness = {}, move-time closeness = {})",
        r.recommendation_rule, r.options.closeness, r.options.move_time_closeness
    );
    match r.recommended {
        Some(i) => {
            let row = &r.rows[i];
            let rule = r.rows.iter().find(|x| x.role == Role::Rule);
            let sway = match (row.residual_sway_rms_rad, row.sway_reduction) {
                (Some(s), Some(x)) => {
                    format!("; sway rms {} mrad, {}", sig(s * 1e3, FIGURES), below(x))
                }
                _ => String::new(),
            };
            println!(
                "* recommended: {} ({}), t_m = {} s: Region-2 rms {} mm, {} the unshaped move{sway}{}; robust to {}",
                row.label,
                row.design.describe(),
                sig(row.move_time_s, FIGURES),
                mm(row.rms.residual.dynamic_deflection_m),
                below(row.reduction),
                rule.map_or(String::new(), |x| format!(
                    " (rule: {} mm, {})",
                    mm(x.rms.residual.dynamic_deflection_m),
                    pct(x.reduction)
                )),
                pct(row.robustness.worst_reduction)
            );
        }
        None => println!("  no searched kind meets the bound"),
    }
    println!("  {} simulations", r.evaluations);
}

/// The comment heading `recommended.toml`.
fn header(name: &str, r: &Report, row: &Row) -> String {
    format!(
        "# moving-mass tune: the recommended profile for {name}\n\
         # {} ({}), t_m = {} s: Region-2 dynamic-deflection rms {} mm, {} the unshaped move.\n\
         # f_1m = {} Hz with the mass at the stop. `moving-mass simulate` on this file reproduces it.\n\n",
        row.label,
        row.design.describe(),
        row.move_time_s,
        mm(row.rms.residual.dynamic_deflection_m),
        below(row.reduction),
        sig(r.stop_mode.frequency_hz, 7)
    )
}

fn write_outputs(name: &str, text: &str, r: &Report, dir: &Path) -> Result<(), CliError> {
    // Build everything first, then write, so a failure leaves nothing half-done.
    let json = output::json_bytes(r)?;
    let toml_text = match r.recommended {
        Some(i) => {
            let row = &r.rows[i];
            // The input file edited in place: its comments and number formats stay.
            let body = tune::recommended_toml(text, &row.scenario)
                .map_err(|e| CliError::Other(anyhow::anyhow!("cannot write the scenario: {e}")))?;
            Some(header(name, r, row) + &body)
        }
        None => None,
    };
    let plot_rows: Vec<&Row> = match r.recommended {
        Some(i) => {
            let mut v: Vec<&Row> = r
                .rows
                .iter()
                .filter(|x| matches!(x.role, Role::Unshaped | Role::Rule))
                .collect();
            v.push(&r.rows[i]);
            v
        }
        None => Vec::new(),
    };
    let sims: Vec<Simulation> = plot_rows
        .par_iter()
        .map(|row| {
            let model = row.scenario.validate()?;
            analysis::simulate(&model)
        })
        .collect::<Result<_, moving_mass::Error>>()?;
    output::ensure_dir(dir)?;
    write_atomic(&dir.join("tune.json"), &json)?;
    if let Some(t) = toml_text {
        write_atomic(&dir.join("recommended.toml"), t.as_bytes())?;
        residual_plot(name, &plot_rows, &sims, &dir.join("residual"))?;
    }
    Ok(())
}

/// Dynamic deflection at the sensor against time for the unshaped, rule and recommended
/// profiles: the whole run, and Region-2 alone; t_m marked.
fn residual_plot(
    name: &str,
    rows: &[&Row],
    sims: &[Simulation],
    stem: &Path,
) -> anyhow::Result<()> {
    let mut markers: Vec<Marker> = Vec::new();
    for row in rows {
        if !markers.iter().any(|m| m.x == row.move_time_s) {
            markers.push(Marker {
                x: row.move_time_s,
                label: format!("t_m = {} s", sig(row.move_time_s, FIGURES)),
            });
        }
    }
    let label = |row: &Row| {
        let what = match row.role {
            Role::Unshaped => "unshaped".to_string(),
            Role::Rule => "rule t_a = t_d = T_1m".to_string(),
            Role::Searched(_) => format!("recommended: {}", row.label),
            Role::Baseline => row.label.clone(),
        };
        format!(
            "{what} (R2 rms {} mm)",
            mm(row.rms.residual.dynamic_deflection_m)
        )
    };
    let series = |residual_only: bool| -> Vec<Series> {
        rows.iter()
            .zip(sims)
            .enumerate()
            .map(|(k, (row, sim))| {
                let pts: Vec<_> = sim
                    .samples
                    .iter()
                    .skip(if residual_only { sim.stop_index } else { 0 })
                    .collect();
                Series::new(
                    label(row),
                    pts.iter().map(|s| s.time).collect(),
                    pts.iter().map(|s| s.dynamic_deflection() * 1e3).collect(),
                    LineStyle::solid(k),
                )
            })
            .collect()
    };
    let end = sims
        .iter()
        .map(|s| s.summary.end_time_s)
        .fold(0.0, f64::max);
    let t_stop = rows
        .iter()
        .map(|r| r.move_time_s)
        .fold(f64::INFINITY, f64::min);
    let whole = Panel {
        title: "Dynamic deflection at the sensor (total − static)".into(),
        x_label: "time (s)".into(),
        y_label: "dynamic deflection (mm)".into(),
        series: series(false),
        spans: vec![],
        markers: markers.clone(),
        log_y: false,
    };
    let residual = Panel {
        title: "Residual vibration (Region-2, after the mass stops)".into(),
        x_label: "time (s)".into(),
        y_label: "dynamic deflection (mm)".into(),
        series: series(true),
        spans: vec![Span {
            from: t_stop,
            to: end,
            label: "Region-2 (residual)".into(),
        }],
        markers,
        log_y: false,
    };
    crate::plot::write_figure(
        &Figure::new(
            format!("{name}: residual response, unshaped vs rule vs recommended"),
            vec![whole, residual],
        ),
        stem,
    )?;
    Ok(())
}
