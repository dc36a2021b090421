//! Reading scenarios: files and built-in examples, TOML errors turned into one line that names
//! the key, and validation into a library [`Model`].

use std::path::{Path, PathBuf};

use moving_mass::model::Model;
use moving_mass::profile::ProfileSpec;
use moving_mass::scenario::Scenario;

use crate::CliError;

/// Built-in scenarios: (name, description, TOML text).
pub const EXAMPLES: &[(&str, &str, &str)] = &[
    (
        "example1",
        "the paper's verification case: L = 10 m, m = 70 kg, constant speed over 3 s, nodal, n_fe = 200",
        include_str!("../../../scenarios/example1.toml"),
    ),
    (
        "table2-unshaped",
        "Table 2, q_p = [10, 0, 10], q_v = [3, 0, 0, 2]: the unshaped move, nodal, n_fe = 200",
        include_str!("../../../scenarios/table2-unshaped.toml"),
    ),
    (
        "table2-shaped",
        "Table 2, q_v = [3, 0.5, 0.5, 2]: the shaped move, nodal, n_fe = 200",
        include_str!("../../../scenarios/table2-shaped.toml"),
    ),
    (
        "midspan-stop",
        "L = 10 m, stop at mid-span, t_m = 3 s, t_a = t_d = 0.3 s: continuous moving-mass model",
        include_str!("../../../scenarios/midspan-stop.toml"),
    ),
];

/// The TOML text of a built-in example.
pub fn example_text(name: &str) -> Result<&'static str, CliError> {
    EXAMPLES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, t)| *t)
        .ok_or_else(|| {
            let names: Vec<_> = EXAMPLES.iter().map(|(n, _, _)| *n).collect();
            CliError::Input(format!(
                "--example: unknown example \"{name}\" (one of: {})",
                names.join(", ")
            ))
        })
}

/// Where a scenario came from.
#[derive(Clone, Debug)]
pub struct Source {
    /// Display name: a path or `example NAME`.
    pub name: String,
    /// The TOML text.
    pub text: String,
    /// Directory that relative paths inside the scenario are resolved against.
    pub dir: PathBuf,
}

impl Source {
    /// From exactly one of a file or an example name.
    pub fn from_args(file: Option<&Path>, example: Option<&str>) -> Result<Self, CliError> {
        match (file, example) {
            (Some(_), Some(_)) => Err(CliError::Input(
                "give either FILE or --example, not both".into(),
            )),
            (None, None) => Err(CliError::Input(
                "give a scenario FILE or --example NAME (see `moving-mass example`)".into(),
            )),
            (None, Some(n)) => Ok(Self {
                name: format!("example {n}"),
                text: example_text(n)?.to_string(),
                dir: PathBuf::from("."),
            }),
            (Some(p), None) => {
                let text = std::fs::read_to_string(p).map_err(|e| {
                    CliError::Input(format!(
                        "{}: cannot read the scenario file: {e}",
                        p.display()
                    ))
                })?;
                let dir = p
                    .parent()
                    .map(Path::to_path_buf)
                    .unwrap_or_else(|| PathBuf::from("."));
                Ok(Self {
                    name: p.display().to_string(),
                    text,
                    dir,
                })
            }
        }
    }
}

/// Reads the table profile's CSV file, if the scenario names one, into `times`/`positions`.
pub fn resolve_table_file(scenario: &mut Scenario, dir: &Path) -> Result<(), CliError> {
    let ProfileSpec::Table {
        times,
        positions,
        file,
        ..
    } = &mut scenario.profile.spec
    else {
        return Ok(());
    };
    let Some(file) = file.take() else {
        return Ok(());
    };
    if times.is_some() || positions.is_some() {
        return Err(CliError::Input(
            "profile.file: give either file or times/positions, not both".into(),
        ));
    }
    let path = dir.join(&file);
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(&path)
        .map_err(|e| {
            CliError::Input(format!("profile.file: cannot read {}: {e}", path.display()))
        })?;
    let (mut t, mut x) = (Vec::new(), Vec::new());
    for (i, rec) in rdr.records().enumerate() {
        let rec =
            rec.map_err(|e| CliError::Input(format!("profile.file: {}: {e}", path.display())))?;
        let num = |k: usize| -> Result<f64, CliError> {
            rec.get(k)
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or_else(|| {
                    CliError::Input(format!(
                        "profile.file: {} row {}: expected two numbers `time_s, position_m`",
                        path.display(),
                        i + 2
                    ))
                })
        };
        t.push(num(0)?);
        x.push(num(1)?);
    }
    *times = Some(t);
    *positions = Some(x);
    Ok(())
}

/// Parses a scenario (not yet validated).
pub fn parse(source: &Source) -> Result<Scenario, CliError> {
    toml::from_str(&source.text).map_err(|e| toml_error(&source.name, &source.text, &e))
}

/// Loads and validates a scenario.
pub fn load(source: &Source) -> Result<(Scenario, Model), CliError> {
    let mut scenario = parse(source)?;
    resolve_table_file(&mut scenario, &source.dir)?;
    let model = validate(&scenario)?;
    Ok((scenario, model))
}

/// Validates a scenario into a model, as a CLI input error.
pub fn validate(scenario: &Scenario) -> Result<Model, CliError> {
    scenario
        .validate()
        .map_err(|e| CliError::Input(e.to_string()))
}

/// One line naming the scenario key behind a TOML error.
pub fn toml_error(name: &str, text: &str, e: &toml::de::Error) -> CliError {
    let msg = e.message().replace('\n', " ");
    let Some(span) = e.span() else {
        return CliError::Input(format!("{name}: {msg}"));
    };
    let before = &text[..span.start.min(text.len())];
    let line_no = before.matches('\n').count() + 1;
    let mut section = String::new();
    for line in before.lines() {
        let l = line.trim();
        if l.starts_with('[') && l.ends_with(']') {
            section = l.trim_matches(|c| c == '[' || c == ']').trim().to_string();
        }
    }
    // A message that already names its key path (`profile.jerk_time: ...`, from the library's
    // checks while reading a section) is kept as it is.
    let named = msg
        .split_once(": ")
        .is_some_and(|(k, _)| k.contains('.') && !k.contains(char::is_whitespace));
    if named {
        return CliError::Input(format!("{name}:{line_no}: {msg}"));
    }
    let line = text.lines().nth(line_no - 1).unwrap_or("");
    let key = if let Some(k) = msg
        .strip_prefix("unknown field `")
        .and_then(|r| r.split('`').next())
    {
        Some(k.to_string())
    } else {
        line.split_once('=')
            .map(|(k, _)| k.trim().to_string())
            .filter(|k| !k.is_empty() && !k.starts_with('['))
    };
    let field = match (section.is_empty(), key) {
        (false, Some(k)) => format!("{section}.{k}"),
        (true, Some(k)) => k,
        (false, None) => section,
        (true, None) => String::new(),
    };
    let msg = msg.replace("unknown field", "unknown key");
    if field.is_empty() {
        CliError::Input(format!("{name}:{line_no}: {msg}"))
    } else {
        CliError::Input(format!("{name}:{line_no}: {field}: {msg}"))
    }
}
