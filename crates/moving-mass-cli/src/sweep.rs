//! `moving-mass sweep`: parameter studies over a grid of scenario keys, in parallel, resumable.
//!
//! The grid, the ties and the evaluation of each point are the library's
//! ([`moving_mass::study`]); this module keeps the files, the progress bar and the plots.
//!
//! # Grid
//! Each `--vary KEY=FROM:TO:STEP` (FROM + i·STEP up to TO included, computed exactly on the
//! numbers as written, so `1e-20:3e-20:1e-20` gives 1e-20, 2e-20, 3e-20) or
//! `--vary KEY=v1,v2,…` adds one axis. The grid is their product; **the first `--vary` varies
//! fastest**, so each curve of the plots (first key on x, one curve per value of the others) is
//! a contiguous block of rows. After the varied keys are set, each `--tie KEY=EXPR` is
//! evaluated in the order given. A `--vary profile.kind=...` leaves out, for each point, the
//! keys its kind does not use (their column is empty).
//!
//! # Files in DIR
//! - `.sweep.lock`: held (an advisory lock) for the whole run; a second sweep into the same DIR
//!   is refused while it is held.
//! - `sweep.json`: the manifest (the command's identity: tool version, scenario text, the
//!   `--vary` and `--tie` arguments; [`moving_mass::study::manifest`]), created once. A different command against DIR is refused.
//! - `.sweep-journal.csv`: one line per finished point (`index,` then the row), appended and
//!   written through as points finish. A re-run of the same command computes only the points
//!   that are not in it (a line whose key columns do not match its grid point is recomputed).
//! - `results.csv`: every point in grid order, written atomically at the end; the same bytes
//!   whether the sweep ran at once or was interrupted and resumed. Numbers are in their
//!   shortest round-trip form.
//! - `rms.svg`, `rms.png`: the four rms levels against the first varied key.
//!
//! Nothing is written before the arguments are checked and the first grid point validates.
//!
//! # Shards
//! `--shard I/N` (or `slurm`: from `SLURM_ARRAY_TASK_ID`/`SLURM_ARRAY_TASK_COUNT`) runs only
//! the points of shard I of the library's partition ([`moving_mass::study::shard`]), with the
//! same lock, journal and resume rules; the manifest records the shard (a DIR holding one
//! shard refuses another), and `results.csv` holds the shard's rows in grid order (no plots:
//! a shard is not a grid). `moving-mass merge` ([`crate::merge`]) checks the shards and writes
//! the whole sweep's files through [`write_outputs`], the writer a whole sweep uses, so the
//! bytes are the same.
//!
//! # Exit codes
//! 0 all points ran; 3 some points failed (their `error` column says why, and they do not stop
//! the others); 2 bad input (the command itself, or DIR in use); 1 anything else.

use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use moving_mass::model::Model;
use moving_mass::scenario::Value;
use moving_mass::scenario::keys::shortest;
use moving_mass::study::{self, Axis, METRICS, Point, Shard, Tie};
use moving_mass::{InputError, modal};
use serde::Serialize;

pub use moving_mass::study::manifest::{Identity, Manifest, ShardRecord};

use crate::format::{FIGURES, sig};
use crate::input::{self, Source};
use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Marker, Panel, Series};
use crate::{CliError, ScenarioArgs};

/// The manifest's file name.
pub const MANIFEST: &str = "sweep.json";
/// The journal's file name.
pub const JOURNAL: &str = ".sweep-journal.csv";
/// The results' file name.
pub const RESULTS: &str = "results.csv";
/// The lock file's name.
pub const LOCK: &str = ".sweep.lock";
/// The plots' stem.
pub const PLOT: &str = "rms";

/// A library input error as the command's one line: `--vary`/`--tie` arguments by their flag.
pub fn input_error(e: InputError) -> CliError {
    if e.field.starts_with("vary") || e.field.starts_with("tie") {
        CliError::Input(format!("--{}: {}", e.field, e.message))
    } else {
        CliError::Input(e.to_string())
    }
}

/// One row of the results: the inputs as printed, the metrics of [`METRICS`], the error.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Row {
    /// Each varied and tied key's value as printed (empty when left out).
    pub inputs: Vec<String>,
    /// The values of [`METRICS`].
    pub metrics: [Option<f64>; METRICS.len()],
    /// Why the point failed (empty when it ran).
    pub error: String,
}

