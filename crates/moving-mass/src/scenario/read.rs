//! Reading a scenario from TOML text, with errors a user can act on.
//!
//! [`Scenario::from_toml_str`] works in three stages, each naming the real key path of what
//! it refuses and the line where it is, where known:
//! 1. TOML syntax ([`toml::de::DeTable::parse`]): a duplicate key or section, a bad value;
//!    the key path is read from the line the parser points at (a section header names its
//!    section).
//! 2. The top level: every entry must be one of the known sections, written as a table
//!    `[beam]` (not an array of tables `[[beam]]`, not a plain value).
//! 3. The sections ([`serde_path_to_error`] over the parsed tree): a missing key, an unknown
//!    key or a value of the wrong type, named by its full path (`load.mass`,
//!    `profile.times[3]`), with serde's wording (Rust type names) turned into a user's
//!    (`a number`, `a whole number`, `a table`).
//!
//! Echoed user text is quoted and truncated by [`crate::error::quote`].

use std::path::Path;

use serde_path_to_error::Segment;
use toml::de::{DeTable, DeValue};

use super::{MAX_SCENARIO_BYTES, Scenario, read_limited};
use crate::error::{InputError, escape, quote};

/// The sections of a scenario, in file order.
const SECTIONS: &[&str] = &[
    "beam", "load", "profile", "damping", "solver", "output", "drive", "payload",
];

impl Scenario {
    /// Parses a scenario from TOML text. Errors name the key path (`load.mass`, `extra`,
    /// `output.sensor`), what is allowed, and the line ([`InputError::line`]) where known.
    /// The text is not validated: call [`Scenario::validate`] next (after resolving a table
    /// profile's `file`, see [`crate::profile::table`]).
    pub fn from_toml_str(text: &str) -> Result<Scenario, InputError> {
        if text.len() as u64 > MAX_SCENARIO_BYTES {
            return Err(InputError::new(
                "scenario",
                format!(
                    "the text is {} bytes; at most {MAX_SCENARIO_BYTES} (16 MiB) are read",
                    text.len()
                ),
            ));
        }
        let doc = DeTable::parse(text).map_err(|e| syntax_error(text, &e))?;
        check_sections(text, doc.get_ref())?;
        let table: toml::Table = text.parse().map_err(|e| syntax_error(text, &e))?;
        serde_path_to_error::deserialize(toml::Value::Table(table.clone()))
            .map_err(|e| schema_error(text, doc.get_ref(), &table, &e))
    }

    /// Reads the scenario file at `path` (at most [`MAX_SCENARIO_BYTES`], UTF-8) and parses it
    /// with [`Scenario::from_toml_str`]; a table profile's `profile.file` is then read
    /// relative to the file's directory ([`crate::profile::table::resolve_file`]). A file
    /// that cannot be read is an error on the field `scenario`.
    pub fn load(path: &Path) -> Result<Scenario, InputError> {
        let bytes = read_limited(path, MAX_SCENARIO_BYTES).map_err(|e| {
            InputError::new(
                "scenario",
                format!(
                    "cannot read the scenario file {}: {e}",
                    quote(&path.display().to_string())
                ),
            )
        })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            InputError::new(
                "scenario",
                format!(
                    "the scenario file is not UTF-8 text (byte {} is not valid)",
                    e.utf8_error().valid_up_to()
                ),
            )
        })?;
        let mut scenario = Scenario::from_toml_str(&text)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        crate::profile::table::resolve_file(&mut scenario, dir)?;
        Ok(scenario)
    }
}

/// A message of the form `key.path: what`, as the library's own checks word them.
fn named_message(message: &str) -> Option<(&str, &str)> {
    let (key, rest) = message.split_once(": ")?;
    (key.contains('.') && !key.contains(char::is_whitespace)).then_some((key, rest))
}

/// The segments of a key path written `profile.times[3]`.
fn key_path(field: &str) -> Vec<Segment> {
    let mut path = Vec::new();
    for part in field.split('.') {
        let (key, rest) = part.split_once('[').unwrap_or((part, ""));
        path.push(Segment::Map { key: key.into() });
        for index in rest.split('[') {
            if let Ok(index) = index.trim_end_matches(']').parse() {
                path.push(Segment::Seq { index });
            }
        }
    }
    path
}

