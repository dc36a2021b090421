//! `sweep --shard I/N` and `merge` (issue 17): the shards of a sweep merged give the whole
//! sweep's files byte for byte, for any N (also more shards than points); a shard killed
//! part-way resumes; shards of different sweeps, missing or duplicated shards and bad
//! `--shard` arguments are refused with one line and exit 2, nothing written. Small meshes
//! (n_fe = 20) and 12-point grids keep every test to a few seconds.

use std::path::{Path, PathBuf};

mod common;

use common::{Run, refused, run, small_scenario};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// 12 points: t_d = 0 … 0.5 (t_a tied to it) × two masses.
const GRID: [&str; 6] = [
    "--vary",
    "profile.decel_time=0:0.5:0.1",
    "--vary",
    "load.mass=60,70",
    "--tie",
    "profile.accel_time=profile.decel_time",
];

fn sweep(scenario: &Path, out: &Path, grid: &[&str], extra: &[&str]) -> Run {
    let mut args = vec!["sweep", s(scenario), "--out", s(out), "--quiet"];
    args.extend(grid);
    args.extend(extra);
    run(&args, &[])
}

fn merge(dirs: &[PathBuf], out: &Path) -> Run {
    let mut args = vec!["merge"];
    args.extend(dirs.iter().map(|d| s(d)));
    args.extend(["--out", s(out)]);
    run(&args, &[])
}

/// Runs shards 0 … n−1 of `grid` into `base/shard-I` and returns their DIRs.
fn shards(scenario: &Path, base: &Path, grid: &[&str], n: usize) -> Vec<PathBuf> {
    (0..n)
        .map(|i| {
            let dir = base.join(format!("shard-{i}"));
            let spec = format!("{i}/{n}");
            let r = sweep(scenario, &dir, grid, &["--shard", &spec]);
            assert_eq!(r.code, 0, "shard {spec}: {}", r.stderr);
            dir
        })
        .collect()
}

const FILES: [&str; 4] = ["results.csv", "rms.svg", "rms.png", "sweep.json"];

fn assert_same_files(a: &Path, b: &Path) {
    for f in FILES {
        let (x, y) = (std::fs::read(a.join(f)), std::fs::read(b.join(f)));
        let (x, y) = (x.unwrap(), y.unwrap_or_else(|e| panic!("{f}: {e}")));
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn one_three_and_seven_shards_merge_byte_identical_to_the_whole_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let whole = dir.path().join("whole");
    let r = sweep(&scenario, &whole, &GRID, &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(
        std::fs::read_to_string(whole.join("results.csv"))
            .unwrap()
            .lines()
            .count(),
        13
    );
    for n in [1, 3, 7] {
        let base = dir.path().join(format!("n{n}"));
        let dirs = shards(&scenario, &base, &GRID, n);
        // Each shard holds its own rows only, and together they are the grid once.
        let rows: usize = dirs
            .iter()
            .map(|d| {
                std::fs::read_to_string(d.join("results.csv"))
                    .unwrap()
                    .lines()
                    .count()
                    - 1
            })
            .sum();
        assert_eq!(rows, 12, "N = {n}");
        assert!(
            dirs.iter().all(|d| !d.join("rms.svg").exists()),
            "a shard drew a plot"
        );
        let manifest: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dirs[0].join("sweep.json")).unwrap())
                .unwrap();
        assert_eq!(manifest["shard"]["count"], n);
        assert_eq!(manifest["shard"]["index"], 0);
        // The shards in any order.
        let mut given = dirs.clone();
        given.reverse();
        let merged = base.join("merged");
        let r = merge(&given, &merged);
        assert_eq!(r.code, 0, "N = {n}: {}", r.stderr);
        assert!(
            r.stdout
                .contains(&format!("merged {n} shards: 12 points, 0 failed")),
            "{}",
            r.stdout
        );
        assert_same_files(&whole, &merged);
        // The merged DIR is a finished sweep: the same command there computes nothing.
        let again = sweep(&scenario, &merged, &GRID, &["--json"]);
        assert_eq!(again.code, 0, "{}", again.stderr);
        assert!(again.stdout.contains("\"computed\": 0"), "{}", again.stdout);
        assert_same_files(&whole, &merged);
    }
}

