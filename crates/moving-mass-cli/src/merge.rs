//! `moving-mass merge`: the shards of one sweep (each run by `sweep --shard I/N` into its
//! own DIR) put back together into the files of the whole sweep, byte for byte.
//!
//! 1. Every DIR's `sweep.json` must describe the same sweep (tool version, scenario text, the
//!    table profile's file, `--vary`, `--tie`; see [`moving_mass::study::manifest::Identity::differences`]) and the same
//!    number of shards N.
//! 2. Every shard 0 … N−1 must be given exactly once: a missing one, or one given twice, is an
//!    error naming it (and the DIRs).
//! 3. Each shard must have finished (its `results.csv` exists), and its rows must be the
//!    points the library's partition ([`moving_mass::study::shard`]) gives it, each row's key
//!    columns matching its grid point.
//! 4. The rows, back in grid order, are written by [`sweep::write_outputs`] — the writer of a
//!    whole sweep — with the whole sweep's `sweep.json` and a complete journal, into a new
//!    directory beside `--out` that is then renamed to `--out`: the output is whole or absent.
//!    `--out` must not exist or be an empty directory.
//!
//! Exit codes as `sweep`'s: 0; 3 when some points failed (their rows say why); 2 a check
//! failed (nothing written); 1 anything else.

use std::path::{Path, PathBuf};

use anyhow::Context;
use moving_mass::study::{Shard, shard};
use serde::Serialize;

use crate::input::Source;
use crate::output;
use crate::sweep::{self, Manifest, Plan, Row};
use crate::{CliError, format::sig};

/// Arguments of `merge`.
pub struct MergeArgs<'a> {
    /// The shards' DIRs.
    pub dirs: &'a [PathBuf],
    /// The merged sweep's DIR.
    pub out: &'a Path,
    /// Print the report as JSON.
    pub json: bool,
}

/// What a merge did.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Shards merged (N).
    pub shards: usize,
    /// Points in the grid.
    pub points: usize,
    /// Points whose `error` column is set.
    pub failed: usize,
    /// Files written (in `--out`).
    pub files: Vec<PathBuf>,
}

fn input(message: String) -> CliError {
    CliError::Input(message)
}

/// The shard a manifest records (a whole sweep's DIR is shard 0/1), checked to be in range.
fn shard_of(dir: &Path, m: &Manifest) -> Result<Shard, CliError> {
    match &m.shard {
        None => Ok(Shard::WHOLE),
        Some(s) => Shard::new(s.index, s.count).map_err(|e| {
            input(format!(
                "{}: {} records an impossible shard: {}",
                dir.display(),
                sweep::MANIFEST,
                e.message
            ))
        }),
    }
}

/// Reads the manifests and checks that they are the shards of one sweep, each exactly once.
fn check_shards(dirs: &[PathBuf]) -> Result<Vec<Manifest>, CliError> {
    let manifests = dirs
        .iter()
        .map(|d| sweep::read_manifest(d))
        .collect::<Result<Vec<_>, _>>()?;
    let (first_dir, first) = (&dirs[0], &manifests[0]);
    let first_shard = shard_of(first_dir, first)?;
    let count = first_shard.count;
    let mut holder: Vec<Option<&PathBuf>> = vec![None; count];
    for (dir, m) in dirs.iter().zip(&manifests) {
        let diff = first.identity.differences(&m.identity);
        if !diff.is_empty() {
            return Err(input(format!(
                "{}: a shard of a different sweep from {} (its {} differ{}); merge the shards of one sweep only",
                dir.display(),
                first_dir.display(),
                diff.join(", "),
                if diff.len() == 1 { "s" } else { "" }
            )));
        }
        let s = shard_of(dir, m)?;
        if s.count != count {
            return Err(input(format!(
                "{}: shard {s}, but {} is shard {} (of {count}); a sweep's shards share one N",
                dir.display(),
                first_dir.display(),
                first_shard
            )));
        }
        if let Some(other) = holder[s.index] {
            return Err(input(format!(
                "shard {s} is given twice: {} and {}",
                other.display(),
                dir.display()
            )));
        }
        holder[s.index] = Some(dir);
    }
    let missing: Vec<String> = (0..count)
        .filter(|&i| holder[i].is_none())
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        let shown = missing.iter().take(10).cloned().collect::<Vec<_>>();
        return Err(input(format!(
            "shard{} {}{} missing: give every shard 0/{count} … {}/{count} once ({} of {count} given)",
            if missing.len() == 1 { "" } else { "s" },
            shown.join(", "),
            if missing.len() > shown.len() {
                format!(" and {} more", missing.len() - shown.len())
            } else {
                String::new()
            },
            count - 1,
            count - missing.len()
        )));
    }
    Ok(manifests)
}

