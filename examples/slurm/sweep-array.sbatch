#!/usr/bin/env bash
# One shard of a moving-mass sweep per task of a Slurm job array; merge.sbatch, submitted to
# run after the whole array has succeeded, joins them into the files of the unsharded sweep.
#
#   jid=$(sbatch --parsable --array=0-15 examples/slurm/sweep-array.sbatch STUDY_DIR \
#           scenario.toml --vary profile.decel_time=0:1.5:0.01 --vary beam.length=5,7.5,10 \
#           --tie profile.accel_time=profile.decel_time)
#   sbatch --dependency=afterok:$jid examples/slurm/merge.sbatch STUDY_DIR
#
# The arguments after STUDY_DIR are the sweep's own (scenario or --example, --vary, --tie);
# task I of an array of N writes STUDY_DIR/shard-I (`--shard slurm` reads the task id and the
# array size). The array must be a contiguous range (--array=0-15 or 1-16; a %4 limit on the
# running tasks is fine). A task that was killed or timed out resumes from its journal when
# run again with the same arguments: `scontrol requeue JOBID_5`, or a new submission of just
# that task, which must then be told N: `MM_SHARDS=16 sbatch --array=5 ...` (the shard is then
# SLURM_ARRAY_TASK_ID/MM_SHARDS, so such arrays count from 0). Paths must be on a file system
# every node sees. MOVING_MASS names the binary (default: moving-mass on PATH).
#SBATCH --job-name=mm-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=mm-sweep-%A_%a.out
set -euo pipefail

[ $# -ge 2 ] || { echo "usage: sbatch --array=0-N $0 STUDY_DIR SWEEP_ARGS..." >&2; exit 2; }
study=$1
shift
mm=${MOVING_MASS:-moving-mass}
# Points run in parallel on the CPUs Slurm gave this task, no more.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
task=${SLURM_ARRAY_TASK_ID:?not inside a job array}
shard=slurm
if [ -n "${MM_SHARDS:-}" ]; then
  shard=$task/$MM_SHARDS
fi
mkdir -p "$study"
exec "$mm" sweep "$@" --shard "$shard" --out "$study/shard-$task" --quiet