impl Row {
    /// The row of an evaluated point.
    pub fn of(point: &Point) -> Row {
        Row {
            inputs: inputs_text(&point.inputs),
            metrics: point.metrics(),
            error: match &point.result {
                Ok(_) => String::new(),
                Err(e) => one_line(&e.to_string()),
            },
        }
    }

    /// Whether the point failed.
    pub fn failed(&self) -> bool {
        !self.error.is_empty()
    }

    /// The metric `m` (NaN when absent, which breaks a plotted line).
    pub fn metric(&self, m: usize) -> f64 {
        self.metrics[m].unwrap_or(f64::NAN)
    }

    /// The CSV fields, in column order.
    fn fields(&self) -> Vec<String> {
        self.inputs
            .iter()
            .cloned()
            .chain(
                self.metrics
                    .iter()
                    .map(|m| m.map_or(String::new(), shortest)),
            )
            .chain(std::iter::once(self.error.clone()))
            .collect()
    }

    /// A row read back from its CSV fields (`n_inputs` input columns first).
    pub fn parse(fields: &[&str], n_inputs: usize) -> Option<Row> {
        if fields.len() != n_inputs + METRICS.len() + 1 {
            return None;
        }
        let mut metrics = [None; METRICS.len()];
        for (m, f) in metrics.iter_mut().zip(&fields[n_inputs..]) {
            *m = if f.is_empty() {
                None
            } else {
                Some(f.parse::<f64>().ok()?)
            };
        }
        Some(Row {
            inputs: fields[..n_inputs].iter().map(|s| s.to_string()).collect(),
            metrics,
            error: fields[n_inputs + METRICS.len()].to_string(),
        })
    }
}

/// A point's inputs as printed in its row.
pub fn inputs_text(inputs: &[Option<Value>]) -> Vec<String> {
    inputs
        .iter()
        .map(|v| v.as_ref().map_or(String::new(), |v| v.to_string()))
        .collect()
}

/// A sweep ready to run: where its scenario came from, and the library's plan.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The scenario swept.
    pub source: Source,
    /// The grid, ties and base scenario.
    pub study: study::Plan,
}

impl Plan {
    /// Parses the arguments and checks them against the scenario (see
    /// [`moving_mass::study::Plan::new`]): nothing is written before this succeeds.
    pub fn new(
        source: Source,
        vary_args: &[String],
        tie_args: &[String],
    ) -> Result<Self, CliError> {
        if vary_args.is_empty() {
            return Err(CliError::Input(
                "--vary: give at least one --vary KEY=FROM:TO:STEP or KEY=v1,v2,...".into(),
            ));
        }
        let mut base = input::parse(&source)?;
        input::resolve_table_file(&mut base, &source.dir)?;
        let axes = vary_args
            .iter()
            .map(|a| Axis::parse(a))
            .collect::<Result<Vec<_>, _>>()
            .map_err(input_error)?;
        let ties = tie_args
            .iter()
            .map(|a| Tie::parse(a))
            .collect::<Result<Vec<_>, _>>()
            .map_err(input_error)?;
        let study = study::Plan::new(base, axes, ties).map_err(input_error)?;
        Ok(Self { source, study })
    }

    /// The axes, first varying fastest.
    pub fn axes(&self) -> &[Axis] {
        self.study.axes()
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.study.len()
    }

    /// Axis indices of point `index` (first axis fastest).
    pub fn coords(&self, index: usize) -> Vec<usize> {
        self.study.coords(index)
    }

    /// The CSV header ([`moving_mass::study::columns::names`]).
    pub fn columns(&self) -> Vec<String> {
        study::columns::names(&self.study)
            .into_iter()
            .map(str::to_string)
            .collect()
    }

    /// The validated model of a point (or why it has none).
    pub fn point_model(&self, index: usize) -> Result<Model, String> {
        self.study.model(index).map_err(|e| e.to_string())
    }

    /// Runs point `index` and returns its row. Never fails: a failure is the `error` field.
    pub fn evaluate(&self, index: usize) -> Row {
        Row::of(&self.study.evaluate(index))
    }

