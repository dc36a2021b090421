//! Writing results: every file is written whole or not at all (a temporary file in the same
//! directory, then a rename), and the same input gives the same bytes.

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use moving_mass::analysis::{self, Simulation};

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .context("output path has no file name")?
        .to_string_lossy();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("cannot write {}", path.display()))
}

/// Creates the output directory (and its parents).
pub fn ensure_dir(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))
}

/// The `timeseries.csv` of a simulation.
pub fn timeseries_csv(sim: &Simulation) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let payload = sim.samples.first().is_some_and(|s| s.payload.is_some());
    let mut header: Vec<&str> = analysis::TIMESERIES_COLUMNS.to_vec();
    if payload {
        header.extend(analysis::PAYLOAD_COLUMNS);
    }
    w.write_record(&header)?;
    for s in &sim.samples {
        let row = analysis::timeseries_row(s);
        let extra = analysis::payload_row(s).filter(|_| payload);
        w.write_record(
            row.iter()
                .chain(extra.iter().flatten())
                .map(|v| v.to_string()),
        )?;
    }
    Ok(w.into_inner()?)
}

/// Pretty JSON with a final newline.
pub fn json_bytes<T: serde::Serialize>(value: &T) -> anyhow::Result<Vec<u8>> {
    let mut v = serde_json::to_vec_pretty(value)?;
    v.push(b'\n');
    Ok(v)
}
