//! The identity of a sweep and its manifest: what makes two runs of a sweep the same sweep
//! (so the same results), recorded beside the results so that a resumed run, a shard and a
//! merge can check that they belong together.
//!
//! - An [`Identity`] is the tool and its version, the layout version [`FORMAT`], the scenario's
//!   text (and an FNV-1a 64 hash of it, for a quick look), a hash of a table profile's CSV file
//!   if the scenario names one, and the specifications of the axes and ties as given. Two
//!   sweeps with equal identities compute the same points with the same results;
//!   [`Identity::differences`] names what differs.
//! - A [`Manifest`] adds what is informational (the scenario's name, the grid order, the number
//!   of points, the column names) and, for one shard of the grid, a [`ShardRecord`].
//!
//! The types are (de)serializable; the command line tool writes a manifest as `sweep.json`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{Plan, Shard, columns};

/// Version of the files' layout, in every identity: a sweep written by another layout is
/// another sweep.
pub const FORMAT: u32 = 2;

/// What makes two sweeps the same: if any of it differs, the results differ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Identity {
    tool: String,
    version: String,
    format: u32,
    /// FNV-1a 64 of the scenario text (for a quick look; the text itself is compared).
    scenario_hash: String,
    /// The scenario's TOML text.
    pub scenario_text: String,
    /// FNV-1a 64 of the table profile's CSV file, if the scenario names one.
    profile_file_hash: Option<String>,
    /// The specifications of the axes (`KEY=VALUES`, as given).
    pub vary: Vec<String>,
    /// The specifications of the ties (`KEY=EXPR`, as given).
    pub tie: Vec<String>,
}

impl Identity {
    /// The identity of a sweep of `plan`, whose base scenario was read from the TOML `text`
    /// with its relative paths (a table profile's `profile.file`) resolved against `dir`.
    /// A profile file that cannot be read is hashed as `unreadable`.
    pub fn of(plan: &Plan, text: &str, dir: &Path) -> Identity {
        let profile_file_hash = text
            .parse::<toml::Table>()
            .ok()
            .and_then(|t| {
                t.get("profile")
                    .and_then(|p| p.get("file"))
                    .and_then(|f| f.as_str())
                    .map(str::to_string)
            })
            .map(|f| match std::fs::read(dir.join(f)) {
                Ok(b) => fnv1a64(&b),
                Err(_) => "unreadable".to_string(),
            });
        Identity {
            tool: "moving-mass".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            format: FORMAT,
            scenario_hash: fnv1a64(text.as_bytes()),
            scenario_text: text.to_string(),
            profile_file_hash,
            vary: plan.axes().iter().map(|a| a.spec.clone()).collect(),
            tie: plan.ties().iter().map(|t| t.spec.clone()).collect(),
        }
    }

    /// What differs between two sweeps' identities, in the command line's words (empty: the
    /// same sweep): `tool version`, `scenario`, `--vary`, `--tie`.
    pub fn differences(&self, other: &Identity) -> Vec<&'static str> {
        let mut d = Vec::new();
        if (self.tool.as_str(), self.version.as_str(), self.format)
            != (other.tool.as_str(), other.version.as_str(), other.format)
        {
            d.push("tool version");
        }
        if self.scenario_text != other.scenario_text
            || self.profile_file_hash != other.profile_file_hash
        {
            d.push("scenario");
        }
        if self.vary != other.vary {
            d.push("--vary");
        }
        if self.tie != other.tie {
            d.push("--tie");
        }
        d
    }
}

/// A sweep's manifest: its identity and what describes it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Manifest {
    /// What makes two sweeps the same.
    pub identity: Identity,
    /// Informational, not compared (the plots' title).
    pub scenario_name: String,
    grid_order: String,
    /// Points in the whole grid.
    pub points: usize,
    columns: Vec<String>,
    /// The shard this manifest's directory holds (absent for a whole sweep, so its manifest
    /// is unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardRecord>,
}

impl Manifest {
    /// The manifest of a sweep of `plan` (or of shard `shard` of it), named `name`, its base
    /// scenario read from `text` with relative paths resolved against `dir` (see
    /// [`Identity::of`]).
    pub fn new(plan: &Plan, name: &str, text: &str, dir: &Path, shard: Option<Shard>) -> Manifest {
        Manifest {
            identity: Identity::of(plan, text, dir),
            scenario_name: name.to_string(),
            grid_order: "row-major with the first --vary varying fastest".into(),
            points: plan.len(),
            columns: columns::names(plan)
                .into_iter()
                .map(str::to_string)
                .collect(),
            shard: shard.map(|s| ShardRecord {
                index: s.index,
                count: s.count,
                points: s.points(plan.len()).len(),
                partition: "shuffled round-robin (moving_mass::study::shard)".into(),
                scenario_dir: absolute_dir(dir),
            }),
        }
    }
}

/// The shard a manifest's directory holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// I.
    pub index: usize,
    /// N.
    pub count: usize,
    /// Points of this shard.
    pub points: usize,
    /// How the grid is partitioned (informational).
    pub partition: String,
    /// The directory the scenario's relative paths (a table profile's CSV file) are resolved
    /// against, absolute, so a merge can rebuild the plan from this manifest.
    pub scenario_dir: PathBuf,
}

impl ShardRecord {
    /// The shard.
    pub fn shard(&self) -> Shard {
        Shard {
            index: self.index,
            count: self.count,
        }
    }
}

/// `dir` as an absolute path (`""`, a file in the working directory's parent, is `.`).
fn absolute_dir(dir: &Path) -> PathBuf {
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    std::fs::canonicalize(dir)
        .or_else(|_| std::path::absolute(dir))
        .unwrap_or_else(|_| dir.to_path_buf())
}

/// The FNV-1a 64 hash of `bytes`, as `fnv1a64:` and 16 hex digits.
fn fnv1a64(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::examples;
    use crate::study::{Axis, Tie};

    /// The published FNV-1a 64 test vectors (offset basis for "", and "a", "foobar").
    #[test]
    fn fnv1a64_matches_the_published_vectors() {
        assert_eq!(fnv1a64(b""), "fnv1a64:cbf29ce484222325");
        assert_eq!(fnv1a64(b"a"), "fnv1a64:af63dc4c8601ec8c");
        assert_eq!(fnv1a64(b"foobar"), "fnv1a64:85944171f73967e8");
    }

    fn plan(vary: &str, tie: Option<&str>) -> Plan {
        let base = examples::example("table2-unshaped").unwrap();
        let ties = tie
            .map(|t| vec![Tie::parse(t).unwrap()])
            .unwrap_or_default();
        Plan::new(base, vec![Axis::parse(vary).unwrap()], ties).unwrap()
    }

    #[test]
    fn differences_name_what_changed() {
        let text = examples::example_text("table2-unshaped").unwrap();
        let dir = Path::new(".");
        let a = Identity::of(&plan("profile.decel_time=0,0.5", None), text, dir);
        assert!(a.differences(&a.clone()).is_empty());
        let b = Identity::of(&plan("profile.decel_time=0,0.4", None), text, dir);
        assert_eq!(a.differences(&b), ["--vary"]);
        let tie = Some("profile.accel_time=profile.decel_time");
        let c = Identity::of(&plan("profile.decel_time=0,0.5", tie), text, dir);
        assert_eq!(a.differences(&c), ["--tie"]);
        let d = Identity::of(&plan("profile.decel_time=0,0.5", None), "# edited\n", dir);
        assert_eq!(a.differences(&d), ["scenario"]);
    }
}