    /// Runs `todo` in parallel; `done(index, row)` is called on this thread as points finish.
    pub fn run(&self, todo: &[usize], progress: &ProgressBar, mut done: impl FnMut(usize, Row)) {
        let cancel = AtomicBool::new(false);
        study::run(&self.study, todo, &cancel, |p| {
            done(p.index, Row::of(&p));
            progress.inc(1);
        });
    }

    /// Runs every point in parallel and returns the rows in grid order (no files).
    pub fn run_all(&self, progress: &ProgressBar) -> Vec<Row> {
        let todo: Vec<usize> = (0..self.len()).collect();
        let mut rows = Vec::with_capacity(todo.len());
        self.run(&todo, progress, |_, row| rows.push(row));
        rows
    }
}

/// The FE model's first bending frequency with the mass at rest at `x` (m from A), Hz, placed
/// as the model's scheme places it ([`moving_mass::modal::first_bending_at`]).
pub fn frequency_at(model: &Model, x: f64) -> Result<Option<f64>, String> {
    modal::first_bending_at(model, x)
        .map(|m| Some(m.frequency_hz))
        .map_err(|e| e.to_string())
}

/// `s` on one line.
pub fn one_line(s: &str) -> String {
    s.replace(['\r', '\n', '\u{2028}', '\u{2029}'], " ")
}

/// CSV bytes of one record.
fn csv_record(fields: &[String]) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(fields)?;
    Ok(w.into_inner()?)
}

/// The whole results CSV: header and rows in grid order.
pub fn results_csv(columns: &[String], rows: &[Row]) -> anyhow::Result<Vec<u8>> {
    let mut out = csv_record(columns)?;
    for r in rows {
        out.extend(csv_record(&r.fields())?);
    }
    Ok(out)
}

/// Number of rows whose `error` field is set.
pub fn failures(rows: &[Row]) -> usize {
    rows.iter().filter(|r| r.failed()).count()
}

// ---------------------------------------------------------------------------------------------
// Manifest, lock and journal.

/// The manifest of a sweep (or of shard `shard` of it) of `plan`
/// ([`moving_mass::study::manifest`]).
pub fn manifest(plan: &Plan, shard: Option<Shard>) -> Manifest {
    let source = &plan.source;
    Manifest::new(&plan.study, &source.name, &source.text, &source.dir, shard)
}

/// The identity of the sweep `plan` describes.
pub fn identity(plan: &Plan) -> Identity {
    Identity::of(&plan.study, &plan.source.text, &plan.source.dir)
}

/// Reads DIR's manifest.
///
/// # Errors
/// No readable `sweep.json`, or not a sweep manifest: a one-line input error.
pub fn read_manifest(dir: &Path) -> Result<Manifest, CliError> {
    let path = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        CliError::Input(format!(
            "{}: cannot read {MANIFEST} ({}); is it a sweep's --out directory?",
            dir.display(),
            one_line(&e.to_string())
        ))
    })?;
    serde_json::from_str(&text).map_err(|e| {
        CliError::Input(format!(
            "{}: {MANIFEST} is not a sweep manifest ({})",
            dir.display(),
            one_line(&e.to_string())
        ))
    })
}

/// Takes the advisory lock on DIR for the whole run (released when the file is dropped or the
/// process ends, however it ends).
fn lock_dir(dir: &Path) -> Result<File, CliError> {
    output::ensure_dir(dir)?;
    let path = dir.join(LOCK);
    let file = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    // File::try_lock is stable since Rust 1.89, newer than the workspace's declared 1.85.
    #[allow(clippy::incompatible_msrv)]
    let locked = file.try_lock();
    match locked {
        Ok(()) => Ok(file),
        Err(std::fs::TryLockError::WouldBlock) => Err(CliError::Input(format!(
            "--out {}: in use by another sweep (it holds {LOCK}); wait for it to finish or use another --out",
            dir.display()
        ))),
        Err(std::fs::TryLockError::Error(e)) => Err(anyhow::Error::new(e)
            .context(format!("cannot lock {}", path.display()))
            .into()),
    }
}