#[test]
fn more_shards_than_points_leaves_empty_shards_that_merge_fine() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let grid = ["--vary", "profile.decel_time=0.1,0.2,0.3", "--tie", GRID[5]];
    let whole = dir.path().join("whole");
    assert_eq!(sweep(&scenario, &whole, &grid, &[]).code, 0);
    let dirs = shards(&scenario, dir.path(), &grid, 5);
    let sizes: Vec<usize> = dirs
        .iter()
        .map(|d| {
            std::fs::read_to_string(d.join("results.csv"))
                .unwrap()
                .lines()
                .count()
                - 1
        })
        .collect();
    assert_eq!(sizes.iter().sum::<usize>(), 3);
    assert_eq!(sizes.iter().filter(|&&k| k == 0).count(), 2, "{sizes:?}");
    let merged = dir.path().join("merged");
    let r = merge(&dirs, &merged);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_same_files(&whole, &merged);
}

/// A shard killed part-way: its journal holds some whole lines and a cut one, and it has no
/// results.csv. Merging then names the unfinished shard; the same command resumes it,
/// computing only the missing points, and the merge is byte-identical.
#[test]
fn a_killed_shard_is_named_by_merge_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let whole = dir.path().join("whole");
    assert_eq!(sweep(&scenario, &whole, &GRID, &[]).code, 0);
    let dirs = shards(&scenario, dir.path(), &GRID, 3);
    let victim = &dirs[1];
    let journal = victim.join(".sweep-journal.csv");
    let text = std::fs::read_to_string(&journal).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5, "header and shard 1/3's 4 points");
    let cut = format!(
        "{}\n{}\n{}\n{}",
        lines[0],
        lines[3],
        lines[1],
        &lines[2][..lines[2].len() / 2]
    );
    std::fs::write(&journal, cut).unwrap();
    std::fs::remove_file(victim.join("results.csv")).unwrap();

    let merged = dir.path().join("merged");
    let r = merge(&dirs, &merged);
    refused(&r, "shard 1/3 has not finished");
    assert!(!merged.exists());

    let r = sweep(&scenario, victim, &GRID, &["--shard", "1/3", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let report: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(report["shard"], "1/3");
    assert_eq!(
        (report["computed"].as_u64(), report["reused"].as_u64()),
        (Some(2), Some(2))
    );
    let r = merge(&dirs, &merged);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_same_files(&whole, &merged);
}

#[test]
fn shards_of_different_sweeps_missing_or_twice_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let a = shards(&scenario, &dir.path().join("a"), &GRID, 2);
    let mut other = GRID;
    other[3] = "load.mass=60,80";
    let b = shards(&scenario, &dir.path().join("b"), &other, 2);
    let three = shards(&scenario, &dir.path().join("c"), &GRID, 3);
    let out = dir.path().join("merged");
    let cases: [(Vec<PathBuf>, String); 5] = [
        (
            vec![a[0].clone(), b[1].clone()],
            format!(
                "{}: a shard of a different sweep from {} (its --vary differs)",
                b[1].display(),
                a[0].display()
            ),
        ),
        (vec![a[0].clone()], "shard 1/2 missing".to_string()),
        (
            vec![a[1].clone(), a[1].clone()],
            "shard 1/2 is given twice".to_string(),
        ),
        (
            vec![a[0].clone(), three[1].clone()],
            "a sweep's shards share one N".to_string(),
        ),
        (
            vec![dir.path().to_path_buf()],
            "cannot read sweep.json".to_string(),
        ),
    ];
    for (dirs, needle) in cases {
        let r = merge(&dirs, &out);
        refused(&r, &needle);
        assert!(!out.exists(), "wrote {}", out.display());
    }
    // A hand-edited manifest naming a shard that cannot exist.
    let forged = dir.path().join("forged");
    std::fs::create_dir(&forged).unwrap();
    let text = std::fs::read_to_string(a[1].join("sweep.json")).unwrap();
    let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
    m["shard"]["index"] = 5.into();
    std::fs::write(forged.join("sweep.json"), m.to_string()).unwrap();
    refused(
        &merge(&[a[0].clone(), forged], &out),
        "records an impossible shard: the shard index I must be in 0 ..= N-1 = 1",
    );
    // The same arguments on a changed scenario file are a different sweep too.
    let changed = dir.path().join("changed.toml");
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(&changed, text.replacen("mass = 70.0", "mass = 65.0", 1)).unwrap();
    let d = dir.path().join("d");
    assert_eq!(sweep(&changed, &d, &GRID, &["--shard", "1/2"]).code, 0);
    refused(&merge(&[a[0].clone(), d], &out), "(its scenario differs)");
    assert!(!out.exists());
    let whole = dir.path().join("whole");
    assert_eq!(sweep(&scenario, &whole, &GRID, &[]).code, 0);
    // --out must be new or empty: the whole sweep's DIR is neither.
    refused(&merge(&a, &whole), "not empty");
    let r = merge(&a, &out);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_same_files(&whole, &out);
    // A DIR holding one shard refuses another shard or the whole sweep.
    let r = sweep(&scenario, &a[0], &GRID, &["--shard", "1/2"]);
    refused(&r, "holds shard 0/2 of this sweep, not shard 1/2");
    let r = sweep(&scenario, &a[0], &GRID, &[]);
    refused(&r, "not the whole sweep");
}

