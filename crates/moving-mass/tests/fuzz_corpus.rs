//! Replays every file of the fuzz corpora (`fuzz/corpus/<target>/`) through the same functions
//! the cargo-fuzz targets call (`fuzz/src/lib.rs`), on stable, so CI checks them on every run:
//! none may panic.

#[path = "../../../fuzz/src/lib.rs"]
#[allow(dead_code)]
mod targets;

use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: no corpus", dir.display());
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let r = std::panic::catch_unwind(|| run(&data));
        assert!(r.is_ok(), "{target}: {} panicked", f.display());
    }
    println!("{target}: {} corpus files replayed", files.len());
}

#[test]
fn scenario_corpus() {
    replay("scenario", targets::scenario);
}

#[test]
fn tie_corpus() {
    replay("tie", targets::tie);
}

#[test]
fn vary_corpus() {
    replay("vary", targets::vary);
}

#[test]
fn table_csv_corpus() {
    replay("table_csv", targets::table_csv);
}
