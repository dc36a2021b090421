//! The TOML form of one `[[moves]]` entry: `to`, `dwell` and the flat profile keys of
//! `[profile]` side by side. Reading hands the profile keys to the `[profile]` reader (so
//! every kind refuses the keys it does not use, in the same words) and names a problem
//! `moves.KEY`; [`crate::scenario::Scenario::from_toml_str`] turns that into the entry's
//! path, `moves[1].KEY`.

use serde::{Deserialize, Serialize};

use super::{MoveSection, ProfileSection};
use crate::error::InputError;
use crate::profile::spec::ProfileTable;

/// `to`, `dwell` and every other key of the entry, as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct MoveTable {
    to: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dwell: Option<f64>,
    #[serde(flatten)]
    rest: toml::Table,
}

/// The field of a `[profile]` message (`profile.max_jerk`) as a move's (`moves.max_jerk`).
fn in_move(e: InputError) -> InputError {
    let field = match e.field.strip_prefix("profile.") {
        Some(key) => format!("moves.{key}"),
        None => e.field,
    };
    InputError::new(field, e.message)
}

impl TryFrom<MoveTable> for MoveSection {
    type Error = InputError;

    fn try_from(t: MoveTable) -> Result<Self, InputError> {
        for key in ["residual_time", "residual_step"] {
            if t.rest.contains_key(key) {
                return Err(InputError::new(
                    format!("moves.{key}"),
                    "is not used in a move (the last move's dwell is the residual time); remove it",
                ));
            }
        }
        let table: ProfileTable =
            serde_path_to_error::deserialize(toml::Value::Table(t.rest)).map_err(|e| {
                let key = e.path().to_string();
                let message = e.inner().message().trim().replace('\n', " ");
                if message.starts_with("missing field `kind`") {
                    InputError::new(
                        "moves.kind",
                        "is required in each move (\"trapezoidal\", \"s-curve\", \"cycloidal\", \"shaped\" or \"limits\")",
                    )
                } else if let Some(name) = message
                    .strip_prefix("unknown field `")
                    .and_then(|r| r.split('`').next())
                {
                    InputError::new(
                        format!("moves.{name}"),
                        "unknown key (a move takes to, dwell and the keys of its profile kind)",
                    )
                } else {
                    InputError::new(format!("moves.{key}"), message)
                }
            })?;
        let spec = ProfileSection::try_from(table).map_err(in_move)?.spec;
        Ok(MoveSection {
            to: t.to,
            dwell: t.dwell,
            spec,
        })
    }
}

impl From<MoveSection> for MoveTable {
    fn from(m: MoveSection) -> Self {
        let table = ProfileTable::from(m.spec);
        let rest = match toml::Value::try_from(table) {
            Ok(toml::Value::Table(t)) => t,
            _ => toml::Table::new(),
        };
        MoveTable {
            to: m.to,
            dwell: m.dwell,
            rest,
        }
    }
}
