//! The fuzz targets' bodies: each takes arbitrary bytes and must return without panicking,
//! whatever they hold. The same file is compiled into the library's test
//! `tests/fuzz_corpus.rs`, which replays every corpus file on stable.

use moving_mass::scenario::Scenario;
use moving_mass::study::{Axis, Expr, Tie};
use serde::Deserialize;

/// Largest input the targets look at (bigger inputs only slow the fuzzer down).
const MAX_INPUT: usize = 1 << 16;

fn text(data: &[u8]) -> Option<&str> {
    if data.len() > MAX_INPUT {
        return None;
    }
    std::str::from_utf8(data).ok()
}

/// Scenario text → scenario → validated model (no simulation).
pub fn scenario(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(scenario) = toml::from_str::<Scenario>(text) else {
        return;
    };
    if let Ok(model) = scenario.validate() {
        // A validated model has a finite, positive move.
        let tm = model.motion().move_time();
        assert!(tm.is_finite() && tm > 0.0);
    }
}

/// A tie's expression: parse, list keys, evaluate; and a whole `KEY=EXPR`.
pub fn tie(data: &[u8]) {
    let Some(text) = text(data) else { return };
    if let Ok(e) = Expr::parse(text) {
        let _ = e.keys();
        let _ = e.eval(&|k| (k.len() % 3 != 0).then_some(k.len() as f64 * 0.5));
    }
    let _ = Tie::parse(text);
}

/// A `--vary` specification.
pub fn vary(data: &[u8]) {
    let Some(text) = text(data) else { return };
    if let Ok(axis) = Axis::parse(text) {
        assert!(!axis.values.is_empty());
        for v in &axis.values {
            // Every number is finite and prints in a form that reads back exactly.
            if let Some(x) = v.as_f64() {
                assert!(x.is_finite());
                let shown = v.to_string();
                assert_eq!(shown.parse::<f64>().ok(), Some(x), "{shown}");
            }
        }
    }
}

/// The beam and load of the table target.
const BASE: &str = "[beam]\nlength = 10.0\nelements = 20\nyoungs_modulus = 2.1e11\n\
density = 7850.0\narea = 1e-3\nsecond_moment = 1e-6\n[load]\nmass = 70.0\nstart = 0.0\n\
stop = 10.0\n";

/// A table profile's CSV → the library's reader (`profile::table::read_csv`: header by name,
/// positions or velocities) → a validated table scenario.
pub fn table_csv(data: &[u8]) {
    let Ok(samples) = moving_mass::profile::table::read_csv(data) else {
        return;
    };
    let times = samples.times.clone();
    let positions = samples.positions(0.0);
    let (Some(&start), Some(&stop)) = (positions.first(), positions.last()) else {
        return;
    };
    let mut profile = toml::Table::new();
    profile.insert("kind".into(), "table".into());
    profile.insert("times".into(), times.into());
    profile.insert("positions".into(), positions.into());
    let mut table: toml::Table = match BASE.parse() {
        Ok(t) => t,
        Err(e) => panic!("the base scenario must parse: {e}"),
    };
    table.insert("profile".into(), profile.into());
    let Ok(mut s) = Scenario::deserialize(toml::Value::Table(table)) else {
        return;
    };
    s.load.start = Some(start);
    s.load.stop = Some(stop);
    let _ = s.validate();
}