/// The sweep's plan, rebuilt from a shard's manifest (the scenario text, its directory for a
/// table profile's file, the `--vary` and `--tie` arguments), checked to be the same sweep.
fn plan_of(dir: &Path, m: &Manifest) -> Result<Plan, CliError> {
    let scenario_dir = m
        .shard
        .as_ref()
        .map_or_else(|| PathBuf::from("."), |s| s.scenario_dir.clone());
    let source = Source {
        name: m.scenario_name.clone(),
        text: m.identity.scenario_text.clone(),
        dir: scenario_dir,
    };
    let ident = &m.identity;
    let plan = Plan::new(source, &ident.vary, &ident.tie).map_err(|e| match e {
        CliError::Input(msg) => input(format!(
            "{}: its sweep cannot be rebuilt here: {msg}",
            dir.display()
        )),
        other => other,
    })?;
    let diff = ident.differences(&sweep::identity(&plan));
    if !diff.is_empty() {
        return Err(input(format!(
            "{}: the sweep it records differs from what this tool rebuilds (its {} differ{}); merge with the moving-mass that ran the shards, with the scenario's files unchanged",
            dir.display(),
            diff.join(", "),
            if diff.len() == 1 { "s" } else { "" }
        )));
    }
    if m.points != plan.len() {
        return Err(input(format!(
            "{}: {} records {} points, the sweep has {}",
            dir.display(),
            sweep::MANIFEST,
            m.points,
            plan.len()
        )));
    }
    Ok(plan)
}

/// The rows of one finished shard, checked against the points the partition gives it.
fn shard_rows(plan: &Plan, dir: &Path, s: Shard, points: &[usize]) -> Result<Vec<Row>, CliError> {
    let path = dir.join(sweep::RESULTS);
    let bad = |what: String| input(format!("{}: {what}", path.display()));
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(input(format!(
                "{}: shard {s} has not finished (no {}); rerun its sweep command, which resumes from its journal",
                dir.display(),
                sweep::RESULTS
            )));
        }
        Err(e) => {
            return Err(anyhow::Error::new(e)
                .context(format!("cannot read {}", path.display()))
                .into());
        }
    };
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(&bytes[..]);
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| {
            bad(format!(
                "unreadable header ({})",
                sweep::one_line(&e.to_string())
            ))
        })?
        .iter()
        .map(str::to_string)
        .collect();
    if header != plan.columns() {
        return Err(bad("its header is not this sweep's columns".into()));
    }
    let n_inputs = plan.study.input_keys().len();
    let mut rows = Vec::with_capacity(points.len());
    for (k, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| {
            bad(format!(
                "unreadable row ({})",
                sweep::one_line(&e.to_string())
            ))
        })?;
        let fields: Vec<&str> = rec.iter().collect();
        let Some(&i) = points.get(k) else {
            return Err(bad(format!(
                "more rows than the {} points of shard {s}",
                points.len()
            )));
        };
        let row = Row::parse(&fields, n_inputs)
            .filter(|r| r.inputs == sweep::inputs_text(&plan.study.point(i).0))
            .ok_or_else(|| {
                bad(format!(
                    "row {} is not grid point {i}, which shard {s} holds",
                    k + 1
                ))
            })?;
        rows.push(row);
    }
    if rows.len() != points.len() {
        return Err(bad(format!(
            "{} rows, but shard {s} has {} points",
            rows.len(),
            points.len()
        )));
    }
    Ok(rows)
}