/// Removes the temporary files a killed run left beside the sweep's files (`.NAME.tmp-PID`).
/// Only called while holding the lock, so no live sweep owns them.
fn remove_stale_temporaries(dir: &Path) {
    let names = [
        MANIFEST.to_string(),
        JOURNAL.to_string(),
        RESULTS.to_string(),
        format!("{PLOT}.svg"),
        format!("{PLOT}.png"),
    ];
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if names
            .iter()
            .any(|n| name.starts_with(&format!(".{n}.tmp-")))
        {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes `bytes` to a new file `path`, failing if it exists (a complete file or none: a
/// temporary file hard-linked into place).
fn create_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let write = || -> std::io::Result<()> {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::hard_link(&tmp, path)
    };
    let result = write();
    let _ = std::fs::remove_file(&tmp);
    match result {
        Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => {
            // No hard links on this file system: create-new directly.
            let mut f = OpenOptions::new().write(true).create_new(true).open(path)?;
            f.write_all(bytes)?;
            f.sync_all()
        }
        r => r,
    }
}

/// Checks DIR against the plan: a new DIR gets a manifest; an existing one must hold the same
/// sweep.
fn claim_dir(plan: &Plan, dir: &Path, shard: Option<Shard>) -> Result<(), CliError> {
    let new = manifest(plan, shard);
    let ident = new.identity.clone();
    let manifest_path = dir.join(MANIFEST);
    if !manifest_path.exists() {
        for f in [JOURNAL, RESULTS] {
            if dir.join(f).exists() {
                return Err(CliError::Input(format!(
                    "--out {}: has a {f} but no {MANIFEST}, so it cannot be checked; use another --out",
                    dir.display()
                )));
            }
        }
        match create_new(&manifest_path, &output::json_bytes(&new)?) {
            Ok(()) => return Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => {
                return Err(anyhow::Error::new(e)
                    .context(format!("cannot write {}", manifest_path.display()))
                    .into());
            }
        }
    }
    let text = std::fs::read_to_string(&manifest_path)
        .with_context(|| format!("cannot read {}", manifest_path.display()))?;
    let old: Manifest = serde_json::from_str(&text).map_err(|e| {
        CliError::Input(format!(
            "--out {}: {MANIFEST} is not a sweep manifest ({}); use another directory",
            dir.display(),
            one_line(&e.to_string())
        ))
    })?;
    let diff = old.identity.differences(&ident);
    if !diff.is_empty() {
        return Err(CliError::Input(format!(
            "--out {}: holds a different sweep (its {} differ{}); use another --out or delete the directory",
            dir.display(),
            diff.join(", "),
            if diff.len() == 1 { "s" } else { "" }
        )));
    }
    let held = old.shard.as_ref().map(ShardRecord::shard);
    if held != shard {
        let name =
            |s: Option<Shard>| s.map_or("the whole sweep".to_string(), |s| format!("shard {s}"));
        return Err(CliError::Input(format!(
            "--out {}: holds {} of this sweep, not {}; give each shard its own --out",
            dir.display(),
            name(held),
            name(shard)
        )));
    }
    Ok(())
}

/// Reads the journal's complete, well-formed lines of the run's `points` (ascending) whose key
/// columns match their grid point (a line cut short by a kill, of another shard, or not
/// matching, is dropped), and rewrites it with exactly those. Element `k` is the row of
/// `points[k]`, so a shard holds only its own rows in memory.
fn load_journal(plan: &Plan, dir: &Path, points: &[usize]) -> anyhow::Result<Vec<Option<Row>>> {
    let n_inputs = plan.study.input_keys().len();
    let mut rows: Vec<Option<Row>> = vec![None; points.len()];
    let path = dir.join(JOURNAL);
    let mut header = vec!["index".to_string()];
    header.extend(plan.columns());
    if let Ok(bytes) = std::fs::read(&path) {
        let complete = match bytes.iter().rposition(|&b| b == b'\n') {
            Some(p) => &bytes[..=p],
            None => &[][..],
        };
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(complete);
        for rec in rdr.records() {
            let Ok(rec) = rec else { continue };
            let fields: Vec<&str> = rec.iter().collect();
            let Some((i, rest)) = fields.split_first() else {
                continue;
            };
            let Ok(i) = i.parse::<usize>() else {
                continue;
            };
            let Ok(k) = points.binary_search(&i) else {
                continue;
            };
            if rows[k].is_some() {
                continue;
            }
            let Some(row) = Row::parse(rest, n_inputs) else {
                continue;
            };
            if row.inputs == inputs_text(&plan.study.point(i).0) {
                rows[k] = Some(row);
            }
        }
    }
    let mut text = csv_record(&header)?;
    for (i, r) in points.iter().zip(&rows) {
        if let Some(r) = r {
            let mut rec = vec![i.to_string()];
            rec.extend(r.fields());
            text.extend(csv_record(&rec)?);
        }
    }
    write_atomic(&path, &text)?;
    Ok(rows)
}

/// What a sweep did.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The shard run (absent for a whole sweep).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    pub points: usize,
    pub computed: usize,
    pub reused: usize,
    pub failed: usize,
    pub seconds: f64,
    pub files: Vec<PathBuf>,
}

/// A progress bar on stderr (hidden when `quiet` or stderr is not a terminal).
pub fn progress_bar(len: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() || len == 0 {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} points  {rate}  {elapsed} elapsed, {eta} left",
    ) {
        pb.set_style(style.with_key(
            "rate",
            |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{} points/s", sig(state.per_sec(), 3));
            },
        ));
    }
    pb
}

