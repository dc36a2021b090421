//! `recommended.toml` in the user's own words: the input file edited in place (with a
//! format-preserving TOML editor, `toml_edit`) so that it holds the recommended scenario, keeping
//! its comments, key order and number formatting wherever a value did not change.
//!
//! Each key of the recommended scenario (serialized by serde) is compared with the input's: an
//! equal value (numbers compared as f64, so `70e9` equals `70000000000.0`) keeps the input's
//! text; a changed one is replaced, keeping the comment after it; a key the recommended
//! scenario no longer has (a profile key of another kind) is removed; a new key or section is
//! appended. The result reads back as exactly the recommended scenario.

use toml_edit::{DocumentMut, Item, Value};

use crate::error::InputError;
use crate::scenario::Scenario;

/// The input text `original` edited to hold `recommended` (module docs). Errors: the input or
/// the scenario does not form a TOML document (reported on `scenario`).
pub fn recommended_toml(original: &str, recommended: &Scenario) -> Result<String, InputError> {
    let bad = |e: String| InputError::new("scenario", e);
    let mut doc: DocumentMut = original.parse().map_err(|e| bad(format!("{e}")))?;
    let text = toml::to_string(recommended).map_err(|e| bad(e.to_string()))?;
    let new: DocumentMut = text.parse().map_err(|e| bad(format!("{e}")))?;
    // Sections of the input the recommended scenario leaves out (all defaults) go.
    let stale: Vec<String> = doc
        .iter()
        .map(|(k, _)| k.to_string())
        .filter(|k| !new.contains_key(k))
        .collect();
    for k in stale {
        doc.remove(&k);
    }
    for (section, item) in new.iter() {
        let Some(new_table) = item.as_table() else {
            doc.insert(section, item.clone());
            continue;
        };
        let Some(table) = doc.get_mut(section).and_then(Item::as_table_mut) else {
            doc.insert(section, item.clone());
            continue;
        };
        let stale: Vec<String> = table
            .iter()
            .map(|(k, _)| k.to_string())
            .filter(|k| !new_table.contains_key(k))
            .collect();
        for k in stale {
            table.remove(&k);
        }
        for (key, value) in new_table.iter() {
            let Some(new_value) = value.as_value() else {
                table.insert(key, value.clone());
                continue;
            };
            match table.get_mut(key).and_then(Item::as_value_mut) {
                Some(old) if same(old, new_value) => {}
                Some(old) => {
                    let decor = old.decor().clone();
                    *old = new_value.clone();
                    *old.decor_mut() = decor;
                }
                None => {
                    table.insert(key, value.clone());
                }
            }
        }
    }
    Ok(doc.to_string())
}

/// Whether two values are equal: numbers as f64, anything else by its canonical text.
fn same(a: &Value, b: &Value) -> bool {
    let num = |v: &Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    match (num(a), num(b)) {
        (Some(x), Some(y)) => x == y,
        _ => match (a.as_array(), b.as_array()) {
            (Some(x), Some(y)) => {
                x.len() == y.len() && x.iter().zip(y.iter()).all(|(p, q)| same(p, q))
            }
            _ => a.to_string().trim() == b.to_string().trim(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const INPUT: &str = "# My gantry\n[beam]\nlength = 3.0   # m\nelements = 40\nyoungs_modulus = 70e9\n\
        density = 2700.0\narea = 1.9e-3\nsecond_moment = 2.9e-6\n\n[load]\nmass = 5.0\nstart = 0.0\n\
        stop = 1.5\n\n[profile]\nkind = \"trapezoidal\"  # the drive's default\nmove_time = 0.5\n\
        accel_time = 0.1\ndecel_time = 0.0\nresidual_time = 0.3   # t_r\n\n[solver]\nscheme = \"continuous\"\n";

    #[test]
    fn comments_and_formats_stay_and_the_result_is_the_scenario() {
        let mut rec: Scenario = toml::from_str(INPUT).unwrap();
        rec.profile.spec = crate::profile::ProfileSpec::SCurve {
            move_time: Some(0.6),
            accel_time: Some(0.2),
            decel_time: Some(0.2),
            jerk_time: Some(0.05),
        };
        let out = recommended_toml(INPUT, &rec).unwrap();
        for kept in [
            "# My gantry",
            "length = 3.0   # m",
            "youngs_modulus = 70e9",
            "area = 1.9e-3",
            "residual_time = 0.3   # t_r",
            "scheme = \"continuous\"",
        ] {
            assert!(out.contains(kept), "{kept}:\n{out}");
        }
        assert!(
            out.contains("kind = \"s-curve\"  # the drive's default"),
            "{out}"
        );
        assert!(out.contains("jerk_time = 0.05"), "{out}");
        let back: Scenario = toml::from_str(&out).unwrap();
        assert_eq!(back, rec);
    }
}