/// The 1-based line of `text` where the key `field` (`load.stop`, `profile.times[3]`) is
/// written, or for a key left out the line of its section; `None` if neither is there or the
/// text does not parse. Used to locate validation errors in their file.
pub fn line_of_key(text: &str, field: &str) -> Option<usize> {
    let doc = DeTable::parse(text).ok()?;
    let path = key_path(field);
    (1..=path.len())
        .rev()
        .find_map(|n| span_at(doc.get_ref(), &path[..n]))
        .map(|at| line_of(text, at))
}

/// The 1-based line of byte offset `at` in `text`.
fn line_of(text: &str, at: usize) -> usize {
    let at = at.min(text.len());
    text.as_bytes()[..at]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// A TOML syntax error on the key path of the line it points at.
fn syntax_error(text: &str, e: &toml::de::Error) -> InputError {
    let message = e.message().trim().replace('\n', " ");
    let message = if message.starts_with("duplicate key") {
        "is given twice (each section and key may appear only once)".to_string()
    } else {
        message
    };
    let Some(span) = e.span() else {
        return InputError::new("scenario", message);
    };
    let line = line_of(text, span.start);
    InputError::new(path_of_line(text, line), message).at_line(line)
}

/// The key path written on `line` (1-based): a section header's name, or the enclosing
/// section joined with the key before `=`.
fn path_of_line(text: &str, line: usize) -> String {
    let mut section = String::new();
    let mut path = String::new();
    for (i, l) in text.lines().enumerate().take(line) {
        let l = l.trim();
        if let Some(header) = l.strip_prefix('[') {
            let name = header.trim_start_matches('[');
            let name = name.split(']').next().unwrap_or("").trim();
            section = name.to_string();
            path = section.clone();
        } else if i + 1 == line {
            let key = l.split_once('=').map(|(k, _)| k.trim()).unwrap_or("");
            path = match (section.is_empty(), key.is_empty()) {
                (_, true) => section.clone(),
                (true, false) => key.to_string(),
                (false, false) => format!("{section}.{key}"),
            };
        }
    }
    if path.is_empty() {
        "scenario".to_string()
    } else {
        escape(&path)
    }
}

/// Every top-level entry is a known section written as a table.
fn check_sections(text: &str, doc: &DeTable) -> Result<(), InputError> {
    for (key, value) in doc.iter() {
        let name: &str = key.get_ref();
        let line = line_of(text, key.span().start);
        if !SECTIONS.contains(&name) {
            return Err(InputError::new(
                escape(name),
                format!(
                    "unknown section or key (allowed sections: {})",
                    SECTIONS.join(", ")
                ),
            )
            .at_line(line));
        }
        let wrong = match value.get_ref() {
            DeValue::Table(_) => None,
            DeValue::Array(a) if a.iter().all(|v| v.get_ref().is_table()) => Some(format!(
                "must be a table [{name}], not an array of tables [[{name}]]"
            )),
            other => Some(format!(
                "must be a table [{name}] (got {})",
                describe_de(other)
            )),
        };
        if let Some(message) = wrong {
            return Err(InputError::new(name, message).at_line(line));
        }
    }
    Ok(())
}

/// A user's name for a parsed TOML value.
fn describe_de(v: &DeValue) -> String {
    match v {
        DeValue::String(s) => format!("the string {}", quote(s)),
        DeValue::Integer(i) => format!("the number {}", escape(i.as_str())),
        DeValue::Float(f) => format!("the number {}", escape(f.as_str())),
        DeValue::Boolean(b) => format!("{b}"),
        DeValue::Datetime(d) => format!("the date {}", escape(&d.to_string())),
        DeValue::Array(_) => "an array".into(),
        DeValue::Table(_) => "a table".into(),
    }
}

/// A user's name for a TOML value.
fn describe(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("the string {}", quote(s)),
        toml::Value::Integer(i) => format!("the number {i}"),
        toml::Value::Float(f) => format!("the number {f}"),
        toml::Value::Boolean(b) => format!("{b}"),
        toml::Value::Datetime(d) => format!("the date {}", escape(&d.to_string())),
        toml::Value::Array(_) => "an array".into(),
        toml::Value::Table(_) => "a table".into(),
    }
}

/// The value at `path` in `table`, if there is one.
fn value_at<'a>(table: &'a toml::Table, path: &[Segment]) -> Option<&'a toml::Value> {
    let mut segments = path.iter();
    let first = match segments.next()? {
        Segment::Map { key } => table.get(key)?,
        _ => return None,
    };
    segments.try_fold(first, |v, s| match s {
        Segment::Map { key } => v.get(key.as_str()),
        Segment::Seq { index } => v.get(*index),
        _ => Some(v),
    })
}

