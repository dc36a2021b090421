//! The synchronous endpoints: simulate, modal, sweep and the examples. Each handler reads
//! its request ([`crate::input`]), makes one library call on the blocking pool
//! ([`compute`]) and answers JSON with the structure of the command line tool's files.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use axum::Json;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use moving_mass::analysis;
use moving_mass::integrate::TimeGrid;
use moving_mass::modal;
use moving_mass::model::Model;
use moving_mass::scenario::{Scenario, Value, examples as builtin};
use moving_mass::study;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value as Json_, json};

use crate::error::ApiError;
use crate::input::{self, only, optional};
use crate::{AppState, OPENAPI};

/// A JSON answer or an error answer.
pub type Answer = Result<Json<Json_>, ApiError>;

/// The request body as JSON; a body over the cap is 413, one that is not JSON is 400 on `body`.
pub fn body_json(body: Result<Bytes, BytesRejection>) -> Result<Json_, ApiError> {
    let bytes = body.map_err(|e| ApiError::status(e.status(), e.body_text()))?;
    serde_json::from_slice(&bytes)
        .map_err(|e| ApiError::bad("body", format!("is not valid JSON ({e})")))
}

/// Runs `f` on the blocking pool once a computation slot is free. The slot is held by the
/// computation itself, so a client that goes away cannot make room for more work than
/// [`crate::Config::compute_slots`]. A panic inside `f` is a 500 answer; the server goes on.
pub async fn compute<T: Send + 'static>(
    state: &AppState,
    f: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    compute_cancellable(state, move |_| f()).await
}

/// Sets its flag when dropped: the request's future was dropped (the client went away).
struct CancelOnDrop(Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// [`compute`] handing `f` a flag that is set once the client has gone away, for library
/// calls that can stop early (a sweep checks it before each point).
pub async fn compute_cancellable<T: Send + 'static>(
    state: &AppState,
    f: impl FnOnce(&AtomicBool) -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    let permit =
        state.compute.clone().acquire_owned().await.map_err(|_| {
            ApiError::status(StatusCode::SERVICE_UNAVAILABLE, "the server is stopping")
        })?;
    let cancel = Arc::new(AtomicBool::new(false));
    let _guard = CancelOnDrop(cancel.clone());
    tokio::task::spawn_blocking(move || {
        let _permit = permit;
        f(&cancel)
    })
    .await
    .map_err(|e| {
        ApiError::status(
            StatusCode::INTERNAL_SERVER_ERROR,
            if e.is_panic() {
                "the computation panicked (a bug: please report the request); the server goes on"
            } else {
                "the computation was stopped"
            },
        )
    })?
}

/// Refuses a run of more than `max` work units: time steps × elements × `points`.
pub fn check_work(model: &Model, points: usize, max: f64) -> Result<(), ApiError> {
    let steps = TimeGrid::of(model)?.times.len();
    let elements = model.beam().elements;
    let work = steps as f64 * elements as f64 * points as f64;
    if work > max {
        return Err(ApiError::bad(
            "scenario",
            format!(
                "the run is {steps} time steps × {elements} elements × {points} point(s) = {work:e}; \
                 the server runs at most {max:e} per request (use the command line tool for longer runs)"
            ),
        ));
    }
    Ok(())
}

/// A value as JSON (serde_json keeps every f64 exactly, in shortest round-trip form).
fn to_json<T: serde::Serialize>(value: &T) -> Result<Json_, ApiError> {
    serde_json::to_value(value).map_err(|e| {
        ApiError::status(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("cannot write JSON: {e}"),
        )
    })
}

/// A scenario as TOML text, the content of a scenario file.
pub fn toml_text(s: &Scenario) -> Result<String, ApiError> {
    toml::to_string(s).map_err(|e| {
        ApiError::status(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("cannot write TOML: {e}"),
        )
    })
}

/// `POST /api/simulate`: the body is the scenario. Answers `summary` (as `summary.json`),
/// `timeseries` (column name → values, as `timeseries.csv`), `scenario` (JSON) and
/// `scenario_toml`.
pub async fn simulate(
    State(state): State<AppState>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let body = body_json(body)?;
    let parsed = input::scenario(&body, "scenario")?;
    let max = state.config.max_work;
    compute(&state, move || {
        let model = parsed.model()?;
        check_work(&model, 1, max)?;
        let sim = analysis::simulate(&model)?;
        let answer = SimulateAnswer {
            summary: &sim.summary,
            timeseries: sim.columns().into_iter().collect(),
            scenario: &parsed.scenario,
            scenario_toml: toml_text(&parsed.scenario)?,
        };
        // Written straight to bytes (no JSON tree in between): the time series is most of it.
        json_bytes(&answer)
    })
    .await
}