#[test]
fn bad_shard_arguments_exit_2_with_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let out = dir.path().join("out");
    for (spec, needle) in [
        ("3/3", "--shard: the shard index I must be in 0 ..= N-1 = 2"),
        (
            "0/0",
            "--shard: the number of shards N must be in 1 ..= 1000000",
        ),
        ("one/two", "--shard: expected I/N"),
        ("slurm", "SLURM_ARRAY_TASK_ID, which is not set"),
    ] {
        let r = sweep(&scenario, &out, &GRID, &["--shard", spec]);
        refused(&r, needle);
        assert!(!out.exists(), "{spec}: wrote {}", out.display());
    }
    // `slurm` inside an array task: task 7 of --array=5-8 is shard 2/4.
    let mut args = vec!["sweep", s(&scenario), "--out", s(&out), "--quiet", "--json"];
    args.extend(GRID);
    args.extend(["--shard", "slurm"]);
    let env = [
        ("SLURM_ARRAY_TASK_ID", "7"),
        ("SLURM_ARRAY_TASK_MIN", "5"),
        ("SLURM_ARRAY_TASK_MAX", "8"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
    ];
    let r = run(&args, &env);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("\"shard\": \"2/4\""), "{}", r.stdout);
    let r = run(&args, &env[..2]);
    refused(&r, "SLURM_ARRAY_TASK_COUNT, which is not set");
}

/// A real kill: shard 0/2 of a 102-point grid on one thread is killed (SIGKILL) once its
/// journal holds at least 3 points; the same command resumes it, computing only the points
/// the journal lacks, and the merge equals the whole sweep byte for byte.
#[test]
fn a_shard_killed_mid_run_resumes_from_its_journal() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_scenario(dir.path());
    let grid = [
        "--vary",
        "profile.decel_time=0:0.5:0.01",
        "--vary",
        "load.mass=60,70",
        "--tie",
        GRID[5],
    ];
    let victim = dir.path().join("shard-0");
    let mut args = vec!["sweep", s(&scenario), "--out", s(&victim), "--quiet"];
    args.extend(grid);
    args.extend(["--shard", "0/2"]);
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("moving-mass"))
        .args(&args)
        .env("RAYON_NUM_THREADS", "1")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let journal = victim.join(".sweep-journal.csv");
    let lines = || {
        std::fs::read_to_string(&journal)
            .map(|t| t.matches('\n').count())
            .unwrap_or(0)
    };
    let start = std::time::Instant::now();
    while lines() < 4 && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !victim.join("results.csv").exists(),
        "the shard finished before it was killed; the test needs a longer shard"
    );
    let kept = lines() - 1;
    assert!((3..51).contains(&kept), "{kept} points in the journal");

    let mut again = args.clone();
    again.push("--json");
    let r = run(&again, &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let report: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(report["points"], 51);
    assert_eq!(report["reused"].as_u64(), Some(kept as u64), "{report}");
    assert_eq!(
        report["computed"].as_u64(),
        Some(51 - kept as u64),
        "{report}"
    );
    let other = dir.path().join("shard-1");
    assert_eq!(sweep(&scenario, &other, &grid, &["--shard", "1/2"]).code, 0);
    let whole = dir.path().join("whole");
    assert_eq!(sweep(&scenario, &whole, &grid, &[]).code, 0);
    let merged = dir.path().join("merged");
    let r = merge(&[victim, other], &merged);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_same_files(&whole, &merged);
}
