//! Tune jobs: `POST /api/tune` starts [`moving_mass::design::tune_cancellable`] on the
//! blocking pool and answers its id at once; `GET /api/jobs/{id}` reports the stage, the
//! simulations run so far and, once done, the report (the structure of `tune.json`) with
//! `recommended_toml`; `DELETE /api/jobs/{id}` cancels it.
//!
//! At most [`crate::Config::max_jobs`] run at once (429 beyond). A job still running after
//! [`crate::Config::job_time_limit`] is cancelled: the progress callback sets the library's
//! cancel flag, which the library checks before each simulation. Finished jobs are kept for
//! [`crate::Config::kept_jobs`] newer ones.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use axum::Json;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use moving_mass::design::{self, Event, Options, Report};
use serde_json::{Value, json};

use crate::AppState;
use crate::api::{Answer, body_json, toml_text};
use crate::error::ApiError;
use crate::input::{self, only, optional};

/// Where a job is.
#[derive(Clone, Debug)]
enum Outcome {
    Running,
    Done(Box<Report>, Option<String>),
    Failed(ApiError),
    Cancelled(String),
}

/// One job's shared state.
struct Job {
    started: Instant,
    stage: Mutex<&'static str>,
    simulations: AtomicUsize,
    cancel: AtomicBool,
    /// Why the cancel flag was set.
    reason: Mutex<Option<String>>,
    outcome: Mutex<Outcome>,
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

impl Job {
    fn stop(&self, reason: String) {
        lock(&self.reason).get_or_insert(reason);
        self.cancel.store(true, Ordering::Relaxed);
    }

    fn report(&self, id: u64) -> Value {
        let mut out = json!({
            "id": id.to_string(),
            "stage": *lock(&self.stage),
            "simulations": self.simulations.load(Ordering::Relaxed),
            "elapsed_s": self.started.elapsed().as_secs_f64(),
        });
        let (status, extra) = match &*lock(&self.outcome) {
            Outcome::Running => ("running", json!({})),
            Outcome::Done(r, toml) => (
                "done",
                json!({ "result": serde_json::to_value(r).unwrap_or(Value::Null), "recommended_toml": toml }),
            ),
            Outcome::Failed(e) => ("failed", json!({ "error": e })),
            Outcome::Cancelled(why) => ("cancelled", json!({ "reason": why })),
        };
        out["status"] = json!(status);
        if let (Some(o), Value::Object(e)) = (out.as_object_mut(), extra) {
            o.extend(e);
        }
        out
    }
}

/// The registry of jobs.
#[derive(Default)]
pub struct Jobs {
    next: AtomicUsize,
    running: AtomicUsize,
    all: Mutex<BTreeMap<u64, Arc<Job>>>,
}

impl Jobs {
    fn get(&self, id: &str) -> Result<Arc<Job>, ApiError> {
        id.parse::<u64>()
            .ok()
            .and_then(|n| lock(&self.all).get(&n).cloned())
            .ok_or_else(|| ApiError::not_found(format!("no job {}", moving_mass::error::quote(id))))
    }

