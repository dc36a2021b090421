//! `moving-mass reproduce`.

use std::path::Path;

use crate::CliError;

/// Runs `reproduce`.
pub fn run(_out: &Path, _quiet: bool) -> Result<(), CliError> {
    Err(CliError::Input("reproduce: not yet".into()))
}