/// `--out` must be new or an empty directory (the merge never mixes with older files).
fn check_out(out: &Path) -> Result<(), CliError> {
    match std::fs::read_dir(out).map(|mut entries| entries.next().is_none()) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Ok(true) => Ok(()),
        Ok(false) => Err(input(format!(
            "--out {}: exists and is not empty; merge writes into a new or empty directory",
            out.display()
        ))),
        Err(e) => Err(input(format!(
            "--out {}: not a directory that can be written ({})",
            out.display(),
            sweep::one_line(&e.to_string())
        ))),
    }
}

/// Writes the whole sweep's files into a new directory beside `out`, then renames it to `out`.
fn write_merged(plan: &Plan, rows: &[Row], out: &Path) -> Result<Vec<PathBuf>, CliError> {
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    output::ensure_dir(&parent)?;
    let name = out
        .file_name()
        .ok_or_else(|| input(format!("--out {}: has no directory name", out.display())))?
        .to_string_lossy();
    let staging = parent.join(format!(".{name}.merge-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&staging);
    let write = || -> anyhow::Result<Vec<PathBuf>> {
        std::fs::create_dir(&staging)
            .with_context(|| format!("cannot create {}", staging.display()))?;
        let manifest = sweep::manifest(plan, None);
        output::write_atomic(
            &staging.join(sweep::MANIFEST),
            &output::json_bytes(&manifest)?,
        )?;
        output::write_atomic(
            &staging.join(sweep::JOURNAL),
            &sweep::journal_text(plan, rows)?,
        )?;
        let files = sweep::write_outputs(plan, rows, &staging)?;
        std::fs::rename(&staging, out)
            .with_context(|| format!("cannot rename {} to {}", staging.display(), out.display()))?;
        Ok(files
            .iter()
            .filter_map(|f| f.file_name().map(|n| out.join(n)))
            .collect())
    };
    write().map_err(|e| {
        let _ = std::fs::remove_dir_all(&staging);
        CliError::from(e)
    })
}

/// Merges `dirs` (shards of one sweep) into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Report, CliError> {
    if dirs.is_empty() {
        return Err(input(
            "give the shards' directories: merge DIR... --out DIR".into(),
        ));
    }
    check_out(out)?;
    let manifests = check_shards(dirs)?;
    let plan = plan_of(&dirs[0], &manifests[0])?;
    let count = shard_of(&dirs[0], &manifests[0])?.count;
    let parts = shard::partition(plan.len(), count);
    let mut rows: Vec<Option<Row>> = vec![None; plan.len()];
    for (dir, m) in dirs.iter().zip(&manifests) {
        let s = shard_of(dir, m)?;
        let points = &parts[s.index];
        for (i, row) in points.iter().zip(shard_rows(&plan, dir, s, points)?) {
            rows[*i] = Some(row);
        }
    }
    let rows: Vec<Row> = rows.into_iter().map(Option::unwrap_or_default).collect();
    let files = write_merged(&plan, &rows, out)?;
    Ok(Report {
        shards: count,
        points: rows.len(),
        failed: sweep::failures(&rows),
        files,
    })
}

/// Runs `merge`.
pub fn run(args: &MergeArgs) -> Result<(), CliError> {
    let start = std::time::Instant::now();
    let report = merge(args.dirs, args.out)?;
    if args.json {
        print!("{}", String::from_utf8_lossy(&output::json_bytes(&report)?));
    } else {
        println!(
            "merged {} shards: {} points, {} failed, {} s",
            report.shards,
            report.points,
            report.failed,
            sig(start.elapsed().as_secs_f64(), 3)
        );
        let names: Vec<String> = report
            .files
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        println!("wrote {}", names.join(", "));
    }
    if report.failed > 0 {
        return Err(CliError::Partial(format!(
            "{} of {} points failed; see the error column of {}",
            report.failed,
            report.points,
            args.out.join(sweep::RESULTS).display()
        )));
    }
    Ok(())
}
