//! `moving-mass serve` against `moving-mass simulate`: the server started by the command line
//! tool on a free loopback port answers the same summary, bit for bit, and the same error
//! (field, message, line) as the command prints for the same scenario.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

use serde_json::{Value, json};

/// The server process, stopped when dropped.
struct Server {
    child: Child,
    addr: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve() -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_moving-mass"))
        .args(["serve", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let addr = line
        .split("http://")
        .nth(1)
        .and_then(|r| r.split('/').next())
        .unwrap_or_else(|| panic!("no URL in {line:?}"))
        .to_string();
    assert!(
        addr.starts_with("127.0.0.1:"),
        "loopback by default: {line}"
    );
    Server { child, addr }
}

/// One POST with a JSON body; (status, body as JSON).
fn post(addr: &str, path: &str, body: &Value) -> (u16, Value) {
    let mut s = TcpStream::connect(addr).unwrap();
    let body = body.to_string();
    write!(
        s,
        "POST {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut raw = String::new();
    s.read_to_string(&mut raw).unwrap();
    let (head, body) = raw.split_once("\r\n\r\n").unwrap();
    let status = head.split_whitespace().nth(1).unwrap().parse().unwrap();
    (status, serde_json::from_str(body).unwrap())
}

fn cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_moving-mass"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn serve_answers_what_simulate_prints() {
    let server = serve();
    for example in ["example1", "midspan-stop"] {
        let out = cli(&["simulate", "--example", example, "--json"]);
        assert!(out.status.success());
        let want: Value = serde_json::from_slice(&out.stdout).unwrap();
        let text = String::from_utf8(cli(&["example", example]).stdout).unwrap();
        let (status, got) = post(&server.addr, "/api/simulate", &json!({ "toml": text }));
        assert_eq!(status, 200);
        assert_eq!(got["summary"], want, "{example}");
    }
}

#[test]
fn serve_refuses_what_simulate_refuses_with_the_same_message() {
    let server = serve();
    let text = String::from_utf8(cli(&["example", "midspan-stop"]).stdout)
        .unwrap()
        .replace("mass = 70.0", "mass = -1.0");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, &text).unwrap();
    let out = cli(&["simulate", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    let (status, e) = post(&server.addr, "/api/simulate", &json!({ "toml": text }));
    assert_eq!(status, 400);
    assert_eq!(
        stderr.trim_end(),
        format!(
            "error: {}:{}: {}: {}",
            path.display(),
            e["line"],
            e["field"].as_str().unwrap(),
            e["message"].as_str().unwrap()
        )
    );
    assert_eq!(e["field"], "load.mass");
}

#[test]
fn serve_with_a_bad_port_is_one_line_and_exit_2() {
    let out = cli(&["serve", "--port", "70000"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("--port"), "{stderr}");
}
