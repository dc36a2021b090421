//! The web page and JSON API of `moving-mass serve`: thin HTTP handlers (axum on tokio) over
//! the `moving-mass` library, which does all the work.
//!
//! Endpoints ([`ROUTES`], described by `GET /api/openapi.json`, the file `openapi.json` of
//! this crate, which a test keeps in step with the routes):
//! - `POST /api/simulate`: a scenario (a JSON object with the TOML file's sections and keys,
//!   or `{"toml": "…"}`) → `summary` (the keys of `summary.json`), `timeseries` (the columns
//!   of `timeseries.csv`), the scenario back as JSON and as TOML ([`api`]).
//! - `POST /api/modal`: frequencies against the mass position (`modal --json`).
//! - `POST /api/sweep`: a small parameter study (`sweep`'s `results.csv` as columns).
//! - `POST /api/tune` → a job id; `GET /api/jobs/{id}` gives its progress and result,
//!   `DELETE /api/jobs/{id}` cancels it ([`jobs`]).
//! - `GET /api/examples`, `GET /api/examples/{name}`: the built-in scenarios.
//! - `GET /`: the page, and its scripts, styles and the vendored uPlot under `/assets/`
//!   ([`assets`]), compiled into the binary.
//!
//! Limits ([`Config`]): a body cap (413), a work cap on the interactive endpoints (400 on the
//! field that makes the run too long), a bounded number of computations at once (the others
//! wait), a bounded number of running tune jobs (429), each cancelled past a time limit.
//! Every computation runs on tokio's blocking pool; a panic in one answers 500 and the server
//! lives on (the catch-panic layer covers the handlers themselves). Errors are
//! `{"field", "message", "line"}` ([`error`]).
#![deny(missing_docs)]

pub mod api;
pub mod assets;
pub mod error;
pub mod input;
pub mod jobs;

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::routing::{get, post};

/// Every route of the server: (method, path), paths in axum's `{param}` syntax. The OpenAPI
/// document lists exactly these (checked by a test).
pub const ROUTES: &[(&str, &str)] = &[
    ("GET", "/"),
    ("GET", "/assets/{file}"),
    ("POST", "/api/simulate"),
    ("POST", "/api/modal"),
    ("POST", "/api/sweep"),
    ("POST", "/api/tune"),
    ("GET", "/api/jobs/{id}"),
    ("DELETE", "/api/jobs/{id}"),
    ("GET", "/api/examples"),
    ("GET", "/api/examples/{name}"),
    ("GET", "/api/openapi.json"),
];

/// The OpenAPI 3 document of the API.
pub const OPENAPI: &str = include_str!("../openapi.json");

/// The server's limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Largest request body, bytes (413 above).
    pub body_limit: usize,
    /// Computations (simulate, modal, sweep) run at once; further requests wait.
    pub compute_slots: usize,
    /// Tune jobs running at once; a further `POST /api/tune` gets 429.
    pub max_jobs: usize,
    /// A tune job still running after this long is cancelled.
    pub job_time_limit: Duration,
    /// Finished jobs kept for `GET /api/jobs/{id}` (the oldest are forgotten first).
    pub kept_jobs: usize,
    /// Largest work of one `simulate`, or of all points of a `sweep`: time steps × elements.
    pub max_work: f64,
    /// Most points of one sweep.
    pub max_sweep_points: usize,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            body_limit: 2 * 1024 * 1024,
            compute_slots: 4,
            max_jobs: 2,
            job_time_limit: Duration::from_secs(300),
            kept_jobs: 64,
            max_work: 2e8,
            max_sweep_points: 201,
        }
    }
}

/// The shared state of the handlers.
#[derive(Clone)]
pub struct AppState {
    /// The limits.
    pub config: Arc<Config>,
    /// Permits for computations.
    pub compute: Arc<tokio::sync::Semaphore>,
    /// The tune jobs.
    pub jobs: Arc<jobs::Jobs>,
}

impl AppState {
    /// Fresh state for `config`.
    pub fn new(config: Config) -> Self {
        Self {
            compute: Arc::new(tokio::sync::Semaphore::new(config.compute_slots.max(1))),
            jobs: Arc::new(jobs::Jobs::default()),
            config: Arc::new(config),
        }
    }
}

/// The router: every route of [`ROUTES`], the body cap and the catch-panic layer.
pub fn router(config: Config) -> Router {
    let limit = config.body_limit;
    Router::new()
        .route("/", get(assets::index))
        .route("/assets/{file}", get(assets::file))
        .route("/api/simulate", post(api::simulate))
        .route("/api/modal", post(api::modal))
        .route("/api/sweep", post(api::sweep))
        .route("/api/tune", post(jobs::start))
        .route("/api/jobs/{id}", get(jobs::status).delete(jobs::cancel))
        .route("/api/examples", get(api::examples))
        .route("/api/examples/{name}", get(api::example))
        .route("/api/openapi.json", get(api::openapi))
        .fallback(api::not_found)
        .with_state(AppState::new(config))
        .layer(axum::extract::DefaultBodyLimit::max(limit))
        .layer(tower_http::limit::RequestBodyLimitLayer::new(limit))
        .layer(tower_http::catch_panic::CatchPanicLayer::custom(
            api::panicked,
        ))
}

/// Whether `addr` is a loopback address (127.0.0.0/8 or ::1): anything else serves the page to
/// other machines.
pub fn is_loopback(addr: &SocketAddr) -> bool {
    addr.ip().is_loopback()
}

/// A server running on its own thread.
pub struct Running {
    /// The bound address (the real port when port 0 was asked for).
    pub addr: SocketAddr,
    thread: std::thread::JoinHandle<std::io::Result<()>>,
}

impl Running {
    /// Blocks until the server stops (it stops only on an I/O error).
    pub fn wait(self) -> std::io::Result<()> {
        self.thread
            .join()
            .unwrap_or_else(|_| Err(std::io::Error::other("the server thread panicked")))
    }
}

/// Binds `host:port` (port 0: any free port) and serves on a new thread with a small tokio
/// runtime; returns once the socket is bound, so the address can be printed or connected to.
///
/// # Errors
/// The host cannot be resolved or the address cannot be bound.
pub fn start(host: &str, port: u16, config: Config) -> std::io::Result<Running> {
    let listener = std::net::TcpListener::bind((host, port))?;
    listener.set_nonblocking(true)?;
    let addr = listener.local_addr()?;
    let thread = std::thread::Builder::new()
        .name("moving-mass-server".into())
        .spawn(move || {
            let runtime = tokio::runtime::Builder::new_multi_thread()
                .worker_threads(2)
                .enable_io()
                .enable_time()
                .build()?;
            runtime.block_on(async move {
                let listener = tokio::net::TcpListener::from_std(listener)?;
                axum::serve(listener, router(config)).await
            })
        })?;
    Ok(Running { addr, thread })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_is_127_and_the_ipv6_one() {
        for (addr, want) in [
            ("127.0.0.1:80", true),
            ("127.3.4.5:80", true),
            ("[::1]:80", true),
            ("0.0.0.0:80", false),
            ("[::]:80", false),
            ("192.168.1.2:80", false),
        ] {
            assert_eq!(is_loopback(&addr.parse().unwrap()), want, "{addr}");
        }
    }
}