/// Runs a sweep, or shard `shard` of it, into DIR (lock, manifest, journal, results, and for a
/// whole sweep the plots) and reports what it did.
pub fn execute(
    plan: &Plan,
    dir: &Path,
    quiet: bool,
    shard: Option<Shard>,
) -> Result<Report, CliError> {
    let _lock = lock_dir(dir)?;
    remove_stale_temporaries(dir);
    claim_dir(plan, dir, shard)?;
    if !quiet {
        for w in plan.study.warnings() {
            eprintln!("warning: --{w}");
        }
    }
    let start = Instant::now();
    let points: Vec<usize> =
        shard.map_or_else(|| (0..plan.len()).collect(), |s| s.points(plan.len()));
    let mut rows = load_journal(plan, dir, &points)?;
    let todo: Vec<usize> = points
        .iter()
        .zip(&rows)
        .filter(|(_, r)| r.is_none())
        .map(|(&i, _)| i)
        .collect();
    let reused = points.len() - todo.len();
    let journal_path = dir.join(JOURNAL);
    let mut journal = OpenOptions::new()
        .append(true)
        .open(&journal_path)
        .with_context(|| format!("cannot open {}", journal_path.display()))?;
    let mut error: Option<anyhow::Error> = None;
    let progress = progress_bar(todo.len(), quiet);
    plan.run(&todo, &progress, |i, row| {
        if error.is_none() {
            // One write per line, straight to the file: a kill leaves whole lines (and at
            // most one cut line at the end, which the next run drops).
            let mut rec = vec![i.to_string()];
            rec.extend(row.fields());
            let r = csv_record(&rec).and_then(|line| {
                journal.write_all(&line)?;
                journal.flush()?;
                Ok(())
            });
            if let Err(e) = r {
                error = Some(e.context(format!("cannot append to {}", journal_path.display())));
            }
        }
        if let Ok(k) = points.binary_search(&i) {
            rows[k] = Some(row);
        }
    });
    progress.finish_and_clear();
    if let Some(e) = error {
        return Err(e.into());
    }
    let _ = journal.sync_all();
    let rows: Vec<Row> = rows.into_iter().map(Option::unwrap_or_default).collect();
    let files = match shard {
        None => write_outputs(plan, &rows, dir)?,
        Some(_) => {
            let results = dir.join(RESULTS);
            write_atomic(&results, &results_csv(&plan.columns(), &rows)?)?;
            vec![results]
        }
    };
    Ok(Report {
        shard: shard.map(|s| s.to_string()),
        points: rows.len(),
        computed: todo.len(),
        reused,
        failed: failures(&rows),
        seconds: start.elapsed().as_secs_f64(),
        files,
    })
}

/// The files of a whole sweep from its rows in grid order: `results.csv` and the plots. A
/// whole sweep and a merge of its shards both write through this, so their bytes are equal.
pub fn write_outputs(plan: &Plan, rows: &[Row], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let results = dir.join(RESULTS);
    // the table and the plots are independent: written side by side
    let (table, plots) = rayon::join(
        || write_atomic(&results, &results_csv(&plan.columns(), rows)?),
        || rms_plot(plan, rows, &dir.join(PLOT)),
    );
    table?;
    let mut files = vec![results];
    files.extend(plots?);
    Ok(files)
}

