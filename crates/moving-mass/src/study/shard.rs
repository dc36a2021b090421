//! Shards of a study: a deterministic partition of a plan's grid points into N parts that
//! independent processes (a Slurm job array, a Kubernetes indexed Job, a shell loop) run
//! separately and a merge puts back together.
//!
//! # The partition
//! The points 0 … n−1 are put in a fixed pseudo-random order — a Fisher–Yates shuffle driven
//! by SplitMix64 (Steele, Lea & Flood, *Fast splittable pseudorandom number generators*,
//! OOPSLA 2014) from a constant seed — and dealt round-robin: the point at position p of that
//! order goes to shard p mod N. Each shard then runs its points in grid order.
//!
//! Why not plain round-robin on the grid index: the cost of a point (elements × steps) often
//! grows along one axis (`beam.elements`, `profile.move_time`, `profile.residual_time`), and a
//! round-robin deal aliases with the grid whenever N divides the length of the axes before
//! it — with `--vary beam.elements=20:200:20` first and N = 10, shard k would get every point
//! with the k-th mesh, a tenfold imbalance. Why not by estimated cost: each shard process must
//! compute the whole partition, and estimating the cost of a point needs its validated model,
//! which for a million-point grid costs more than a small shard's own work. The shuffled deal
//! costs O(n) integer operations, gives every shard ⌊n/N⌋ or ⌈n/N⌉ points, and makes each
//! shard a uniform sample of the grid, so its expected work is the mean whatever axis drives
//! the cost (for m points per shard the spread is about cv/√m of the mean, cv being the
//! coefficient of variation of the cost per point).
//!
//! The order depends only on n (u64 arithmetic, the same on every platform), so every shard
//! process and the merge compute the same partition. Shards are named `I/N` with
//! 0 ≤ I < N ≤ [`MAX_SHARDS`]; a shard may be empty when the grid has fewer than N points.

use crate::error::InputError;

use super::MAX_POINTS;

/// Most shards a study may be split into (as many as a grid may have points).
pub const MAX_SHARDS: usize = MAX_POINTS;

/// Seed of the shuffle: fixed, so the partition is a function of n alone.
const SEED: u64 = 0x6d6f_7669_6e67_6d61; // "movingma"

/// One shard of a study: part `index` of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shard {
    /// I, 0 ≤ I < N.
    pub index: usize,
    /// N, 1 ≤ N ≤ [`MAX_SHARDS`].
    pub count: usize,
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

fn shard_error(message: impl Into<String>) -> InputError {
    InputError::new("shard", message)
}

impl Shard {
    /// The whole study as one shard, 0/1.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`.
    ///
    /// # Errors
    /// `count` outside 1 ..= [`MAX_SHARDS`], or `index` not below `count`. The error's field
    /// is `shard`.
    pub fn new(index: usize, count: usize) -> Result<Shard, InputError> {
        if !(1..=MAX_SHARDS).contains(&count) {
            return Err(shard_error(format!(
                "the number of shards N must be in 1 ..= {MAX_SHARDS} (got {count})"
            )));
        }
        if index >= count {
            return Err(shard_error(format!(
                "the shard index I must be in 0 ..= N-1 = {} (got {index}; shards count from 0)",
                count - 1
            )));
        }
        Ok(Shard { index, count })
    }

    /// Parses `I/N` (decimal, 0 ≤ I < N ≤ [`MAX_SHARDS`]).
    ///
    /// # Errors
    /// Not of the form `I/N`, or out of range (see [`Shard::new`]).
    pub fn parse(spec: &str) -> Result<Shard, InputError> {
        let number = |s: &str| -> Option<usize> {
            let s = s.trim();
            (!s.is_empty() && s.len() <= 12 && s.bytes().all(|b| b.is_ascii_digit()))
                .then(|| s.parse().ok())
                .flatten()
        };
        let parsed = spec
            .split_once('/')
            .and_then(|(i, n)| Some((number(i)?, number(n)?)));
        match parsed {
            Some((i, n)) => Shard::new(i, n),
            None => Err(shard_error(format!(
                "expected I/N with 0 <= I < N <= {MAX_SHARDS}, or `slurm` (got {:?})",
                crate::error::escape(spec)
            ))),
        }
    }

