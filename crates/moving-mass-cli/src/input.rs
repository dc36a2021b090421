//! Scenarios for the commands: a file or a built-in example, read and validated by the
//! library ([`Scenario::from_toml_str`], [`moving_mass::profile::table::resolve_file`],
//! [`Scenario::validate`]); this module only turns their errors into one line.

use std::path::{Path, PathBuf};

use moving_mass::error::escape;
use moving_mass::model::Model;
use moving_mass::profile::table;
use moving_mass::scenario::{MAX_SCENARIO_BYTES, Scenario, examples, line_of_key, read_limited};

use crate::CliError;

/// The TOML text of a built-in example.
pub fn example_text(name: &str) -> Result<&'static str, CliError> {
    examples::example_text(name).map_err(|e| CliError::Input(format!("--example: {}", e.message)))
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
                name: format!("example {}", escape(n)),
                text: example_text(n)?.to_string(),
                dir: PathBuf::from("."),
            }),
            (Some(p), None) => {
                let name = escape(&p.display().to_string());
                let bytes = read_limited(p, MAX_SCENARIO_BYTES).map_err(|e| {
                    CliError::Input(format!("{name}: cannot read the scenario file: {e}"))
                })?;
                let text = String::from_utf8(bytes).map_err(|e| {
                    CliError::Input(format!(
                        "{name}: the scenario file is not UTF-8 text (byte {} is not valid)",
                        e.utf8_error().valid_up_to()
                    ))
                })?;
                let dir = p
                    .parent()
                    .map(Path::to_path_buf)
                    .unwrap_or_else(|| PathBuf::from("."));
                Ok(Self { name, text, dir })
            }
        }
    }
}

/// Reads the table profile's CSV file, if the scenario names one, into `times`/`positions`.
pub fn resolve_table_file(scenario: &mut Scenario, dir: &Path) -> Result<(), CliError> {
    table::resolve_file(scenario, dir).map_err(|e| CliError::Input(e.to_string()))
}

/// Parses a scenario (not yet validated); errors name the key path and line.
pub fn parse(source: &Source) -> Result<Scenario, CliError> {
    Scenario::from_toml_str(&source.text).map_err(|e| CliError::Input(e.located(&source.name)))
}

/// Loads and validates a scenario.
pub fn load(source: &Source) -> Result<(Scenario, Model), CliError> {
    let mut scenario = parse(source)?;
    resolve_table_file(&mut scenario, &source.dir)?;
    let model = scenario.validate().map_err(|mut e| {
        e.line = line_of_key(&source.text, &e.field);
        CliError::Input(e.located(&source.name))
    })?;
    Ok((scenario, model))
}
