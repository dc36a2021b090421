#!/usr/bin/env bash
# Overhead of the Python package: `moving_mass.simulate` of example1 against the library's own
# time for the same work (validation + simulate, `crates/moving-mass/examples/simulate_timing.rs`).
# Both are timed the same way: one warm-up, then REPEATS runs (default 51); median and best.
#
#   scripts/test.sh            # once, to build target/py-venv with the package
#   scripts/bench-python.sh [REPEATS]
#
# PYTHON (default target/py-venv/bin/python) must have moving_mass installed.
set -euo pipefail
cd "$(dirname "$0")/.."
REPEATS=${1:-51}
PYTHON=${PYTHON:-target/py-venv/bin/python}
[ -x "$PYTHON" ] || { echo "bench-python.sh: $PYTHON not found: run scripts/test.sh first" >&2; exit 1; }

rust=$(cargo run --quiet --release -p moving-mass --example simulate_timing -- scenarios/example1.toml "$REPEATS")
py=$("$PYTHON" - "$REPEATS" <<'PY'
import sys, timeit
import moving_mass as mm
n = int(sys.argv[1])
s = mm.Scenario.load("scenarios/example1.toml")
mm.simulate(s)
t = sorted(timeit.repeat(lambda: mm.simulate(s), number=1, repeat=n))
print(f"median_s {t[len(t) // 2]:.6e} best_s {t[0]:.6e} runs {n}")
PY
)
echo "library (Rust) : $rust"
echo "moving_mass    : $py"
python3 - "$rust" "$py" <<'PY'
import sys
r, p = (dict(zip(x.split()[::2], x.split()[1::2])) for x in sys.argv[1:])
for k in ("median_s", "best_s"):
    print(f"overhead ({k[:-2]}): {100 * (float(p[k]) / float(r[k]) - 1):+.1f} %")
PY