/// The journal of a finished sweep: the header and one line per point, in grid order.
pub fn journal_text(plan: &Plan, rows: &[Row]) -> anyhow::Result<Vec<u8>> {
    let mut header = vec!["index".to_string()];
    header.extend(plan.columns());
    let mut text = csv_record(&header)?;
    for (i, r) in rows.iter().enumerate() {
        let mut rec = vec![i.to_string()];
        rec.extend(r.fields());
        text.extend(csv_record(&rec)?);
    }
    Ok(text)
}

// Plots.

/// A curve of the plots: the rows sharing the values of every key but the first.
pub struct Curve {
    /// "key = value, ..." of the other keys (empty with one key).
    pub label: String,
    /// Row indices, in order of the first key.
    pub rows: Vec<usize>,
}

/// The rows grouped into curves along the first key (contiguous, since it varies fastest).
pub fn curves(plan: &Plan) -> Vec<Curve> {
    let n0 = plan.axes()[0].values.len();
    (0..plan.len() / n0)
        .map(|c| {
            let first = c * n0;
            let coords = plan.coords(first);
            let label = plan
                .axes()
                .iter()
                .zip(&coords)
                .skip(1)
                .map(|(a, &k)| format!("{} = {}", a.key.path, a.values[k]))
                .collect::<Vec<_>>()
                .join(", ");
            Curve {
                label,
                rows: (first..first + n0).collect(),
            }
        })
        .collect()
}

/// Most curves drawn in one plot.
const MAX_CURVES: usize = 40;

/// The rms panels: (title, y label, metric index, scale to the plotted unit).
pub const RMS_PANELS: [(&str, &str, usize, f64); 4] = [
    (
        "Region-1 (moving): rms dynamic deflection",
        "rms (mm)",
        0,
        1e3,
    ),
    ("Region-1 (moving): rms acceleration", "rms (m/s²)", 1, 1.0),
    (
        "Region-2 (residual): rms dynamic deflection",
        "rms (mm)",
        2,
        1e3,
    ),
    (
        "Region-2 (residual): rms acceleration",
        "rms (m/s²)",
        3,
        1.0,
    ),
];

/// T_1m markers from the rows' `t1_stop_s` column, when the x axis is a profile duration.
pub fn default_markers(plan: &Plan, rows: &[Row]) -> Vec<Marker> {
    let x_key = &plan.axes()[0];
    if !x_key.key.is_profile_duration() || x_key.key.path == "profile.move_time" || !x_key.numeric()
    {
        return Vec::new();
    }
    let t1_of = |r: &Row| r.metric(5);
    t1_markers(&curves(plan), rows, &t1_of, x_key)
}

/// A figure of the chosen rms panels (indices into [`RMS_PANELS`]) against the first varied
/// key, one curve per combination of the other keys; None when the first key is not numeric
/// or there are too many curves to tell apart.
pub fn rms_figure(
    plan: &Plan,
    rows: &[Row],
    title: String,
    panels: &[usize],
    markers: Vec<Marker>,
) -> Option<Figure> {
    let x_key = &plan.axes()[0];
    let curves = curves(plan);
    if !x_key.numeric() || curves.len() > MAX_CURVES || rows.len() != plan.len() {
        return None;
    }
    let x_of = |r: usize| x_key.values[plan.coords(r)[0]].as_f64().unwrap_or(f64::NAN);
    let x_label = if x_key.key.unit.is_empty() {
        x_key.key.path.to_string()
    } else {
        format!("{} ({})", x_key.key.path, x_key.key.unit)
    };
    let panels = panels
        .iter()
        .map(|&p| {
            let (title, y_label, m, scale) = RMS_PANELS[p];
            Panel {
                title: title.into(),
                x_label: x_label.clone(),
                y_label: y_label.into(),
                series: curves
                    .iter()
                    .enumerate()
                    .map(|(k, c)| {
                        Series::new(
                            if c.label.is_empty() {
                                "rms".to_string()
                            } else {
                                c.label.clone()
                            },
                            c.rows.iter().map(|&r| x_of(r)).collect(),
                            c.rows.iter().map(|&r| rows[r].metric(m) * scale).collect(),
                            LineStyle::solid(k),
                        )
                    })
                    .collect(),
                spans: Vec::new(),
                markers: markers.clone(),
                log_y: false,
            }
        })
        .collect();
    Some(Figure::new(title, panels))
}

