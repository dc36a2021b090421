//! `moving-mass serve`: the web page and JSON API of the `moving-mass-server` crate, on
//! loopback unless another host is asked for.

use std::io::Write;

use moving_mass_server::{Config, is_loopback, start};

use crate::CliError;

/// Runs `serve` until the process is stopped.
pub fn run(host: &str, port: u16) -> Result<(), CliError> {
    let running = start(host, port, Config::default()).map_err(|e| {
        CliError::Input(format!(
            "--host/--port: cannot listen on {}:{port} ({e})",
            moving_mass::error::escape(host)
        ))
    })?;
    if !is_loopback(&running.addr) {
        eprintln!(
            "warning: listening on {}, reachable from other machines: anyone who can connect may run simulations",
            running.addr
        );
    }
    println!(
        "moving-mass serve: http://{}/ (the page and the JSON API, /api/openapi.json; Ctrl-C stops)",
        running.addr
    );
    std::io::stdout()
        .flush()
        .map_err(|e| CliError::Other(e.into()))?;
    running.wait().map_err(|e| CliError::Other(e.into()))
}
