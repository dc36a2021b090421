#!/usr/bin/env bash
# Joins the shards that sweep-array.sbatch wrote into STUDY_DIR/merged: results.csv and the
# plots byte for byte as an unsharded `moving-mass sweep` writes them. Submit it with
# --dependency=afterok:ARRAY_JOB_ID (see sweep-array.sbatch). merge checks that the shards
# are of one sweep and that every shard is there once; a missing one is named.
#SBATCH --job-name=mm-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=mm-merge-%j.out
#SBATCH --kill-on-invalid-dep=yes
set -euo pipefail

[ $# -eq 1 ] || { echo "usage: sbatch --dependency=afterok:JOB $0 STUDY_DIR" >&2; exit 2; }
study=$1
mm=${MOVING_MASS:-moving-mass}
exec "$mm" merge "$study"/shard-* --out "$study/merged"
