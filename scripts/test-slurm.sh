#!/usr/bin/env bash
# A sharded sweep on a real Slurm: submits examples/slurm/sweep-array.sbatch as a job array of
# 4 shards and examples/slurm/merge.sbatch after it (--dependency=afterok), waits for the
# merge, and compares its results.csv, plots and sweep.json byte for byte with the same sweep
# run locally in one piece. Needs a running cluster (scripts/start-slurm.sh starts a one-node
# one) whose nodes see /tmp of this machine; scripts/test.sh runs it when `sinfo` answers.
set -euo pipefail
cd "$(dirname "$0")/.."

fail() {
  printf 'test-slurm: %s\n' "$*" >&2
  exit 1
}

command -v sbatch >/dev/null || fail "sbatch is not installed (scripts/start-slurm.sh sets up a one-node cluster)"
sinfo -h >/dev/null 2>&1 || fail "no Slurm controller answers (scripts/start-slurm.sh starts one)"
mm=$PWD/target/release/moving-mass
[ -x "$mm" ] || cargo build --release -p moving-mass-cli
export MOVING_MASS=$mm

work=$(mktemp -d /tmp/moving-mass-slurm.XXXXXX)
chmod 755 "$work"
trap 'rm -rf "$work"' EXIT
# table2-unshaped with 20 elements: 12 points, a second or two in all.
"$mm" example table2-unshaped | sed 's/^elements = 200 /elements = 20 /' >"$work/small.toml"
grep -q '^elements = 20 ' "$work/small.toml" || fail "the example no longer has elements = 200"
args=(--vary profile.decel_time=0:0.5:0.1 --vary load.mass=60,70 --tie profile.accel_time=profile.decel_time)

jid=$(sbatch --parsable --array=0-3 --chdir="$work" --output="$work/sweep-%A_%a.out" \
  examples/slurm/sweep-array.sbatch "$work/study" "$work/small.toml" "${args[@]}")
echo "test-slurm: submitted the array as job $jid; waiting for the merge"
if ! timeout 600 sbatch --wait --kill-on-invalid-dep=yes --dependency="afterok:$jid" \
  --chdir="$work" --output="$work/merge.out" examples/slurm/merge.sbatch "$work/study"; then
  tail -n 5 "$work"/*.out >&2 || true
  fail "the array or the merge job failed (job $jid)"
fi
cat "$work/merge.out"

"$mm" sweep "$work/small.toml" "${args[@]}" --out "$work/local" --quiet >/dev/null
for f in results.csv rms.svg rms.png sweep.json; do
  cmp "$work/local/$f" "$work/study/merged/$f" || fail "$f of the Slurm run differs from the local run's"
done
shards=$(ls -d "$work"/study/shard-* | wc -l)
[ "$shards" -eq 4 ] || fail "expected 4 shard directories, found $shards"
echo "test-slurm: 4 shards on Slurm merged byte-identical to the local sweep ($(wc -l <"$work/local/results.csv") lines of results.csv, rms.svg, rms.png, sweep.json)"

# Shard 2 as a kill leaves it (one point in its journal, no results.csv), resubmitted alone.
s2=$work/study/shard-2
head -n 2 "$s2/.sweep-journal.csv" >"$s2/cut" && mv "$s2/cut" "$s2/.sweep-journal.csv"
rm "$s2/results.csv"
MM_SHARDS=4 timeout 600 sbatch --wait --array=2 --chdir="$work" --output="$work/resume.out" \
  examples/slurm/sweep-array.sbatch "$work/study" "$work/small.toml" "${args[@]}" >/dev/null \
  || fail "the resubmitted shard 2 failed: $(cat "$work/resume.out")"
grep -q 'shard 2/4 of a 12-point grid: 3 points (2 computed, 1 from the journal)' "$work/resume.out" \
  || fail "shard 2 did not resume from its journal: $(cat "$work/resume.out")"
"$mm" merge "$work"/study/shard-* --out "$work/merged2" >/dev/null
for f in results.csv rms.svg rms.png sweep.json; do
  cmp "$work/local/$f" "$work/merged2/$f" || fail "$f after resuming shard 2 differs from the local run's"
done
echo "test-slurm: shard 2, cut to one point and resubmitted alone, resumed (2 computed, 1 from the journal); merged again byte-identical"
