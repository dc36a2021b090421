//! Helpers shared by the command line's integration tests: running the binary, the built-in
//! examples as text, and what a run printed and left behind. They set tests up; they assert
//! only that the setup itself worked.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Output;

use assert_cmd::Command;

/// The `moving-mass` binary of this build.
pub fn cmd() -> Command {
    Command::cargo_bin("moving-mass").unwrap()
}

/// The text of the built-in example `name` (`moving-mass example NAME`).
pub fn example(name: &str) -> String {
    let out = cmd().args(["example", name]).output().unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

/// `table2-unshaped` with n_fe = 20, written into `dir` (`small.toml`): a fast scenario.
pub fn small_scenario(dir: &Path) -> PathBuf {
    let text = example("table2-unshaped");
    assert!(text.contains("elements = 200"));
    let path = dir.join("small.toml");
    std::fs::write(&path, text.replacen("elements = 200", "elements = 20", 1)).unwrap();
    path
}

/// Runs `simulate FILE --out OUT_DIR`.
pub fn simulate_into(file: &Path, out_dir: &Path) -> Output {
    cmd()
        .arg("simulate")
        .arg(file)
        .arg("--out")
        .arg(out_dir)
        .output()
        .unwrap()
}

/// `simulate FILE --json`: the summary, after checking the run succeeded.
pub fn simulate_json(file: &Path) -> serde_json::Value {
    let out = cmd()
        .arg("simulate")
        .arg(file)
        .arg("--json")
        .output()
        .unwrap();
    assert_success(&out);
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Panics with the run's stderr unless it succeeded.
pub fn assert_success(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Whether `dir` exists and holds anything.
pub fn holds_anything(dir: &Path) -> bool {
    dir.exists() && std::fs::read_dir(dir).unwrap().next().is_some()
}

/// A finished run: its exit code and what it printed.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    /// The run of `out`.
    pub fn of(out: Output) -> Run {
        Run {
            code: out.status.code().unwrap(),
            stdout: String::from_utf8(out.stdout).unwrap(),
            stderr: String::from_utf8(out.stderr).unwrap(),
        }
    }
}

/// Runs the binary with `args` and the environment variables `env`.
pub fn run(args: &[&str], env: &[(&str, &str)]) -> Run {
    let mut c = cmd();
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    Run::of(c.output().unwrap())
}

/// Panics unless the run was refused as bad input: exit code 2 and one line on stderr that
/// contains `needle`.
pub fn refused(r: &Run, needle: &str) {
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert_eq!(r.stderr.trim_end().lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.contains(needle), "wanted {needle:?}: {}", r.stderr);
}
