#!/usr/bin/env bash
# Issue 14: the continuous FE scheme against OpenSees on Example-1 (200 elements, Δt = 1e-3 s,
# 3 000 steps), whole process each, best of REPEATS (default 5):
#
#   cargo build --release && scripts/bench-opensees.sh [REPEATS]
#
# OpenSees (openseespy, pip-installed into a venv under target/ on first use; it needs Debian's
# libblas3 and liblapack3: apt-get install libblas3 liblapack3) runs scripts/opensees_example1.py:
# the same beam, mesh, Newmark parameters and step, with the mass as a moving force (OpenSees
# has no moving mass), factorized once. moving-mass runs `simulate
# scenarios/example1-continuous.toml --json` (the moving mass with all its terms, the summary
# with f_1m). Outputs: neither side writes a file. OpenSees reads the mid-span deflection after
# every step (one analyze(1) per step) and prints its minimum; moving-mass keeps every sample
# in memory (the time series it would write with --out), reduces them to the summary (rms by
# region, peaks, f_1m by a Lanczos solve, about 2 % of its instructions) and prints it as JSON:
# it does at least the work OpenSees does. Both wall time and CPU time (user + sys) are
# reported: on a loaded machine the CPU time is the fairer measure. The same move as a force
# in moving-mass checks that the two models agree (minimum mid-span deflection). OpenSees is
# not a test dependency.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET=${CARGO_TARGET_DIR:-target}
BIN=${BIN:-$TARGET/release/moving-mass}
REPEATS=${1:-5}
VENV=$TARGET/opensees-venv
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q openseespy
fi
if ! "$VENV/bin/python" -c 'import openseespy.opensees' >/dev/null 2>&1; then
  echo "openseespy does not import: it needs libblas3 and liblapack3 (apt-get install libblas3 liblapack3)" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed 's/^model = "mass" .*/model = "force"/' scenarios/example1-continuous.toml > "$work/force.toml"
grep -q '^model = "force"' "$work/force.toml"

python3 - "$BIN" "$VENV/bin/python" "$REPEATS" "$work/force.toml" <<'PY'
import json, os, resource, subprocess, sys, time

bin_, py, repeats, force = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]

def timed(cmd):
    """(wall s, cpu s, stdout) of one run of cmd, cpu = the child's user + sys."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall, cpu, out

def best(cmd):
    runs = [timed(cmd) for _ in range(repeats)]
    return min(r[0] for r in runs), min(r[1] for r in runs), runs[0][2]

ours = [bin_, "simulate", "scenarios/example1-continuous.toml", "--json"]
ow, oc, _ = best(ours)
sw, sc, out = best([py, "scripts/opensees_example1.py", "200"])
ops = json.loads(out.strip().splitlines()[0])
mine = json.loads(subprocess.run([bin_, "simulate", force, "--json"], check=True,
                                 capture_output=True, text=True).stdout)
load = open("/proc/loadavg").read().split()[:3]
print(f"Example-1, 200 elements, dt = 1e-3 s, {ops['steps']} steps; best of {repeats}; load {' '.join(load)}")
print(f"  moving-mass (continuous, moving mass)  wall {ow*1e3:8.1f} ms   cpu {oc*1e3:8.1f} ms")
print(f"  OpenSees (moving force, factor once)    wall {sw*1e3:8.1f} ms   cpu {sc*1e3:8.1f} ms"
      f"   (its own timer: transient {ops['transient_s']*1e3:.1f} ms, process {ops['process_s']*1e3:.1f} ms)")
print(f"  ratio OpenSees / moving-mass: wall {sw/ow:.0f}x, cpu {sc/oc:.0f}x")
w_o, w_m = ops["min_midspan_deflection_m"], mine["min_deflection_m"]
print(f"  same move as a force: min mid-span deflection OpenSees {w_o:.6e} m, moving-mass {w_m:.6e} m"
      f" (rel. diff {w_o/w_m-1:+.2e})")
PY