/// The span (byte range start) of the key or element at `path` in `doc`; for a path that is
/// not there (a missing key), the deepest part that is.
fn span_at(doc: &DeTable, path: &[Segment]) -> Option<usize> {
    let mut at = None;
    let mut table = Some(doc);
    let mut value: Option<&DeValue> = None;
    for s in path {
        match s {
            Segment::Map { key } => {
                let t = table?;
                let (k, v) = t
                    .iter()
                    .find(|(k, _)| k.get_ref().as_ref() == key.as_str())?;
                at = Some(k.span().start);
                value = Some(v.get_ref());
            }
            Segment::Seq { index } => {
                let item = value?.as_array()?.get(*index)?;
                at = Some(item.span().start);
                value = Some(item.get_ref());
            }
            _ => {}
        }
        table = value.and_then(DeValue::as_table);
    }
    at
}

/// The key path of `path` as a user writes it: `profile.times[3]`, keys escaped.
fn path_text(path: &[Segment]) -> String {
    let mut out = String::new();
    for s in path {
        match s {
            Segment::Map { key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(&escape(key));
            }
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            _ => {}
        }
    }
    out
}

/// The text between the first pair of backticks after `prefix`, e.g. the field of
/// "missing field `mass`".
fn backticked<'a>(message: &'a str, prefix: &str) -> Option<&'a str> {
    let rest = message.strip_prefix(prefix)?;
    let rest = rest.strip_prefix('`')?;
    Some(&rest[..rest.find('`')?])
}

