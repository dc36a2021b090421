#!/usr/bin/env bash
# Sweep throughput: points per second with 1 thread and with every core, and the speed-up.
#
#   cargo build --release && scripts/bench-sweep.sh [REPEATS]
#
# Two sweeps: the 31-point t_d sweep of table2-unshaped (n_fe = 200, t_d = 0:1.5:0.05, t_a = t_d)
# and a 1000-point grid, 40 t_d values x 25 masses on table2-unshaped with n_fe = 50 (nodal, then
# the modal scheme at a 5 ms step). Each is run
# REPEATS times (default 3) into a fresh directory; the best time is kept (other load on the
# machine only ever slows a run down). Times are the sweep's own (`--json` "seconds": the points,
# the journal, results.csv and the plots).
#
# SWEEPS=modal runs only the modal-scheme grid (the issue-14 goal), SWEEPS=all (default) all three.
set -euo pipefail
SWEEPS=${SWEEPS:-all}
BIN=${BIN:-${CARGO_TARGET_DIR:-target}/release/moving-mass}
REPEATS=${1:-3}
CORES=$(nproc)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$BIN" example table2-unshaped | sed 's/^elements = 200 /elements = 50  /' > "$work/small.toml"
grep -q '^elements = 50 ' "$work/small.toml"

seconds() { # threads, sweep args...: one run into $work/out, its "seconds"
  local threads=$1; shift
  RAYON_NUM_THREADS=$threads "$BIN" sweep "$@" --out "$work/out" --quiet --json |
    sed -n 's/^ *"seconds": *\([0-9.e-]*\),*$/\1/p'
}

min() { awk -v a="$1" -v b="$2" 'BEGIN{ if (a == "" || b < a) print b; else print a }'; }

# Best total time of a fresh sweep, then best time of a re-run that finds every point in the
# journal (the fixed cost: reading the journal, writing results.csv and the plots).
best_seconds() { # threads, sweep args...
  local threads=$1; shift
  local best="" fixed=""
  for _ in $(seq "$REPEATS"); do
    rm -rf "$work/out"
    best=$(min "$best" "$(seconds "$threads" "$@")")
    fixed=$(min "$fixed" "$(seconds "$threads" "$@")")
  done
  echo "$best $fixed"
}

report() { # name, points, sweep args...
  local name=$1 points=$2; shift 2
  local r1 rn
  r1=$(best_seconds 1 "$@")
  rn=$(best_seconds "$CORES" "$@")
  awk -v n="$name" -v p="$points" -v r1="$r1" -v rn="$rn" -v c="$CORES" 'BEGIN{
    split(r1, x, " "); split(rn, y, " ");
    a = x[1]; b = y[1]; fa = x[2]; fb = y[2];
    printf "%s, %d points:\n", n, p;
    printf "  whole sweep   1 thread %7.3f s = %7.1f points/s   %d threads %7.3f s = %7.1f points/s   speed-up %.2fx\n", a, p/a, c, b, p/b, a/b;
    printf "  points only   1 thread %7.3f s = %7.1f points/s   %d threads %7.3f s = %7.1f points/s   speed-up %.2fx   (fixed cost %.3f s: results.csv + plots)\n", a-fa, p/(a-fa), c, b-fb, p/(b-fb), (a-fa)/(b-fb), fb }'
}

echo "moving-mass sweep benchmark on $CORES cores ($(uname -m)), best of $REPEATS; load: $(cut -d' ' -f1-3 /proc/loadavg)"
[ "$SWEEPS" = modal ] || report "table2-unshaped t_d sweep (n_fe=200)" 31 --example table2-unshaped \
  --vary profile.decel_time=0:1.5:0.05 --tie profile.accel_time=profile.decel_time
[ "$SWEEPS" = modal ] || report "40x25 t_d x mass grid (n_fe=50)" 1000 "$work/small.toml" \
  --vary profile.decel_time=0:1.4625:0.0375 --vary load.mass=20:140:5 \
  --tie profile.accel_time=profile.decel_time
# the same grid with the modal scheme (issue 14) at the nodal run's residual step, 5 ms
# (20 modes, the default's minimum)
sed 's/^residual_step .*//; s/^scheme = "nodal" .*/scheme = "modal"\ntime_step = 0.005/' "$work/small.toml" > "$work/modal.toml"
grep -q '^scheme = "modal"' "$work/modal.toml"
report "40x25 t_d x mass grid (n_fe=50), modal scheme, dt = 5 ms" 1000 "$work/modal.toml" \
  --vary profile.decel_time=0:1.4625:0.0375 --vary load.mass=20:140:5 \
  --tie profile.accel_time=profile.decel_time