    /// Forgets the oldest finished jobs beyond `keep`.
    fn prune(&self, keep: usize) {
        let mut all = lock(&self.all);
        let finished: Vec<u64> = all
            .iter()
            .filter(|(_, j)| !matches!(*lock(&j.outcome), Outcome::Running))
            .map(|(&id, _)| id)
            .collect();
        for id in finished.iter().take(finished.len().saturating_sub(keep)) {
            all.remove(id);
        }
    }
}

/// `POST /api/tune`: `{"scenario", "options"}` (the fields of the library's
/// `design::Options`, each optional: `kinds`, `move_time`, `payload_range`, `max_residual`, …)
/// → 202 `{"id"}`. The scenario and options are checked first (400).
pub async fn start(
    State(state): State<AppState>,
    body: Result<Bytes, BytesRejection>,
) -> Result<(StatusCode, Json<Value>), ApiError> {
    let body = body_json(body)?;
    only(&body, &["scenario", "options"])?;
    let parsed = input::scenario_of(&body)?;
    let opts: Options =
        optional(&body, "options", "an object of tune options")?.unwrap_or_default();
    opts.check()?;
    // Each of the run's simulations is held to the work cap of one simulate, so the time
    // limit (checked between simulations) can stop it.
    crate::api::check_work(&parsed.model()?, 1, state.config.max_work)?;
    let jobs = state.jobs.clone();
    let max = state.config.max_jobs;
    if jobs.running.fetch_add(1, Ordering::SeqCst) >= max {
        jobs.running.fetch_sub(1, Ordering::SeqCst);
        return Err(ApiError::status(
            StatusCode::TOO_MANY_REQUESTS,
            format!("{max} tune job(s) are running, the most at once; try again when one finishes"),
        ));
    }
    jobs.prune(state.config.kept_jobs);
    let id = jobs.next.fetch_add(1, Ordering::SeqCst) as u64 + 1;
    let job = Arc::new(Job {
        started: Instant::now(),
        stage: Mutex::new("starting"),
        simulations: AtomicUsize::new(0),
        cancel: AtomicBool::new(false),
        reason: Mutex::new(None),
        outcome: Mutex::new(Outcome::Running),
    });
    lock(&jobs.all).insert(id, job.clone());
    let limit = state.config.job_time_limit;
    let worker = job.clone();
    let run = move || {
        let observer = |e: Event| {
            match e {
                Event::Stage(s) => *lock(&worker.stage) = s,
                Event::Simulated(n) => worker.simulations.store(n, Ordering::Relaxed),
            }
            if worker.started.elapsed() > limit {
                worker.stop(format!(
                    "the time limit of {} s was reached",
                    limit.as_secs_f64()
                ));
            }
        };
        match design::tune_cancellable(&parsed.scenario, &opts, &observer, &worker.cancel) {
            Ok(Some(report)) => {
                let recommended = report
                    .recommended
                    .map(|i| recommended_toml(&report, i))
                    .transpose();
                match recommended {
                    Ok(t) => Outcome::Done(Box::new(report), t),
                    Err(e) => Outcome::Failed(e),
                }
            }
            Ok(None) => Outcome::Cancelled(
                lock(&worker.reason)
                    .clone()
                    .unwrap_or_else(|| "cancelled".into()),
            ),
            Err(e) => Outcome::Failed(e.into()),
        }
    };
    tokio::spawn(async move {
        let outcome = tokio::task::spawn_blocking(run).await.unwrap_or_else(|_| {
            Outcome::Failed(ApiError::status(
                StatusCode::INTERNAL_SERVER_ERROR,
                "the tune run panicked (a bug: please report the request); the server goes on",
            ))
        });
        *lock(&job.outcome) = outcome;
        jobs.running.fetch_sub(1, Ordering::SeqCst);
    });
    Ok((StatusCode::ACCEPTED, Json(json!({ "id": id.to_string() }))))
}

/// The recommended row's scenario as a scenario file, with a comment naming the design.
fn recommended_toml(report: &Report, i: usize) -> Result<String, ApiError> {
    let row = &report.rows[i];
    Ok(format!(
        "# moving-mass serve: the recommended profile, {} ({}), t_m = {} s.\n\
         # `moving-mass simulate` on this file reproduces it.\n\n{}",
        row.label,
        row.design.describe(),
        row.move_time_s,
        toml_text(&row.scenario)?
    ))
}

/// `GET /api/jobs/{id}`: `{"id", "status" (running, done, failed, cancelled), "stage",
/// "simulations", "elapsed_s"}`, and `result` + `recommended_toml` once done, `error` when
/// failed, `reason` when cancelled.
pub async fn status(State(state): State<AppState>, Path(id): Path<String>) -> Answer {
    let n = id.parse::<u64>().unwrap_or(0);
    Ok(Json(state.jobs.get(&id)?.report(n)))
}

/// `DELETE /api/jobs/{id}`: asks a running job to stop (it is `cancelled` once the current
/// simulations finish); answers the job's state.
pub async fn cancel(State(state): State<AppState>, Path(id): Path<String>) -> Answer {
    let job = state.jobs.get(&id)?;
    if matches!(*lock(&job.outcome), Outcome::Running) {
        job.stop("cancelled by request".into());
    }
    Ok(Json(job.report(id.parse().unwrap_or(0))))
}
