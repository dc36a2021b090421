//! The API against the library and against published numbers, with the server started on an
//! ephemeral loopback port: every endpoint, the errors, the limits, concurrent requests and
//! job cancellation. (`crates/moving-mass-cli/tests/serve.rs` compares it with the command
//! line tool's output.)

mod common;

use std::collections::BTreeSet;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

use common::{get, post, request};
use moving_mass::analysis;
use moving_mass::scenario::{Scenario, Value as Key};
use moving_mass_server::{Config, ROUTES, start};
use serde_json::{Value, json};

fn server(config: Config) -> SocketAddr {
    start("127.0.0.1", 0, config).expect("bind").addr
}

/// A scenario file of the repository (read here, not through the library's examples).
fn scenario_file(name: &str) -> String {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn library_summary(text: &str) -> (Value, analysis::Simulation) {
    let model = Scenario::from_toml_str(text).unwrap().validate().unwrap();
    let sim = analysis::simulate(&model).unwrap();
    (serde_json::to_value(&sim.summary).unwrap(), sim)
}

#[test]
fn simulate_equals_the_library_and_table_2() {
    let addr = server(Config::default());
    let text = scenario_file("table2-shaped");
    let r = post(addr, "/api/simulate", &json!({ "toml": text }));
    assert_eq!(r.status, 200, "{}", r.text());
    let body = r.json();
    let (want, sim) = library_summary(&text);
    // Bit for bit: serde_json writes every f64 in shortest round-trip form on both sides.
    assert_eq!(body["summary"], want);
    for (name, column) in sim.columns() {
        let got: Vec<f64> = serde_json::from_value(body["timeseries"][name].clone()).unwrap();
        assert_eq!(got, column, "column {name}");
    }
    // The paper's Table 2, shaped move: Region-2 rms 1.258 mm, as published to 4 figures
    // (so within half a unit of the last figure, 0.0005 mm).
    let r2 = body["summary"]["rms"]["residual"]["dynamic_deflection_m"]
        .as_f64()
        .unwrap();
    println!("table2-shaped Region-2 rms {r2} m (paper: 1.258 mm)");
    assert!((r2 - 1.258e-3).abs() <= 0.0005e-3, "{r2}");

    // The same scenario as a JSON object (the shape of GET /api/examples/{name}) gives the
    // same answer, and the scenario comes back as TOML that reads to the same scenario.
    let example = get(addr, "/api/examples/table2-shaped").json();
    assert_eq!(example["toml"], json!(text));
    let again = post(addr, "/api/simulate", &example["scenario"]).json();
    assert_eq!(again["summary"], want);
    let back = Scenario::from_toml_str(again["scenario_toml"].as_str().unwrap()).unwrap();
    assert_eq!(back, Scenario::from_toml_str(&text).unwrap());
}

#[test]
fn modal_equals_the_library_and_the_paper() {
    let addr = server(Config::default());
    let text = scenario_file("example1");
    let r = post(
        addr,
        "/api/modal",
        &json!({ "scenario": { "toml": text }, "positions": 5, "modes": 2 }),
    );
    assert_eq!(r.status, 200, "{}", r.text());
    let body = r.json();
    let model = Scenario::from_toml_str(&text).unwrap().validate().unwrap();
    let xs = moving_mass::modal::travel_positions(&model, 5).unwrap();
    let table = moving_mass::modal::frequency_table(&model, &xs, 2, false).unwrap();
    assert_eq!(body, serde_json::to_value(&table).unwrap());
    // README / the paper's Fig. 6: f_1m = 2.7455 Hz with the mass at the stop (5 figures).
    let f = body["stop"]["bending_hz"][0].as_f64().unwrap();
    println!("example1 f_1m {f} Hz (paper: 2.7455 Hz)");
    assert!((f - 2.7455).abs() <= 0.00005, "{f}");
    // Positions as a list.
    let r = post(
        addr,
        "/api/modal",
        &json!({ "scenario": { "toml": text }, "positions": [2.5, 5.0], "modes": 1 }),
    );
    assert_eq!(r.json()["positions"][1]["position_m"], json!(5.0));
}

#[test]
fn sweep_points_equal_single_simulations() {
    let addr = server(Config::default());
    let text = scenario_file("table2-shaped");
    let values = [0.3, 0.5, 0.7];
    let r = post(
        addr,
        "/api/sweep",
        &json!({
            "scenario": { "toml": text },
            "vary": [{ "key": "profile.decel_time", "values": values }],
            "tie": [{ "key": "profile.accel_time", "expr": "profile.decel_time" }],
        }),
    );
    assert_eq!(r.status, 200, "{}", r.text());
    let body = r.json();
    assert_eq!(
        body["order"].as_array().unwrap()[0..2],
        [json!("profile.decel_time"), json!("profile.accel_time")]
    );
    for (i, td) in values.into_iter().enumerate() {
        let mut s = Scenario::from_toml_str(&text).unwrap();
        s.set("profile.decel_time", Key::Num(td)).unwrap();
        s.set("profile.accel_time", Key::Num(td)).unwrap();
        let summary = analysis::summarize(&s.validate().unwrap()).unwrap();
        let col = &body["columns"]["rms_residual_dynamic_deflection_m"];
        assert_eq!(
            col[i].as_f64(),
            summary.rms.residual.dynamic_deflection_m,
            "t_d = {td}"
        );
        assert_eq!(body["columns"]["error"][i], json!(""));
    }
    // The Table 2 point (t_a = t_d = 0.5 s) is the shaped move: 1.258 mm again.
    let mid = body["columns"]["rms_residual_dynamic_deflection_m"][1]
        .as_f64()
        .unwrap();
    assert!((mid - 1.258e-3).abs() <= 0.0005e-3, "{mid}");
}

fn wait_job(addr: SocketAddr, id: &str, limit: Duration) -> Value {
    let t0 = Instant::now();
    loop {
        let job = get(addr, &format!("/api/jobs/{id}")).json();
        if job["status"] != "running" || t0.elapsed() > limit {
            return job;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn tune_job_runs_and_its_recommendation_reproduces() {
    let addr = server(Config::default());
    let text = scenario_file("table2-shaped");
    let r = post(
        addr,
        "/api/tune",
        &json!({ "scenario": { "toml": text }, "options": { "kinds": ["trapezoidal"] } }),
    );
    assert_eq!(r.status, 202, "{}", r.text());
    let id = r.json()["id"].as_str().unwrap().to_string();
    let job = wait_job(addr, &id, Duration::from_secs(300));
    assert_eq!(job["status"], "done", "{job}");
    let result = &job["result"];
    let labels: Vec<&str> = result["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["unshaped", "rule", "trapezoidal"]);
    assert!(job["simulations"].as_u64().unwrap() > 10);
    // The same search through the library gives the same report.
    let opts = moving_mass::design::Options {
        kinds: vec![moving_mass::profile::ProfileKind::Trapezoidal],
        ..Default::default()
    };
    let base = Scenario::from_toml_str(&text).unwrap();
    let report = moving_mass::design::tune(&base, &opts, &|_| {}).unwrap();
    assert_eq!(*result, serde_json::to_value(&report).unwrap());
    // recommended_toml reproduces the recommended row's residual exactly.
    let i = result["recommended"].as_u64().unwrap() as usize;
    let rec = job["recommended_toml"].as_str().unwrap();
    let sim = post(addr, "/api/simulate", &json!({ "toml": rec })).json();
    assert_eq!(
        sim["summary"]["rms"]["residual"]["dynamic_deflection_m"],
        result["rows"][i]["rms"]["residual"]["dynamic_deflection_m"]
    );
}

#[test]
fn jobs_are_bounded_and_cancelled() {
    let config = Config {
        max_jobs: 1,
        ..Config::default()
    };
    let addr = server(config);
    let body = json!({ "scenario": { "toml": scenario_file("midspan-stop") } });
    let first = post(addr, "/api/tune", &body);
    assert_eq!(first.status, 202);
    let id = first.json()["id"].as_str().unwrap().to_string();
    // A second job while the first runs: 429.
    let second = post(addr, "/api/tune", &body);
    assert_eq!(second.status, 429, "{}", second.text());
    // Cancel the first.
    let r = request(addr, "DELETE", &format!("/api/jobs/{id}"), None);
    assert_eq!(r.status, 200);
    let job = wait_job(addr, &id, Duration::from_secs(60));
    assert_eq!(job["status"], "cancelled", "{job}");
    assert_eq!(job["reason"], "cancelled by request");
    // The slot is free again; with a zero time limit the job is cancelled at once.
    let addr = server(Config {
        job_time_limit: Duration::ZERO,
        ..Config::default()
    });
    let id = post(addr, "/api/tune", &body).json()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let job = wait_job(addr, &id, Duration::from_secs(60));
    assert_eq!(job["status"], "cancelled", "{job}");
    assert!(
        job["reason"].as_str().unwrap().contains("time limit"),
        "{job}"
    );
    assert_eq!(get(addr, "/api/jobs/999").status, 404);
    assert_eq!(get(addr, "/api/jobs/x").status, 404);
}

#[test]
fn bad_input_is_400_with_the_field_and_the_library_message() {
    let addr = server(Config::default());
    let text = scenario_file("midspan-stop").replace("decel_time = 0.3", "decel_time = 2.9");
    let r = post(addr, "/api/simulate", &json!({ "toml": text }));
    assert_eq!(r.status, 400);
    let e = Scenario::from_toml_str(&text)
        .unwrap()
        .validate()
        .unwrap_err();
    let body = r.json();
    assert_eq!(body["field"], json!(e.field));
    assert_eq!(body["message"], json!(e.message));
    // The line of the key in the text given.
    let line = text
        .lines()
        .position(|l| l.starts_with(&e.field.replace("profile.", "")))
        .map(|i| i + 1);
    assert!(line.is_some() && body["line"] == json!(line), "{body}");

    let cases = [
        (
            "/api/simulate",
            json!({ "toml": "[beam]\nlength = 1\n" }),
            "beam.elements",
        ),
        ("/api/simulate", json!([1, 2]), "scenario"),
        (
            "/api/simulate",
            json!({ "beam": { "length": null } }),
            "scenario",
        ),
        ("/api/modal", json!({ "toml": "x" }), "toml"),
        ("/api/modal", json!({}), "scenario"),
        (
            "/api/modal",
            json!({ "scenario": { "toml": scenario_file("example1") }, "positions": 1 }),
            "positions",
        ),
        (
            "/api/sweep",
            json!({ "scenario": { "toml": scenario_file("example1") }, "vary": [{ "key": "beam.colour", "values": [1] }] }),
            "beam.colour",
        ),
        (
            "/api/tune",
            json!({ "scenario": { "toml": scenario_file("example1") }, "options": { "kinds": ["wobbly"] } }),
            "options",
        ),
    ];
    for (path, body, field) in cases {
        let r = post(addr, path, &body);
        assert_eq!(r.status, 400, "{path} {body}: {}", r.text());
        let got = r.json();
        assert!(
            got["field"].as_str().unwrap().starts_with(field),
            "{path} {body}: {got}"
        );
        assert!(!got["message"].as_str().unwrap().is_empty());
    }
    // Not JSON at all.
    let r = request(addr, "POST", "/api/simulate", Some(b"{nope"));
    assert_eq!((r.status, r.json()["field"].clone()), (400, json!("body")));
    // A table profile's file is not read by the server.
    let table = "[beam]\nlength = 10.0\nelements = 10\nyoungs_modulus = 2e11\ndensity = 7800.0\narea = 1e-3\nsecond_moment = 1e-6\n[load]\nmass = 1.0\n[profile]\nkind = \"table\"\nfile = \"/etc/passwd\"\n";
    let r = post(addr, "/api/simulate", &json!({ "toml": table }));
    assert_eq!(
        (r.status, r.json()["field"].clone()),
        (400, json!("profile.file"))
    );
    // Unknown example, unknown route.
    assert_eq!(get(addr, "/api/examples/nope").status, 404);
    assert_eq!(get(addr, "/api/nothing").status, 404);
    // After all that the server still answers.
    assert_eq!(get(addr, "/api/examples").status, 200);
}

#[test]
fn limits_body_size_and_work() {
    let addr = server(Config {
        body_limit: 1000,
        max_work: 1.0,
        ..Config::default()
    });
    let big = json!({ "toml": "#".repeat(5000) });
    assert_eq!(post(addr, "/api/simulate", &big).status, 413);
    // A small scenario (10 elements) is still more work than a cap of 1 step-element.
    let small = json!({ "toml": SMALL });
    assert!(small.to_string().len() < 1000);
    let r = post(addr, "/api/simulate", &small);
    assert_eq!(
        (r.status, r.json()["field"].clone()),
        (400, json!("scenario"))
    );
    assert!(
        r.json()["message"]
            .as_str()
            .unwrap()
            .contains("× 10 elements")
    );
}

/// A small continuous-scheme scenario (10 elements, cycloidal).
const SMALL: &str = "[beam]\nlength = 10.0\nelements = 10\nyoungs_modulus = 2e11\ndensity = 7800.0\narea = 1e-3\nsecond_moment = 1e-6\n[load]\nmass = 1.0\nstart = 0.0\nstop = 5.0\n[profile]\nkind = \"cycloidal\"\nmove_time = 1.0\nresidual_time = 0.1\n";

#[test]
fn concurrent_requests_all_answer_the_same() {
    let addr = server(Config::default());
    let body = json!({ "toml": scenario_file("table2-unshaped") });
    let replies: Vec<(u16, Vec<u8>)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|_| {
                s.spawn(|| {
                    let r = post(addr, "/api/simulate", &body);
                    (r.status, r.body)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (status, bytes) in &replies {
        assert_eq!(*status, 200);
        assert_eq!(bytes, &replies[0].1, "same input, same bytes");
    }
}

#[test]
fn every_route_is_in_the_openapi_document_and_answers() {
    let addr = server(Config::default());
    let doc = get(addr, "/api/openapi.json").json();
    let mut documented = BTreeSet::new();
    for (path, item) in doc["paths"].as_object().unwrap() {
        for method in item.as_object().unwrap().keys() {
            documented.insert((method.to_uppercase(), path.clone()));
        }
    }
    let routes: BTreeSet<(String, String)> = ROUTES
        .iter()
        .map(|(m, p)| (m.to_string(), p.to_string()))
        .collect();
    assert_eq!(documented, routes);
    // Every route is routed (not the fallback's "no such route", not 405).
    for (method, path) in ROUTES {
        let concrete = path
            .replace("{file}", "app.js")
            .replace("{id}", "1")
            .replace("{name}", "example1");
        let r = request(addr, method, &concrete, Some(b"{}"));
        assert_ne!(r.status, 405, "{method} {path}");
        assert!(!r.text().contains("no such route"), "{method} {path}");
    }
    // The page and the vendored chart library.
    assert!(get(addr, "/").text().contains("<title>moving-mass</title>"));
    let uplot = get(addr, "/assets/uPlot.iife.min.js").text();
    let file = std::fs::read_to_string(format!(
        "{}/assets/uPlot.iife.min.js",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    assert_eq!(uplot, file);
    let names: Vec<String> = get(addr, "/api/examples")
        .json()
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap().to_string())
        .collect();
    for n in &names {
        assert_eq!(
            get(addr, &format!("/api/examples/{n}")).json()["toml"],
            json!(scenario_file(n))
        );
    }
}