/// `rms.svg`/`rms.png`: the four rms levels against the first varied key, one curve per
/// combination of the other keys, T_1m marked when the x axis is a duration of the profile.
pub fn rms_plot(plan: &Plan, rows: &[Row], stem: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let title = format!(
        "Sweep of {} over {}",
        plan.source.name,
        plan.axes()[0].key.path
    );
    match rms_figure(
        plan,
        rows,
        title,
        &[0, 1, 2, 3],
        default_markers(plan, rows),
    ) {
        Some(fig) => crate::plot::write_figure(&fig, stem),
        None => Ok(Vec::new()),
    }
}

/// T_1m markers: one if every curve has the same T_1m, else one per curve.
pub fn t1_markers(
    curves: &[Curve],
    rows: &[Row],
    t1_of: &dyn Fn(&Row) -> f64,
    x_key: &Axis,
) -> Vec<Marker> {
    let xs: Vec<f64> = x_key.values.iter().filter_map(Value::as_f64).collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let t1: Vec<(String, f64)> = curves
        .iter()
        .filter_map(|c| {
            c.rows
                .iter()
                .map(|&r| t1_of(&rows[r]))
                .find(|t| t.is_finite())
                .map(|t| (c.label.clone(), t))
        })
        .collect();
    let Some(&(_, first)) = t1.first() else {
        return Vec::new();
    };
    let all_equal = t1
        .iter()
        .all(|(_, t)| (t - first).abs() <= 1e-9 * first.abs());
    let list: Vec<(String, f64)> = if all_equal {
        vec![(format!("T_1m = {} s", sig(first, FIGURES)), first)]
    } else {
        t1.into_iter()
            .map(|(l, t)| (format!("T_1m = {} s ({l})", sig(t, FIGURES)), t))
            .collect()
    };
    list.into_iter()
        .filter(|(_, t)| *t >= lo && *t <= hi)
        .map(|(label, x)| Marker { x, label })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// The command.

/// Arguments of `sweep`.
pub struct SweepArgs<'a> {
    pub scenario: &'a ScenarioArgs,
    pub vary: &'a [String],
    pub tie: &'a [String],
    pub out: &'a Path,
    pub json: bool,
    pub quiet: bool,
    /// `--shard I/N` or `slurm`.
    pub shard: Option<&'a str>,
}

/// The shard of `--shard I/N`, or of `--shard slurm` from the Slurm array's variables.
pub fn shard_arg(spec: &str) -> Result<Shard, CliError> {
    let shard = if spec.trim() == "slurm" {
        Shard::from_slurm(|k| std::env::var(k).ok())
    } else {
        Shard::parse(spec)
    };
    shard.map_err(|e| CliError::Input(format!("--shard: {}", e.message)))
}

/// Runs `sweep`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let shard = args.shard.map(shard_arg).transpose()?;
    let source = args.scenario.source()?;
    let plan = Plan::new(source, args.vary, args.tie)?;
    let report = execute(&plan, args.out, args.quiet, shard)?;
    if args.json {
        print!("{}", String::from_utf8_lossy(&output::json_bytes(&report)?));
    } else {
        println!(
            "{}: {}{} points ({} computed, {} from the journal), {} failed, {} s",
            plan.source.name,
            shard.map_or(String::new(), |s| format!(
                "shard {s} of a {}-point grid: ",
                plan.len()
            )),
            report.points,
            report.computed,
            report.reused,
            report.failed,
            sig(report.seconds, 3)
        );
        let names: Vec<String> = report
            .files
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        println!("wrote {}", names.join(", "));
    }
    if !args.quiet {
        eprintln!(
            "computed {} of {} points ({} already in {})",
            report.computed,
            report.points,
            report.reused,
            args.out.join(JOURNAL).display()
        );
    }
    if report.failed > 0 {
        return Err(CliError::Partial(format!(
            "{} of {} points failed; see the error column of {}",
            report.failed,
            report.points,
            args.out.join(RESULTS).display()
        )));
    }
    Ok(())
}