/// The answer of `POST /api/simulate`.
#[derive(Serialize)]
struct SimulateAnswer<'a> {
    summary: &'a analysis::Summary,
    /// Column name → values (sorted by name).
    timeseries: BTreeMap<&'static str, Vec<f64>>,
    scenario: &'a Scenario,
    scenario_toml: String,
}

/// A JSON answer written from a value.
pub fn json_bytes<T: serde::Serialize>(value: &T) -> Result<Response, ApiError> {
    let bytes = serde_json::to_vec(value).map_err(|e| {
        ApiError::status(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("cannot write JSON: {e}"),
        )
    })?;
    Ok(([(header::CONTENT_TYPE, "application/json")], bytes).into_response())
}

/// Positions of a modal request: a count spread over the travel, or the positions themselves.
#[derive(Deserialize)]
#[serde(untagged)]
enum Positions {
    Count(usize),
    List(Vec<f64>),
}

/// `POST /api/modal`: `{"scenario", "positions" (count, default 21, or a list in m),
/// "modes" (default 3), "axial" (default false)}` → the structure of `modal --json`.
pub async fn modal(State(state): State<AppState>, body: Result<Bytes, BytesRejection>) -> Answer {
    let body = body_json(body)?;
    only(&body, &["scenario", "positions", "modes", "axial"])?;
    let parsed = input::scenario_of(&body)?;
    let positions: Option<Positions> = optional(
        &body,
        "positions",
        "a whole number in [2, 100000] or a list of positions in m",
    )?;
    let modes: usize = optional(&body, "modes", "a whole number ≥ 1")?.unwrap_or(3);
    let axial: bool = optional(&body, "axial", "true or false")?.unwrap_or(false);
    let out = compute(&state, move || {
        let model = parsed.model()?;
        let xs = match positions {
            None => modal::travel_positions(&model, 21)?,
            Some(Positions::Count(n)) => modal::travel_positions(&model, n)?,
            Some(Positions::List(xs)) => xs,
        };
        to_json(&modal::frequency_table(&model, &xs, modes, axial)?)
    })
    .await?;
    Ok(Json(out))
}

/// One axis of a sweep request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VaryAxis {
    key: String,
    values: Vec<Json_>,
}

/// One tie of a sweep request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TieSpec {
    key: String,
    expr: String,
}

/// A JSON number or string as a scenario value.
fn value_of(v: &Json_, key: &str) -> Result<Value, ApiError> {
    match v {
        Json_::Number(n) if n.is_i64() => Ok(Value::Int(n.as_i64().unwrap_or_default())),
        Json_::Number(n) => n
            .as_f64()
            .map(Value::Num)
            .ok_or_else(|| ApiError::bad(key, "must be a finite number")),
        Json_::String(s) => Ok(Value::Text(s.clone())),
        _ => Err(ApiError::bad(
            key,
            "each value must be a number or a string",
        )),
    }
}

/// `POST /api/sweep`: `{"scenario", "vary": [{"key", "values"}…] (the first varies fastest),
/// "tie": [{"key", "expr"}…]}` → `columns` (the columns of `results.csv`: the varied and tied
/// keys, the metrics, `error`; a missing number is null) and `order` (their names in order).
pub async fn sweep(State(state): State<AppState>, body: Result<Bytes, BytesRejection>) -> Answer {
    let body = body_json(body)?;
    only(&body, &["scenario", "vary", "tie"])?;
    let parsed = input::scenario_of(&body)?;
    let vary: Vec<VaryAxis> = optional(&body, "vary", "a list of {\"key\", \"values\"}")?
        .ok_or_else(|| ApiError::bad("vary", "is required: a list of {\"key\", \"values\"}"))?;
    let tie: Vec<TieSpec> =
        optional(&body, "tie", "a list of {\"key\", \"expr\"}")?.unwrap_or_default();
    let mut axes = Vec::with_capacity(vary.len());
    for a in &vary {
        let values = a
            .values
            .iter()
            .map(|v| value_of(v, &a.key))
            .collect::<Result<Vec<_>, _>>()?;
        axes.push(study::Axis::new(&a.key, values)?);
    }
    let ties = tie
        .iter()
        .map(|t| study::Tie::parse(&format!("{}={}", t.key, t.expr)))
        .collect::<Result<Vec<_>, _>>()?;
    let (max_points, max_work) = (state.config.max_sweep_points, state.config.max_work);
    let out = compute_cancellable(&state, move |cancel| {
        let plan = study::Plan::new(parsed.scenario, axes, ties)?;
        if plan.len() > max_points {
            return Err(ApiError::bad(
                "vary",
                format!(
                    "the grid has {} points; the server runs at most {max_points} (use `moving-mass sweep`)",
                    plan.len()
                ),
            ));
        }
        check_work(&plan.model(0)?, plan.len(), max_work)?;
        let points = study::run_all(&plan, cancel);
        if cancel.load(Ordering::Relaxed) {
            return Err(ApiError::status(StatusCode::SERVICE_UNAVAILABLE, "the client went away"));
        }
        results_columns(&plan, &points)
    })
    .await?;
    Ok(Json(out))
}