    /// The shard of a Slurm array task: I = `SLURM_ARRAY_TASK_ID` − `SLURM_ARRAY_TASK_MIN`
    /// (0 when unset) and N = `SLURM_ARRAY_TASK_COUNT`; `var` looks a variable up (e.g.
    /// `|k| std::env::var(k).ok()`). The array must be a contiguous range of task ids
    /// (`--array=0-15`, or `1-16`; a `%` limit on running tasks is fine, a `:step` is not).
    ///
    /// # Errors
    /// A variable missing (not inside an array job) or not a number, or an array that is not
    /// a contiguous range. The error's field is `shard`.
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Shard, InputError> {
        let get = |name: &str, required: bool| -> Result<Option<usize>, InputError> {
            match var(name) {
                None if required => Err(shard_error(format!(
                    "`slurm` reads {name}, which is not set: run it inside a Slurm job array (sbatch --array=0-N), or give --shard I/N"
                ))),
                None => Ok(None),
                Some(v) => v.trim().parse::<usize>().map(Some).map_err(|_| {
                    shard_error(format!(
                        "{name}={:?} is not a whole number",
                        crate::error::escape(&v)
                    ))
                }),
            }
        };
        let id = get("SLURM_ARRAY_TASK_ID", true)?.unwrap_or(0);
        let count = get("SLURM_ARRAY_TASK_COUNT", true)?.unwrap_or(0);
        let min = get("SLURM_ARRAY_TASK_MIN", false)?.unwrap_or(0);
        let max = get("SLURM_ARRAY_TASK_MAX", false)?;
        let contiguous = max.is_none_or(|max| max >= min && max - min + 1 == count);
        if id < min || !contiguous || id - min >= count {
            return Err(shard_error(format!(
                "the job array is not a contiguous range of task ids (SLURM_ARRAY_TASK_ID={id}, MIN={min}, MAX={}, COUNT={count}); submit it as --array=0-{}",
                max.map_or("unset".to_string(), |m| m.to_string()),
                count.saturating_sub(1)
            )));
        }
        Shard::new(id - min, count)
    }

    /// The points of a grid of `n` points that belong to this shard, in grid order.
    pub fn points(&self, n: usize) -> Vec<usize> {
        let mut mine: Vec<usize> = shuffled(n)
            .into_iter()
            .skip(self.index)
            .step_by(self.count)
            .collect();
        mine.sort_unstable();
        mine
    }
}