/// The allowed names of "…, expected `a`", "… `a` or `b`" or "… one of `a`, `b`, `c`"
/// as `a, b, c` (serde's wordings), or `none`.
fn allowed_names(message: &str) -> String {
    let Some((_, expected)) = message.rsplit_once(", expected ") else {
        return "none".into();
    };
    let names: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// serde's name of an expected type in a user's words.
fn expected_words(expected: &str) -> String {
    let e = expected.trim();
    match e {
        "f64" | "f32" => "a number".into(),
        "u64" | "u32" | "u16" | "u8" | "usize" => "a whole number >= 0".into(),
        "i64" | "i32" | "i16" | "i8" | "isize" => "a whole number".into(),
        "a string" | "a borrowed string" | "string" => "a string".into(),
        "a boolean" | "bool" => "true or false".into(),
        "a sequence" => "an array".into(),
        _ if e.starts_with("struct ") || e.contains("enum ") || e.starts_with("a map") => {
            "a table".into()
        }
        _ => e.into(),
    }
}

/// A deserialization error in a section, on its real key path with a user's wording.
fn schema_error(
    text: &str,
    doc: &DeTable,
    table: &toml::Table,
    e: &serde_path_to_error::Error<toml::de::Error>,
) -> InputError {
    let path: Vec<Segment> = e.path().iter().cloned().collect();
    let message = e.inner().message().trim().replace('\n', " ");
    let line = |p: &[Segment]| span_at(doc, p).map(|s| line_of(text, s));
    let (field_path, message) = if let Some(name) = backticked(&message, "missing field ") {
        let mut p = path.clone();
        p.push(Segment::Map { key: name.into() });
        let section = path_text(&path);
        let inside = if section.is_empty() {
            "the file (as a section [NAME])".to_string()
        } else {
            format!("[{section}]")
        };
        (p, format!("is required in {inside}"))
    } else if let Some(name) = backticked(&message, "unknown field ") {
        // The path already ends in the unknown key; a key escaped in the message is not.
        let mut p = path.clone();
        if !matches!(p.last(), Some(Segment::Map { key }) if key == name) {
            p.push(Segment::Map { key: name.into() });
        }
        let what = if path.is_empty() { "section" } else { "key" };
        (
            p,
            format!("unknown {what} (allowed: {})", allowed_names(&message)),
        )
    } else if let Some(name) = backticked(&message, "unknown variant ") {
        let allowed: Vec<String> = allowed_names(&message)
            .split(", ")
            .map(|n| format!("\"{n}\""))
            .collect();
        (
            path.clone(),
            format!(
                "must be one of {} (got {})",
                allowed.join(", "),
                quote(name)
            ),
        )
    } else if message.starts_with("invalid type") || message.starts_with("invalid value") {
        let expected = message
            .rsplit_once(", expected ")
            .map(|(_, x)| expected_words(x))
            .unwrap_or_else(|| "a different value".into());
        let got = value_at(table, &path)
            .map(describe)
            .unwrap_or_else(|| "another type".into());
        (path.clone(), format!("must be {expected} (got {got})"))
    } else if message.starts_with("invalid length") {
        let expected = message
            .rsplit_once(", expected ")
            .map(|(_, x)| x.to_string())
            .unwrap_or_default();
        (path.clone(), format!("must have {expected}"))
    } else if let Some((key, rest)) = named_message(&message) {
        // A check of the library that already names its key (`profile.jerk_time: ...`).
        (key_path(key), rest.to_string())
    } else {
        (path.clone(), message)
    };
    let field = path_text(&field_path);
    let field = if field.is_empty() {
        "scenario".to_string()
    } else {
        field
    };
    let error = InputError::new(field, message);
    match line(&field_path).or_else(|| line(&path)) {
        Some(l) => error.at_line(l),
        None => error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "[beam]\nlength = 10.0\nelements = 20\nyoungs_modulus = 2.1e11\n\
        density = 7850.0\narea = 0.01\nsecond_moment = 1e-5\n\n[load]\nmass = 70.0\n\
        start = 0.0\nstop = 5.0\n\n[profile]\nkind = \"cycloidal\"\nmove_time = 1.0\n\n\
        [output]\nsensor = \"mid\"\n";

    fn err(text: &str) -> InputError {
        Scenario::from_toml_str(text).expect_err("must be refused")
    }

    /// No Rust type names and no serde jargon in a message.
    fn plain(e: &InputError) {
        let s = e.to_string();
        for word in [
            "f64", "u64", "usize", "struct", "untagged", "variant", "Section", "Spec", "map,",
            "sequence",
        ] {
            assert!(!s.contains(word), "{word:?} in {s:?}");
        }
        assert!(!s.contains('\n') && !s.contains('\r'), "{s:?}");
    }

    #[test]
    fn base_reads() {
        let s = Scenario::from_toml_str(BASE).unwrap();
        assert_eq!(s.load.mass, Some(70.0));
        assert!(s.validate().is_ok());
    }

    #[test]
    fn missing_key_names_its_section() {
        // load.mass may give way to load.axles, so validation (not parsing) asks for one.
        let e = Scenario::from_toml_str(&BASE.replace("mass = 70.0\n", ""))
            .unwrap()
            .validate()
            .unwrap_err();
        assert_eq!(e.field, "load.mass");
        assert_eq!(
            e.message,
            "is required in [load] (kg, in [0, 1e7]), or give load.axles"
        );
        plain(&e);
    }

    #[test]
    fn missing_section_is_named() {
        let e = err(&BASE.replace("[beam]", "[damping]").replace("length = 10.0\nelements = 20\nyoungs_modulus = 2.1e11\ndensity = 7850.0\narea = 0.01\nsecond_moment = 1e-5\n", ""));
        assert_eq!(e.field, "beam", "{e}");
        assert!(e.message.starts_with("is required"), "{e}");
        plain(&e);
    }

    #[test]
    fn duplicate_section_names_it() {
        let e = err(&format!("{BASE}\n[beam]\nlength = 3.0\n"));
        assert_eq!(e.field, "beam", "{e}");
        assert!(e.message.contains("twice"), "{e}");
        assert_eq!(e.line, Some(21));
        plain(&e);
        let e = err(&BASE.replace("mass = 70.0\n", "mass = 70.0\nmass = 71.0\n"));
        assert_eq!(e.field, "load.mass", "{e}");
        assert_eq!(e.line, Some(11));
    }

    #[test]
    fn stray_section_is_named_with_the_allowed_ones() {
        let e = err(&format!("{BASE}\n[extra]\nx = 1\n"));
        assert_eq!(e.field, "extra");
        assert_eq!(
            e.message,
            "unknown section or key (allowed sections: beam, load, profile, damping, solver, output, drive, payload)"
        );
        assert_eq!(e.line, Some(21));
        plain(&e);
    }

    #[test]
    fn unknown_key_lists_the_allowed_keys() {
        let e = err(&BASE.replace("mass = 70.0", "mas = 70.0\nmass = 70.0"));
        assert_eq!(e.field, "load.mas");
        assert!(
            e.message
                .starts_with("unknown key (allowed: mass, axles, start, stop, gravity, model"),
            "{e}"
        );
        assert_eq!(e.line, Some(10));
        plain(&e);
    }

    /// serde words a list of one, two or more names differently; all read the same.
    #[test]
    fn allowed_lists_of_any_length() {
        let e = err(&BASE.replace("[output]", "[damping]\nx = 1\n[output]"));
        assert_eq!(e.field, "damping.x");
        assert_eq!(
            e.message,
            "unknown key (allowed: mass_coefficient, stiffness_coefficient, ratio, frequencies)"
        );
        let e = err(&BASE.replace("[load]", "point_masses = [{ x = 0.0, mas = 1.0 }]\n[load]"));
        assert_eq!(e.field, "beam.point_masses[0].mas");
        assert_eq!(e.message, "unknown key (allowed: x, mass)");
        let e = err(&BASE.replace("sensor = \"mid\"", "sensor = \"mid\"\nx = 1"));
        assert_eq!(e.message, "unknown key (allowed: sensor)");
        assert_eq!(
            allowed_names("unknown field `x`, there are no fields"),
            "none"
        );
    }

    #[test]
    fn array_of_tables_is_refused_by_name() {
        for section in ["beam", "load"] {
            let e = err(&BASE.replace(&format!("[{section}]"), &format!("[[{section}]]")));
            assert_eq!(e.field, section);
            assert_eq!(
                e.message,
                format!("must be a table [{section}], not an array of tables [[{section}]]")
            );
            plain(&e);
        }
        let e = err(&format!("beam = 3\n{}", BASE.replace("[beam]", "[beam2]")));
        assert_eq!(e.field, "beam");
        assert_eq!(e.message, "must be a table [beam] (got the number 3)");
    }

    #[test]
    fn sensor_of_the_wrong_type_says_what_is_allowed() {
        let e = err(&BASE.replace("sensor = \"mid\"", "sensor = [\"mid\", 4.0]"));
        assert_eq!(e.field, "output.sensor");
        assert_eq!(
            e.message,
            "must be \"mid\", \"stop\" or a position in m (got an array)"
        );
        assert_eq!(e.line, Some(19));
        plain(&e);
        let s = Scenario::from_toml_str(&BASE.replace("\"mid\"", "4")).unwrap();
        assert_eq!(
            s.output.sensor,
            Some(super::super::SensorSpec::Position(4.0))
        );
    }

    #[test]
    fn wrong_types_in_plain_words() {
        let e = err(&BASE.replace("length = 10.0", "length = \"ten\""));
        assert_eq!(e.field, "beam.length");
        assert_eq!(e.message, "must be a number (got the string \"ten\")");
        assert_eq!(e.line, Some(2));
        plain(&e);
        let e = err(&BASE.replace("elements = 20", "elements = 2.5"));
        assert_eq!(e.field, "beam.elements");
        assert_eq!(
            e.message,
            "must be a whole number >= 0 (got the number 2.5)"
        );
        plain(&e);
        let e = err(&BASE.replace("elements = 20", "elements = -3"));
        assert_eq!(e.message, "must be a whole number >= 0 (got the number -3)");
        let e = err(&BASE.replace("[load]", "[load.gravity]\n[load]"));
        plain(&e);
        let e = err(&BASE.replace("kind = \"cycloidal\"", "kind = 3"));
        assert_eq!(e.field, "profile.kind");
        assert_eq!(e.message, "must be a string (got the number 3)");
    }

    #[test]
    fn syntax_errors_name_line_and_key() {
        let e = err(&BASE.replace("area = 0.01", "area = 0.01.0"));
        assert_eq!(e.field, "beam.area", "{e}");
        assert_eq!(e.line, Some(6));
        plain(&e);
    }

    #[test]
    fn echoed_text_is_escaped_and_truncated() {
        let long = "x".repeat(1_000_000);
        let e = err(&BASE.replace("length = 10.0", &format!("length = \"{long}\"")));
        let s = e.to_string();
        assert!(s.len() < 200, "{} bytes", s.len());
        assert!(s.contains("…\" (1000000 characters)"), "{s}");
        let e = err(&BASE.replace("mass = 70.0", "\"ma\\rss\\u2028\" = 70.0"));
        assert_eq!(e.field, "load.ma\\rss\\u{2028}", "{e}");
        plain(&e);
    }

    #[test]
    fn oversized_text_is_refused_unparsed() {
        let big = " ".repeat(MAX_SCENARIO_BYTES as usize + 1);
        let e = err(&big);
        assert_eq!(e.field, "scenario");
        assert!(e.message.contains("16 MiB"), "{e}");
    }

    /// `load.start` and `load.stop` default to a table's first and last positions; other
    /// kinds still require them.
    #[test]
    fn table_profiles_default_the_travel_to_the_table() {
        let table = BASE.replace("start = 0.0\nstop = 5.0\n", "").replace(
            "kind = \"cycloidal\"\nmove_time = 1.0",
            "kind = \"table\"\ntimes = [0.0, 0.5, 1.0, 1.5]\npositions = [1.0, 2.0, 3.0, 4.5]",
        );
        let m = Scenario::from_toml_str(&table).unwrap().validate().unwrap();
        assert_eq!((m.load().start, m.load().stop), (1.0, 4.5));
        let e = Scenario::from_toml_str(&BASE.replace("start = 0.0\n", ""))
            .unwrap()
            .validate()
            .unwrap_err();
        assert_eq!(e.field, "load.start");
        assert!(e.message.starts_with("is required"), "{e}");
    }

    /// A 50 MB sensor name is echoed as 80 characters, on one line.
    #[test]
    fn a_huge_sensor_name_is_echoed_short() {
        let long = format!("mid\u{2028}{}", "y".repeat(50_000_000));
        let mut scenario = Scenario::from_toml_str(BASE).unwrap();
        scenario.output.sensor = Some(super::super::SensorSpec::Named(long));
        let e = scenario.validate().unwrap_err();
        assert_eq!(e.field, "output.sensor");
        let s = e.to_string();
        assert!(s.len() < 300, "{} bytes", s.len());
        assert!(s.contains("\"mid\\u{2028}yyy"), "{s}");
        assert!(s.ends_with("…\" (50000004 characters))"), "{s}");
    }

    /// Every one-line edit of the base file (a line dropped, doubled, or its value replaced
    /// by a string, an array or a table) is read or refused with one plain line naming a key.
    #[test]
    fn every_line_edit_gets_a_plain_one_line_answer() {
        let lines: Vec<String> = BASE.lines().map(String::from).collect();
        let mut refused = 0;
        for k in 0..lines.len() {
            let mut edits = vec![
                [&lines[..k], &lines[k + 1..]].concat(),
                [&lines[..=k], &lines[k..]].concat(),
            ];
            if let Some((key, _)) = lines[k].split_once('=') {
                for v in ["\"x\"", "[1, \"a\"]", "{ a = 1 }", "true"] {
                    let edited = [format!("{key}= {v}")];
                    edits.push([&lines[..k], &edited[..], &lines[k + 1..]].concat());
                }
            }
            for edit in edits {
                let text = edit.join("\n");
                if let Err(e) = Scenario::from_toml_str(&text) {
                    refused += 1;
                    plain(&e);
                    assert!(!e.field.is_empty() && e.line.is_some(), "{e:?}\n{text}");
                }
            }
        }
        assert!(refused > 50, "{refused}");
    }

    #[test]
    fn validation_errors_can_be_located() {
        assert_eq!(line_of_key(BASE, "load.stop"), Some(12));
        assert_eq!(line_of_key(BASE, "load.gravity"), Some(9), "the section");
        assert_eq!(line_of_key(BASE, "solver.scheme"), None);
        let table = BASE.replace("move_time = 1.0", "times = [0.0,\n 1.0, 2.0]");
        assert_eq!(line_of_key(&table, "profile.times[2]"), Some(17));
        assert_eq!(line_of_key("[beam", "beam.length"), None);
    }

    /// A key another kind uses is refused while reading, on its own key and line.
    #[test]
    fn keys_refused_by_the_profile_kind_keep_their_key() {
        let e = err(&BASE.replace("move_time = 1.0", "move_time = 1.0\njerk_time = 0.1"));
        assert_eq!(e.field, "profile.jerk_time", "{e}");
        assert_eq!(e.line, Some(17), "{e}");
        plain(&e);
    }

    #[cfg(unix)]
    #[test]
    fn read_limited_stops_at_the_limit_on_endless_input() {
        let e = read_limited(Path::new("/dev/zero"), 1024).unwrap_err();
        assert!(e.to_string().contains("limit of 1024 bytes"), "{e}");
    }
}