/// The columns of `results.csv` ([`study::Columns`]) as `{"columns", "order"}`: an input
/// value as a number or a string, a missing number as null.
fn results_columns(plan: &study::Plan, points: &[study::Point]) -> Result<Json_, ApiError> {
    let table = study::Columns::of(plan, points);
    let mut columns = Map::new();
    for (key, values) in &table.inputs {
        let column = values
            .iter()
            .map(|v| match v {
                None => Json_::Null,
                Some(Value::Text(t)) => Json_::String(t.clone()),
                Some(v) => v.as_f64().map_or(Json_::Null, |x| json!(x)),
            })
            .collect();
        columns.insert(key.to_string(), Json_::Array(column));
    }
    for (name, values) in &table.metrics {
        columns.insert(name.to_string(), to_json(values)?);
    }
    columns.insert(study::ERROR_COLUMN.into(), to_json(&table.errors)?);
    Ok(json!({ "columns": columns, "order": study::columns::names(plan) }))
}

/// `GET /api/examples`: `[{"name", "description", "cycle"}…]` (`cycle`: a cycle of
/// `[[moves]]`, which the page does not list).
pub async fn examples() -> Json<Json_> {
    Json(Json_::Array(
        builtin::EXAMPLES
            .iter()
            .map(|e| {
                let cycle = Scenario::from_toml_str(e.toml).is_ok_and(|s| s.moves.is_some());
                json!({ "name": e.name, "description": e.description, "cycle": cycle })
            })
            .collect(),
    ))
}

/// `GET /api/examples/{name}`: `{"name", "description", "toml", "scenario"}` (the scenario as
/// JSON, the shape `POST /api/simulate` takes).
pub async fn example(Path(name): Path<String>) -> Answer {
    let e = builtin::EXAMPLES
        .iter()
        .find(|e| e.name == name)
        .ok_or_else(|| {
            let err = builtin::example_text(&name).err();
            ApiError::not_found(err.map_or_else(String::new, |e| e.message))
        })?;
    let scenario = Scenario::from_toml_str(e.toml)?;
    Ok(Json(json!({
        "name": e.name,
        "description": e.description,
        "toml": e.toml,
        "scenario": to_json(&scenario)?,
    })))
}

/// `GET /api/openapi.json`.
pub async fn openapi() -> Response {
    ([(header::CONTENT_TYPE, "application/json")], OPENAPI).into_response()
}

/// Any other path: 404 in the API's error shape.
pub async fn not_found() -> ApiError {
    ApiError::not_found("no such route (see GET /api/openapi.json)")
}

/// The answer to a panic in a handler (the catch-panic layer): 500, the server goes on.
pub fn panicked(_: Box<dyn std::any::Any + Send + 'static>) -> Response {
    ApiError::status(
        StatusCode::INTERNAL_SERVER_ERROR,
        "the request panicked (a bug: please report it); the server goes on",
    )
    .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;

    fn runtime() -> tokio::runtime::Runtime {
        tokio::runtime::Builder::new_current_thread()
            .enable_time()
            .build()
            .unwrap()
    }

    #[test]
    fn a_panicking_computation_is_a_500_and_frees_its_slot() {
        let state = AppState::new(Config {
            compute_slots: 1,
            ..Config::default()
        });
        let rt = runtime();
        let e = rt
            .block_on(compute(&state, || -> Result<(), ApiError> {
                panic!("a bug in a computation")
            }))
            .unwrap_err();
        assert_eq!(e.status, StatusCode::INTERNAL_SERVER_ERROR);
        assert!(e.message.contains("panicked"), "{}", e.message);
        // The one slot is free again: the next computation runs.
        assert_eq!(rt.block_on(compute(&state, || Ok(7))).unwrap(), 7);
        assert_eq!(
            panicked(Box::new("boom")).status(),
            StatusCode::INTERNAL_SERVER_ERROR
        );
    }

    #[test]
    fn a_dropped_request_cancels_its_computation() {
        let state = AppState::new(Config::default());
        let rt = runtime();
        let (tx, rx) = std::sync::mpsc::channel();
        rt.block_on(async {
            let call = compute_cancellable(&state, move |cancel| {
                // Wait until the request is dropped, then report the flag.
                let t0 = std::time::Instant::now();
                while !cancel.load(Ordering::Relaxed) && t0.elapsed().as_secs() < 10 {
                    std::thread::sleep(std::time::Duration::from_millis(1));
                }
                tx.send(cancel.load(Ordering::Relaxed)).unwrap();
                Ok(())
            });
            // Give up on the request after 50 ms: its future is dropped.
            let _ = tokio::time::timeout(std::time::Duration::from_millis(50), call).await;
        });
        assert!(
            rx.recv().unwrap(),
            "the flag was set when the request was dropped"
        );
    }
}