/// SplitMix64: the next state and its output.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The points 0 … n−1 in the partition's fixed pseudo-random order.
fn shuffled(n: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    let mut state = SEED;
    for i in (1..n).rev() {
        let j = (splitmix64(&mut state) % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
    order
}

/// The partition of a grid of `n` points into `count` shards: element `I` lists the points
/// of shard `I/count`, in grid order (see the module docs). Every point is in exactly one
/// shard.
pub fn partition(n: usize, count: usize) -> Vec<Vec<usize>> {
    let count = count.max(1);
    let mut parts = vec![Vec::with_capacity(n / count + 1); count];
    for (p, i) in shuffled(n).into_iter().enumerate() {
        parts[p % count].push(i);
    }
    for part in &mut parts {
        part.sort_unstable();
    }
    parts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_is_in_exactly_one_shard_and_sizes_differ_by_at_most_one() {
        for (n, count) in [(1, 1), (3, 7), (12, 3), (12, 7), (1000, 16), (7, 7)] {
            let parts = partition(n, count);
            assert_eq!(parts.len(), count);
            let mut seen = vec![0_u32; n];
            for (k, part) in parts.iter().enumerate() {
                assert!(part.windows(2).all(|w| w[0] < w[1]), "grid order");
                assert_eq!(*part, Shard::new(k, count).unwrap().points(n));
                for &i in part {
                    seen[i] += 1;
                }
            }
            assert!(seen.iter().all(|&s| s == 1), "n = {n}, N = {count}");
            let sizes: Vec<usize> = parts.iter().map(Vec::len).collect();
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(hi - lo <= 1 && *lo == n / count, "{sizes:?}");
        }
        // One shard is the whole grid; fewer points than shards leaves some empty.
        assert_eq!(Shard::WHOLE.points(5), [0, 1, 2, 3, 4]);
        assert_eq!(partition(3, 7).iter().filter(|p| p.is_empty()).count(), 4);
    }

    /// The case plain round-robin gets wrong: the first axis (10 values, cost 1 … 10 per
    /// point, e.g. a mesh of 20 … 200 elements) varies fastest and N = 10 divides it. Round-
    /// robin gives shard k only cost k+1: the busiest shard does 10/5.5 = 1.82× the mean.
    /// The shuffled deal gives each shard a uniform sample of 100 of the 1000 points: the
    /// cost per point has mean 5.5 and standard deviation 2.87, so a shard's total is
    /// 550 ± 2.87·√100·√(1 − 100/1000) = 550 ± 27 (5 %); 15 % is more than 2.5 σ for the
    /// busiest of 10 shards. The partition is fixed, so this cannot flake.
    #[test]
    fn the_shuffled_deal_balances_a_cost_that_grows_along_the_fastest_axis() {
        let cost = |i: usize| (i % 10 + 1) as f64;
        let mean = (0..1000).map(cost).sum::<f64>() / 10.0;
        let worst = |parts: &[Vec<usize>]| {
            parts
                .iter()
                .map(|p| p.iter().map(|&i| cost(i)).sum::<f64>())
                .fold(0.0, f64::max)
                / mean
        };
        let round_robin: Vec<Vec<usize>> = (0..10)
            .map(|k| (0..1000).filter(|i| i % 10 == k).collect())
            .collect();
        assert!((worst(&round_robin) - 10.0 / 5.5).abs() < 1e-12);
        let shuffled = worst(&partition(1000, 10));
        println!("busiest shard: shuffled {shuffled:.4} × the mean, round-robin 1.8182 ×");
        assert!(shuffled < 1.15, "busiest shard {shuffled} × the mean");
    }

    /// The partition is part of the shards' file format: shards run by one build must merge
    /// with another of the same version. These values come from an independent Python
    /// implementation of the documented algorithm (SplitMix64 with Steele et al.'s constants
    /// from the seed 0x6d6f76696e676d61, Fisher–Yates from the last position down with
    /// j = next % (i + 1), then position p to shard p mod N).
    #[test]
    fn the_partition_is_the_documented_shuffle() {
        assert_eq!(
            partition(12, 3),
            [vec![4, 5, 6, 10], vec![0, 1, 2, 7], vec![3, 8, 9, 11]]
        );
        assert_eq!(
            partition(10, 4),
            [vec![4, 5, 7], vec![1, 3, 9], vec![0, 8], vec![2, 6]]
        );
    }

    #[test]
    fn shards_parse_as_i_over_n_and_refuse_out_of_range() {
        assert_eq!(Shard::parse("2/7").unwrap(), Shard { index: 2, count: 7 });
        assert_eq!(Shard::parse(" 0 / 1 ").unwrap(), Shard::WHOLE);
        assert_eq!(Shard::parse("2/7").unwrap().to_string(), "2/7");
        for (bad, needle) in [
            ("7/7", "0 ..= N-1 = 6"),
            ("0/0", "1 ..= 1000000"),
            ("0/1000001", "1 ..= 1000000"),
            ("1", "expected I/N"),
            ("-1/3", "expected I/N"),
            ("a/b", "expected I/N"),
            ("1/3/4", "expected I/N"),
            ("99999999999999999999/3", "expected I/N"),
        ] {
            let e = Shard::parse(bad).unwrap_err();
            assert_eq!(e.field, "shard");
            assert!(e.message.contains(needle), "{bad}: {e}");
        }
    }

    #[test]
    fn a_slurm_array_task_is_its_offset_from_the_first_task() {
        fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
            move |k| {
                vars.iter()
                    .find(|(name, _)| *name == k)
                    .map(|(_, v)| v.to_string())
            }
        }
        let s = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
        ]));
        assert_eq!(s.unwrap(), Shard { index: 3, count: 4 });
        // --array=1-16: task 1 is shard 0.
        let s = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "16"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "16"),
        ]));
        assert_eq!(
            s.unwrap(),
            Shard {
                index: 0,
                count: 16
            }
        );
        for (vars, needle) in [
            (&[][..], "SLURM_ARRAY_TASK_ID, which is not set"),
            (
                &[("SLURM_ARRAY_TASK_ID", "2")][..],
                "SLURM_ARRAY_TASK_COUNT, which is not set",
            ),
            (
                &[
                    ("SLURM_ARRAY_TASK_ID", "x"),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                ][..],
                "not a whole number",
            ),
            // --array=0-6:2: ids 0, 2, 4, 6 and a count of 4.
            (
                &[
                    ("SLURM_ARRAY_TASK_ID", "6"),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                    ("SLURM_ARRAY_TASK_MIN", "0"),
                    ("SLURM_ARRAY_TASK_MAX", "6"),
                ][..],
                "contiguous",
            ),
        ] {
            let e = Shard::from_slurm(env(vars)).unwrap_err();
            assert_eq!(e.field, "shard");
            assert!(e.message.contains(needle), "{e}");
        }
    }
}
